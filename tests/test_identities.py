"""Physical identities that any correct inverse dynamics must satisfy, on seeded random robots.

The robots come from tests/robotgen.py (1–7 joints, standard and modified DH, revolute and
prismatic joints, arbitrary gravity directions, full inertia tensors). Everything the checks need
besides the tool itself — forward kinematics, CoM velocities, angular velocities, energies,
Jacobians — is computed here from the DH formulas alone, by multiplying the full 4×4 matrices

    standard:  A_i(q) = Rz(θ_i [+q_i]) Tz(d_i [+q_i]) Tx(a_i) Rx(α_i)
    modified:  A_i(q) = Rx(α_i) Tx(a_i) Rz(θ_i [+q_i]) Tz(d_i [+q_i])

(q added to θ for a revolute joint, to d for a prismatic one), and never from rnea_cli.dh, so the
tool's own conventions are not trusted twice. Link frame i is T_0i = A_1 ⋯ A_i; every link's CoM
and inertia (about the CoM) are written in link frame i.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
import yaml

from rnea_cli import parse_spec, rnea
from robotgen import RandomRobot, random_robot

SEEDS = range(40)  # every test runs on these robots; test_seeds_cover_the_model_space checks the mix
STATES = 4  # states per robot and test


@functools.lru_cache(maxsize=None)
def robot_for(seed: int) -> tuple[RandomRobot, object]:
    rr = random_robot(np.random.default_rng(seed))
    return rr, rr.robot()


def states_for(rr: RandomRobot, seed: int, salt: int, count: int = STATES):
    """Random states, different per test (``salt``) but reproducible."""
    return rr.states(np.random.default_rng([seed, salt]), count)


def scaled(actual, expected, rel: float, scale: float | None = None, **kwargs):
    """assert_allclose with rtol = rel and atol = rel × (the largest magnitude involved), so
    entries that cancel to near zero are judged against the size of the torques, not their own."""
    scale = np.abs(expected).max() if scale is None else scale
    np.testing.assert_allclose(actual, expected, rtol=rel, atol=rel * max(scale, 1e-300), **kwargs)


# --- independent kinematics --------------------------------------------------------------------

def rot_x(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def d_rot_z(angle):
    """d/dangle of rot_z."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[-s, -c, 0, 0], [c, -s, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0.0]])


def trans_x(x):
    out = np.eye(4)
    out[0, 3] = x
    return out


def trans_z(z):
    out = np.eye(4)
    out[2, 3] = z
    return out


D_TRANS_Z = np.zeros((4, 4))  # d/dz of trans_z
D_TRANS_Z[2, 3] = 1.0


def dh_matrix(convention: str, kind: str, row, qi: float, derivative: bool = False) -> np.ndarray:
    """A_i(q_i) from the formulas in the module docstring, or its derivative dA_i/dq_i."""
    a, alpha, d, theta = row
    if kind == "revolute":
        z_rot = (d_rot_z if derivative else rot_z)(theta + qi)
        z_shift = trans_z(d)
    else:
        z_rot = rot_z(theta)
        z_shift = D_TRANS_Z if derivative else trans_z(d + qi)
    if convention == "standard":
        return z_rot @ z_shift @ trans_x(a) @ rot_x(alpha)
    return rot_x(alpha) @ trans_x(a) @ z_rot @ z_shift


def frames(rr: RandomRobot, q) -> list[np.ndarray]:
    """T_0i for every link."""
    T, out = np.eye(4), []
    for i in range(rr.n):
        T = T @ dh_matrix(rr.convention, rr.types[i], rr.dh[i], q[i])
        out.append(T)
    return out


def frames_and_rates(rr: RandomRobot, q, qd) -> list[tuple[np.ndarray, np.ndarray]]:
    """(T_0i, dT_0i/dt) for every link, dT/dt by the product rule on the chain of A's:
    d(T_{i-1} A_i)/dt = dT_{i-1}/dt · A_i + T_{i-1} · dA_i/dq_i · q̇_i. Exact, no differencing."""
    T, T_dot, out = np.eye(4), np.zeros((4, 4)), []
    for i in range(rr.n):
        A = dh_matrix(rr.convention, rr.types[i], rr.dh[i], q[i])
        dA = dh_matrix(rr.convention, rr.types[i], rr.dh[i], q[i], derivative=True)
        T, T_dot = T @ A, T_dot @ A + T @ dA * qd[i]
        out.append((T, T_dot))
    return out


def com_position(T: np.ndarray, com) -> np.ndarray:
    return T[:3, :3] @ com + T[:3, 3]


def link_velocities(rr: RandomRobot, q, qd) -> list[tuple[np.ndarray, np.ndarray]]:
    """(CoM velocity, angular velocity) of every link, both in base axes.

    v_c = dT/dt applied to the CoM point; ω from the skew matrix Ṙ Rᵀ."""
    out = []
    for i, (T, T_dot) in enumerate(frames_and_rates(rr, q, qd)):
        v = T_dot[:3, :3] @ rr.coms[i] + T_dot[:3, 3]
        W = T_dot[:3, :3] @ T[:3, :3].T
        out.append((v, np.array([W[2, 1], W[0, 2], W[1, 0]])))
    return out


def kinetic_energy(rr: RandomRobot, q, qd) -> float:
    total = 0.0
    for i, ((v, w), T) in enumerate(zip(link_velocities(rr, q, qd), frames(rr, q))):
        w_link = T[:3, :3].T @ w  # the inertia is written in link axes
        total += 0.5 * rr.masses[i] * v @ v + 0.5 * w_link @ rr.inertias[i] @ w_link
    return total


def potential_energy(rr: RandomRobot, q) -> float:
    """V(q) = −Σ m_i g·p_ci(q): the work gravity does moving every CoM from the base origin."""
    return -sum(m * rr.gravity @ com_position(T, c) for m, c, T in zip(rr.masses, rr.coms, frames(rr, q)))


def jacobians(rr: RandomRobot, q) -> tuple[np.ndarray, np.ndarray]:
    """CoM and angular Jacobians, (n links, 3, n joints): column k is the velocities at q̇ = e_k."""
    Jv, Jw = np.zeros((rr.n, 3, rr.n)), np.zeros((rr.n, 3, rr.n))
    for k in range(rr.n):
        for i, (v, w) in enumerate(link_velocities(rr, q, np.eye(rr.n)[k])):
            Jv[i, :, k], Jw[i, :, k] = v, w
    return Jv, Jw


def derivative(f, x0: float, h: float) -> float:
    """Fourth-order central difference f'(x0): error O(h⁴), round-off O(ε/h)."""
    return (-f(x0 + 2 * h) + 8 * f(x0 + h) - 8 * f(x0 - h) + f(x0 - 2 * h)) / (12 * h)


def mass_matrix(robot, q) -> np.ndarray:
    """M(q) column by column: τ(q, 0, e_k) without gravity is M e_k (all n columns in one batch)."""
    n = q.shape[0]
    return rnea(robot, np.tile(q, (n, 1)), np.zeros((n, n)), np.eye(n), gravity=0).T


# --- the robots ----------------------------------------------------------------------------------

def test_seeds_cover_the_model_space():
    # Every test below runs on all of SEEDS (and the DH-conversion test on both conventions of
    # each), so this mix is what each of them covers.
    robots = [robot_for(seed)[0] for seed in SEEDS]
    for convention in ("standard", "modified"):
        mine = [rr for rr in robots if rr.convention == convention]
        assert sum("prismatic" in rr.types for rr in mine) >= 5, convention
        assert sum("revolute" in rr.types and "prismatic" in rr.types for rr in mine) >= 5, convention
        assert sum(set(rr.types) == {"revolute"} for rr in mine) >= 2, convention
    assert {rr.n for rr in robots} == set(range(1, 8))
    assert any(rr.types == ["prismatic"] for rr in robots)
    # The DH-conversion test draws its own robots, one convention at a time.
    for convention in ("standard", "modified"):
        converted = [conversion_source(seed, convention) for seed in SEEDS]
        assert sum("prismatic" in rr.types for rr in converted) >= 5, convention


def test_independent_kinematics_sanity():
    # A check of the helpers themselves, without the tool: the RR arm of robots/rr.yaml at
    # q = (0, π/2) has its tip at (1, 0.8) and link 2 pointing along +y.
    rr = RandomRobot("standard", ["revolute", "revolute"], np.array([[1.0, 0, 0, 0], [0.8, 0, 0, 0]]),
                     np.ones(2), np.zeros((2, 3)), np.array([np.eye(3)] * 2), np.array([0, -9.81, 0]))
    _, T2 = frames(rr, [0.0, np.pi / 2])
    np.testing.assert_allclose(T2[:3, 3], [1.0, 0.8, 0.0], atol=1e-15)
    np.testing.assert_allclose(T2[:3, 0], [0.0, 1.0, 0.0], atol=1e-15)
    # ... and the product-rule rates equal finite differences of the frames.
    rr = robot_for(7)[0]
    q, qd, _ = states_for(rr, 7, salt=99, count=1)
    for i, (_, T_dot) in enumerate(frames_and_rates(rr, q[0], qd[0])):
        fd = derivative(lambda t: frames(rr, q[0] + t * qd[0])[i], 0.0, 1e-3)
        np.testing.assert_allclose(T_dot, fd, atol=1e-8)


# --- the identities ------------------------------------------------------------------------------

@pytest.mark.parametrize("seed", SEEDS)
def test_torque_is_affine_in_acceleration(seed):
    # τ = M(q) q̈ + h(q, q̇): subtracting τ at q̈ = 0 leaves a linear map of q̈.
    rr, robot = robot_for(seed)
    rng = np.random.default_rng([seed, 1])
    q, qd, x = states_for(rr, seed, salt=1)
    y, (a, b) = rng.normal(0, 2.0, x.shape), rng.normal(0, 2.0, 2)
    h = rnea(robot, q, qd, np.zeros_like(q))
    lhs = rnea(robot, q, qd, a * x + b * y) - h
    rhs = a * (rnea(robot, q, qd, x) - h) + b * (rnea(robot, q, qd, y) - h)
    scaled(lhs, rhs, 1e-11, scale=np.abs([lhs, rhs, h]).max())


@pytest.mark.parametrize("seed", SEEDS)
def test_mass_matrix_is_symmetric_positive_definite(seed):
    rr, robot = robot_for(seed)
    q, qd, qdd = states_for(rr, seed, salt=2)
    for k in range(len(q)):
        M = mass_matrix(robot, q[k])
        scaled(M, M.T, 1e-12, scale=np.abs(M).max(), err_msg="M(q) is not symmetric")
        eigenvalues = np.linalg.eigvalsh((M + M.T) / 2)
        # Every joint moves a body of positive mass and inertia, so M is strictly positive definite.
        assert eigenvalues.min() > 1e-9 * eigenvalues.max(), eigenvalues
        # The columns reassemble the full torque: τ(q, q̇, q̈) = M q̈ + τ(q, q̇, 0).
        scaled(rnea(robot, q[k], qd[k], qdd[k]), M @ qdd[k] + rnea(robot, q[k], qd[k], 0 * qdd[k]), 1e-11)


@pytest.mark.parametrize("seed", SEEDS)
def test_mass_matrix_gives_the_kinetic_energy(seed):
    # ½ q̇ᵀ M q̇ equals Σ ½ m v_c² + ½ ωᵀ I ω from the independent kinematics: this pins M(q)
    # itself (mass, CoM and inertia placement), not just its symmetry.
    rr, robot = robot_for(seed)
    q, qd, _ = states_for(rr, seed, salt=3)
    for k in range(len(q)):
        M = mass_matrix(robot, q[k])
        np.testing.assert_allclose(0.5 * qd[k] @ M @ qd[k], kinetic_energy(rr, q[k], qd[k]), rtol=1e-11)


@pytest.mark.parametrize("seed", SEEDS)
def test_gravity_torque_is_the_gradient_of_the_potential(seed):
    # Static equilibrium: τ(q, 0, 0) with gravity = ∂V/∂q, V = −Σ m_i g·p_ci(q).
    rr, robot = robot_for(seed)
    q, _, _ = states_for(rr, seed, salt=4)
    weight_scale = rr.masses.sum() * np.linalg.norm(rr.gravity)  # N: torques are this × metres
    for k in range(len(q)):
        gradient = np.array([
            derivative(lambda t: potential_energy(rr, q[k] + t * np.eye(rr.n)[j]), 0.0, 1e-3)
            for j in range(rr.n)
        ])
        tau = rnea(robot, q[k], np.zeros(rr.n), np.zeros(rr.n))
        np.testing.assert_allclose(tau, gradient, rtol=1e-6, atol=1e-8 * weight_scale)


@pytest.mark.parametrize("seed", SEEDS)
def test_power_balance(seed):
    # The actuators' power equals the rate of change of the total energy: τ·q̇ = d(T + V)/dt.
    # Along q(t) = q0 + q̇0 t + ½ q̈0 t², q̇(t) = q̇0 + q̈0 t, the tool's τ(q0, q̇0, q̈0)·q̇0 must equal
    # dE/dt at t = 0, which we difference from energies computed by the independent kinematics.
    # (It checks M q̈ and the q̇ᵀ C q̇ = ½ q̇ᵀ Ṁ q̇ part of the Coriolis terms, and gravity.)
    rr, robot = robot_for(seed)
    q0, qd0, qdd0 = states_for(rr, seed, salt=5)
    for k in range(len(q0)):
        def energy(t):
            q, qd = q0[k] + qd0[k] * t + 0.5 * qdd0[k] * t * t, qd0[k] + qdd0[k] * t
            return kinetic_energy(rr, q, qd) + potential_energy(rr, q)

        tau = rnea(robot, q0[k], qd0[k], qdd0[k])
        power, energy_rate = tau @ qd0[k], derivative(energy, 0.0, 1e-3)
        scale = np.abs(tau * qd0[k]).sum()  # the joints' powers before they cancel each other
        assert abs(power - energy_rate) <= 1e-6 * scale + 1e-9, f"τ·q̇ = {power!r} but dE/dt = {energy_rate!r}"


def own_mass_matrix(rr: RandomRobot, q) -> np.ndarray:
    """M(q) = Σ m_i J_v,iᵀ J_v,i + J_ω,iᵀ (R_i I_i R_iᵀ) J_ω,i from the independent kinematics."""
    Jv, Jw = jacobians(rr, q)
    M = np.zeros((rr.n, rr.n))
    for i, T in enumerate(frames(rr, q)):
        R = T[:3, :3]
        M += rr.masses[i] * Jv[i].T @ Jv[i] + Jw[i].T @ (R @ rr.inertias[i] @ R.T) @ Jw[i]
    return M


@pytest.mark.parametrize("seed", SEEDS)
def test_lagrange_equations(seed):
    # The whole equation of motion, term by term, from the independent kinematics:
    #     τ = M q̈ + Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q + ∂V/∂q      (d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q)
    # with Ṁ = d/dt M(q + q̇ t) and the gradients by finite differences. Unlike the power balance,
    # which only sees q̇ᵀ(C q̇), this pins every component of the velocity terms, including the
    # gyroscopic ω × I ω moments that do no work.
    rr, robot = robot_for(seed)
    q, qd, qdd = states_for(rr, seed, salt=12, count=2)
    h = 1e-4
    for k in range(len(q)):
        M = own_mass_matrix(rr, q[k])
        M_dot = derivative(lambda t: own_mass_matrix(rr, q[k] + t * qd[k]), 0.0, h)
        unit = np.eye(rr.n)
        grad_T = np.array([
            derivative(lambda t: 0.5 * qd[k] @ own_mass_matrix(rr, q[k] + t * unit[j]) @ qd[k], 0.0, h)
            for j in range(rr.n)
        ])
        grad_V = np.array([derivative(lambda t: potential_energy(rr, q[k] + t * unit[j]), 0.0, h) for j in range(rr.n)])
        velocity_terms = M_dot @ qd[k] - grad_T
        expected = M @ qdd[k] + velocity_terms + grad_V
        scale = np.abs([M @ qdd[k], velocity_terms, grad_V]).max()
        scaled(rnea(robot, q[k], qd[k], qdd[k]), expected, 1e-7, scale=scale)
        scaled(rnea(robot, q[k], qd[k], 0 * qdd[k], gravity=0), velocity_terms, 1e-7, scale=scale, err_msg="C q̇")


@pytest.mark.parametrize("seed", SEEDS)
def test_load_against_weight_cancels_gravity(seed):
    # A force −m_i g at every CoM holds up each link's weight: the torques become those without
    # gravity. Once in base axes (loads) and once in each link's own axes (link_loads, rotated by
    # the independent forward kinematics, R_0iᵀ (−m_i g)).
    rr, robot = robot_for(seed)
    q, qd, qdd = states_for(rr, seed, salt=6)
    weightless = rnea(robot, q, qd, qdd, gravity=0)
    scale = max(np.abs(weightless).max(), np.abs(rnea(robot, q, 0 * qd, 0 * qdd)).max())  # incl. gravity part

    loads = np.zeros((rr.n, 6))
    loads[:, :3] = -rr.masses[:, None] * rr.gravity
    scaled(rnea(robot, q, qd, qdd, loads=loads), weightless, 1e-12, scale=scale, err_msg="base-axes loads")

    link_loads = np.zeros((len(q), rr.n, 6))
    for k in range(len(q)):
        for i, T in enumerate(frames(rr, q[k])):
            link_loads[k, i, :3] = T[:3, :3].T @ loads[i, :3]
    scaled(rnea(robot, q, qd, qdd, link_loads=link_loads), weightless, 1e-12, scale=scale, err_msg="link-axes loads")


@pytest.mark.parametrize("seed", SEEDS)
def test_external_wrench_does_virtual_work(seed):
    # Random wrenches (f_i, m_i) on every link at its CoM change the required torques by exactly
    # −Σ (J_v,iᵀ f_i + J_ω,iᵀ m_i): the generalized force they supply, by virtual work. This pins
    # the sign of a load, its point of application (the CoM) and the frame of link_loads.
    rr, robot = robot_for(seed)
    rng = np.random.default_rng([seed, 7])
    q, qd, qdd = states_for(rr, seed, salt=7)
    free = rnea(robot, q, qd, qdd)
    wrenches = rng.normal(0, 20.0, (len(q), rr.n, 6))  # base axes
    expected = np.empty_like(free)
    link_wrenches = np.empty_like(wrenches)
    for k in range(len(q)):
        Jv, Jw = jacobians(rr, q[k])
        generalized = sum(Jv[i].T @ wrenches[k, i, :3] + Jw[i].T @ wrenches[k, i, 3:] for i in range(rr.n))
        expected[k] = free[k] - generalized
        for i, T in enumerate(frames(rr, q[k])):
            R = T[:3, :3]
            link_wrenches[k, i] = np.r_[R.T @ wrenches[k, i, :3], R.T @ wrenches[k, i, 3:]]
    scale = max(np.abs(free).max(), np.abs(expected).max())
    scaled(rnea(robot, q, qd, qdd, loads=wrenches), expected, 1e-11, scale=scale, err_msg="base-axes loads")
    scaled(rnea(robot, q, qd, qdd, link_loads=link_wrenches), expected, 1e-11, scale=scale, err_msg="link-axes loads")


@pytest.mark.parametrize("seed", SEEDS)
def test_dh_offset_is_a_joint_shift(seed):
    # The joint variable is added to θ (revolute) or d (prismatic), so a spec whose θ_i (or d_i)
    # is larger by δ_i, evaluated at q, is the original spec evaluated at q + δ.
    rr, robot = robot_for(seed)
    rng = np.random.default_rng([seed, 8])
    delta = rng.uniform(-1.0, 1.0, rr.n)
    shifted = rr.spec_dict()
    for joint, step in zip(shifted["joints"], delta):
        joint["theta" if joint["type"] == "revolute" else "d"] += float(step)
    shifted_robot = parse_spec(yaml.safe_dump(shifted, sort_keys=False), "shifted.yaml").robot
    q, qd, qdd = states_for(rr, seed, salt=8)
    for gravity in (None, 0):
        expected = rnea(robot, q + delta, qd, qdd, gravity=gravity)
        scaled(rnea(shifted_robot, q, qd, qdd, gravity=gravity), expected, 1e-11, err_msg=f"gravity={gravity}")


def conversion_source(seed: int, convention: str) -> RandomRobot:
    return random_robot(np.random.default_rng([seed, 9]), convention=convention)


def standard_to_modified(rr: RandomRobot) -> RandomRobot:
    """The same arm in modified DH. Row i takes α_{i−1}, a_{i−1} of the standard rows (0 for i=1)
    and keeps θ_i, d_i; then standard link frame i = modified frame i · Tx(a_i) Rx(α_i), so the
    mass properties move into the modified frame by that transform."""
    a, alpha, d, theta = rr.dh.T
    dh = np.column_stack([np.r_[0.0, a[:-1]], np.r_[0.0, alpha[:-1]], d, theta])
    coms, inertias = [], []
    for i in range(rr.n):
        X = trans_x(a[i]) @ rot_x(alpha[i])
        coms.append(com_position(X, rr.coms[i]))
        inertias.append(X[:3, :3] @ rr.inertias[i] @ X[:3, :3].T)
    return RandomRobot("modified", rr.types, dh, rr.masses, np.array(coms), np.array(inertias), rr.gravity)


def modified_to_standard(rr: RandomRobot) -> RandomRobot:
    """The converse: standard row i takes α'_{i+1}, a'_{i+1} (0 for the last) and keeps θ_i, d_i.
    Modified frame i = B · standard frame i · X_{i+1}⁻¹ with X = Rx(α')Tx(a') and the base offset
    B = X_1, which standard DH cannot express: its rotation goes into gravity (g = R_Bᵀ g'),
    its translation does not matter."""
    a, alpha, d, theta = rr.dh.T
    dh = np.column_stack([np.r_[a[1:], 0.0], np.r_[alpha[1:], 0.0], d, theta])
    coms, inertias = [], []
    for i in range(rr.n):
        X_inv = np.linalg.inv(rot_x(dh[i, 1]) @ trans_x(dh[i, 0]))
        coms.append(com_position(X_inv, rr.coms[i]))
        inertias.append(X_inv[:3, :3] @ rr.inertias[i] @ X_inv[:3, :3].T)
    gravity = rot_x(alpha[0])[:3, :3].T @ rr.gravity
    return RandomRobot("standard", rr.types, dh, rr.masses, np.array(coms), np.array(inertias), gravity)


@pytest.mark.parametrize("direction", ["standard-to-modified", "modified-to-standard"])
@pytest.mark.parametrize("seed", SEEDS)
def test_standard_and_modified_dh_agree(seed, direction):
    source = direction.split("-")[0]
    rr = conversion_source(seed, source)
    other = standard_to_modified(rr) if source == "standard" else modified_to_standard(rr)
    assert other.convention != rr.convention
    q, qd, qdd = rr.states(np.random.default_rng([seed, 10]), STATES)
    # The conversion is ours, so first confirm with the independent kinematics that it is the same
    # arm: every CoM at the same place (modified = B · standard, B = Rx(α'_1) Tx(a'_1) when the
    # source is modified, the identity otherwise).
    std, mod = (rr, other) if source == "standard" else (other, rr)
    B = rot_x(mod.dh[0, 1]) @ trans_x(mod.dh[0, 0])
    for k in range(len(q)):
        for i, (T_std, T_mod) in enumerate(zip(frames(std, q[k]), frames(mod, q[k]))):
            np.testing.assert_allclose(
                com_position(T_mod, mod.coms[i]), com_position(B @ T_std, std.coms[i]), atol=1e-12
            )
    if source == "standard":
        np.testing.assert_array_equal(B, np.eye(4))
    robot, other_robot = rr.robot(), other.robot()
    for gravity in (None, 0):
        expected = rnea(robot, q, qd, qdd, gravity=gravity)
        scaled(rnea(other_robot, q, qd, qdd, gravity=gravity), expected, 1e-10, err_msg=f"gravity={gravity}")


@pytest.mark.parametrize("seed", SEEDS)
def test_batch_equals_single_states(seed):
    # (N, n) in one call is N independent (n,) calls, loads included, per-state (N, n, 6) or
    # shared (n, 6).
    rr, robot = robot_for(seed)
    rng = np.random.default_rng([seed, 11])
    N = 6
    q, qd, qdd = states_for(rr, seed, salt=11, count=N)
    loads, link_loads = rng.normal(0, 10.0, (N, rr.n, 6)), rng.normal(0, 10.0, (rr.n, 6))
    batch = rnea(robot, q, qd, qdd, loads=loads, link_loads=link_loads)
    assert batch.shape == (N, rr.n)
    singles = np.array([rnea(robot, q[k], qd[k], qdd[k], loads=loads[k], link_loads=link_loads) for k in range(N)])
    assert singles.shape == (N, rr.n)
    scaled(batch, singles, 1e-14)
    # And without loads, with and without gravity.
    for gravity in (None, 0):
        batch = rnea(robot, q, qd, qdd, gravity=gravity)
        singles = np.array([rnea(robot, q[k], qd[k], qdd[k], gravity=gravity) for k in range(N)])
        scaled(batch, singles, 1e-14, err_msg=f"gravity={gravity}")
