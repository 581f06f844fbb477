"""Explicit joint frames (URDF style) to the fixed transforms of the model: the only place that knows them.

A joint given as URDF gives it has

* ``origin`` (``xyz``, ``rpy``): the fixed placement of its joint frame J in the parent link frame,
  ``R = Rz(yaw) · Ry(pitch) · Rx(roll)``;
* ``axis``: the unit direction it rotates about or slides along, in J;
* mass properties in the link frame, which *is* J (the child link frame coincides with the joint
  frame and moves with it).

The model wants every joint to move along the z axis of its own joint frame (``joint_kinds.py``).
So the body frame of link i is J_i rotated by ``A_i`` (``A_i · e_z = axis_i``): the motion about the
axis commutes with A_i, ``J · Rot_axis(q) · A = J · A · Rz(q)``. That one rotation is carried into

* the joint's placement: parent body → joint frame = ``A_{i-1}ᵀ · origin_i · A_i`` (``A_0 = I`` for
  the base, which is the root link frame);
* the link's mass properties: ``com_body = A_iᵀ com``, ``I_body = A_iᵀ I A_i``;
* the user's link frame (for ``frame: link`` loads): body ← link = ``A_iᵀ``.

This is ``dh.chain_transforms``'s shape, ``(parent body → joint frame, joint frame → link frame)``
per joint, with ``pre_i = origin_i · A_i`` and ``post_i = A_iᵀ``; ``spec.py`` uses either.
For an axis along +z, ``A = I`` exactly, so such a joint's numbers pass through untouched.
"""

from __future__ import annotations

import math

import numpy as np

CONVENTION = "frames"
ZERO_AXIS = 1e-12  # an axis shorter than this is no direction


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: ``Rz(yaw) · Ry(pitch) · Rx(roll)``."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rpy_from_matrix(R: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) with ``rpy_matrix(*rpy) = R`` to rounding, also at and near gimbal lock.

    Yaw first (0 when pitch is ±π/2 to rounding, where only roll ∓ yaw is defined); then roll and
    pitch from ``Rz(−yaw) · R = Ry(pitch) · Rx(roll)``, whose entries are all of order one, so an
    inaccurate yaw near gimbal lock is absorbed by roll instead of spoiling the product.
    """
    R = np.asarray(R, dtype=float)
    yaw = math.atan2(R[1, 0], R[0, 0]) if math.hypot(R[0, 0], R[1, 0]) > 1e-14 else 0.0
    c, s = math.cos(yaw), math.sin(yaw)
    pitch = math.atan2(-R[2, 0], max(0.0, c * R[0, 0] + s * R[1, 0]))  # that is cos(pitch) >= 0
    roll = math.atan2(s * R[0, 2] - c * R[1, 2], c * R[1, 1] - s * R[0, 1])
    return roll, pitch, yaw


def origin_transform(xyz, rpy) -> np.ndarray:
    """The 4×4 transform of a URDF ``<origin xyz rpy>``: parent frame ← child frame."""
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(*rpy)
    T[:3, 3] = [float(x) for x in xyz]
    return T


def origin_of(T: np.ndarray) -> tuple[list[float], list[float]]:
    """A 4×4 rigid transform as URDF's (xyz, rpy), plain floats."""
    return [float(x) for x in T[:3, 3]], [float(x) for x in rpy_from_matrix(T[:3, :3])]


def unit_axis(axis) -> list[float]:
    """The axis normalised; ValueError when it has (next to) no length."""
    v = np.asarray(axis, dtype=float)
    largest = float(np.abs(v).max())
    if not math.isfinite(largest):
        raise ValueError("has zero length") if math.isnan(largest) else ValueError("is not finite")
    norm = math.sqrt(sum((x / largest) ** 2 for x in v.tolist())) * largest if largest > 0 else 0.0  # no overflow
    if not norm > ZERO_AXIS:
        raise ValueError("has zero length")
    if norm == 1.0:
        return [float(x) for x in v]
    return [float(x / norm) for x in v.tolist()]


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def align_z(axis) -> np.ndarray:
    """A rotation ``A`` with ``A · e_z = axis`` (unit): the smallest one, exact for ±x, ±y, ±z.

    Rodrigues' formula from e_z to the axis, ``I + [v]× + [v]×² / (1 + c)`` with ``v = e_z × a``,
    ``c = a_z``; for an axis in the lower half (c < 0) the turn to −a, then a half turn about x, keeps
    ``1 + c`` away from zero.
    """
    a = np.asarray(axis, dtype=float)
    flip = a[2] < 0
    if flip:
        a = -a
    if a[0] == 0.0 and a[1] == 0.0:
        A = np.eye(3)
    else:
        K = _skew(np.array([-a[1], a[0], 0.0]))
        A = np.eye(3) + K + K @ K / (1.0 + a[2])
    return A @ np.diag([1.0, -1.0, -1.0]) if flip else A


def chain_transforms(joints: list[tuple]) -> list[tuple[np.ndarray, np.ndarray]]:
    """For each ``(xyz, rpy, axis)``: (parent body → joint frame, joint frame → link frame), both 4×4.

    ``axis`` must be a unit vector (the spec loader normalises it).
    """
    out, previous_post = [], np.eye(4)
    for xyz, rpy, axis in joints:
        A = np.eye(4)
        A[:3, :3] = align_z(axis)
        post = np.eye(4)
        post[:3, :3] = A[:3, :3].T
        out.append((previous_post @ origin_transform(xyz, rpy) @ A, post))
        previous_post = post
    return out


# --- a loaded spec as explicit frames (``rnea convert``) -----------------------------------------

def frames_data(spec) -> dict:
    """The data of a ``convention: frames`` spec for a loaded spec's robot, same torques.

    A frames spec (or a URDF's) comes back as it is. A DH spec becomes its fixed transforms: each
    joint's origin is its parent body → joint frame placement, its axis +z, its CoM and inertia those
    of the body frame; ``frame: link`` loads are turned into the body axes (the DH link frame does not
    exist in the new file, whose link frame is the body frame). Everything else (states, expectations,
    drives, ...) is copied as written.
    """
    import copy

    from .schema import vector

    data = copy.deepcopy(spec.document.data)
    robot = spec.robot
    if robot.convention == CONVENTION:
        return data
    dh_keys = ("a", "alpha", "d", "theta")
    joints = []
    for raw, joint in zip(data["joints"], robot.joints):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = joint.rotation, joint.translation
        xyz, rpy = origin_of(T)
        out = {}
        for key, value in raw.items():
            if key in dh_keys:
                continue
            out[key] = value
            if key == "type":
                out["origin"] = {"xyz": xyz, "rpy": rpy}
                out["axis"] = [0.0, 0.0, 1.0]
        out["com"] = [float(x) for x in joint.com]
        I = joint.inertia
        out["inertia"] = [float(I[0, 0]), float(I[1, 1]), float(I[2, 2]), float(I[0, 1]), float(I[1, 2]), float(I[0, 2])]
        joints.append(out)
    data["joints"] = joints
    for state in data.get("states") or []:
        for load in state.get("loads") or []:
            if load.get("frame") == "link":
                R = robot.joints[robot.index(load["link"])].link_rotation  # body ← DH link frame
                for key in ("force", "moment"):
                    if key in load:
                        load[key] = [float(x) for x in R @ np.array(vector(3)(load[key], ()))]
    was = f"{spec.document.file} ({robot.convention} DH)"
    data["source"] = f"{data['source']}; as explicit frames from {was}" if data.get("source") else f"explicit frames from {was}"
    data["name"] = robot.name
    data["convention"] = CONVENTION
    return {key: data[key] for key in ("schema", "name", "source", "convention") if key in data} | data


def frames_yaml(data: dict, notes: list[str] = ()) -> str:
    """A frames spec's data as YAML text, floats in full precision (they read back to the same doubles)."""
    import yaml

    header = [
        "Explicit joint frames (convention: frames), written by rnea convert.",
        "origin: parent link frame -> joint frame (xyz in m; rpy in rad, R = Rz(yaw) Ry(pitch) Rx(roll));",
        "axis: in the joint frame; com and inertia (about the CoM, [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]) in the",
        "link frame, which is the joint frame moved by q.",
        *notes,
    ]
    body = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, allow_unicode=True, width=100)
    return "".join(f"# {line}\n" for line in header) + body
