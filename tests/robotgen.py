"""Seeded random serial robots for the property and peer tests, as spec text and raw parameters."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import yaml

from rnea_cli import parse_spec


@dataclass
class RandomRobot:
    convention: str
    types: list[str]
    dh: np.ndarray  # (n, 4): a, alpha, d, theta
    masses: np.ndarray  # (n,)
    coms: np.ndarray  # (n, 3) in the DH link frame
    inertias: np.ndarray  # (n, 3, 3) about the CoM, link-frame axes
    gravity: np.ndarray  # (3,)

    @property
    def n(self) -> int:
        return len(self.types)

    def spec_dict(self) -> dict:
        joints = []
        for i in range(self.n):
            a, alpha, d, theta = (float(x) for x in self.dh[i])
            joints.append(
                {
                    "name": f"j{i + 1}",
                    "type": self.types[i],
                    "a": a, "alpha": alpha, "d": d, "theta": theta,
                    "mass": float(self.masses[i]),
                    "com": [float(x) for x in self.coms[i]],
                    "inertia": [[float(x) for x in row] for row in self.inertias[i]],
                }
            )
        return {
            "name": "random",
            "convention": self.convention,
            "gravity": [float(x) for x in self.gravity],
            "joints": joints,
        }

    def spec_text(self) -> str:
        return yaml.safe_dump(self.spec_dict(), sort_keys=False)

    def robot(self):
        return parse_spec(self.spec_text(), "random.yaml").robot

    def states(self, rng: np.random.Generator, count: int):
        q = rng.uniform(-np.pi, np.pi, (count, self.n))
        prismatic = np.array([t == "prismatic" for t in self.types])
        q[:, prismatic] = rng.uniform(-0.5, 0.5, (count, prismatic.sum()))
        return q, rng.normal(0, 1.5, (count, self.n)), rng.normal(0, 2.0, (count, self.n))


def random_inertia(rng: np.random.Generator, mass: float) -> np.ndarray:
    """A physically valid inertia: a random box's tensor about its CoM, rotated arbitrarily."""
    x, y, z = rng.uniform(0.05, 0.6, 3)
    principal = mass / 12 * np.array([y * y + z * z, x * x + z * z, x * x + y * y])
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return rotation @ np.diag(principal) @ rotation.T


def random_robot(
    rng: np.random.Generator,
    n: int | None = None,
    convention: str | None = None,
    types: list[str] | None = None,
) -> RandomRobot:
    n = int(rng.integers(1, 8)) if n is None else n
    convention = convention or str(rng.choice(["standard", "modified"]))
    types = types or [str(rng.choice(["revolute", "prismatic"], p=[0.7, 0.3])) for _ in range(n)]
    dh = np.column_stack(
        [
            rng.uniform(-0.8, 0.8, n),  # a
            rng.uniform(-np.pi, np.pi, n),  # alpha
            rng.uniform(-0.5, 0.5, n),  # d
            rng.uniform(-np.pi, np.pi, n),  # theta
        ]
    )
    masses = rng.uniform(0.2, 15.0, n)
    coms = rng.uniform(-0.4, 0.4, (n, 3))
    inertias = np.array([random_inertia(rng, m) for m in masses])
    gravity = rng.normal(0, 1, 3)
    gravity *= 9.81 / np.linalg.norm(gravity)
    return RandomRobot(convention, types, dh, masses, coms, inertias, gravity)
