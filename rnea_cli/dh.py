"""Denavit–Hartenberg rows to the fixed transforms of the model: the only place that knows conventions.

Each DH row's transform factors into ``pre · M(q) · post``, where ``M(q)`` is the joint's motion
along its local z (a rotation Rz(q) or a translation Tz(q)) and ``pre``/``post`` are constant:

* standard (distal, Corke's ``RevoluteDH``):   ``A = Rz(θ+q) Tz(d) Tx(a) Rx(α)``
  → ``pre = I``, ``post = Rz(θ) Tz(d) Tx(a) Rx(α)``
* modified (proximal, Craig, Corke's ``RevoluteMDH``): ``A = Rx(α) Tx(a) Rz(θ+q) Tz(d)``
  → ``pre = Rx(α) Tx(a)``, ``post = Rz(θ) Tz(d)``

(Rz and Tz commute with Rz(q) and Tz(q), so θ and d may move to the right of the motion.)
The body frame of link i is the joint frame just after the motion; the parent-to-joint transform
is then ``post_{i-1} · pre_i``, and the DH link frame is ``body · post_i``.
"""

from __future__ import annotations

import numpy as np

CONVENTIONS = ("standard", "modified")


def rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return _homogeneous(np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), np.zeros(3))


def rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return _homogeneous(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]), np.zeros(3))


def trans(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    return _homogeneous(np.eye(3), np.array([x, y, z], dtype=float))


def _homogeneous(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rotation, translation
    return out


def split_row(convention: str, a: float, alpha: float, d: float, theta: float) -> tuple[np.ndarray, np.ndarray]:
    """The constant ``(pre, post)`` 4×4 transforms around the joint motion of one DH row."""
    if convention == "standard":
        return np.eye(4), rot_z(theta) @ trans(z=d) @ trans(x=a) @ rot_x(alpha)
    if convention == "modified":
        return rot_x(alpha) @ trans(x=a), rot_z(theta) @ trans(z=d)
    raise ValueError(f"unknown DH convention {convention!r}; expected one of {CONVENTIONS}")


def chain_transforms(convention: str, rows: list[tuple[float, float, float, float]]):
    """For each row: (parent body → joint frame, joint frame → DH link frame), both 4×4."""
    parts = [split_row(convention, *row) for row in rows]
    out, previous_post = [], np.eye(4)
    for pre, post in parts:
        out.append((previous_post @ pre, post))
        previous_post = post
    return out
