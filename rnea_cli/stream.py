"""Batch runs: a states table streams through the engine into a torque table, chunk by chunk.

A source (``CsvStates``, ``ParquetStates``, ``TrajectoryStates``) yields validated chunks; each chunk
goes through ``engine.rnea`` in one batched call per gravity setting it needs (with, without, or both
for ``--both`` and the summary), and its passthrough columns and torques are appended to the output
table. Memory is bounded by the chunk size, never by the table's length.

The output file is written through ``atomic.atomic_open``: it appears only when the whole run has
succeeded; a bad row, an error or an interrupt leaves no file (and an existing one untouched).
"""

from __future__ import annotations

import io
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager, suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .atomic import atomic_open
from .engine import rnea
from .solve import OVERFLOW_HINT, first_non_finite
from .errors import SpecError
from .model import Robot
from .plot import MAX_BUCKETS, Envelope, PlotData, plot_columns, signals
from .sizing import GRAVITY, NO_GRAVITY, Sizing, SizingReport
from .states_csv import Chunk, CsvStates, CsvTable
from .tables import ParquetStates, ParquetTable, is_parquet

TORQUES = ("gravity", "no_gravity", "both")
Progress = Callable[[int, "float | None"], None]  # (rows done, fraction done or None)
_LABELS = {GRAVITY: "with gravity", NO_GRAVITY: "without gravity"}


def torque_names(robot: Robot, torques: str = "gravity") -> list[str]:
    """The columns a batch run adds: tau1..taun, and tau1_nog..taun_nog too with ``both``."""
    names = [f"tau{i}" for i in range(1, robot.n + 1)]
    return names + [f"{name}_nog" for name in names] if torques == "both" else names


def open_states(path: str | Path, robot: Robot, *, chunk_rows: int | None = None, time: bool = False,
                reserved: Sequence[str] = ()) -> CsvStates | ParquetStates:
    """The states table at ``path`` (``.parquet``: Parquet; ``-``: CSV on stdin; else CSV)."""
    kind = ParquetStates if is_parquet(path) else CsvStates
    return kind(path, robot, chunk_rows=chunk_rows, time=time, reserved=reserved)


@dataclass
class BatchResult:
    rows: int
    sizing: SizingReport | None = None
    plot: PlotData | None = None
    seconds: dict[str, float] = field(default_factory=dict)  # read, engine, write, total


def run_batch(robot: Robot, source, output: str | Path | None, *, torques: str = "gravity",
              digits: int | None = None, summary: bool = False, plot: bool = False,
              max_plot_buckets: int = MAX_BUCKETS, progress: Progress | None = None) -> BatchResult:
    """Stream ``source`` through the engine into ``output`` (a path, ``-`` for stdout, None for none).

    ``torques``: ``"gravity"`` (tau1..n), ``"no_gravity"`` (tau1..n without gravity) or ``"both"``.
    ``summary`` collects the sizing report (both gravity settings); ``plot`` a decimated envelope
    of q, q̇ and the written torques. Raises SpecError for a bad row or an unwritable output.
    """
    if torques not in TORQUES:
        raise ValueError(f"torques must be one of {', '.join(TORQUES)}; got {torques!r}")
    written = {"gravity": [GRAVITY], "no_gravity": [NO_GRAVITY], "both": [GRAVITY, NO_GRAVITY]}[torques]
    needed = sorted(set(written) | ({GRAVITY, NO_GRAVITY} if summary else set()))
    sizing = Sizing(robot, source.time_name) if summary else None
    envelope = Envelope(plot_columns(robot, torques == "both"), max_plot_buckets) if plot else None
    clock = dict.fromkeys(("read", "engine", "write"), 0.0)
    begin = time.perf_counter()
    rows = 0
    with open_table(output, list(source.names) + torque_names(robot, torques), digits) as table:
        for chunk in _timed(source.chunks(), clock):
            tick = time.perf_counter()
            tau = _torques(robot, chunk, needed)
            clock["engine"] += time.perf_counter() - tick
            tick = time.perf_counter()
            if table is not None:
                table.write(chunk.passthrough + [t for key in written for t in tau[key].T])
            clock["write"] += time.perf_counter() - tick
            if sizing is not None:
                sizing.add(chunk.time, chunk.qd, tau[GRAVITY], tau[NO_GRAVITY])
            if envelope is not None:
                envelope.add(_times(chunk), signals(chunk.q, chunk.qd, [tau[key] for key in written]))
            rows += len(chunk)
            if progress is not None:
                progress(rows, source.fraction())
    clock["total"] = time.perf_counter() - begin
    label = " (solid) / ".join(_LABELS[key] for key in written) + (" (dashed)" if torques == "both" else "")
    plot_data = PlotData(envelope, label, torques == "both", source.time_name) if envelope is not None else None
    return BatchResult(rows, sizing.report() if sizing else None, plot_data, clock)


def write_table(source, output: str | Path, *, digits: int | None = None, progress: Progress | None = None) -> int:
    """Copy a source's own columns (e.g. a sampled trajectory) to a table; returns the row count."""
    rows = 0
    with open_table(output, list(source.names), digits) as table:
        for chunk in source.chunks():
            table.write(chunk.passthrough)
            rows += len(chunk)
            if progress is not None:
                progress(rows, source.fraction())
    return rows


def batch_file(robot: Robot, states: str | Path, output: str | Path | None, *, chunk_rows: int | None = None,
               **options: Any) -> BatchResult:
    """``run_batch`` on the states table at ``states`` (CSV or Parquet): the library's one-call form."""
    torques = options.get("torques", "gravity")
    time_needed = bool(options.get("summary") or options.get("plot"))
    with open_states(states, robot, chunk_rows=chunk_rows, time=time_needed, reserved=torque_names(robot, torques)) as source:
        return run_batch(robot, source, output, **options)


@contextmanager
def open_table(output: str | Path | None, names: Sequence[str], digits: int | None) -> Iterator[Any]:
    """A table writer for ``output``: None (no output), ``-`` (CSV on stdout) or a path, atomically."""
    if output is None:
        yield None
    elif str(output) == "-":
        yield from _stdout_table(names, digits)
    else:
        with atomic_open(output, "wb") as binary:
            if is_parquet(output):
                table = ParquetTable(binary, names, digits)
                try:
                    yield table
                except BaseException:
                    # Finish the writer now, into the file about to be discarded: left open, it would
                    # try to write its footer from __del__ into a closed file, noisily.
                    with suppress(Exception):
                        table.close()
                    raise
                table.close()
            else:
                text = io.TextIOWrapper(binary, encoding="utf-8", errors="surrogateescape", newline="")
                try:
                    yield CsvTable(text, names, digits)
                finally:
                    text.detach()  # flushes; the binary file stays atomic_open's to finish or discard


def _stdout_table(names: Sequence[str], digits: int | None):
    """CSV on stdout, through a UTF-8 writer of our own (passthrough bytes survive as they came)."""
    buffer = getattr(sys.stdout, "buffer", None)
    if buffer is None:  # a stream without bytes underneath (some embedding): write text to it directly
        yield CsvTable(sys.stdout, names, digits)
        sys.stdout.flush()
        return
    sys.stdout.flush()
    text = io.TextIOWrapper(buffer, encoding="utf-8", errors="surrogateescape", newline="")
    try:
        yield CsvTable(text, names, digits)
        text.flush()
    finally:
        with suppress(OSError, ValueError):  # after a closed pipe, flushing again fails again
            text.detach()


def _timed(chunks: Iterator[Chunk], clock: dict[str, float]) -> Iterator[Chunk]:
    while True:
        tick = time.perf_counter()
        chunk = next(chunks, None)
        clock["read"] += time.perf_counter() - tick
        if chunk is None:
            return
        yield chunk
        chunk = None  # let it go before the next one is read


def _torques(robot: Robot, chunk: Chunk, needed: Sequence[str]) -> dict[str, np.ndarray]:
    out = {}
    for key in needed:
        if len(chunk) == 0:
            out[key] = np.zeros((0, robot.n))
            continue
        with np.errstate(all="ignore"):  # overflow is reported below, with the row and joint
            out[key] = rnea(robot, chunk.q, chunk.qd, chunk.qdd, gravity=None if key == GRAVITY else 0)
        _ensure_finite(robot, chunk, out[key], _LABELS[key])
    return out


def _ensure_finite(robot: Robot, chunk: Chunk, tau: np.ndarray, label: str) -> None:
    found = first_non_finite(tau, len(tau), robot.n)
    if found:
        k, i, value = found
        joint = robot.joints[i]
        raise SpecError(
            chunk.locate(k), f"the {joint.kind.effort_name} {label} at joint {joint.name!r} is {value} " + OVERFLOW_HINT
        )


def _times(chunk: Chunk) -> np.ndarray:
    if chunk.time is not None:
        return chunk.time
    return np.arange(chunk.start + 1, chunk.start + len(chunk) + 1, dtype=float)
