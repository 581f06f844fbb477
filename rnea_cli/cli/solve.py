"""``rnea solve`` and ``rnea validate``."""

from __future__ import annotations

import sys

from ..errors import SpecError
from . import app, fail, load, select
from .options import CsvOpt, DigitsOpt, Format, FormatOpt, SpecArg, StateOpt, StrictOpt


@app.command()
def solve(
    spec_path: SpecArg,
    state: StateOpt = None,
    format: FormatOpt = Format.table,
    csv: CsvOpt = None,
    digits: DigitsOpt = None,
    strict: StrictOpt = False,
) -> None:
    """Joint torques (N·m) and forces (N) of every listed state, without and with gravity."""
    from .. import output
    from ..solve import solve_states

    try:
        spec = load(spec_path, strict)
        results = solve_states(spec.robot, select(spec, state, spec_path))
        if csv is not None:
            output.write_atomic(csv, output.results_csv(spec.robot, results, digits))
    except SpecError as error:
        fail(error)
    if format is Format.csv:
        sys.stdout.write(output.results_csv(spec.robot, results, digits))
    elif format is Format.json:
        sys.stdout.write(output.results_json(spec.robot, results, digits))
    else:
        from rich.console import Console

        from .render import torque_tables

        torque_tables(Console(file=sys.stdout), spec.robot, results, digits)


@app.command()
def validate(spec_path: SpecArg, strict: StrictOpt = False) -> None:
    """Check a spec and summarise its chain (joints, DH rows, masses) without computing anything."""
    try:
        spec = load(spec_path, strict)
    except SpecError as error:
        fail(error)
    from rich.console import Console

    from .render import chain_summary

    chain_summary(Console(file=sys.stdout), str(spec_path), spec)
