"""The tool against closed-form Lagrange models of the two planar course arms (2R and RP).

Both arms move in the vertical x–y plane of the base, gravity points along −y, and q = 0 puts
link 1 along +x. The models below are derived here from the Lagrangian L = T − V, not taken from
the tool, so an agreement to 1e-12 means the recursion, the DH frames and the mass properties all
line up with textbook mechanics:

    τ = M(q) q̈ + C(q, q̇) q̇ + G(q),   C q̇ from the Christoffel symbols of M,   G = ∂V/∂q.

They are checked on the course robots (robots/rr.yaml, robots/rp.yaml: their own states plus a few
hundred random states) and on random planar arms written in the same DH layout.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from rnea_cli import load_spec, parse_spec, rnea

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
TOL = dict(rtol=1e-12, atol=1e-12)


# --- planar 2R ---------------------------------------------------------------------------------

@dataclass
class RR:
    l1: float
    l2: float
    m1: float
    m2: float
    lc1: float  # CoM distance from joint 1 along link 1
    lc2: float  # CoM distance from joint 2 along link 2
    I1: float  # about the CoM, about the plane normal
    I2: float
    g: float = 9.81  # gravity is −g along y


def rr_closed_form(p: RR, q, qd, qdd, g: float) -> np.ndarray:
    """τ of the planar 2R arm, batched over the leading axis of q, qd, qdd (shape (..., 2)).

    Derivation. With c1 = cos q1, c12 = cos(q1+q2), s… likewise, the CoMs are
        p_c1 = lc1 (c1, s1),   p_c2 = l1 (c1, s1) + lc2 (c12, s12),
    link 1 turns at q̇1 and link 2 at q̇1+q̇2, so
        |v_c2|² = l1² q̇1² + lc2² (q̇1+q̇2)² + 2 l1 lc2 c2 q̇1 (q̇1+q̇2)
        T = ½ (m1 lc1² + I1) q̇1² + ½ m2 |v_c2|² + ½ I2 (q̇1+q̇2)² = ½ q̇ᵀ M q̇ with
        M11 = m1 lc1² + I1 + I2 + m2 (l1² + lc2² + 2 l1 lc2 c2)
        M12 = I2 + m2 (lc2² + l1 lc2 c2),   M22 = I2 + m2 lc2².
    Only M11 and M12 depend on q (on q2): ∂M11/∂q2 = −2h, ∂M12/∂q2 = −h with h = m2 l1 lc2 s2.
    Christoffel symbols c_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i):
        c_112 = c_121 = −h, c_122 = −h, c_211 = +h, the others 0
        → (C q̇)_1 = −h (2 q̇1 q̇2 + q̇2²),   (C q̇)_2 = h q̇1².
    V = g (m1 lc1 s1 + m2 (l1 s1 + lc2 s12)) →
        G1 = g ((m1 lc1 + m2 l1) c1 + m2 lc2 c12),   G2 = g m2 lc2 c12.
    """
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    q1, q2 = q[..., 0], q[..., 1]
    qd1, qd2 = qd[..., 0], qd[..., 1]
    qdd1, qdd2 = qdd[..., 0], qdd[..., 1]
    c1, c2, s2, c12 = np.cos(q1), np.cos(q2), np.sin(q2), np.cos(q1 + q2)
    M11 = p.m1 * p.lc1**2 + p.I1 + p.I2 + p.m2 * (p.l1**2 + p.lc2**2 + 2 * p.l1 * p.lc2 * c2)
    M12 = p.I2 + p.m2 * (p.lc2**2 + p.l1 * p.lc2 * c2)
    M22 = p.I2 + p.m2 * p.lc2**2
    h = p.m2 * p.l1 * p.lc2 * s2
    tau1 = M11 * qdd1 + M12 * qdd2 - h * (2 * qd1 * qd2 + qd2**2) + g * ((p.m1 * p.lc1 + p.m2 * p.l1) * c1 + p.m2 * p.lc2 * c12)
    tau2 = M12 * qdd1 + M22 * qdd2 + h * qd1**2 + g * p.m2 * p.lc2 * c12
    return np.stack([tau1, tau2], axis=-1)


def rr_spec(p: RR, rng: np.random.Generator | None = None) -> str:
    """The arm in robots/rr.yaml's layout: standard DH, a = link length, x_i along link i, z_i the
    plane normal, so the CoM is at −(l − lc) on x_i and the inertia about the normal is I_zz.

    With ``rng``, the parts of the mass properties that planar motion cannot see are randomised:
    a full (rotated) inertia tensor whose zz entry is the given I, and a CoM offset along the
    plane normal. The in-plane torques must not change.
    """
    joints = []
    for name, l, m, lc, I in (("j1", p.l1, p.m1, p.lc1, p.I1), ("j2", p.l2, p.m2, p.lc2, p.I2)):
        com = [lc - l, 0.0, 0.0]
        inertia = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, I]]
        if rng is not None:
            com[2] = rng.uniform(-0.3, 0.3)
            inertia = _tensor_with(rng, I, axis=2)
        joints.append(
            f"  - name: {name}\n    type: revolute\n    a: {_num(l)}\n    mass: {_num(m)}\n"
            f"    com: {_seq(com)}\n    inertia: {_matrix(inertia)}\n"
        )
    return f"convention: standard\ngravity: [0, {_num(-p.g)}, 0]\njoints:\n" + "".join(joints)


# --- planar RP ---------------------------------------------------------------------------------

@dataclass
class RP:
    l1: float  # the slider frame is l1 + q2 from joint 1
    m1: float
    lc1: float  # CoM of link 1, from joint 1 along the link
    I1: float  # link 1 about its CoM, about the plane normal
    m2: float  # slider, its CoM at the slider frame origin
    I2: float  # slider about its CoM, about the plane normal
    g: float = 9.81


def rp_closed_form(p: RP, q, qd, qdd, g: float) -> np.ndarray:
    """τ1 (N·m) and f2 (N) of the planar RP arm, batched over the leading axis.

    Derivation. With r = l1 + q2 (ṙ = q̇2) and u = (c1, s1) the link direction,
        p_c1 = lc1 u,   p_c2 = r u,   v_c2 = ṙ u + r q̇1 u⊥,   both bodies turn at q̇1:
        T = ½ (I1 + m1 lc1² + I2) q̇1² + ½ m2 (ṙ² + r² q̇1²)
        → M11 = I1 + m1 lc1² + I2 + m2 r²,   M12 = 0,   M22 = m2.
    ∂M11/∂q2 = 2 m2 r is the only non-zero derivative, so
        c_112 = c_121 = m2 r,  c_211 = −m2 r  → (C q̇)_1 = 2 m2 r q̇1 q̇2,  (C q̇)_2 = −m2 r q̇1²
    (Coriolis on the revolute joint, centrifugal pull on the slider).
    V = g s1 (m1 lc1 + m2 r) → G1 = g c1 (m1 lc1 + m2 r),  G2 = g m2 s1.
    """
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    q1, q2 = q[..., 0], q[..., 1]
    qd1, qd2 = qd[..., 0], qd[..., 1]
    qdd1, qdd2 = qdd[..., 0], qdd[..., 1]
    r = p.l1 + q2
    c1, s1 = np.cos(q1), np.sin(q1)
    M11 = p.I1 + p.m1 * p.lc1**2 + p.I2 + p.m2 * r**2
    tau1 = M11 * qdd1 + 2 * p.m2 * r * qd1 * qd2 + g * c1 * (p.m1 * p.lc1 + p.m2 * r)
    tau2 = p.m2 * qdd2 - p.m2 * r * qd1**2 + g * p.m2 * s1
    return np.stack([tau1, tau2], axis=-1)


def rp_spec(p: RP, rng: np.random.Generator | None = None) -> str:
    """The arm in robots/rp.yaml's layout: joint 1 with θ = α = 90° turns z1 onto the link
    direction (the prismatic axis) and makes y1 the plane normal; joint 2 has d = l1, so the slider
    frame sits l1 + q2 along z1 with the axes of frame 1. Inertia about the normal is I_yy.

    With ``rng``: full inertia tensors with the given yy entry and CoM offsets along the normal y,
    which planar motion cannot see.
    """
    com1, com2 = [0.0, 0.0, p.lc1], [0.0, 0.0, 0.0]
    inertia1 = [[0.0, 0.0, 0.0], [0.0, p.I1, 0.0], [0.0, 0.0, 0.0]]
    inertia2 = [[p.I2, 0.0, 0.0], [0.0, p.I2, 0.0], [0.0, 0.0, p.I2]]  # as rp.yaml: a "ball" slider
    if rng is not None:
        com1[1], com2[1] = rng.uniform(-0.3, 0.3, 2)
        inertia1, inertia2 = _tensor_with(rng, p.I1, axis=1), _tensor_with(rng, p.I2, axis=1)
    return (
        f"convention: standard\ngravity: [0, {_num(-p.g)}, 0]\njoints:\n"
        f"  - name: j1\n    type: revolute\n    theta: 90 deg\n    alpha: 90 deg\n    mass: {_num(p.m1)}\n"
        f"    com: {_seq(com1)}\n    inertia: {_matrix(inertia1)}\n"
        f"  - name: j2\n    type: prismatic\n    d: {_num(p.l1)}\n    mass: {_num(p.m2)}\n"
        f"    com: {_seq(com2)}\n    inertia: {_matrix(inertia2)}\n"
    )


# --- helpers ----------------------------------------------------------------------------------

def _num(value) -> str:
    return repr(float(value))  # repr round-trips a float exactly, so spec and closed form share it


def _seq(values) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _matrix(rows) -> str:
    return "[" + ", ".join(_seq(row) for row in rows) + "]"


def _tensor_with(rng: np.random.Generator, value: float, axis: int) -> list[list[float]]:
    """A random positive-definite inertia tensor whose (axis, axis) entry is exactly ``value``.

    A planar motion about ``axis`` only sees that entry (I ω̇ and ω × I ω have no other component
    along the axis when ω is along it), so such a tensor must give the planar closed form.
    """
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    tensor = rotation @ np.diag(rng.uniform(0.05, 1.0, 3)) @ rotation.T
    tensor *= value / tensor[axis, axis]
    tensor[axis, axis] = value
    return tensor.tolist()


def random_states(rng: np.random.Generator, count: int, prismatic_joint_2: bool = False):
    q = rng.uniform(-np.pi, np.pi, (count, 2))
    if prismatic_joint_2:
        q[:, 1] = rng.uniform(-0.5, 1.0, count)  # metres of slide from the end of link 1
    return q, rng.normal(0, 2.0, (count, 2)), rng.normal(0, 3.0, (count, 2))


def _load(name: str):
    # load_spec collects warnings in Spec.warnings instead of emitting them.
    return load_spec(ROBOTS / name)


# The course robots' parameters, read off robots/rr.yaml and robots/rp.yaml (see their comments).
COURSE_RR = RR(l1=1.0, l2=0.8, m1=22.0, m2=19.0, lc1=0.5, lc2=0.4, I1=0.4, I2=0.3)
COURSE_RP = RP(l1=1.0, m1=10.0, lc1=0.5, I1=0.4, m2=6.0, I2=0.3)

ARMS = {
    "rr": (COURSE_RR, rr_closed_form, "rr.yaml", False),
    "rp": (COURSE_RP, rp_closed_form, "rp.yaml", True),
}


# --- (a) the course robots -----------------------------------------------------------------------

@pytest.mark.parametrize("arm", ARMS)
def test_course_robot_parameters_are_the_closed_form_ones(arm):
    # Guards the hand-copied parameters above: if the yaml changes, this says so first.
    params, _, file, _ = ARMS[arm]
    robot = _load(file).robot
    assert [j.mass for j in robot.joints] == [params.m1, params.m2]
    np.testing.assert_array_equal(robot.gravity, [0.0, -params.g, 0.0])
    if arm == "rr":
        assert [row.a for row in robot.dh] == [params.l1, params.l2]
    else:
        assert [j.kind.name for j in robot.joints] == ["revolute", "prismatic"]
        assert robot.dh[1].d == params.l1


@pytest.mark.parametrize("arm", ARMS)
def test_course_robot_states(arm):
    params, closed_form, file, _ = ARMS[arm]
    spec = _load(file)
    assert spec.states, "the course robot lists its exercise states"
    for state in spec.states:
        expected = closed_form(params, state.q, state.qd, state.qdd, g=params.g)
        np.testing.assert_allclose(rnea(spec.robot, state.q, state.qd, state.qdd), expected, **TOL, err_msg=state.name)
        np.testing.assert_allclose(
            rnea(spec.robot, state.q, state.qd, state.qdd, gravity=0),
            closed_form(params, state.q, state.qd, state.qdd, g=0.0),
            **TOL, err_msg=f"{state.name}, no gravity",
        )


@pytest.mark.parametrize("gravity", ["robot", "none"])
@pytest.mark.parametrize("arm", ARMS)
def test_course_robot_random_states(arm, gravity):
    params, closed_form, file, prismatic = ARMS[arm]
    robot = _load(file).robot
    q, qd, qdd = random_states(np.random.default_rng(2022), 200, prismatic)
    if gravity == "robot":
        tau, expected = rnea(robot, q, qd, qdd), closed_form(params, q, qd, qdd, g=params.g)
    else:
        tau, expected = rnea(robot, q, qd, qdd, gravity=0), closed_form(params, q, qd, qdd, g=0.0)
    np.testing.assert_allclose(tau, expected, **TOL)


@pytest.mark.parametrize("arm", ARMS)
def test_course_robot_terms_one_at_a_time(arm):
    # Pull the three parts of the model apart: G alone (q̇ = q̈ = 0), M q̈ alone (q̇ = 0, no gravity),
    # and C q̇ alone (q̈ = 0, no gravity), so a failure points at the term that is wrong.
    params, closed_form, file, prismatic = ARMS[arm]
    robot = _load(file).robot
    q, qd, qdd = random_states(np.random.default_rng(7), 50, prismatic)
    zero = np.zeros_like(q)
    np.testing.assert_allclose(rnea(robot, q, zero, zero), closed_form(params, q, zero, zero, params.g), **TOL, err_msg="G(q)")
    np.testing.assert_allclose(rnea(robot, q, zero, qdd, gravity=0), closed_form(params, q, zero, qdd, 0.0), **TOL, err_msg="M q̈")
    np.testing.assert_allclose(rnea(robot, q, qd, zero, gravity=0), closed_form(params, q, qd, zero, 0.0), **TOL, err_msg="C q̇")


# --- (b) random planar arms ----------------------------------------------------------------------

def random_rr(rng: np.random.Generator) -> RR:
    l1, l2 = rng.uniform(0.2, 2.0, 2)
    return RR(
        l1=l1, l2=l2, m1=rng.uniform(0.5, 30), m2=rng.uniform(0.5, 30),
        lc1=rng.uniform(0.0, l1), lc2=rng.uniform(0.0, l2),
        I1=rng.uniform(0.01, 2.0), I2=rng.uniform(0.01, 2.0), g=rng.uniform(1.0, 25.0),
    )


def random_rp(rng: np.random.Generator) -> RP:
    l1 = rng.uniform(0.2, 2.0)
    return RP(
        l1=l1, m1=rng.uniform(0.5, 30), lc1=rng.uniform(0.0, l1), I1=rng.uniform(0.01, 2.0),
        m2=rng.uniform(0.5, 30), I2=rng.uniform(0.01, 2.0), g=rng.uniform(1.0, 25.0),
    )


RANDOM_ARMS = {
    "rr": (random_rr, rr_spec, rr_closed_form, False),
    "rp": (random_rp, rp_spec, rp_closed_form, True),
}


@pytest.mark.parametrize("extras", [False, True], ids=["planar-inertia", "full-inertia-offset-com"])
@pytest.mark.parametrize("seed", range(25))
@pytest.mark.parametrize("arm", RANDOM_ARMS)
def test_random_planar_arm(arm, seed, extras):
    make, spec_text, closed_form, prismatic = RANDOM_ARMS[arm]
    rng = np.random.default_rng([seed, int(extras), int(arm == "rp")])
    params = make(rng)
    spec = parse_spec(spec_text(params, rng if extras else None), f"random_{arm}.yaml")
    q, qd, qdd = random_states(rng, 40, prismatic)
    np.testing.assert_allclose(rnea(spec.robot, q, qd, qdd), closed_form(params, q, qd, qdd, params.g), **TOL)
    np.testing.assert_allclose(rnea(spec.robot, q, qd, qdd, gravity=0), closed_form(params, q, qd, qdd, 0.0), **TOL)
    # One state through the single-state path too.
    np.testing.assert_allclose(rnea(spec.robot, q[0], qd[0], qdd[0]), closed_form(params, q[0], qd[0], qdd[0], params.g), **TOL)
