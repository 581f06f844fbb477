"""``rnea batch`` (a whole table of states in, torques out) and ``rnea traj`` (a trajectory to feed it)."""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import Location, SpecError
from . import command_set, console, fail, load
from .options import DigitsOpt, SpecArg, StrictOpt, TipOpt

commands = command_set()

DEFAULT_RATE = 1000.0
EXIT_INTERRUPTED = 130


class Profile(str, Enum):
    quintic = "quintic"
    cubic = "cubic"


class SummaryFormat(str, Enum):
    table = "table"
    json = "json"


StatesArg = Annotated[
    Optional[Path],
    typer.Argument(metavar="STATES.csv", help="Joint states: CSV, .parquet, or - for CSV on stdin.", show_default=False),
]
OutputOpt = Annotated[
    Optional[Path],
    typer.Option("--output", "-o", help="Write the table here (.parquet: Parquet; - : CSV on stdout); atomically.",
                 show_default=False),
]
ViaOpt = Annotated[
    Optional[list[str]],
    typer.Option("--via", metavar="T:Q1,...,QN", show_default=False,
                 help="A waypoint: time (s), a colon, one position per joint (rad or m; pi/2, 30 deg allowed). "
                      "Repeat in time order. Default: the spec's waypoints."),
]
ProfileOpt = Annotated[Optional[Profile], typer.Option("--profile", help="Segment polynomial [default: quintic].", show_default=False)]
RateOpt = Annotated[Optional[float], typer.Option("--rate", help=f"Samples per second [default: {DEFAULT_RATE:g}].", show_default=False)]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar (it only shows on a terminal anyway).")]
ChunkOpt = Annotated[
    Optional[int],
    typer.Option("--chunk-rows", min=1, show_default=False,
                 help="Rows per engine call (default 65536, fewer for wide tables); bounds memory."),
]


@commands.command()
def batch(
    spec_path: SpecArg,
    states: StatesArg = None,
    output: OutputOpt = None,
    traj: Annotated[bool, typer.Option("--traj", help="Take the states from the spec's trajectory (waypoints:) instead.")] = False,
    no_gravity: Annotated[bool, typer.Option("--no-gravity", help="Write the torques without gravity.")] = False,
    both: Annotated[bool, typer.Option("--both", help="Write tau1..n with gravity and tau1_nog..n_nog without.")] = False,
    digits: DigitsOpt = None,
    summary: Annotated[bool, typer.Option("--summary", help="Print per-joint sizing numbers (peaks, RMS, power).")] = False,
    format: Annotated[SummaryFormat, typer.Option("--format", "-f", help="Summary as rich tables or JSON.")] = SummaryFormat.table,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="Draw q, q̇, τ over time to this .png/.pdf/.svg.", show_default=False)] = None,
    via: ViaOpt = None,
    profile: ProfileOpt = None,
    rate: RateOpt = None,
    quiet: QuietOpt = False,
    chunk_rows: ChunkOpt = None,
    tip: TipOpt = None,
    strict: StrictOpt = False,
) -> None:
    """Torques of every row of a joint-states table, streamed in chunks (any length, bounded memory).

    The table has columns q1..qn (qd1..qdn, qdd1..qdn optional, zero when absent) or q_<joint>, ...;
    other columns pass through unchanged. Output: those columns, then tau1..taun. Nothing is written
    unless the whole run succeeds."""
    from ..stream import open_states, run_batch, torque_names

    summary = summary or plot is not None or format is SummaryFormat.json
    torques = "both" if both else "no_gravity" if no_gravity else "gravity"
    try:
        _check_batch_options(states, traj, output, summary, no_gravity, both, via, profile, rate, plot)
        spec = load(spec_path, strict, tip)
        if traj:
            source = _trajectory_source(spec, spec_path, via, profile, rate, chunk_rows)
        else:
            source = open_states(states, spec.robot, chunk_rows=chunk_rows, time=summary,
                                 reserved=torque_names(spec.robot, torques))
        with source, _progress_bar(quiet, Path(str(output)).name if output else "summary") as progress:
            result = run_batch(spec.robot, source, output, torques=torques, digits=digits, summary=summary,
                               plot=plot is not None, progress=progress)
        if plot is not None:
            _draw(plot, spec.robot, result.plot, source.file)
    except SpecError as error:
        fail(error)
    except KeyboardInterrupt:
        typer.echo("interrupted: no output written", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    _report(result, output, format, digits, plot, quiet)


@commands.command()
def traj(
    spec_path: SpecArg,
    output: Annotated[Path, typer.Option("--output", "-o", help="Write the trajectory here (.parquet: Parquet; - : stdout).",
                                         show_default=False)],
    via: ViaOpt = None,
    profile: ProfileOpt = None,
    rate: RateOpt = None,
    digits: DigitsOpt = None,
    quiet: QuietOpt = False,
    tip: TipOpt = None,
    strict: StrictOpt = False,
) -> None:
    """A joint trajectory through waypoints, to feed 'rnea batch': columns t, q1..qn, qd1..qdn, qdd1..qdn.

    Each segment is a polynomial from rest to rest (zero velocity at every waypoint). quintic (the
    default) also has zero accelerations there; a cubic cannot, so its acceleration jumps at waypoints.
    Derivatives are analytic; samples at t0 + k/rate."""
    from ..stream import write_table

    try:
        if str(output) != "-":
            _early_table_checks(output)
        spec = load(spec_path, strict, tip)
        source = _trajectory_source(spec, spec_path, via, profile, rate, None)
        with _progress_bar(quiet, output.name) as progress:
            rows = write_table(source, output, digits=digits, progress=progress)
    except SpecError as error:
        fail(error)
    except KeyboardInterrupt:
        typer.echo("interrupted: no output written", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    if _interactive(quiet) and str(output) != "-":
        typer.echo(f"wrote {output}: {rows:,} samples, t = {source.trajectory.start:g} … {source.trajectory.end:g} s", err=True)


# --- checks before any work ----------------------------------------------------------------------

def _check_batch_options(states, traj, output, summary, no_gravity, both, via, profile, rate, plot) -> None:
    if no_gravity and both:
        raise SpecError(Location("--both"), "cannot be combined with --no-gravity (--both writes both)")
    if traj and states is not None:
        raise SpecError(Location("--traj"), f"takes the states from the spec; drop {states} or --traj")
    if not traj and states is None:
        raise SpecError(Location("STATES.csv"), "missing: give a states table (CSV, .parquet or - for stdin), or --traj")
    if not traj:
        for name, given in (("--via", bool(via)), ("--profile", profile is not None), ("--rate", rate is not None)):
            if given:
                raise SpecError(Location(name), "only with --traj (or in 'rnea traj')")
    if output is None and not summary:
        raise SpecError(Location("--output"), "nothing to do: give -o PATH (or - for stdout), --summary or --plot")
    if states is not None and str(states) != "-":
        _early_table_checks(states, reading=True)
    if output is not None and str(output) != "-":
        _early_table_checks(output)
    if plot is not None:
        from ..plot import require_matplotlib

        require_matplotlib(str(plot))
        _folder_exists(plot)


def _early_table_checks(path: Path, reading: bool = False) -> None:
    """What would otherwise fail only after the run: a missing extra, a missing output folder."""
    from ..tables import is_parquet, require_pyarrow

    if is_parquet(path):
        require_pyarrow(str(path))
    if not reading:
        _folder_exists(path)


def _folder_exists(path: Path) -> None:
    if not path.parent.is_dir():
        raise SpecError(Location(str(path)), "cannot write: No such file or directory")


def _trajectory_source(spec, spec_path, via, profile, rate, chunk_rows):
    from ..trajectory import TrajectoryStates, make_trajectory, parse_via, require_rate

    if via:
        waypoints = parse_via(via, spec.robot)
    elif spec.waypoints:
        waypoints = spec.waypoints
    else:
        raise SpecError(
            Location(str(spec_path)),
            f"no waypoints: give --via T:q1,...,q{spec.robot.n} at least twice, or a 'waypoints:' list "
            "(each with t and q) in the spec",
            "waypoints",
        )
    rate = require_rate(DEFAULT_RATE if rate is None else rate)
    trajectory = make_trajectory(waypoints, (profile or Profile.quintic).value)
    return TrajectoryStates(trajectory, rate, spec.robot, chunk_rows=chunk_rows, file="--traj" if not via else "--via")


# --- progress, summary, plot --------------------------------------------------------------------

def _interactive(quiet: bool) -> bool:
    return not quiet and sys.stderr.isatty()


@contextmanager
def _progress_bar(quiet: bool, label: str):
    """A rich progress bar on stderr (rows, rows/s, ETA) when stderr is a terminal; else no callback."""
    if not _interactive(quiet):
        yield None
        return
    from rich.progress import BarColumn, Progress, TaskProgressColumn, TextColumn, TimeRemainingColumn

    from rich.table import Column

    columns = (
        TextColumn("{task.description}", markup=False, table_column=Column(max_width=20, no_wrap=True, overflow="ellipsis")),
        BarColumn(bar_width=24), TaskProgressColumn(),
        TextColumn("{task.fields[rows]:>12,} rows"), TextColumn("{task.fields[speed]:>10,.0f} rows/s"),
        TextColumn("ETA"), TimeRemainingColumn(),
    )
    start = time.perf_counter()
    with Progress(*columns, console=console(sys.stderr), transient=True) as bar:
        task = bar.add_task(label, total=1.0, rows=0, speed=0.0)

        def update(rows: int, fraction: float | None) -> None:
            elapsed = max(time.perf_counter() - start, 1e-9)
            bar.update(task, completed=fraction, total=1.0 if fraction is not None else None,
                       rows=rows, speed=rows / elapsed)

        yield update


def _report(result, output, format: SummaryFormat, digits, plot, quiet: bool) -> None:
    # The summary goes to stdout, unless the torques themselves are on stdout (-o -).
    stream = sys.stderr if output is not None and str(output) == "-" else sys.stdout
    if result.sizing is not None:
        if format is SummaryFormat.json:
            from ..sizing import sizing_json

            stream.write(sizing_json(result.sizing, digits))
        else:
            _summary_tables(console(stream), result.sizing, digits)
    if _interactive(quiet):
        total = result.seconds.get("total", 0.0)
        done = f"wrote {output}: " if output is not None and str(output) != "-" else ""
        speed = f" ({result.rows / total:,.0f} rows/s)" if total > 0 else ""
        extra = f"; plot {plot}" if plot is not None else ""
        typer.echo(f"{done}{result.rows:,} rows in {total:.1f} s{speed}{extra}", err=True)


def _summary_tables(console, report, digits: int | None) -> None:
    from rich.table import Table
    from rich.text import Text

    from ..sizing import GRAVITY, NO_GRAVITY
    from .render import TABLE_DIGITS, _number

    d = TABLE_DIGITS if digits is None else digits
    fmt = lambda value: "–" if value is None else _number(value, d)  # noqa: E731
    when = (lambda value: "–" if value is None else _number(value, d)) if report.time == "t" else (
        lambda value: "–" if value is None else f"{int(value):,}")
    span = ""
    if report.rows:
        span = f", t = {report.start:g} … {report.end:g} s" if report.time == "t" else " (no 't' column: times are row numbers)"
    console.print(Text(f"{report.robot}: {report.rows:,} rows{span}", style="bold"), soft_wrap=True)
    for key, title in ((GRAVITY, "with gravity"), (NO_GRAVITY, "without gravity")):
        table = Table(title=f"sizing {title}", title_justify="left", header_style="bold")
        table.add_column("joint", overflow="fold")
        table.add_column("unit", overflow="fold")
        heads = ("peak |τ|", "at t (s)" if report.time == "t" else "at row", "RMS τ", "peak |q̇|", "peak |τ·q̇| W")
        for heading in heads:
            table.add_column(heading, justify="right", overflow="fold")
        for joint in report.joints:
            stats = getattr(joint, key)
            table.add_row(joint.joint, f"{joint.unit}, {joint.velocity_unit}", fmt(stats.peak), when(stats.peak_time),
                          fmt(stats.rms), fmt(joint.peak_qd), fmt(stats.peak_power))
        console.print(table)


def _draw(path: Path, robot, data, source: str) -> None:
    from ..atomic import atomic_open
    from ..plot import render

    with atomic_open(path, "wb") as out:
        render(out, path.suffix.lower().lstrip("."), robot, data, source)
