"""``rnea solve`` and ``rnea validate``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import Location, SpecError
from . import command_set, console, emit, fail, load, select
from .dynamics import WrenchesOpt, motor_columns, state_wrenches
from .options import CsvOpt, DigitsOpt, Format, FormatOpt, SpecArg, StateOpt, StrictOpt, TipOpt

commands = command_set()


_COLUMNS = "columns q1..qn or q_<joint name>, optional qd… and qdd…, as for rnea batch"
StatesOpt = Annotated[
    Optional[Path],
    typer.Option("--states", metavar="STATES.csv", show_default=False,
                 help=f"Evaluate the rows of this table instead of the spec's states ({_COLUMNS}; a 'name' column names them)."),
]


def _with_table_states(spec, path: Path):
    """The spec with its states replaced by the rows of a states table (read by ``rnea batch``'s reader)."""
    from dataclasses import replace

    import numpy as np

    from ..spec import State
    from ..stream import open_states

    found = []
    with open_states(path, spec.robot) as table:
        name_column = next((k for k, name in enumerate(table.names) if name.strip() == "name"), None)
        for chunk in table.chunks():
            names = None if name_column is None else [str(x) for x in chunk.passthrough[name_column]]
            for k in range(len(chunk)):
                q, qd, qdd = (np.array(a[k]) for a in (chunk.q, chunk.qd, chunk.qdd))
                for a in (q, qd, qdd):
                    a.setflags(write=False)
                found.append(State(name=names[k] if names else str(chunk.start + k + 1), q=q, qd=qd, qdd=qdd))
    if not found:
        raise SpecError(Location(str(path)), f"no rows: the table has a header but no states ({_COLUMNS})")
    seen: set[str] = set()
    for s in found:
        if s.name in seen:
            raise SpecError(Location(str(path)), f"two rows are named {s.name!r} (names in the 'name' column must be unique)", "name")
        seen.add(s.name)
    return replace(spec, states=tuple(found))


@commands.command()
def solve(
    spec_path: SpecArg,
    state: StateOpt = None,
    states: StatesOpt = None,
    tip: TipOpt = None,
    format: FormatOpt = Format.table,
    csv: CsvOpt = None,
    digits: DigitsOpt = None,
    strict: StrictOpt = False,
    wrenches: WrenchesOpt = False,
) -> None:
    """Joint torques (N·m) and forces (N) of every listed state, without and with gravity."""
    from ..solve import solve_states
    from ..spec import is_urdf

    try:
        spec = load(spec_path, strict, tip)
        if states is not None:
            spec = _with_table_states(spec, states)
        elif not spec.states and is_urdf(spec_path):
            raise SpecError(Location(str(spec_path)), f"a URDF has no states: give them with --states STATES.csv ({_COLUMNS})")
        results = solve_states(spec.robot, select(spec, state, spec_path))
        motor = motor_columns(spec.robot, results)  # None unless the spec declares a drive
        reactions = state_wrenches(spec.robot, results) if wrenches else None
        if csv is not None:
            from ..atomic import write_atomic

            write_atomic(csv, _csv_text(spec.robot, results, motor, reactions, digits))
    except SpecError as error:
        fail(error)

    def as_json() -> str:
        from .. import output

        if motor is None and reactions is None:
            return output.results_json(spec.robot, results, digits)
        return output.extended_results_json(spec.robot, results, motor, reactions, digits)

    def draw(console) -> None:
        from .render import torque_tables, wrench_tables

        torque_tables(console, spec.robot, results, digits, None if motor is None else motor[1])
        if reactions is not None:
            wrench_tables(console, spec.robot, results, reactions, digits)

    emit(format, csv=lambda: _csv_text(spec.robot, results, motor, reactions, digits), json=as_json, table=draw)


def _csv_text(robot, results, motor, reactions, digits) -> str:
    from .. import output  # CSV and JSON writers only when asked for: start-up time

    if motor is None and reactions is None:
        return output.results_csv(robot, results, digits)
    return output.extended_results_csv(robot, results, motor, reactions, digits)


@commands.command()
def validate(spec_path: SpecArg, tip: TipOpt = None, strict: StrictOpt = False) -> None:
    """Check a spec and summarise its chain (joints, DH rows, masses) without computing anything."""
    try:
        spec = load(spec_path, strict, tip)
    except SpecError as error:
        fail(error)
    from .render import chain_summary

    chain_summary(console(sys.stdout), str(spec_path), spec)
