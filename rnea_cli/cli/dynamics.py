"""``rnea terms``, ``rnea fd`` and ``rnea simulate``: the equation of motion beyond τ."""

from __future__ import annotations

import math
import sys
from enum import Enum
from pathlib import Path
from typing import Annotated

import typer

from ..errors import Location, SpecError
from . import command_set, emit, fail, load, select
from .options import DigitsOpt, Format, FormatOpt, SpecArg, StateOpt, StrictOpt

commands = command_set()


class Torque(str, Enum):
    zero = "zero"
    gravity_comp = "gravity-comp"


TorqueOpt = Annotated[
    Torque,
    typer.Option("--torque", help="Joint torques during the motion: zero (passive) or gravity-comp (τ = g(q))."),
]
OneStateOpt = Annotated[str, typer.Option("--state", "-s", help="The state whose q and q̇ start the motion.", show_default=False)]
DurationOpt = Annotated[float, typer.Option("--duration", help="Time to simulate, s.", show_default=False)]
StepOpt = Annotated[float, typer.Option("--dt", help="Fixed RK4 step, s; must divide the duration.", show_default=False)]
OutputOpt = Annotated[
    Path, typer.Option("--output", "-o", help="CSV file to write (atomically), or - for stdout.", show_default=False)
]


def _batch(robot, states):
    """q, q̇, q̈ (N, n) and the loads (N, n, 6) of the states, as one batch."""
    import numpy as np

    q, qd, qdd = (np.array([getattr(s, key) for s in states]) for key in ("q", "qd", "qdd"))
    none = np.zeros((robot.n, 6))
    loads = np.array([none if s.loads is None else s.loads for s in states])
    link_loads = np.array([none if s.link_loads is None else s.link_loads for s in states])
    return q, qd, qdd, loads, link_loads


def _ensure_finite(robot, states, values, what: str) -> None:
    from ..solve import OVERFLOW_HINT, first_non_finite

    found = first_non_finite(values, len(states), robot.n)
    if found:
        k, i, _ = found
        raise SpecError(
            states[k].location or Location("<states>"),
            f"state {states[k].name!r}: {what} at joint {robot.joints[i].name!r} is not finite " + OVERFLOW_HINT,
        )


@commands.command()
def terms(
    spec_path: SpecArg,
    state: StateOpt = None,
    format: FormatOpt = Format.table,
    digits: DigitsOpt = None,
    strict: StrictOpt = False,
) -> None:
    """The equation of motion per state: M(q), C(q, q̇) q̇, g(q), and their sum against RNEA's τ."""
    import numpy as np

    from .. import output
    from ..dynamics import equation_terms

    try:
        spec = load(spec_path, strict)
        states = select(spec, state, spec_path)
        q, qd, qdd, loads, link_loads = _batch(spec.robot, states)
        with np.errstate(all="ignore"):
            result = equation_terms(spec.robot, q, qd, qdd, loads=loads, link_loads=link_loads)
        for what, values in (("M(q)", result.M), ("C(q, q̇)", result.C), ("τ", result.tau), ("M q̈", result.inertial),
                             ("C q̇", result.coriolis), ("g(q)", result.gravity), ("the load torque", result.loads)):
            _ensure_finite(spec.robot, states, values, what)
    except SpecError as error:
        fail(error)
    def draw(console) -> None:
        from .render import terms_tables

        terms_tables(console, spec.robot, states, result, digits)

    emit(format, csv=lambda: output.terms_csv(spec.robot, states, result, digits),
         json=lambda: output.terms_json(spec.robot, states, result, digits), table=draw)


def _tau_states(spec, names: list[str] | None, path) -> list:
    """The states rnea fd evaluates: those named (each must give tau:), else all that give tau:."""
    states = select(spec, names, path)
    if names:
        missing = [s for s in states if s.tau is None]
        if missing:
            given = ", ".join(s.name for s in spec.states if s.tau is not None) or "none"
            raise SpecError(Location("--state"), f"state {missing[0].name!r} gives no 'tau:' (rnea fd needs the "
                            f"torques; states with tau: {given})")
        return states
    states = [s for s in states if s.tau is not None]
    if not states:
        raise SpecError(Location(str(path)), "no state gives 'tau:' (rnea fd needs the torques: give a state "
                        "'tau: [...]' instead of 'qdd:')", "states")
    return states


@commands.command()
def fd(
    spec_path: SpecArg,
    state: StateOpt = None,
    format: FormatOpt = Format.table,
    digits: DigitsOpt = None,
    strict: StrictOpt = False,
) -> None:
    """Forward dynamics: the accelerations q̈ = M⁻¹(τ − C q̇ − g) that each state's torques (tau:) produce."""
    import numpy as np

    from .. import output

    try:
        spec = load(spec_path, strict)  # the loader solves every tau: state for its q̈ (spec.py)
        states = _tau_states(spec, state, spec_path)
    except SpecError as error:
        fail(error)
    qdd = np.array([s.qdd for s in states])
    def draw(console) -> None:
        from .render import fd_tables

        fd_tables(console, spec.robot, states, qdd, digits)

    emit(format, csv=lambda: output.fd_csv(spec.robot, states, qdd, digits),
         json=lambda: output.fd_json(spec.robot, states, qdd, digits), table=draw)


def _positive_seconds(value: float, option: str) -> None:
    if not math.isfinite(value) or value <= 0:
        raise SpecError(Location(option), f"must be a positive number of seconds; got {value}")


@commands.command()
def simulate(
    spec_path: SpecArg,
    state: OneStateOpt,
    duration: DurationOpt,
    dt: StepOpt,
    output_path: OutputOpt,
    torque: TorqueOpt = Torque.zero,
    strict: StrictOpt = False,
) -> None:
    """Integrate forward dynamics from a state's q, q̇ (fixed-step RK4) and write t, q, q̇, q̈ as CSV.

    The drift of the conserved energy goes to stderr: T + V for the passive motion (--torque zero),
    the kinetic energy T under gravity compensation (the robot then moves as if without gravity).
    """
    from ..simulate import MAX_STEPS, SimulationError, energy_drift, simulate as integrate, trajectory_csv

    try:
        _positive_seconds(duration, "--duration")
        _positive_seconds(dt, "--dt")
        steps = round(duration / dt)
        if steps < 1 or abs(steps * dt - duration) > 1e-9 * duration:
            raise SpecError(Location("--dt"), f"must divide --duration into whole steps; {duration:g} / {dt:g} = "
                            f"{duration / dt:.6g}")
        if steps > MAX_STEPS:
            raise SpecError(Location("--dt"), f"{steps} steps; at most {MAX_STEPS} (a larger --dt or a shorter "
                            "--duration)")
        spec = load(spec_path, strict)
        (start,) = select(spec, [state], spec_path)
        if start.loads is not None or start.link_loads is not None:
            raise SpecError(start.location or Location(str(spec_path)), f"state {start.name!r}: has external loads; "
                            "rnea simulate integrates the robot without loads (pick a state without them)")
        try:
            trajectory = integrate(spec.robot, start.q, start.qd, duration, dt, torque.value)
        except SimulationError as exc:
            raise SpecError(start.location or Location(str(spec_path)),
                            f"state {start.name!r}: simulation stopped at t = {exc.t:g} s: {exc.message}") from None
        text = trajectory_csv(spec.robot, trajectory)
        if str(output_path) != "-":
            from ..atomic import write_atomic

            write_atomic(output_path, text)
    except SpecError as error:
        fail(error)
    if str(output_path) == "-":
        sys.stdout.write(text)
    absolute, relative = energy_drift(spec.robot, trajectory)
    why = "passive motion" if torque is Torque.zero else "gravity compensation: the robot moves as without gravity"
    typer.echo(
        f"simulated state {start.name!r}: {steps} RK4 steps of {dt:g} s to t = {steps * dt:g} s, torque {torque.value}; "
        f"{trajectory.conserved_name} ({why}) drifts by max |E(t) − E(0)| = {absolute:.3e} J, "
        f"relative {relative:.3e}",
        err=True,
    )


# --- motor-side torque for rnea solve (drives declared in the spec) --------------------------------

def motor_columns(robot, results):
    """(motor τ without gravity, with gravity), each (N, n) N·m, when the spec declares a drive; else None."""
    from ..drives import has_drives, motor_torques

    if not results or not has_drives(robot):
        return None
    import numpy as np

    qd, qdd = (np.array([getattr(r.state, key) for r in results]) for key in ("qd", "qdd"))
    return tuple(motor_torques(robot, np.array([getattr(r, key) for r in results]), qd, qdd)
                 for key in ("no_gravity", "gravity"))


# --- joint reaction wrenches for rnea solve --wrenches -----------------------------------------------

WrenchesOpt = Annotated[
    bool,
    typer.Option("--wrenches", help="Also the joint reaction forces (N) and moments (N·m): link i−1 on link i."),
]


def state_wrenches(robot, results):
    """dynamics.JointWrenches of the solved states (with their loads), batched; None without states."""
    if not results:
        return None
    import numpy as np

    from ..dynamics import joint_wrenches

    states = [r.state for r in results]
    q, qd, qdd, loads, link_loads = _batch(robot, states)
    with np.errstate(all="ignore"):
        wrenches = joint_wrenches(robot, q, qd, qdd, loads=loads, link_loads=link_loads)
    for values in (wrenches.base, wrenches.base_no_gravity, wrenches.link, wrenches.link_no_gravity):
        _ensure_finite(robot, states, values, "the reaction wrench")
    return wrenches
