"""Joint trajectories through waypoints: rest-to-rest polynomial segments sampled at a fixed rate.

Between waypoints (t_k, q_k) and (t_k+1, q_k+1) every joint follows q_k + (q_k+1 − q_k)·s(τ) with
τ = (t − t_k)/T_k, T_k = t_k+1 − t_k, and a normalised profile s from 0 to 1:

* quintic, s = 10τ³ − 15τ⁴ + 6τ⁵: zero velocity *and* acceleration at both ends, so q, q̇ and q̈
  are continuous everywhere and the robot comes to rest at every waypoint;
* cubic, s = 3τ² − 2τ³: zero end velocities. A cubic has four coefficients, all spent on the two
  end positions and velocities, so its end accelerations cannot also be zero (they are ±6Δ/T²):
  q̈ jumps at every waypoint, and a sample that falls exactly on an inner waypoint carries the
  starting acceleration of the segment after it.

Derivatives are analytic: q̇ = Δ·s'(τ)/T, q̈ = Δ·s''(τ)/T². Samples are taken at t_0 + k/rate
(computed from k, not accumulated, so there is no drift), from the first waypoint to the last grid
time not after the last waypoint.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import Location, SpecError, shorten
from .expr import ExpressionError, parse_scalar
from .model import Robot
from .spec import Waypoint
from .states_csv import MAX_CHUNK_ROWS, PREFIXES, Chunk

Profile = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


def quintic(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s, ds/dτ, d²s/dτ² of the rest-to-rest quintic."""
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2
    dds = 60 * tau * (1 - tau) * (1 - 2 * tau)
    return s, ds, dds


def cubic(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s, ds/dτ, d²s/dτ² of the cubic with zero end velocities."""
    return tau**2 * (3 - 2 * tau), 6 * tau * (1 - tau), 6 - 12 * tau


PROFILES: dict[str, Profile] = {"quintic": quintic, "cubic": cubic}


@dataclass(frozen=True, eq=False)
class Trajectory:
    times: np.ndarray  # (m,) s, strictly increasing
    positions: np.ndarray  # (m, n) rad or m
    profile: str = "quintic"

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise ValueError(f"unknown profile {self.profile!r}; expected one of {', '.join(PROFILES)}")
        if len(self.times) < 2 or np.any(np.diff(self.times) <= 0):
            raise ValueError("a trajectory needs at least 2 waypoints with strictly increasing times")

    @property
    def start(self) -> float:
        return float(self.times[0])

    @property
    def end(self) -> float:
        return float(self.times[-1])

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q̇, q̈ at times ``t`` (N,), each (N, n); outside [start, end] the robot rests at the ends."""
        t = np.asarray(t, dtype=float)
        k = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        T = self.times[k + 1] - self.times[k]
        tau = np.clip((t - self.times[k]) / T, 0.0, 1.0)
        s, ds, dds = PROFILES[self.profile](tau)
        q0, q1 = self.positions[k], self.positions[k + 1]
        delta = q1 - q0
        s = s[:, None]
        q = (1 - s) * q0 + s * q1  # not q0 + Δ·s: this form hits both waypoints exactly
        qd, qdd = delta * (ds / T)[:, None], delta * (dds / T**2)[:, None]
        return q + 0.0, qd + 0.0, qdd + 0.0  # + 0.0 turns the -0.0 of a falling joint at rest into 0.0

    def sample_count(self, rate: float) -> int:
        """Samples at t_0 + k/rate up to the last waypoint (which is included when it is on the grid)."""
        steps = (self.end - self.start) * rate
        nearest = round(steps)
        last = nearest if abs(steps - nearest) <= 1e-9 * max(1.0, steps) else math.floor(steps)
        return int(last) + 1

    def sample_times(self, rate: float, first: int, stop: int) -> np.ndarray:
        return self.start + np.arange(first, stop) / rate


def make_trajectory(waypoints: Sequence[Waypoint], profile: str = "quintic") -> Trajectory:
    return Trajectory(np.array([w.t for w in waypoints], dtype=float), np.array([w.q for w in waypoints], dtype=float), profile)


def parse_via(texts: Sequence[str], robot: Robot) -> tuple[Waypoint, ...]:
    """Waypoints from ``--via "T:q1,...,qn"`` values (expressions allowed, e.g. ``1.5:pi/2,0,-30 deg``)."""
    where = Location("--via")
    if len(texts) < 2:
        raise SpecError(where, f"needs at least 2 waypoints (give --via T:q1,...,q{robot.n} for each); got {len(texts)}")
    out: list[Waypoint] = []
    for text in texts:
        t, q = _via(text, robot, where)
        if out and t <= out[-1].t:
            raise SpecError(where, f"{shorten(text)}: time {t:g} s does not follow {out[-1].t:g} s (times must increase)")
        out.append(Waypoint(t, np.array(q)))
    return tuple(out)


def _via(text: str, robot: Robot, where: Location) -> tuple[float, list[float]]:
    time_text, colon, values_text = text.partition(":")
    if not colon:
        raise SpecError(where, f"{shorten(text)}: expected T:q1,...,q{robot.n} (time in s, a colon, then one position per joint)")
    items = values_text.split(",")
    if len(items) != robot.n:
        raise SpecError(where, f"{shorten(text)}: has {len(items)} positions; the robot has {robot.n} joints ({', '.join(robot.joint_names)})")
    try:
        return parse_scalar(time_text.strip()), [parse_scalar(item.strip()) for item in items]
    except ExpressionError as exc:
        raise SpecError(where, f"{shorten(text)}: {exc} (expected numbers or expressions such as pi/2 or 30 deg)") from None


def require_rate(rate: float) -> float:
    if not (math.isfinite(rate) and rate > 0):
        raise SpecError(Location("--rate"), f"must be a positive number of samples per second; got {rate:g}")
    return rate


def state_names(robot: Robot) -> list[str]:
    """The columns a trajectory is written with: t, q1..qn, qd1..qdn, qdd1..qdn."""
    return ["t"] + [f"{prefix}{i}" for prefix in PREFIXES for i in range(1, robot.n + 1)]


class TrajectoryStates:
    """A sampled trajectory as a states source (the interface of CsvStates): t, q, q̇, q̈ in chunks."""

    def __init__(self, trajectory: Trajectory, rate: float, robot: Robot, *, chunk_rows: int | None = None,
                 time: bool = True, file: str = "trajectory"):
        self.trajectory = trajectory
        self.rate = require_rate(rate)
        self.robot = robot
        self.file = file
        self.names = tuple(state_names(robot))
        self.time_name = "t"
        self.chunk_rows = chunk_rows or MAX_CHUNK_ROWS
        self.total = trajectory.sample_count(rate)
        self.rows = 0

    def __enter__(self) -> TrajectoryStates:
        return self

    def __exit__(self, *exc: Any) -> None:
        pass

    def fraction(self) -> float | None:
        return self.rows / self.total

    def chunks(self) -> Iterator[Chunk]:
        for first in range(0, self.total, self.chunk_rows):
            t = self.trajectory.sample_times(self.rate, first, min(first + self.chunk_rows, self.total))
            q, qd, qdd = self.trajectory.evaluate(t)
            columns = [t, *q.T, *qd.T, *qdd.T]
            self.rows = first + len(t)
            yield Chunk(first, q, qd, qdd, columns, t, lambda k, first=first: Location(self.file, first + k + 1))
