"""Peer cross-check: our RNEA against Pinocchio's on random robots, external loads and the course robots.

Pinocchio is an independent, widely used rigid-body dynamics library, so agreement to ~1e-9 relative
on many random robots is strong evidence that our recursion, our DH handling and our load
conventions are right. To keep the check independent, the Pinocchio model is built here from the raw
DH parameters — nothing from ``rnea_cli.dh`` or the ``Robot``'s transforms is used — and the
construction is itself verified against a plain numpy product of the spec's DH matrices, so a shared
mistake in "what the DH table means" cannot make both sides agree by accident.

Pinocchio is imported unconditionally on purpose: CI installs it (``pip install -e '.[test]'``), and a
missing peer must fail the run, not silently skip the cross-check.
"""

from __future__ import annotations

import ast
import functools
import math
import operator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

import rnea_cli
from robotgen import RandomRobot, random_robot

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
RTOL = 1e-9  # |ours - pin| <= RTOL * max(1, |pin|)
SWEEP_SEEDS = range(100)
STATES_PER_ROBOT = 5


# --- the spec's DH matrices, written literally from the formulas ----------------------------------

def rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[0:2, 0:2] = [[c, -s], [s, c]]
    return T


def trans(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def dh_matrix(convention: str, kind: str, row, q: float) -> np.ndarray:
    """A_i of the spec: revolute adds q to θ, prismatic adds q to d."""
    a, alpha, d, theta = row
    theta = theta + q if kind == "revolute" else theta
    d = d + q if kind == "prismatic" else d
    if convention == "standard":
        return rot_z(theta) @ trans(z=d) @ trans(x=a) @ rot_x(alpha)
    return rot_x(alpha) @ trans(x=a) @ rot_z(theta) @ trans(z=d)


def dh_chain(convention: str, types, dh, q) -> list[np.ndarray]:
    """Base → link frame i for every i: the running product A_1 ··· A_i."""
    frames, T = [], np.eye(4)
    for kind, row, qi in zip(types, dh, q):
        T = T @ dh_matrix(convention, kind, row, qi)
        frames.append(T)
    return frames


# --- the Pinocchio model, built from the same DH rows ----------------------------------------------

def joint_split(convention: str, row) -> tuple[np.ndarray, np.ndarray]:
    """Constant (pre, post) with A_i(q) = pre · M(q) · post, M(q) = Rz(q) or Tz(q) about/along local z.

    Deliberately a different factorisation from the library's (it puts θ and d *before* the joint),
    so the two sides do not even share their body frames:

    * standard: Rz(θ+q)Tz(d) = Rz(θ)Tz(d)·Rz(q) and Tz(d+q) = Tz(d)·Tz(q), since Rz and Tz commute
      with each other → pre = Rz(θ)Tz(d), post = Tx(a)Rx(α);
    * modified: Rx(α)Tx(a)Rz(θ+q)Tz(d) = Rx(α)Tx(a)Rz(θ)Tz(d)·Rz(q) likewise → pre = A_i(0),
      post = I (Craig's joint frame *is* the link frame).
    """
    a, alpha, d, theta = row
    if convention == "standard":
        return rot_z(theta) @ trans(z=d), trans(x=a) @ rot_x(alpha)
    return rot_x(alpha) @ trans(x=a) @ rot_z(theta) @ trans(z=d), np.eye(4)


def se3(T: np.ndarray) -> pin.SE3:
    return pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())


@dataclass
class PinRobot:
    model: pin.Model
    data: pin.Data
    posts: list[np.ndarray]  # joint frame → DH link frame, per joint
    coms: np.ndarray  # (n, 3) CoM in the joint frame
    frame_ids: list[int]  # an OP frame at each DH link frame

    @property
    def n(self) -> int:
        return len(self.posts)


def build_pinocchio(convention, types, dh, masses, coms, inertias) -> PinRobot:
    """A serial chain of RZ / PZ joints whose link frames are the DH frames of the table."""
    model = pin.Model()
    parent, post_parent = 0, np.eye(4)  # the universe; base frame 0 is the universe frame
    posts, joint_coms, frame_ids = [], [], []
    for i, (kind, row) in enumerate(zip(types, dh)):
        pre, post = joint_split(convention, row)
        joint_model = pin.JointModelRZ() if kind == "revolute" else pin.JointModelPZ()
        # Pinocchio places a joint relative to its parent *joint* frame; the parent's DH link frame
        # is post_{i-1} away from that joint frame, and this joint is pre_i further on.
        joint_id = model.addJoint(parent, joint_model, se3(post_parent @ pre), f"j{i + 1}")

        # The link's mass properties are given in its DH link frame; move them into the joint frame
        # (CoM by the full transform, the inertia about the CoM by the rotation only).
        R, p = post[:3, :3], post[:3, 3]
        com_j = R @ coms[i] + p
        inertia_j = R @ inertias[i] @ R.T
        body = pin.Inertia(float(masses[i]), com_j, inertia_j)
        # Self-check of that transform with Pinocchio's own SE3 action on a spatial inertia.
        in_link = pin.Inertia(float(masses[i]), np.asarray(coms[i], float), np.asarray(inertias[i], float))
        assert np.allclose(se3(post).act(in_link).matrix(), body.matrix(), rtol=0, atol=1e-12)
        model.appendBodyToJoint(joint_id, body, pin.SE3.Identity())

        frame_ids.append(model.addFrame(pin.Frame(f"link{i + 1}", joint_id, se3(post), pin.FrameType.OP_FRAME)))
        posts.append(post)
        joint_coms.append(com_j)
        parent, post_parent = joint_id, post
    return PinRobot(model, model.createData(), posts, np.array(joint_coms), frame_ids)


def pin_from_random(rr: RandomRobot) -> PinRobot:
    return build_pinocchio(rr.convention, rr.types, rr.dh, rr.masses, rr.coms, rr.inertias)


def pin_fext(pr: PinRobot, q, loads=None, link_loads=None) -> list:
    """Our per-link wrenches at the CoM → Pinocchio's fext: forces on each joint's body, joint-local
    axes, moment about the joint origin (m + c × f with c the CoM in the joint frame)."""
    pin.forwardKinematics(pr.model, pr.data, q)
    fext = [pin.Force.Zero() for _ in range(pr.model.njoints)]  # index 0 is the universe
    for i in range(pr.n):
        f, m = np.zeros(3), np.zeros(3)
        if loads is not None:  # base axes → joint axes
            R0 = pr.data.oMi[i + 1].rotation
            f, m = f + R0.T @ loads[i, :3], m + R0.T @ loads[i, 3:]
        if link_loads is not None:  # DH link axes → joint axes
            R = pr.posts[i][:3, :3]
            f, m = f + R @ link_loads[i, :3], m + R @ link_loads[i, 3:]
        fext[i + 1] = pin.Force(f, m + np.cross(pr.coms[i], f))
    return fext


def pin_torques(pr: PinRobot, q, qd, qdd, gravity, loads=None, link_loads=None) -> np.ndarray:
    pr.model.gravity = pin.Motion(np.asarray(gravity, float), np.zeros(3))
    if loads is None and link_loads is None:
        tau = pin.rnea(pr.model, pr.data, q, qd, qdd)
    else:
        tau = pin.rnea(pr.model, pr.data, q, qd, qdd, pin_fext(pr, q, loads, link_loads))
    return np.array(tau)  # a copy: Pinocchio returns a view of data.tau, overwritten by the next call


def rel_err(ours, ref) -> float:
    ours, ref = np.asarray(ours), np.asarray(ref)
    assert ours.shape == ref.shape, (ours.shape, ref.shape)
    return float(np.max(np.abs(ours - ref) / np.maximum(1.0, np.abs(ref))))


# --- the random sweep -----------------------------------------------------------------------------

@dataclass
class Case:
    label: str
    rr: RandomRobot
    robot: rnea_cli.Robot
    pin: PinRobot
    q: np.ndarray  # (STATES_PER_ROBOT, n)
    qd: np.ndarray
    qdd: np.ndarray


def first_axis(rr: RandomRobot) -> np.ndarray:
    """Joint 1's axis in base axes: z0 for standard DH, z1 = Rx(α1)·z for modified."""
    if rr.convention == "standard":
        return np.array([0.0, 0.0, 1.0])
    return rot_x(rr.dh[0, 1])[:3, 2]


def sideways(rr: RandomRobot) -> bool:
    """Gravity with a large component across joint 1's axis (so it must be rotated, not just projected)."""
    return np.linalg.norm(np.cross(rr.gravity, first_axis(rr))) > 0.5 * np.linalg.norm(rr.gravity)


def _targeted(seed: int, convention: str, types: list[str]) -> RandomRobot:
    """A random robot with fixed convention/types and gravity exactly across joint 1's axis."""
    rr = random_robot(np.random.default_rng(seed), len(types), convention, types)
    axis = first_axis(rr)
    across = np.cross(axis, rr.gravity + np.array([1.0, 2.0, 3.0]))
    rr.gravity = 9.81 * across / np.linalg.norm(across)
    return rr


@functools.cache
def sweep() -> tuple[Case, ...]:
    robots = [(f"seed {s}", random_robot(np.random.default_rng(s))) for s in SWEEP_SEEDS]
    # A few hand-picked shapes on top of the random ones, so coverage never depends on luck.
    robots += [
        ("prismatic first, standard", _targeted(1001, "standard", ["prismatic", "revolute", "revolute"])),
        ("prismatic first, modified", _targeted(1002, "modified", ["prismatic", "revolute", "prismatic"])),
        ("single prismatic, modified", _targeted(1003, "modified", ["prismatic"])),
        ("seven prismatic, standard", _targeted(1004, "standard", ["prismatic"] * 7)),
    ]
    cases = []
    for k, (label, rr) in enumerate(robots):
        q, qd, qdd = rr.states(np.random.default_rng([k, 7]), STATES_PER_ROBOT)
        cases.append(Case(f"{label} ({rr.convention}, {'/'.join(t[0].upper() for t in rr.types)})",
                          rr, rr.robot(), pin_from_random(rr), q, qd, qdd))
    return tuple(cases)


def test_sweep_covers_conventions_and_joint_types():
    cases = sweep()
    random_cases = cases[: len(SWEEP_SEEDS)]
    assert len(random_cases) >= 100
    assert {c.rr.n for c in random_cases} == set(range(1, 8))
    for group in (random_cases, cases):
        assert any(c.rr.convention == "standard" for c in group)
        assert any(c.rr.convention == "modified" for c in group)
        assert any("prismatic" in c.rr.types for c in group)
        assert any(c.rr.types[0] == "prismatic" and c.rr.n > 1 for c in group)
        for convention in ("standard", "modified"):
            assert any(
                c.rr.convention == convention and c.rr.types[0] == "prismatic" and sideways(c.rr) for c in group
            ), f"no prismatic first joint under sideways gravity with {convention} DH"


def test_pinocchio_model_reproduces_dh_frames():
    """The cross-check is only as good as the peer model: its link frames must be the DH frames."""
    for case in sweep():
        rr, pr = case.rr, case.pin
        for q in np.vstack([np.zeros(rr.n), case.q]):
            pin.forwardKinematics(pr.model, pr.data, q)
            pin.updateFramePlacements(pr.model, pr.data)
            for i, expected in enumerate(dh_chain(rr.convention, rr.types, rr.dh, q)):
                got = pr.data.oMf[pr.frame_ids[i]].homogeneous
                assert np.allclose(got, expected, rtol=0, atol=1e-12), f"{case.label}, link {i + 1}, q={q}"


def test_rnea_matches_pinocchio_on_random_robots():
    """≥ 100 robots x 5 states x {own gravity, no gravity, another gravity vector}, one state per call."""
    mismatches = []
    for case in sweep():
        other_g = np.array([1.5, -4.0, 7.25])
        for gravity, pin_g in ((None, case.rr.gravity), (0, np.zeros(3)), (other_g, other_g)):
            for q, qd, qdd in zip(case.q, case.qd, case.qdd):
                ours = rnea_cli.rnea(case.robot, q, qd, qdd, gravity=gravity)
                ref = pin_torques(case.pin, q, qd, qdd, pin_g)
                if rel_err(ours, ref) > RTOL:
                    mismatches.append((case.rr.n, case.label, gravity, q, qd, qdd, ours, ref))
    # Report the smallest failing robots first: they are the easiest to reason about.
    mismatches.sort(key=lambda m: m[0])
    assert not mismatches, f"{len(mismatches)} mismatches; smallest:\n" + "\n".join(
        f"{label} gravity={g} q={q} qd={qd} qdd={qdd}\n  ours={o}\n  pin ={r}"
        for _, label, g, q, qd, qdd, o, r in mismatches[:3]
    )


def test_batched_call_matches_per_state_pinocchio():
    """The (N, n) call must give, row by row, what Pinocchio gives for each state alone."""
    for case in sweep():
        ours = rnea_cli.rnea(case.robot, case.q, case.qd, case.qdd)
        assert ours.shape == case.q.shape
        ref = np.array([pin_torques(case.pin, *s, case.rr.gravity) for s in zip(case.q, case.qd, case.qdd)])
        assert rel_err(ours, ref) <= RTOL, f"{case.label}\n ours={ours}\n pin ={ref}"


def test_external_loads_match_pinocchio_fext():
    """Wrenches at the CoM in base axes (loads) and in link axes (link_loads), alone and together,
    one state at a time with one (n, 6) table, and batched with one table per state (N, n, 6)."""
    for k, case in enumerate(sweep()):
        rng = np.random.default_rng([k, 11])
        N, n = case.q.shape
        base = rng.normal(0, 20, (N, n, 6))
        own = rng.normal(0, 20, (N, n, 6))
        for loads, link_loads in ((base, None), (None, own), (base, own)):
            for s in range(N):
                state = (case.q[s], case.qd[s], case.qdd[s])
                L = None if loads is None else loads[s]
                LL = None if link_loads is None else link_loads[s]
                ours = rnea_cli.rnea(case.robot, *state, loads=L, link_loads=LL)
                ref = pin_torques(case.pin, *state, case.rr.gravity, L, LL)
                assert rel_err(ours, ref) <= RTOL, (
                    f"{case.label} state {s} loads={L} link_loads={LL}\n ours={ours}\n pin ={ref}"
                )
            ours = rnea_cli.rnea(case.robot, case.q, case.qd, case.qdd, loads=loads, link_loads=link_loads)
            ref = np.array([
                pin_torques(case.pin, case.q[s], case.qd[s], case.qdd[s], case.rr.gravity,
                            None if loads is None else loads[s], None if link_loads is None else link_loads[s])
                for s in range(N)
            ])
            assert rel_err(ours, ref) <= RTOL, f"{case.label} batched loads\n ours={ours}\n pin ={ref}"
        # One (n, 6) table shared by every state of a batch.
        ours = rnea_cli.rnea(case.robot, case.q, case.qd, case.qdd, loads=base[0], link_loads=own[0], gravity=0)
        ref = np.array([pin_torques(case.pin, *s, np.zeros(3), base[0], own[0])
                        for s in zip(case.q, case.qd, case.qdd)])
        assert rel_err(ours, ref) <= RTOL, f"{case.label} shared load table\n ours={ours}\n pin ={ref}"


def test_pure_load_is_jacobian_transpose():
    """Sanity of the fext conversion itself (independent of our library): with no motion and no
    gravity, Pinocchio's torque for a wrench at the CoM must be −Jᵀ·wrench at the CoM."""
    for case in sweep()[:20]:
        pr, q = case.pin, case.q[0]
        rng = np.random.default_rng(5)
        i = int(rng.integers(case.rr.n))
        wrench = rng.normal(0, 10, 6)
        loads = np.zeros((case.rr.n, 6))
        loads[i] = wrench
        tau = pin_torques(pr, q, np.zeros(pr.n), np.zeros(pr.n), np.zeros(3), loads=loads)
        # Jacobian of a frame at the CoM of link i with base-parallel axes (LOCAL_WORLD_ALIGNED),
        # on a copy of the model so the shared sweep model is left as it was.
        model = pin.Model(pr.model)
        com_frame = model.addFrame(pin.Frame("com", i + 1, pin.SE3(np.eye(3), pr.coms[i]), pin.FrameType.OP_FRAME))
        J = pin.computeFrameJacobian(model, model.createData(), q, com_frame, pin.LOCAL_WORLD_ALIGNED)
        assert np.allclose(tau, -J.T @ wrench, rtol=0, atol=1e-10), case.label


# --- the course robots -----------------------------------------------------------------------------

_OPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}


def scalar(value) -> float:
    """The few scalar forms the course specs use: numbers, "90 deg", "pi/9", "2*pi/3"."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    text = value.strip()
    if text.endswith("deg"):
        return math.radians(scalar(text[: -len("deg")]))

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id == "pi":
            return math.pi
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -ev(node.operand)
        raise ValueError(f"unsupported scalar {value!r}")

    return ev(ast.parse(text, mode="eval"))


def inertia_tensor(value) -> np.ndarray:
    """[Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3×3 matrix."""
    if len(value) == 3 and isinstance(value[0], list):
        return np.array([[scalar(x) for x in row] for row in value])
    v = [scalar(x) for x in value]
    if len(v) == 3:
        return np.diag(v)
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = v
    return np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])


@pytest.mark.parametrize("name", ["rr", "rp", "rrr"])
def test_course_robots_match_pinocchio(name):
    path = ROBOTS / f"{name}.yaml"
    raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    joints = raw["joints"]
    types = [j["type"] for j in joints]
    dh = np.array([[scalar(j.get(key, 0)) for key in ("a", "alpha", "d", "theta")] for j in joints])
    gravity = np.array([scalar(x) for x in raw.get("gravity", [0, 0, -9.81])])
    pr = build_pinocchio(
        raw["convention"], types, dh,
        masses=[scalar(j["mass"]) for j in joints],
        coms=[np.array([scalar(x) for x in j["com"]]) for j in joints],
        inertias=[inertia_tensor(j["inertia"]) for j in joints],
    )
    spec = rnea_cli.load_spec(path)
    assert len(spec.states) == len(raw["states"]) > 0

    for raw_state, state in zip(raw["states"], spec.states):
        # The states straight from the YAML text, for Pinocchio (and to confirm our reading of it).
        q, qd, qdd = (np.array([scalar(x) for x in raw_state.get(k, [0] * len(joints))]) for k in ("q", "qd", "qdd"))
        assert np.allclose(np.c_[state.q, state.qd, state.qdd], np.c_[q, qd, qdd], rtol=0, atol=1e-15)

        # The frames of this hand-written model are the DH frames, as for the random robots.
        pin.forwardKinematics(pr.model, pr.data, q)
        pin.updateFramePlacements(pr.model, pr.data)
        for i, expected in enumerate(dh_chain(raw["convention"], types, dh, q)):
            assert np.allclose(pr.data.oMf[pr.frame_ids[i]].homogeneous, expected, rtol=0, atol=1e-12)

        for g_ours, g_pin in ((None, gravity), (0, np.zeros(3))):
            ours = rnea_cli.rnea(spec.robot, state.q, state.qd, state.qdd, gravity=g_ours,
                                 loads=state.loads, link_loads=state.link_loads)
            ref = pin_torques(pr, q, qd, qdd, g_pin, state.loads, state.link_loads)
            assert rel_err(ours, ref) <= RTOL, f"{name} state {state.name} gravity={g_ours}\n ours={ours}\n pin ={ref}"

        # The spec's expect: block (what `rnea check robots/*.yaml` guards) must be Pinocchio's values.
        for column, g_pin in (("no_gravity", np.zeros(3)), ("gravity", gravity)):
            ref = pin_torques(pr, q, qd, qdd, g_pin, state.loads, state.link_loads)
            assert rel_err(np.array(raw_state["expect"][column], dtype=float), ref) <= RTOL, (name, state.name, column)
