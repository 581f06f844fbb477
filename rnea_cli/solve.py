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


def _ensure_finite(robot: Robot, states, tau: np.ndarray, label: str) -> None:
    """Every number that leaves the tool is finite: extreme (valid) inputs that overflow are an error."""
    bad = np.argwhere(~np.isfinite(tau))
    if bad.size:
        k, i = bad[0]
        state = states[k]
        raise SpecError(
            state.location or Location("<states>"),
            f"state {state.name!r}: the {robot.joints[i].kind.effort_name} {label} at joint "
            f"{robot.joints[i].name!r} is {tau[k, i]} (the inputs overflow double precision; use SI units "
            "and physically sensible values)",
        )
