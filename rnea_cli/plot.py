"""Plots of a batch run: q(t), q̇(t) and τ(t) of every joint, one colour per joint.

matplotlib is an optional extra (``pip install 'rnea[plot]'``) imported only when a plot is drawn,
and only through its object API (no pyplot, no global state, no display needed).

A run may have millions of rows; a figure needs a few thousand points per line. ``Envelope``
decimates while the rows stream past: it keeps, for buckets of consecutive rows, the minimum and
maximum of every signal, doubling the bucket size (merging neighbours) whenever there are too many.
Drawing each bucket's min and max keeps every peak visible, which plain subsampling would miss.
Up to ``max_buckets`` rows the plot shows every sample.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from dataclasses import dataclass
from typing import BinaryIO

import numpy as np

from .errors import Location, SpecError
from .model import Robot

MAX_BUCKETS = 4_000
FORMATS = (".png", ".pdf", ".svg")


def require_matplotlib(where: str) -> None:
    """Fail early, before the run, when a plot is asked for and matplotlib is missing."""
    if not where.lower().endswith(FORMATS):
        raise SpecError(Location("--plot"), f"{where}: unsupported file type (allowed: {', '.join(FORMATS)})")
    if importlib.util.find_spec("matplotlib") is None:
        raise SpecError(Location("--plot"), "plots need matplotlib: pip install 'rnea[plot]'")


class Envelope:
    """Streaming min/max decimation of ``width`` signals over rows."""

    def __init__(self, width: int, max_buckets: int = MAX_BUCKETS):
        self.width = width
        self.max_buckets = max_buckets
        self.size = 1  # rows per bucket
        self.rows = 0
        self._ids = np.empty(0, dtype=np.int64)
        self._t = np.empty(0)
        self._lo = np.empty((0, width))
        self._hi = np.empty((0, width))

    def add(self, t: np.ndarray, values: np.ndarray) -> None:
        N = len(t)
        if N == 0:
            return
        ids = np.arange(self.rows, self.rows + N) // self.size
        self.rows += N
        ids, t0, lo, hi = _reduce(ids, t, values, values)
        if len(self._ids) and self._ids[-1] == ids[0]:  # the last bucket continues into this chunk
            self._lo[-1] = np.minimum(self._lo[-1], lo[0])
            self._hi[-1] = np.maximum(self._hi[-1], hi[0])
            ids, t0, lo, hi = ids[1:], t0[1:], lo[1:], hi[1:]
        self._ids = np.concatenate([self._ids, ids])
        self._t = np.concatenate([self._t, t0])
        self._lo = np.concatenate([self._lo, lo])
        self._hi = np.concatenate([self._hi, hi])
        while len(self._ids) > self.max_buckets:
            self.size *= 2
            self._ids, self._t, self._lo, self._hi = _reduce(self._ids // 2, self._t, self._lo, self._hi)

    def series(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(t, lo, hi): each bucket's first time and the min and max of every signal in it."""
        return self._t, self._lo, self._hi


def _reduce(ids, t, lo, hi):
    """Merge consecutive rows with equal bucket ids (ids are sorted)."""
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    return ids[starts], t[starts], np.minimum.reduceat(lo, starts, axis=0), np.maximum.reduceat(hi, starts, axis=0)


@dataclass(frozen=True)
class PlotData:
    """What a batch run hands the plot: its envelope and how to read it."""

    envelope: Envelope  # columns: q (n), q̇ (n), τ shown (n), and τ without gravity (n) with both
    torque_label: str  # "with gravity", "without gravity" or "with gravity (solid) / without (dashed)"
    both: bool
    time_name: str | None  # "t", or None for row numbers


def plot_columns(robot: Robot, both: bool) -> int:
    return robot.n * (4 if both else 3)


def render(out: BinaryIO, fmt: str, robot: Robot, data: PlotData, source: str) -> None:
    """Draw the figure into ``out`` (a binary file) as ``fmt`` (png, pdf, svg)."""
    from matplotlib import colormaps
    from matplotlib.figure import Figure

    n = robot.n
    t, lo, hi = data.envelope.series()
    env = data.envelope
    colours = colormaps["tab10" if n <= 10 else "tab20"].colors
    fig = Figure(figsize=(11, 8.5), dpi=110, layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    panels = [("q", _units(robot, "variable")), ("q̇", _units(robot, "velocity")), ("τ", _units(robot, "effort"))]
    for p, (ax, (symbol, unit)) in enumerate(zip(axes, panels)):
        for i, joint in enumerate(robot.joints):
            colour = colours[i % len(colours)]
            _line(ax, t, lo[:, p * n + i], hi[:, p * n + i], env.size, colour, "-", joint.name if p == 0 else None)
            if p == 2 and data.both:
                _line(ax, t, lo[:, 3 * n + i], hi[:, 3 * n + i], env.size, colour, "--", None)
        ax.set_ylabel(f"{symbol} ({unit})")
        ax.grid(True, alpha=0.3)
    axes[2].set_title(f"torques {data.torque_label}", fontsize="medium", loc="left")
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), title="joint", fontsize="small")
    axes[2].set_xlabel("t (s)" if data.time_name else "row (the table has no 't' column)")
    note = f"{env.rows:,} rows" + (f", min/max envelope of every {env.size:,} rows" if env.size > 1 else "")
    fig.suptitle(f"{robot.name} — {source}\n{note}")
    fig.savefig(out, format=fmt)


def _line(ax, t, lo, hi, size: int, colour, style: str, label: str | None) -> None:
    if size == 1:
        ax.plot(t, lo, style, color=colour, lw=1.0, label=label)
    else:  # each bucket as a vertical stroke from its min to its max, joined to the next
        ax.plot(np.repeat(t, 2), np.column_stack([lo, hi]).ravel(), style, color=colour, lw=0.8, label=label)


def _units(robot: Robot, which: str) -> str:
    kinds = []
    for joint in robot.joints:
        unit = {
            "variable": joint.kind.variable_unit,
            "velocity": f"{joint.kind.variable_unit}/s",
            "effort": joint.kind.effort_unit,
        }[which]
        if unit not in kinds:
            kinds.append(unit)
    return " | ".join(kinds)


def signals(q: np.ndarray, qd: np.ndarray, torques: Sequence[np.ndarray]) -> np.ndarray:
    """The envelope's columns for one chunk."""
    return np.concatenate([q, qd, *torques], axis=1)
