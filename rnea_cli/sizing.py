"""Motor and gearbox sizing numbers of a whole motion, computed as it streams past.

Per joint, with and without gravity: peak |τ| and when it occurs, RMS τ (the thermal load), and
peak mechanical power |τ·q̇|; and peak |q̇| (the speed). Only running peaks and sums of squares are
kept, so a 10-million-row run costs no more memory than a ten-row one. Times are the 't' column
when the table has one, else the 1-based row number.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass

import numpy as np

from .model import Robot

GRAVITY, NO_GRAVITY = "gravity", "no_gravity"


class _RunningPeak:
    """max |x| per column over all rows seen, and the time of its first occurrence."""

    def __init__(self, n: int):
        self.value = np.full(n, -np.inf)
        self.time = np.full(n, np.nan)

    def add(self, magnitude: np.ndarray, times: np.ndarray) -> None:
        k = magnitude.argmax(axis=0)  # first occurrence within the chunk
        peak = magnitude[k, np.arange(magnitude.shape[1])]
        better = peak > self.value  # strictly: an equal later peak keeps the earlier time
        self.value[better] = peak[better]
        self.time[better] = times[k[better]]


class _TorqueAccumulator:
    def __init__(self, n: int):
        self.peak = _RunningPeak(n)
        self.power = _RunningPeak(n)
        self.squares = np.zeros(n)

    def add(self, tau: np.ndarray, qd: np.ndarray, times: np.ndarray) -> None:
        self.peak.add(np.abs(tau), times)
        self.power.add(np.abs(tau * qd), times)
        self.squares += np.einsum("ij,ij->j", tau, tau)


@dataclass(frozen=True)
class TorqueStats:
    peak: float | None  # max |τ|, N·m or N
    peak_time: float | None  # s, or row number
    rms: float | None
    peak_power: float | None  # max |τ·q̇|, W
    peak_power_time: float | None


@dataclass(frozen=True)
class JointStats:
    joint: str
    type: str
    unit: str  # of τ
    velocity_unit: str
    peak_qd: float | None
    peak_qd_time: float | None
    gravity: TorqueStats
    no_gravity: TorqueStats


@dataclass(frozen=True)
class SizingReport:
    robot: str
    rows: int
    time: str  # "t" (seconds, from the table) or "row" (1-based row numbers)
    start: float | None  # first and last time seen
    end: float | None
    joints: tuple[JointStats, ...]


class Sizing:
    """Feed it chunk by chunk (``add``), then ask for the ``report``."""

    def __init__(self, robot: Robot, time_name: str | None):
        self.robot = robot
        self.time = "t" if time_name else "row"
        n = robot.n
        self.rows = 0
        self._qd = _RunningPeak(n)
        self._torques = {GRAVITY: _TorqueAccumulator(n), NO_GRAVITY: _TorqueAccumulator(n)}
        self._start = self._end = None

    def add(self, times: np.ndarray | None, qd: np.ndarray, tau_gravity: np.ndarray, tau_no_gravity: np.ndarray) -> None:
        N = qd.shape[0]
        if N == 0:
            return
        if times is None:
            times = np.arange(self.rows + 1, self.rows + N + 1, dtype=float)
        self._start = float(times[0]) if self._start is None else self._start
        self._end = float(times[-1])
        self._qd.add(np.abs(qd), times)
        self._torques[GRAVITY].add(tau_gravity, qd, times)
        self._torques[NO_GRAVITY].add(tau_no_gravity, qd, times)
        self.rows += N

    def report(self) -> SizingReport:
        joints = []
        for i, joint in enumerate(self.robot.joints):
            stats = {key: self._stats(acc, i) for key, acc in self._torques.items()}
            joints.append(JointStats(
                joint=joint.name, type=joint.kind.name, unit=joint.kind.effort_unit,
                velocity_unit=f"{joint.kind.variable_unit}/s",
                peak_qd=self._number(self._qd.value[i]), peak_qd_time=self._number(self._qd.time[i]),
                **stats,
            ))
        return SizingReport(self.robot.name, self.rows, self.time, self._start, self._end, tuple(joints))

    def _stats(self, acc: _TorqueAccumulator, i: int) -> TorqueStats:
        rms = math.sqrt(acc.squares[i] / self.rows) if self.rows else None
        return TorqueStats(
            peak=self._number(acc.peak.value[i]), peak_time=self._number(acc.peak.time[i]), rms=rms,
            peak_power=self._number(acc.power.value[i]), peak_power_time=self._number(acc.power.time[i]),
        )

    def _number(self, value: float) -> float | None:
        return float(value) if self.rows and math.isfinite(value) else None


def sizing_json(report: SizingReport, digits: int | None = None) -> str:
    """The report as JSON for scripts; floats in full precision unless ``digits`` rounds them."""
    document = asdict(report)
    if digits is not None:
        document = _rounded(document, digits)
    return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def _rounded(value, digits: int):
    if isinstance(value, float):
        return round(value, digits)
    if isinstance(value, dict):
        return {k: _rounded(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_rounded(v, digits) for v in value]
    return value
