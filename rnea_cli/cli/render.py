"""Rich rendering of results for people at a terminal."""

from __future__ import annotations

import math

import numpy as np

from rich import box
from rich.console import Console
from rich.table import Table
from rich.text import Text

from ..model import Robot
from ..solve import StateResult

TABLE_DIGITS = 4


def _vector(values, digits: int) -> str:
    return "[" + ", ".join(_number(v, digits) for v in values) + "]"


def _number(value: float, digits: int) -> str:
    if abs(value) >= 1e9:  # fixed point would print dozens of meaningless digits
        return f"{value:.{digits}e}"
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text  # no "-0.0000"


def torque_tables(console: Console, robot: Robot, results: list[StateResult], digits: int | None, motor=None) -> None:
    """``motor``: (N, n) motor-side torques with gravity (drives.py), an extra column; None: no drives."""
    digits = TABLE_DIGITS if digits is None else digits
    g = robot.gravity
    console.print(Text(f"{robot.name}", style="bold"), Text(f"  gravity {_vector(g, 3)} m/s²", style="dim"), soft_wrap=True)
    for k, result in enumerate(results):
        state = result.state
        console.print()
        console.print(Text(f"State {state.name}", style="bold cyan"), soft_wrap=True)
        for label, values in (("q", state.q), ("q̇", state.qd), ("q̈", state.qdd)):
            console.print(f"  {label} = {_vector(values, digits)}")
        if state.loads is not None or state.link_loads is not None:
            console.print("  external loads applied (see the spec)")
        table = Table(show_edge=True, header_style="bold")
        for heading in ("joint", "type", "unit"):
            table.add_column(heading, overflow="fold")
        for heading in ("τ without gravity", "τ with gravity", "gravity share"):
            table.add_column(heading, justify="right", overflow="fold")  # fold, never cut a number
        if motor is not None:
            table.add_column("motor τ_m (N·m)", justify="right", overflow="fold")
        for i, joint in enumerate(robot.joints):
            share = result.gravity[i] - result.no_gravity[i]
            table.add_row(
                joint.name,
                joint.kind.name,
                joint.kind.effort_unit,
                *(_number(v, digits) for v in (result.no_gravity[i], result.gravity[i], share)),
                *([] if motor is None else [_number(motor[k][i], digits)]),
            )
        console.print(table)


def _com_in_link(joint) -> str:
    com_link = joint.link_rotation.T @ (joint.com - joint.link_translation)
    return ", ".join(f"{c:g}" for c in np.round(com_link, 12) + 0.0)


def _dh_table(robot: Robot) -> Table:
    table = Table(header_style="bold", caption="lengths in m (CoM in the link frame), angles in degrees, mass in kg")
    for heading in ("#", "joint", "type", "a", "α", "d", "θ", "mass", "CoM"):
        table.add_column(heading, justify="left" if heading in ("joint", "type", "CoM") else "right")
    for i, (joint, row) in enumerate(zip(robot.joints, robot.dh), start=1):
        table.add_row(
            str(i), joint.name, joint.kind.name,
            f"{row.a:g}", f"{math.degrees(row.alpha):g}", f"{row.d:g}", f"{math.degrees(row.theta):g}",
            f"{joint.mass:g}", _com_in_link(joint),
        )
    return table


def _frames_table(spec) -> Table:
    """Explicit frames as the spec (or URDF) gave them: origin xyz, rpy and axis per joint."""
    table = Table(header_style="bold", caption="origin xyz in m and rpy in rad (parent link → joint), axis in the joint frame, mass in kg, CoM in m")
    for heading in ("#", "joint", "type", "xyz", "rpy", "axis", "mass", "CoM"):
        table.add_column(heading, justify="right" if heading in ("#", "mass") else "left", overflow="fold")
    raw = spec.document.data.get("joints", []) if isinstance(spec.document.data, dict) else []
    for i, joint in enumerate(spec.robot.joints):
        given = raw[i] if i < len(raw) and isinstance(raw[i], dict) else {}
        origin = given.get("origin") or {}
        table.add_row(
            str(i + 1), joint.name, joint.kind.name,
            _given(origin.get("xyz", [0, 0, 0])), _given(origin.get("rpy", [0, 0, 0])), _given(given.get("axis", [0, 0, 1])),
            f"{joint.mass:g}", _com_in_link(joint),
        )
    return table


def _given(values) -> str:
    return ", ".join(f"{v:g}" if isinstance(v, (int, float)) else str(v) for v in values)


def chain_summary(console: Console, spec_path: str, spec) -> None:
    robot = spec.robot
    console.print(Text(robot.name, style="bold"), soft_wrap=True)
    if robot.source:
        console.print(Text(f"source: {robot.source}", style="dim"), soft_wrap=True)
    if robot.convention == "frames":
        console.print(f"convention: explicit joint frames    gravity: {_vector(robot.gravity, 3)} m/s²")
        table = _frames_table(spec)
    else:
        console.print(f"convention: {robot.convention} DH    gravity: {_vector(robot.gravity, 3)} m/s²")
        table = _dh_table(robot)
    console.print(table)
    names = ", ".join(s.name for s in spec.states) or "none"
    console.print(f"states: {len(spec.states)} ({names})")
    console.print(Text(f"OK: {spec_path} is a valid spec with {robot.n} joints", style="green"), soft_wrap=True)


def check_report(console: Console, report) -> None:
    """One line per file; for a failing file, a table of what moved and the stale expectations."""
    values = len(report.checks)
    states = len({c.state for c in report.checks})
    if report.passed and not report.checks:
        console.print(Text(f"UNCHECKED {report.file}: no expected values", style="yellow"), soft_wrap=True)
    elif report.passed:
        noun = "state" if states == 1 else "states"
        console.print(Text(f"PASS {report.file}: {values} values in {states} {noun} within tolerance", style="green"), soft_wrap=True)
    else:
        failures = report.failures
        what = f"{len(failures)} of {values} values outside tolerance" if failures else "expectations do not match the model"
        console.print(Text(f"FAIL {report.file}: {what}", style="bold red"), soft_wrap=True)
    if report.failures:
        table = Table(header_style="bold", show_edge=False)  # fits 80 columns
        for heading in ("state", "joint", "column", "expected", "got", "difference", "tolerance"):
            justify = "left" if heading in ("state", "joint", "column") else "right"
            table.add_column(heading, justify=justify, overflow="fold", min_width=len(heading))  # never cut a number
        for c in report.failures:
            table.add_row(
                c.state, c.joint, c.column, f"{c.expected:.9g}", f"{c.got:.9g}",
                Text(f"{c.difference:+.2e}", style="red"), f"{c.allowed:.2e}",
            )
        console.print(table)
    for problem in report.problems:
        console.print(Text(f"  {problem}", style="red"), soft_wrap=True)
    if report.unchecked:
        style = "red" if report.require_all else "yellow"
        label = "unchecked (--require-all)" if report.require_all else "unchecked"
        console.print(Text(f"  {label}: {', '.join(report.unchecked)}", style=style), soft_wrap=True)


def check_summary(console: Console, reports, errors) -> None:
    passed = sum(r.passed for r in reports)
    unchecked = sum(len(r.unchecked) for r in reports)
    files = len(reports) + len(errors)
    line = f"{files} file{'s' if files != 1 else ''}: {passed} passed, {len(reports) - passed} failed, {len(errors)} bad input"
    if unchecked:
        line += f"; {unchecked} state{'s' if unchecked != 1 else ''} unchecked"
    style = "green" if passed == len(reports) and not errors else "bold red"
    console.print(Text(line, style=style), soft_wrap=True)


# --- dynamics beyond τ: rnea terms, rnea fd (cli/dynamics.py) ------------------------------------

def acceleration_unit(joint) -> str:
    return f"{joint.kind.variable_unit}/s²"


def _robot_line(console: Console, robot: Robot) -> None:
    console.print(Text(f"{robot.name}", style="bold"), Text(f"  gravity {_vector(robot.gravity, 3)} m/s²", style="dim"), soft_wrap=True)


def _state_lines(console: Console, state, rows, digits: int) -> None:
    console.print()
    console.print(Text(f"State {state.name}", style="bold cyan"), soft_wrap=True)
    for label, values in rows:
        console.print(f"  {label} = {_vector(values, digits)}", soft_wrap=True)
    if state.loads is not None or state.link_loads is not None:
        console.print("  external loads applied (see the spec)")


def _mass_matrix_unit(robot: Robot) -> str:
    kinds = {joint.kind.is_revolute for joint in robot.joints}
    if kinds == {True}:
        return "kg·m²"
    if kinds == {False}:
        return "kg"
    return "kg·m² (revolute rows and columns), kg·m (mixed), kg (prismatic)"


def terms_tables(console: Console, robot: Robot, states, terms, digits: int | None) -> None:
    """Per state: M(q) as a matrix, then τ = M q̈ + C q̇ + g (+ loads) term by term against RNEA's τ."""
    digits = TABLE_DIGITS if digits is None else digits
    _robot_line(console, robot)
    with_loads = bool(np.any(terms.loads != 0))
    for k, state in enumerate(states):
        rows = [("q", state.q), ("q̇", state.qd)]
        rows += [("q̈", state.qdd)] if state.tau is None else [("τ", state.tau), ("q̈ (from τ)", state.qdd)]
        _state_lines(console, state, rows, digits)
        console.print(f"  M(q), {_mass_matrix_unit(robot)}:", soft_wrap=True)
        matrix = Table(header_style="bold")
        matrix.add_column("", style="bold", overflow="fold")
        for joint in robot.joints:
            matrix.add_column(joint.name, justify="right", overflow="fold")
        for i, joint in enumerate(robot.joints):
            matrix.add_row(joint.name, *(_number(v, digits) for v in terms.M[k, i]))
        console.print(matrix)
        table = Table(header_style="bold")
        for heading in ("joint", "unit"):
            table.add_column(heading, overflow="fold")
        headings = ["M q̈", "C q̇", "g", *(["loads"] if with_loads else []), "sum", "τ (RNEA)"]
        for heading in headings:
            table.add_column(heading, justify="right", overflow="fold")
        for i, joint in enumerate(robot.joints):
            values = [terms.inertial[k, i], terms.coriolis[k, i], terms.gravity[k, i]]
            values += [terms.loads[k, i]] if with_loads else []
            values += [terms.sum[k, i], terms.tau[k, i]]
            table.add_row(joint.name, joint.kind.effort_unit, *(_number(v, digits) for v in values))
        console.print(table)


def fd_tables(console: Console, robot: Robot, states, qdd, digits: int | None) -> None:
    """Per state: the torques given and the accelerations they produce."""
    digits = TABLE_DIGITS if digits is None else digits
    _robot_line(console, robot)
    for k, state in enumerate(states):
        _state_lines(console, state, [("q", state.q), ("q̇", state.qd)], digits)
        table = Table(header_style="bold")
        for heading in ("joint", "type"):
            table.add_column(heading, overflow="fold")
        table.add_column("τ", justify="right", overflow="fold")
        table.add_column("unit", overflow="fold")
        table.add_column("q̈", justify="right", overflow="fold")
        table.add_column("unit", overflow="fold")
        for i, joint in enumerate(robot.joints):
            table.add_row(joint.name, joint.kind.name, _number(state.tau[i], digits), joint.kind.effort_unit,
                          _number(qdd[k, i], digits), acceleration_unit(joint))
        console.print(table)


def wrench_tables(console: Console, robot: Robot, results: list[StateResult], wrenches, digits: int | None) -> None:
    """Per state: the force (N) and moment (N·m) link i−1 exerts on link i, with gravity, about the
    joint's origin, in base axes and in link frame i's axes (dynamics.JointWrenches)."""
    digits = TABLE_DIGITS if digits is None else digits
    for k, result in enumerate(results):
        console.print()
        console.print(Text(f"State {result.state.name}: joint reactions, with gravity", style="bold cyan"), soft_wrap=True)
        console.print(Text("  link i−1 on link i through joint i; moments about the joint's origin", style="dim"))
        table = Table(header_style="bold", box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False)  # fits 80 columns
        for heading in ("joint", "axes"):
            table.add_column(heading, overflow="fold")
        for heading in ("Fx (N)", "Fy (N)", "Fz (N)", "Mx (N·m)", "My (N·m)", "Mz (N·m)"):
            table.add_column(heading, justify="right", overflow="fold", min_width=len(heading))  # never cut a number
        for i, joint in enumerate(robot.joints):
            for axes, values in (("base", wrenches.base[k, i]), ("link", wrenches.link[k, i])):
                table.add_row(joint.name if axes == "base" else "", axes, *(_number(v, digits) for v in values))
        console.print(table)
