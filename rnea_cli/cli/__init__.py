"""The ``rnea`` command: parse the command line, call the library, render. Nothing else lives here.

Each command lives in its own module of this package, on that module's ``commands``; the root group
imports a module only when one of its commands runs (all of them for ``--help``), so that a command
pays at start-up for itself alone (click's "lazily loading subcommands" pattern).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import typer
from typer._click.exceptions import NoArgsIsHelpError
from typer.core import TyperGroup

from ..errors import Location, SpecError

EXIT_BAD_INPUT = 2

# Every command, in the order ``rnea --help`` lists them, and the module of this package that defines it.
COMMANDS = {
    "solve": "solve", "validate": "solve", "check": "check",
    "batch": "batch", "traj": "batch",
    "terms": "dynamics", "fd": "dynamics", "simulate": "dynamics",
    "convert": "convert",
}
_SETTINGS = dict(add_completion=False, pretty_exceptions_enable=False, rich_markup_mode=None)


def command_set() -> typer.Typer:
    """The ``commands`` of one module of this package: the root group takes them from there on demand."""
    return typer.Typer(**_SETTINGS)


class _Root(TyperGroup):
    """Commands loaded on demand; command-line mistakes get one line on stderr and exit code 2, like every other bad input."""

    def list_commands(self, ctx) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx, name: str):
        if name not in self.commands:
            # An unknown name loads every module, so that the error can suggest the nearest command.
            for module in [COMMANDS[name]] if name in COMMANDS else dict.fromkeys(COMMANDS.values()):
                self._load(module)
        return self.commands.get(name)

    def _load(self, module: str) -> None:
        from importlib import import_module

        group = typer.main.get_group(import_module(f"{__name__}.{module}").commands)
        for name, command in group.commands.items():
            self.commands.setdefault(name, command)

    def main(self, args=None, prog_name=None, **extra: Any):  # type: ignore[override]
        extra["standalone_mode"] = False
        try:
            code = super().main(args, prog_name, **extra)
        except NoArgsIsHelpError as exc:  # bare `rnea`: the help itself, not wrapped as one error line
            typer.echo(exc.format_message(), err=True)
            sys.exit(EXIT_BAD_INPUT)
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
    cls=_Root,
    help="Robot inverse dynamics with the Recursive Newton–Euler Algorithm.",
    no_args_is_help=True,
    **_SETTINGS,
)


@app.callback()
def _root() -> None:
    """A callback keeps ``app`` a group of commands while none is loaded yet."""


def fail(error: SpecError) -> None:
    typer.echo(str(error), err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def load(path, strict: bool, tip: str | None = None):
    from ..spec import load_any  # a .urdf file as URDF (its chain to tip), anything else as a YAML spec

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
        table(console(sys.stdout))


def console(file):
    """A rich console that prints text as given: a name from a spec ("[bold]x", ":smile:") is never read
    as markup or an emoji code, and nothing is coloured by guesswork (rich's highlighter)."""
    from rich.console import Console  # only when something is drawn: start-up time

    return Console(file=file, markup=False, emoji=False, highlight=False)


def main() -> None:
    """The console script ``rnea``."""
    try:
        app()
    finally:
        # The interpreter's last cyclic collection at exit walks every object the imports made
        # (~30 ms of a ~250 ms command, measured); frozen objects are skipped. Files are closed and
        # atexit handlers run as usual; only that final sweep is spared.
        import gc

        gc.freeze()

