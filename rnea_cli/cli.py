"""The ``rnea`` command: parse the command line, call the library, render. Nothing else lives here."""

from __future__ import annotations

import sys
from typing import Any

import typer
from typer.core import TyperGroup

from pathlib import Path
from typing import Annotated, Optional

from .cli_options import AbsOpt, CsvOpt, DigitsOpt, Format, FormatOpt, RelOpt, SpecArg, StateOpt, StrictOpt
from .errors import Location, SpecError

EXIT_BAD_INPUT = 2


class _OneLineErrors(TyperGroup):
    """Command-line mistakes get one line on stderr and exit code 2, like every other bad input."""

    def main(self, args=None, prog_name=None, **extra: Any):  # type: ignore[override]
        extra["standalone_mode"] = False
        try:
            code = super().main(args, prog_name, **extra)
        except typer.TyperException as exc:  # usage errors from the parser
            ctx = getattr(exc, "ctx", None)
            name = ctx.command_path if ctx is not None else (prog_name or "rnea")
            typer.echo(f"{name}: {exc.format_message()} (see '{name} --help')", err=True)
            sys.exit(getattr(exc, "exit_code", EXIT_BAD_INPUT))
        except typer.Abort:
            typer.echo("aborted", err=True)
            sys.exit(130)
        sys.exit(code if isinstance(code, int) else 0)


app = typer.Typer(
    cls=_OneLineErrors,
    help="Robot inverse dynamics with the Recursive Newton–Euler Algorithm.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def _fail(error: SpecError) -> None:
    typer.echo(str(error), err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _load(path, strict: bool):
    from .spec import load_spec

    spec = load_spec(path, strict=strict)
    for warning in spec.warnings:
        typer.echo(str(warning), err=True)
    return spec


def _select(spec, names: list[str] | None, path) -> list:
    states = list(spec.states)
    if not states:
        raise SpecError(Location(str(path)), "no states to evaluate (add a 'states:' list to the spec)", "states")
    if not names:
        return states
    by_name = {s.name: s for s in states}
    unknown = [name for name in names if name not in by_name]
    if unknown:
        raise SpecError(
            Location("--state"), f"no state named {unknown[0]!r} in {path} (allowed: {', '.join(by_name)})"
        )
    return [by_name[name] for name in names]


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
    from . import output
    from .solve import solve_states

    try:
        spec = _load(spec_path, strict)
        results = solve_states(spec.robot, _select(spec, state, spec_path))
        if csv is not None:
            output.write_atomic(csv, output.results_csv(spec.robot, results, digits))
    except SpecError as error:
        _fail(error)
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
        spec = _load(spec_path, strict)
    except SpecError as error:
        _fail(error)
    from rich.console import Console

    from .render import chain_summary

    chain_summary(Console(file=sys.stdout), str(spec_path), spec)


EXIT_MISMATCH = 1


@app.command()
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
    from . import output
    from .check import check_golden, check_inline
    from .golden import read_golden
    from .solve import solve_states
    from .spec import Tolerance

    try:
        if (expected or update) and len(spec_paths) != 1:
            raise SpecError(Location("--expected" if expected else "--update"), f"takes exactly one robot spec; got {len(spec_paths)}")
        if expected and update:
            raise SpecError(Location("--update"), "cannot be combined with --expected")
        if update:
            spec = _load(spec_paths[0], strict)
            results = solve_states(spec.robot, _select(spec, None, spec_paths[0]))
            output.write_atomic(update, output.results_csv(spec.robot, results))
            typer.echo(f"wrote {update}: {len(results) * spec.robot.n} rows, {len(results)} states of {spec_paths[0]}")
            return
        golden = read_golden(expected) if expected else None
    except SpecError as error:
        _fail(error)

    override = Tolerance(abs_tol, rel_tol)
    reports, errors = [], []
    for path in spec_paths:
        try:
            spec = _load(path, strict)
            results = solve_states(spec.robot, spec.states)
            if golden is not None:
                reports.append(check_golden(spec, results, golden, override, require_all))
            else:
                reports.append(check_inline(spec, results, override, require_all))
        except SpecError as error:
            typer.echo(str(error), err=True)
            errors.append((str(path), str(error)))

    if format is Format.json:
        sys.stdout.write(output.check_json(reports, errors))
    elif format is Format.csv:
        sys.stdout.write(output.check_csv(reports))
    else:
        from rich.console import Console

        from .render import check_report, check_summary

        console = Console(file=sys.stdout)
        for report in reports:
            check_report(console, report)
        for file, message in errors:
            console.print(f"ERROR {message}", style="bold red", markup=False, highlight=False)
        check_summary(console, reports, errors)
    if junit is not None:
        from .junit import junit_xml

        try:
            output.write_atomic(junit, junit_xml(reports, errors))
        except SpecError as error:
            _fail(error)
    if errors:
        raise typer.Exit(EXIT_BAD_INPUT)
    if not all(r.passed for r in reports):
        raise typer.Exit(EXIT_MISMATCH)


def main() -> None:
    app()
