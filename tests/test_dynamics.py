"""The terms of the equation of motion and forward dynamics (rnea_cli.dynamics).

Every identity is checked against something the library does not share:

* the closed-form 2R arm (tests/test_closed_form.py's derivation): M, C, g entry by entry;
* the independent DH kinematics of tests/test_identities.py (4×4 products of the DH formulas,
  Jacobians from them): M = Σ m Jvᵀ Jv + Jωᵀ I Jω, the kinetic and potential energies;
* finite differences: g = ∂V/∂q, Ṁ by differencing M along the motion, ∂M/∂q;
* rnea itself (a different algorithm from the CRBA): M's columns, C q̇ = bias − g, fd ∘ id;
* Pinocchio (crba, computeCoriolisMatrix, nonLinearEffects, computeGeneralizedGravity, aba, energies)
  on the ≥ 100 random robots of tests/test_pinocchio.py, whose model is built from the DH rows alone.
"""

from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin
import pytest

import rnea_cli
import test_identities as indep
import test_pinocchio as peer
from rnea_cli import dynamics
from robotgen import random_robot
from test_closed_form import COURSE_RR, RR, rr_spec

SEEDS = range(30)
STATES = 4


@functools.lru_cache(maxsize=None)
def robot_for(seed: int):
    rr = random_robot(np.random.default_rng([seed, 606]))
    return rr, rr.robot()


def states_for(rr, seed: int, salt: int, count: int = STATES):
    return rr.states(np.random.default_rng([seed, salt]), count)


def close(actual, expected, rel: float, scale: float | None = None):
    """|actual − expected| ≤ rel · max(1, largest |expected|) entry-wise: absolute at the size of the terms."""
    expected = np.asarray(expected)
    scale = max(1.0, float(np.abs(expected).max()) if scale is None else scale)
    np.testing.assert_allclose(actual, expected, rtol=0, atol=rel * scale)


def test_seeds_cover_both_conventions_and_joint_types():
    robots = [robot_for(s)[0] for s in SEEDS]
    assert {r.convention for r in robots} == {"standard", "modified"}
    assert any("prismatic" in r.types for r in robots) and any(r.n >= 6 for r in robots)
    assert any(r.types[0] == "prismatic" for r in robots)


# --- the closed-form 2R arm ------------------------------------------------------------------------

def rr_terms(p: RR, q, qd):
    """M, C (Christoffel) and g of the planar 2R arm, from the derivation in test_closed_form.py."""
    q1, q2 = q
    c2, s2 = np.cos(q2), np.sin(q2)
    M11 = p.m1 * p.lc1**2 + p.I1 + p.I2 + p.m2 * (p.l1**2 + p.lc2**2 + 2 * p.l1 * p.lc2 * c2)
    M12 = p.I2 + p.m2 * (p.lc2**2 + p.l1 * p.lc2 * c2)
    M22 = p.I2 + p.m2 * p.lc2**2
    h = p.m2 * p.l1 * p.lc2 * s2
    # c_112 = c_121 = c_122 = −h, c_211 = h: C_ij = Σ_k c_ijk q̇_k
    C = np.array([[-h * qd[1], -h * (qd[0] + qd[1])], [h * qd[0], 0.0]])
    g = p.g * np.array([(p.m1 * p.lc1 + p.m2 * p.l1) * np.cos(q1) + p.m2 * p.lc2 * np.cos(q1 + q2),
                        p.m2 * p.lc2 * np.cos(q1 + q2)])
    return np.array([[M11, M12], [M12, M22]]), C, g


def test_2r_arm_terms_are_the_closed_form_ones():
    robot = rnea_cli.parse_spec(rr_spec(COURSE_RR), "rr.yaml").robot
    rng = np.random.default_rng(2)
    q, qd = rng.uniform(-np.pi, np.pi, (20, 2)), rng.normal(0, 2, (20, 2))
    M, C, g = dynamics.mass_matrix(robot, q), dynamics.coriolis_matrix(robot, q, qd), dynamics.gravity_torques(robot, q)
    for k in range(len(q)):
        M_ref, C_ref, g_ref = rr_terms(COURSE_RR, q[k], qd[k])
        close(M[k], M_ref, 1e-13)
        close(C[k], C_ref, 1e-13)
        close(g[k], g_ref, 1e-13)


# --- the mass matrix -----------------------------------------------------------------------------

@pytest.mark.parametrize("seed", SEEDS)
def test_mass_matrix_is_rnea_columns_symmetric_positive_definite(seed):
    rr, robot = robot_for(seed)
    q, _, _ = states_for(rr, seed, 1)
    M = rnea_cli.mass_matrix(robot, q)
    assert M.shape == (STATES, rr.n, rr.n)
    for k in range(STATES):
        columns = indep.mass_matrix(robot, q[k])  # τ(q, 0, e_j) without gravity, by RNEA
        close(M[k], columns, 1e-12)
        close(M[k], indep.own_mass_matrix(rr, q[k]), 1e-10)  # Σ m Jvᵀ Jv + Jωᵀ I Jω, DH kinematics
        np.testing.assert_array_equal(M[k], M[k].T)
        assert np.linalg.eigvalsh(M[k]).min() > 0


@pytest.mark.parametrize("seed", SEEDS[:10])
def test_energies_match_the_independent_kinematics(seed):
    rr, robot = robot_for(seed)
    q, qd, _ = states_for(rr, seed, 2)
    T, V = rnea_cli.kinetic_energy(robot, q, qd), rnea_cli.potential_energy(robot, q)
    for k in range(STATES):
        close(T[k], indep.kinetic_energy(rr, q[k], qd[k]), 1e-12)
        close(V[k], indep.potential_energy(rr, q[k]), 1e-12)
    close(rnea_cli.total_energy(robot, q, qd), T + V, 1e-15)


@pytest.mark.parametrize("seed", SEEDS)
def test_gravity_torque_is_the_gradient_of_the_potential(seed):
    rr, robot = robot_for(seed)
    q, _, _ = states_for(rr, seed, 3)
    g = rnea_cli.gravity_torques(robot, q)
    for k in range(STATES):
        grad = [indep.derivative(lambda x: indep.potential_energy(rr, q[k] + x * e), 0.0, 1e-3) for e in np.eye(rr.n)]
        close(g[k], grad, 1e-8)
        close(g[k], rnea_cli.rnea(robot, q[k]), 1e-15)


# --- the Coriolis matrix ---------------------------------------------------------------------------

@pytest.mark.parametrize("seed", SEEDS)
def test_coriolis_matrix_gives_the_bias_and_mdot_minus_2c_is_skew(seed):
    rr, robot = robot_for(seed)
    q, qd, _ = states_for(rr, seed, 4)
    C = rnea_cli.coriolis_matrix(robot, q, qd)
    bias = rnea_cli.bias_torques(robot, q, qd)
    close(np.einsum("nij,nj->ni", C, qd), bias - rnea_cli.gravity_torques(robot, q), 1e-12, np.abs(bias).max())
    close(bias, rnea_cli.rnea(robot, q, qd), 1e-15)
    for k in range(STATES):
        # Ṁ = dM(q + t q̇)/dt at t = 0, by a fourth-order central difference (never the complex step)
        M_dot = indep.derivative(lambda t: rnea_cli.mass_matrix(robot, q[k] + t * qd[k]), 0.0, 1e-3)
        N = M_dot - 2 * C[k]
        scale = np.abs(M_dot).max() + np.abs(C[k]).max()
        close(N + N.T, np.zeros_like(N), 1e-8, scale)
        close(C[k] + C[k].T, M_dot, 1e-8, scale)  # the Christoffel C: Ṁ = C + Cᵀ exactly


@pytest.mark.parametrize("seed", SEEDS[:10])
def test_complex_step_gradient_equals_finite_differences(seed):
    rr, robot = robot_for(seed)
    q, _, _ = states_for(rr, seed, 5, 2)
    dM = dynamics.mass_matrix_gradient(robot, q)
    for k in range(2):
        for j, e in enumerate(np.eye(rr.n)):
            fd = indep.derivative(lambda x: dynamics.mass_matrix(robot, q[k] + x * e), 0.0, 1e-3)
            close(dM[k, :, :, j], fd, 1e-8)


# --- forward dynamics ------------------------------------------------------------------------------

@pytest.mark.parametrize("seed", SEEDS)
def test_forward_dynamics_inverts_inverse_dynamics(seed):
    rr, robot = robot_for(seed)
    q, qd, qdd = states_for(rr, seed, 6)
    tau = rnea_cli.rnea(robot, q, qd, qdd)
    a = rnea_cli.forward_dynamics(robot, q, qd, tau)
    close(a, qdd, 1e-9, np.abs(qdd).max())  # the conditioning of M costs a few digits
    tau_any = np.random.default_rng([seed, 7]).normal(0, 30, q.shape)
    close(rnea_cli.rnea(robot, q, qd, rnea_cli.forward_dynamics(robot, q, qd, tau_any)), tau_any, 1e-10, 30)
    # gravity and external loads enter through the bias, exactly as in rnea
    loads = np.random.default_rng([seed, 8]).normal(0, 10, (STATES, rr.n, 6))
    for kwargs in (dict(gravity=0), dict(gravity=[1.0, -2.0, 3.0]), dict(loads=loads), dict(link_loads=loads[0])):
        a = rnea_cli.forward_dynamics(robot, q, qd, tau_any, **kwargs)
        close(rnea_cli.rnea(robot, q, qd, a, **kwargs), tau_any, 1e-10, 30)


def test_forward_dynamics_refuses_a_singular_mass_matrix():
    text = """convention: standard
joints:
  - {name: j1, type: revolute, a: 1, mass: 2, com: [-0.5, 0, 0], inertia: [0, 0, 0.1]}
  - {name: j2, type: revolute, mass: 0, com: [0, 0, 0], inertia: [0, 0, 0]}
"""
    robot = rnea_cli.parse_spec(text, "massless.yaml").robot
    with pytest.raises(np.linalg.LinAlgError):
        rnea_cli.forward_dynamics(robot, [0.1, 0.2], [0, 0], [1, 1])


def test_cholesky_solve_is_a_solve():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(5, 6, 6))
    M = A @ np.swapaxes(A, 1, 2) + 6 * np.eye(6)
    b = rng.normal(size=(5, 6))
    close(dynamics.cholesky_solve(M, b), np.linalg.solve(M, b[..., None])[..., 0], 1e-12)


# --- shapes and batching ---------------------------------------------------------------------------

def test_one_state_and_batches_give_the_same_numbers():
    rr, robot = robot_for(3)
    q, qd, qdd = states_for(rr, 3, 9)
    tau = rnea_cli.rnea(robot, q, qd, qdd)
    calls = {
        "mass_matrix": lambda s: rnea_cli.mass_matrix(robot, q[s]),
        "gravity": lambda s: rnea_cli.gravity_torques(robot, q[s]),
        "bias": lambda s: rnea_cli.bias_torques(robot, q[s], qd[s]),
        "coriolis": lambda s: rnea_cli.coriolis_matrix(robot, q[s], qd[s]),
        "fd": lambda s: rnea_cli.forward_dynamics(robot, q[s], qd[s], tau[s]),
        "T": lambda s: rnea_cli.kinetic_energy(robot, q[s], qd[s]),
        "V": lambda s: rnea_cli.potential_energy(robot, q[s]),
    }
    for name, call in calls.items():
        batch = call(slice(None))
        singles = np.array([call(k) for k in range(STATES)])
        assert batch.shape == singles.shape, name
        assert singles[0].shape == {"mass_matrix": (rr.n, rr.n), "coriolis": (rr.n, rr.n), "T": (), "V": ()}.get(name, (rr.n,))
        close(batch, singles, 1e-13)


def test_bad_shapes_are_value_errors():
    rr, robot = robot_for(3)
    with pytest.raises(ValueError, match=r"q must have shape"):
        rnea_cli.mass_matrix(robot, np.zeros(rr.n + 1))
    with pytest.raises(ValueError, match=r"qd must have the shape of q"):
        rnea_cli.coriolis_matrix(robot, np.zeros(rr.n), np.zeros(rr.n + 1))
    with pytest.raises(ValueError, match=r"tau must have the shape of q"):
        rnea_cli.forward_dynamics(robot, np.zeros((2, rr.n)), np.zeros((2, rr.n)), np.zeros((3, rr.n)))


# --- Pinocchio ---------------------------------------------------------------------------------

RTOL = 1e-9  # |ours − pin| ≤ RTOL · max(1, max |pin|), per state and quantity


def pin_terms(pr, rr, q, qd, tau):
    model, data = pr.model, pr.data
    model.gravity = pin.Motion(np.asarray(rr.gravity, float), np.zeros(3))
    M = np.array(pin.crba(model, data, q))
    M = np.triu(M) + np.triu(M, 1).T  # Pinocchio fills the upper triangle
    out = {
        "M": M,
        "C": np.array(pin.computeCoriolisMatrix(model, data, q, qd)),
        "nle": np.array(pin.nonLinearEffects(model, data, q, qd)),
        "g": np.array(pin.computeGeneralizedGravity(model, data, q)),
        "qdd": np.array(pin.aba(model, data, q, qd, tau)),
        "T": float(pin.computeKineticEnergy(model, data, q, qd)),
        "V": float(pin.computePotentialEnergy(model, data, q)),
    }
    out["Cqd"] = out["nle"] - out["g"]
    return out


def test_terms_match_pinocchio_on_random_robots():
    worst: dict[str, float] = {}
    failures = []
    for case in peer.sweep():
        robot, rr = case.robot, case.rr
        tau = np.random.default_rng(len(case.label)).normal(0, 20, case.q.shape)
        ours = {
            "M": rnea_cli.mass_matrix(robot, case.q),
            "C": rnea_cli.coriolis_matrix(robot, case.q, case.qd),
            "nle": rnea_cli.bias_torques(robot, case.q, case.qd),
            "g": rnea_cli.gravity_torques(robot, case.q),
            "qdd": rnea_cli.forward_dynamics(robot, case.q, case.qd, tau),
            "T": rnea_cli.kinetic_energy(robot, case.q, case.qd),
            "V": rnea_cli.potential_energy(robot, case.q),
        }
        ours["Cqd"] = np.einsum("nij,nj->ni", ours["C"], case.qd)
        for s in range(len(case.q)):
            ref = pin_terms(case.pin, rr, case.q[s], case.qd[s], tau[s])
            for key, value in ref.items():
                err = peer.rel_err(np.asarray(ours[key][s]), np.asarray(value))
                worst[key] = max(worst.get(key, 0.0), err)
                if err > RTOL:
                    failures.append(f"{case.label} state {s} {key}: {err:.2e}")
    print("worst relative differences from Pinocchio:", {k: f"{v:.1e}" for k, v in worst.items()})
    assert len(peer.sweep()) >= 100
    assert not failures, "\n".join(failures[:10])


# --- joint reaction wrenches -------------------------------------------------------------------

def joint_origins(rr, q) -> list[np.ndarray]:
    """Where each joint's moment is taken, from the DH frames alone: the point of joint i's axis that
    moves with link i — link frame i−1's origin (standard DH) or link frame i's origin less d_i along
    z_i (modified DH), moved by q_i along the axis for a prismatic joint."""
    frames = indep.frames(rr, q)
    out = []
    for i in range(rr.n):
        slide = q[i] if rr.types[i] == "prismatic" else 0.0
        if rr.convention == "standard":
            previous = frames[i - 1] if i else np.eye(4)
            out.append(previous[:3, 3] + slide * previous[:3, 2])
        else:
            out.append(frames[i][:3, 3] - rr.dh[i, 2] * frames[i][:3, 2])  # d_i + q_i − d_i: q_i stays
    return out


def link_accelerations(rr, q, qd, qdd):
    """(CoM acceleration, angular velocity, angular acceleration) of every link, base axes, by
    differencing the exact velocities of test_identities along q(t) = q + q̇t + ½q̈t²."""
    def velocities(t):
        return indep.link_velocities(rr, q + qd * t + 0.5 * qdd * t * t, qd + qdd * t)

    out = []
    for i, (v, w) in enumerate(velocities(0.0)):
        a = indep.derivative(lambda t: velocities(t)[i][0], 0.0, 1e-3)
        dw = indep.derivative(lambda t: velocities(t)[i][1], 0.0, 1e-3)
        out.append((a, w, dw))
    return out


@pytest.mark.parametrize("seed", SEEDS[:15])
def test_joint_wrenches_satisfy_newton_euler_for_every_link(seed):
    rr, robot = robot_for(seed)
    q, qd, qdd = states_for(rr, seed, 10, 2)
    loads = np.random.default_rng([seed, 11]).normal(0, 10, (2, rr.n, 6))  # on each CoM, base axes
    W = rnea_cli.joint_wrenches(robot, q, qd, qdd, loads=loads)
    for k in range(2):
        frames = indep.frames(rr, q[k])
        origins = joint_origins(rr, q[k])
        np.testing.assert_allclose(W.origin[k], origins, rtol=0, atol=1e-12)
        scale = np.abs(W.base[k]).max()
        for i, (a, w, dw) in enumerate(link_accelerations(rr, q[k], qd[k], qdd[k])):
            R = frames[i][:3, :3]
            c = indep.com_position(frames[i], rr.coms[i])
            I = R @ rr.inertias[i] @ R.T
            F, M = W.base[k, i, :3], W.base[k, i, 3:]
            F_next, M_next = (W.base[k, i + 1, :3], W.base[k, i + 1, 3:]) if i + 1 < rr.n else (np.zeros(3), np.zeros(3))
            o_next = origins[i + 1] if i + 1 < rr.n else c
            f_ext, n_ext = loads[k, i, :3], loads[k, i, 3:]
            # Newton: what link i−1 pushes, less what link i+1 pushes back, weight and load = m a_c
            close(F - F_next + rr.masses[i] * rr.gravity + f_ext, rr.masses[i] * a, 1e-8, scale)
            # Euler about the CoM
            moment = M + np.cross(origins[i] - c, F) - M_next - np.cross(o_next - c, F_next) + n_ext
            close(moment, I @ dw + np.cross(w, I @ w), 1e-8, scale)


@pytest.mark.parametrize("seed", SEEDS[:10])
def test_joint_wrenches_project_to_tau_and_change_axes_consistently(seed):
    rr, robot = robot_for(seed)
    q, qd, qdd = states_for(rr, seed, 12)
    W = rnea_cli.joint_wrenches(robot, q, qd, qdd)
    for gravity, base, link in ((None, W.base, W.link), (0, W.base_no_gravity, W.link_no_gravity)):
        tau = rnea_cli.rnea(robot, q, qd, qdd, gravity=gravity)
        for k in range(STATES):
            frames = indep.frames(rr, q[k])
            for i in range(rr.n):
                # joint i moves along z_{i−1} (standard) or z_i (modified), in base axes
                z = (frames[i - 1][:3, 2] if i else np.array([0.0, 0, 1])) if rr.convention == "standard" else frames[i][:3, 2]
                wrench = base[k, i]
                along = wrench[3:] @ z if rr.types[i] == "revolute" else wrench[:3] @ z
                close(along, tau[k, i], 1e-12, np.abs(tau[k]).max())
                R = frames[i][:3, :3]  # link frame i
                close(link[k, i], np.r_[R.T @ wrench[:3], R.T @ wrench[3:]], 1e-12, np.abs(wrench).max())


def test_joint_wrenches_at_rest_carry_the_weight():
    rr, robot = robot_for(4)
    q, _, _ = states_for(rr, 4, 13, 1)
    W = rnea_cli.joint_wrenches(robot, q[0])  # one state: (n, 6)
    assert W.base.shape == W.link.shape == (rr.n, 6) and W.origin.shape == (rr.n, 3)
    close(W.base[0, :3], -rr.masses.sum() * rr.gravity, 1e-12)  # the base holds up the whole robot
    coms = [indep.com_position(T, c) for T, c in zip(indep.frames(rr, q[0]), rr.coms)]
    moment = -sum(np.cross(c - W.origin[0], m * rr.gravity) for c, m in zip(coms, rr.masses))
    close(W.base[0, 3:], moment, 1e-12)
    np.testing.assert_array_equal(W.base_no_gravity, np.zeros_like(W.base))
