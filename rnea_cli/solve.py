"""Evaluate a spec's states with and without gravity: the computation behind ``rnea solve``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .engine import rnea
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
    without = rnea(robot, q, qd, qdd, gravity=0, **kwargs)
    with_gravity = rnea(robot, q, qd, qdd, **kwargs)
    return [StateResult(s, without[k], with_gravity[k]) for k, s in enumerate(states)]
