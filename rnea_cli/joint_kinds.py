"""What each kind of joint is: the one place that knows revolute from prismatic.

Every joint moves along the z axis of its own joint frame. A kind is its motion subspace
``S = [angular; linear]`` (Featherstone's notation): revolute joints rotate about z, prismatic
joints slide along z. The engine uses ``S`` and never asks which kind it has.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class JointKind:
    name: str
    angular: tuple[float, float, float]  # motion subspace, rotational part (joint-frame axes)
    linear: tuple[float, float, float]  # motion subspace, translational part
    variable_unit: str  # of q
    effort_unit: str  # of tau
    dh_variable: str  # the DH parameter the joint variable is added to
    effort_name: str

    @property
    def is_revolute(self) -> bool:
        return any(self.angular)


_Z = (0.0, 0.0, 1.0)
_0 = (0.0, 0.0, 0.0)

REVOLUTE = JointKind("revolute", _Z, _0, "rad", "N·m", "theta", "torque")
PRISMATIC = JointKind("prismatic", _0, _Z, "m", "N", "d", "force")

KINDS = {kind.name: kind for kind in (REVOLUTE, PRISMATIC)}


def joint_motion(kind: JointKind, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation (N, 3, 3) and translation (N, 3) that joint variable ``q`` (N,) produces in the joint frame."""
    axis = np.asarray(kind.angular)
    c, s = np.cos(q * axis[2]), np.sin(q * axis[2])  # only z axes exist: S is (0, 0, 1) or zero
    rot = np.zeros(q.shape + (3, 3), dtype=c.dtype)  # complex q stays complex (complex-step derivatives)
    rot[..., 0, 0], rot[..., 0, 1] = c, -s
    rot[..., 1, 0], rot[..., 1, 1] = s, c
    rot[..., 2, 2] = 1.0
    shift = np.asarray(kind.linear) * q[..., None]
    return rot, shift
