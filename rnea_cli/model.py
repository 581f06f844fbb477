"""The immutable robot model the engine runs on: fixed transforms, joint kinds, link inertias.

Built once by the spec loader; it carries no trace of the DH convention or of the spec text.
All vectors and matrices are read-only numpy arrays.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .drives import Drive
from .joint_kinds import JointKind


def frozen_array(value) -> np.ndarray:
    array = np.array(value, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Joint:
    """One joint with the link it moves, everything in that link's body (joint) frame.

    ``rotation``/``translation`` place the joint frame in the parent body frame (rotation maps
    joint-frame coordinates to parent coordinates). The body frame is the joint frame moved by q.
    """

    name: str
    kind: JointKind
    rotation: np.ndarray  # (3, 3) parent ← joint frame
    translation: np.ndarray  # (3,) joint origin in parent body frame
    mass: float
    com: np.ndarray  # (3,) centre of mass in the body frame
    inertia: np.ndarray  # (3, 3) about the CoM, body-frame axes
    link_rotation: np.ndarray  # (3, 3) body ← user's link frame (DH frame i), for link-frame loads
    link_translation: np.ndarray  # (3,) link frame origin in the body frame
    drive: Drive | None = None  # motor and gear (drives.py); None: not modelled


@dataclass(frozen=True, eq=False)
class DHRow:
    """The spec's DH row as given, kept only to show the user what was loaded."""

    a: float
    alpha: float
    d: float
    theta: float


@dataclass(frozen=True, eq=False)
class Robot:
    name: str
    joints: tuple[Joint, ...]
    gravity: np.ndarray  # (3,) gravitational acceleration in base axes, m/s²
    source: str = ""
    convention: str = ""  # for display only; the engine never reads it
    dh: tuple[DHRow, ...] = field(default=())

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(joint.name for joint in self.joints)

    def index(self, joint_name: str) -> int:
        return self.joint_names.index(joint_name)
