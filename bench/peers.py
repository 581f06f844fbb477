"""The peers of the benchmark, each built from the spec's own DH rows and mass properties.

Nothing from rnea_cli's DH handling or model is used here: the rows, masses, CoMs and inertias are
read from the YAML with rnea_cli's scalar parser only, and each peer builds its own model from them
(the same construction tests/test_pinocchio.py verifies frame by frame against the DH formulas).
Each builder returns ``None`` and a reason when its library is missing or cannot model the robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from rnea_cli.expr import parse_scalar
from rnea_cli.inertia import inertia_matrix


@dataclass
class RawRobot:
    """The spec's numbers as written: DH rows, joint types, link-frame mass properties, gravity."""

    name: str
    convention: str
    types: list[str]
    dh: np.ndarray  # (n, 4): a, alpha, d, theta
    masses: np.ndarray
    coms: np.ndarray  # (n, 3) link frame
    inertias: np.ndarray  # (n, 3, 3) about the CoM, link-frame axes
    gravity: np.ndarray

    @property
    def n(self) -> int:
        return len(self.types)


def _scalar(value) -> float:
    return float(value) if isinstance(value, (int, float)) else parse_scalar(str(value))


def read_raw(path: str | Path) -> RawRobot:
    data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    joints = data["joints"]
    return RawRobot(
        name=data.get("name", Path(path).stem),
        convention=data["convention"],
        types=[j["type"] for j in joints],
        dh=np.array([[_scalar(j.get(k, 0)) for k in ("a", "alpha", "d", "theta")] for j in joints]),
        masses=np.array([_scalar(j["mass"]) for j in joints]),
        coms=np.array([[_scalar(x) for x in j["com"]] for j in joints]),
        inertias=np.array([inertia_matrix(_inertia_values(j["inertia"])) for j in joints]),
        gravity=np.array([_scalar(x) for x in data.get("gravity", [0, 0, -9.81])]),
    )


def _inertia_values(value):
    if isinstance(value[0], list):
        return [[_scalar(x) for x in row] for row in value]
    return [_scalar(x) for x in value]


# --- Pinocchio -----------------------------------------------------------------------------------

def _rot_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def _rot_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[0:2, 0:2] = [[c, -s], [s, c]]
    return T


def _trans(x=0.0, y=0.0, z=0.0):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def build_pinocchio(raw: RawRobot):
    """(model, data) of a chain of RZ/PZ joints whose link frames are the spec's DH frames."""
    try:
        import pinocchio as pin
    except ImportError as exc:
        return None, f"pinocchio not importable ({exc}); pip install 'rnea[bench]'"
    model = pin.Model()
    parent, post_parent = 0, np.eye(4)
    for i, (kind, (a, alpha, d, theta)) in enumerate(zip(raw.types, raw.dh)):
        if raw.convention == "standard":  # A = Rz(θ+q)Tz(d+q)Tx(a)Rx(α) = [Rz(θ)Tz(d)]·M(q)·[Tx(a)Rx(α)]
            pre, post = _rot_z(theta) @ _trans(z=d), _trans(x=a) @ _rot_x(alpha)
        else:  # A = Rx(α)Tx(a)Rz(θ+q)Tz(d+q) = A(0)·M(q)
            pre, post = _rot_x(alpha) @ _trans(x=a) @ _rot_z(theta) @ _trans(z=d), np.eye(4)
        joint = pin.JointModelRZ() if kind == "revolute" else pin.JointModelPZ()
        placement = post_parent @ pre
        jid = model.addJoint(parent, joint, pin.SE3(placement[:3, :3].copy(), placement[:3, 3].copy()), f"j{i + 1}")
        R, p = post[:3, :3], post[:3, 3]
        model.appendBodyToJoint(jid, pin.Inertia(float(raw.masses[i]), R @ raw.coms[i] + p, R @ raw.inertias[i] @ R.T),
                                pin.SE3.Identity())
        parent, post_parent = jid, post
    model.gravity = pin.Motion(np.asarray(raw.gravity, float), np.zeros(3))
    return (model, model.createData()), f"pinocchio {pin.__version__}"


def pinocchio_loop(peer, q, qd, qdd) -> np.ndarray:
    """pinocchio.rnea once per state, in a Python loop: how a Python user batches it today."""
    import pinocchio as pin

    model, data = peer
    out = np.empty(q.shape)
    rnea = pin.rnea
    for k in range(q.shape[0]):
        out[k] = rnea(model, data, q[k], qd[k], qdd[k])
    return out


# --- Robotics Toolbox for Python ------------------------------------------------------------------

def build_rtb(raw: RawRobot):
    """A DHRobot of the same rows and rigid bodies (no motor inertia, gearing or friction)."""
    if "prismatic" in raw.types:
        return None, "robot has prismatic joints: Robotics Toolbox 1.5's rne is wrong for them"
    try:
        import roboticstoolbox as rtb
    except ImportError as exc:
        return None, f"roboticstoolbox not importable ({exc}); pip install 'rnea[bench]'"
    Link = rtb.RevoluteDH if raw.convention == "standard" else rtb.RevoluteMDH
    links = []
    for i, (a, alpha, d, theta) in enumerate(raw.dh):
        I = raw.inertias[i]
        links.append(Link(a=a, alpha=alpha, d=d, offset=theta, m=float(raw.masses[i]), r=list(raw.coms[i]),
                          I=[I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[1, 2], I[0, 2]], Jm=0.0, G=1.0, B=0.0, Tc=[0.0, 0.0]))
    robot = rtb.DHRobot(links, name=raw.name, gravity=list(raw.gravity))
    robot.rne(np.zeros(raw.n), np.zeros(raw.n), np.zeros(raw.n))  # builds the C model
    if getattr(robot, "_frne", None) is None:
        return None, f"roboticstoolbox {rtb.__version__}: compiled rne (frne) not available"
    return robot, f"roboticstoolbox-python {rtb.__version__} (compiled frne)"


def rtb_matrix(robot, q, qd, qdd) -> np.ndarray:
    """Robotics Toolbox's rne on the whole (N, n) matrix: one call into its C code."""
    return np.asarray(robot.rne(q, qd, qdd)).reshape(q.shape)
