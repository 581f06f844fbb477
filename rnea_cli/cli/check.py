"""``rnea check``: expected torque tables guard a robot model."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import Location, SpecError
from . import EXIT_BAD_INPUT, command_set, emit, fail, load, select
from .options import AbsOpt, Format, FormatOpt, RelOpt, StrictOpt

commands = command_set()

EXIT_MISMATCH = 1


@commands.command()
def check(
    spec_paths: Annotated[list[Path], typer.Argument(metavar="ROBOT.yaml...", help="Robot specs (shell globs welcome).")],
    expected: Annotated[
        Optional[Path],
        typer.Option("--expected", help="Golden CSV (what 'rnea solve --csv' writes) to check instead of the expect: blocks."),
    ] = None,
    update: Annotated[
        Optional[Path], typer.Option("--update", help="(Re)write this golden CSV from the current results, atomically.")
    ] = None,
    abs_tol: AbsOpt = None,
    rel_tol: RelOpt = None,
    junit: Annotated[Optional[Path], typer.Option("--junit", help="Also write a JUnit XML report here.")] = None,
    format: FormatOpt = Format.table,
    require_all: Annotated[bool, typer.Option("--require-all", help="A state without expectations fails.")] = False,
    strict: StrictOpt = False,
) -> None:
    """Check torques against expected values: a value passes when |got - expected| <= abs + rel*|expected|
    (as numpy.isclose; default abs 1e-6, rel 1e-6; the command line overrides a state's expect.tolerance,
    which overrides the file's tolerance). Exit 0: all pass; 1: a value outside tolerance, or an
    expectation for a state or joint the model no longer has; 2: bad input."""
    from .. import output
    from ..check import check_golden, check_inline
    from ..golden import read_golden
    from ..solve import solve_states
    from ..spec import Tolerance

    try:
        if (expected or update) and len(spec_paths) != 1:
            raise SpecError(Location("--expected" if expected else "--update"), f"takes exactly one robot spec; got {len(spec_paths)}")
        if expected and update:
            raise SpecError(Location("--update"), "cannot be combined with --expected")
        if update:
            spec = load(spec_paths[0], strict)
            results = solve_states(spec.robot, select(spec, None, spec_paths[0]))
            from ..atomic import write_atomic

            write_atomic(update, output.results_csv(spec.robot, results))
            typer.echo(f"wrote {update}: {len(results) * spec.robot.n} rows, {len(results)} states of {spec_paths[0]}")
            return
        golden = read_golden(expected) if expected else None
    except SpecError as error:
        fail(error)

    override = Tolerance(abs_tol, rel_tol)
    reports, errors = [], []
    for path in spec_paths:
        try:
            spec = load(path, strict)
            results = solve_states(spec.robot, spec.states)
            if golden is not None:
                reports.append(check_golden(spec, results, golden, override, require_all))
            else:
                reports.append(check_inline(spec, results, override, require_all))
        except SpecError as error:
            typer.echo(str(error), err=True)
            errors.append((str(path), str(error)))

    def draw(console) -> None:
        from .render import check_report, check_summary

        for report in reports:
            check_report(console, report)
        for file, message in errors:
            console.print(f"ERROR {message}", style="bold red", markup=False, highlight=False)
        check_summary(console, reports, errors)

    emit(format, csv=lambda: output.check_csv(reports), json=lambda: output.check_json(reports, errors), table=draw)
    if junit is not None:
        from ..junit import junit_xml

        try:
            from ..atomic import write_atomic

            write_atomic(junit, junit_xml(reports, errors))
        except SpecError as error:
            fail(error)
    if errors:
        raise typer.Exit(EXIT_BAD_INPUT)
    if not all(r.passed for r in reports):
        raise typer.Exit(EXIT_MISMATCH)
