"""Evaluate a spec's states with and without gravity: the computation behind ``rnea solve``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .engine import rnea
from .errors import Location, SpecError
from .model import Robot
from .spec import State


@dataclass(frozen=True, eq=False)
class StateResult:
    state: State
    no_gravity: np.ndarray  # (n,)
    gravity: np.ndarray  # (n,)


def solve_states(robot: Robot, states: tuple[State, ...] | list[State]) -> list[StateResult]:
    """Torques of every state, as one batch through the engine, once without and once with gravity."""
    if not states:
        return []
    q, qd, qdd = (np.array([getattr(s, key) for s in states]) for key in ("q", "qd", "qdd"))
    none = np.zeros((robot.n, 6))
    loads = np.array([none if s.loads is None else s.loads for s in states])
    link_loads = np.array([none if s.link_loads is None else s.link_loads for s in states])
    kwargs = dict(loads=loads, link_loads=link_loads)
    with np.errstate(all="ignore"):  # overflow is reported below, per state and joint, not as a warning
        without = rnea(robot, q, qd, qdd, gravity=0, **kwargs)
        with_gravity = rnea(robot, q, qd, qdd, **kwargs)
    for label, tau in (("without gravity", without), ("with gravity", with_gravity)):
        _ensure_finite(robot, states, tau, label)
    return [StateResult(s, without[k], with_gravity[k]) for k, s in enumerate(states)]


OVERFLOW_HINT = "(the inputs overflow double precision; use SI units and physically sensible values)"


def first_non_finite(values: np.ndarray, states: int, joints: int) -> tuple[int, int, float] | None:
    """(state, joint, value) of the first non-finite number of a (states, joints, …) result, or None.

    Every number that leaves the tool must be finite: the callers turn this into an error that names
    the state (or CSV line) and the joint, in their own terms."""
    shaped = np.asarray(values).reshape(states, joints, -1)
    bad = np.argwhere(~np.isfinite(shaped))
    if not bad.size:
        return None
    k, i, j = bad[0]
    return int(k), int(i), float(shaped[k, i, j])


def _ensure_finite(robot: Robot, states, tau: np.ndarray, label: str) -> None:
    found = first_non_finite(tau, len(states), robot.n)
    if found:
        k, i, value = found
        joint = robot.joints[i]
        raise SpecError(
            states[k].location or Location("<states>"),
            f"state {states[k].name!r}: the {joint.kind.effort_name} {label} at joint {joint.name!r} is {value} "
            + OVERFLOW_HINT,
        )
