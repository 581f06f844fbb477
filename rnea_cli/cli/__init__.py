"""The ``rnea`` command: parse the command line, call the library, render. Nothing else lives here.

Each command lives in its own module of this package and registers itself on ``app``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import typer
from typer.core import TyperGroup

from ..errors import Location, SpecError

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


def fail(error: SpecError) -> None:
    typer.echo(str(error), err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def load(path, strict: bool, tip: str | None = None):
    from ..urdf import load_any  # a .urdf file as URDF (its chain to tip), anything else as a YAML spec

    spec = load_any(path, strict=strict, tip=tip)
    for warning in spec.warnings:
        typer.echo(str(warning), err=True)
    return spec


def select(spec, names: list[str] | None, path) -> list:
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


def emit(format, *, csv: Callable[[], str], json: Callable[[], str], table: Callable[[Any], None]) -> None:
    """A command's results on stdout in the chosen format: CSV and JSON as plain text, tables via rich."""
    if format.value == "csv":
        sys.stdout.write(csv())
    elif format.value == "json":
        sys.stdout.write(json())
    else:
        from rich.console import Console  # only when a table is drawn: start-up time

        table(Console(file=sys.stdout))


def main() -> None:
    app()


from . import solve, check, dynamics, batch, convert  # noqa: E402,F401  (the commands register themselves on app)
