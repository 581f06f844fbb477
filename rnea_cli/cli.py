"""The ``rnea`` command: parse the command line, call the library, render. Nothing else lives here."""

from __future__ import annotations

import sys
from typing import Any

import typer
from typer.core import TyperGroup

from .cli_options import CsvOpt, DigitsOpt, Format, FormatOpt, SpecArg, StateOpt, StrictOpt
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


def main() -> None:
    app()
