"""Shared by the batch and trajectory tests: a small arm with both joint kinds, and CSV helpers."""

from __future__ import annotations

import csv
import io

import numpy as np

from rnea_cli import parse_spec

# Physically plausible inertias (no triangle-inequality warnings), so stderr holds only what is tested.
SPEC = """\
name: Test arm
convention: standard
joints:
  - {name: base, type: revolute, d: 0.3, alpha: pi/2, mass: 2, com: [0, -0.1, 0], inertia: [0.02, 0.01, 0.02]}
  - {name: shoulder, type: revolute, a: 0.4, mass: 3, com: [-0.2, 0, 0], inertia: [0.01, 0.04, 0.04]}
  - {name: slide, type: prismatic, mass: 1, com: [0, 0, -0.1], inertia: [0.01, 0.01, 0.005]}
waypoints:
  - {t: 0, q: [0, 0, 0]}
  - {t: 0.5, q: [pi/2, -pi/4, 0.2]}
  - {t: 1.2, q: [0, pi/6, 0.05]}
"""
ROBOT = parse_spec(SPEC, "arm.yaml").robot
NUMBERED = [f"{p}{i}" for p in ("q", "qd", "qdd") for i in (1, 2, 3)]


def random_states(N: int, seed: int = 0) -> np.ndarray:
    """(N, 9): q, q̇, q̈ of the test arm."""
    return np.random.default_rng(seed).uniform(-2, 2, size=(N, 9))


def states_csv(states: np.ndarray, names=NUMBERED, extra: dict | None = None) -> str:
    """A states CSV: ``extra`` columns (name → list of text) first, then the state columns in repr."""
    extra = extra or {}
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([*extra, *names])
    for k, row in enumerate(states.tolist()):
        writer.writerow([*(values[k] for values in extra.values()), *map(repr, row)])
    return buffer.getvalue()


def read_csv(text: str) -> tuple[list[str], list[list[str]]]:
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]
