"""The terms of the equation of motion and forward dynamics, batched over states like ``rnea``.

For a serial chain the joint torques are

    τ = M(q) q̈ + C(q, q̇) q̇ + g(q)                                   (1)

with M symmetric positive definite, g(q) = ∂V/∂q the gradient of the potential energy, and C the
Coriolis/centrifugal matrix built from the Christoffel symbols of M, so that Ṁ − 2C is
skew-symmetric. Here

* ``mass_matrix`` is the composite rigid body algorithm (Featherstone, *Rigid Body Dynamics
  Algorithms* §6.2) on spatial 6-vectors [angular; linear] in body coordinates — one backward
  sweep of composite inertias, then each column propagated to the base;
* ``gravity_torques`` and ``bias_torques`` are RNEA calls: g(q) = rnea(q, 0, 0) and
  C q̇ + g = rnea(q, q̇, 0);
* ``coriolis_matrix`` is C_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k, with ∂M/∂q_k
  exact to rounding by complex-step differentiation of the CRBA (M(q + i h e_k) has imaginary
  part h ∂M/∂q_k + O(h³); with h = 1e-30 that is exact in double precision, no subtraction);
* ``forward_dynamics`` solves (1) for q̈ with a batched Cholesky factorisation of M.

Every function takes ``q``/``qd`` of shape ``(n,)`` for one state or ``(N, n)`` for N states and
returns the matching shape (``(n, n)`` or ``(N, n, n)`` for matrices). Inputs are not validated
beyond their shapes: the spec loader is the boundary.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from .engine import _gravity, rnea
from .joint_kinds import joint_motion
from .model import Robot

COMPLEX_STEP = 1e-30


# --- the public functions ------------------------------------------------------------------------

def mass_matrix(robot: Robot, q) -> np.ndarray:
    """M(q): τ = M(q) q̈ + C q̇ + g, i.e. column j of M is rnea(q, 0, e_j) without gravity.

    Symmetric positive definite whenever every joint moves some mass. Shape (n, n) or (N, n, n).
    """
    q, single = _batch(robot, q)
    M = _crba(robot, q)
    return M[0] if single else M


def gravity_torques(robot: Robot, q, *, gravity=None) -> np.ndarray:
    """g(q) = rnea(q, 0, 0) = ∂V/∂q, the torques that hold the robot still against gravity."""
    q, single = _batch(robot, q)
    tau = rnea(robot, q, None, None, gravity=gravity)
    return tau[0] if single else tau


def bias_torques(robot: Robot, q, qd, *, gravity=None) -> np.ndarray:
    """C(q, q̇) q̇ + g(q) = rnea(q, q̇, 0): the torques at zero acceleration."""
    q, single = _batch(robot, q)
    qd = _like(q, qd, "qd")
    tau = rnea(robot, q, qd, None, gravity=gravity)
    return tau[0] if single else tau


def coriolis_matrix(robot: Robot, q, qd) -> np.ndarray:
    """C(q, q̇) from the Christoffel symbols of M: C q̇ = bias − g and Ṁ − 2C is skew-symmetric."""
    q, single = _batch(robot, q)
    qd = _like(q, qd, "qd")
    dM = mass_matrix_gradient(robot, q)  # [N, i, j, k] = ∂M_ij/∂q_k
    C = 0.5 * (
        np.einsum("nijk,nk->nij", dM, qd)
        + np.einsum("nikj,nk->nij", dM, qd)
        - np.einsum("njki,nk->nij", dM, qd)
    )
    return C[0] if single else C


def mass_matrix_gradient(robot: Robot, q) -> np.ndarray:
    """∂M_ij/∂q_k as an array [..., i, j, k], exact to rounding (complex step through the CRBA)."""
    q, single = _batch(robot, q)
    N, n = q.shape
    dM = np.empty((N, n, n, n))
    for k in range(n):
        shifted = q.astype(complex)
        shifted[:, k] += 1j * COMPLEX_STEP
        dM[..., k] = _crba(robot, shifted).imag / COMPLEX_STEP
    return dM[0] if single else dM


def forward_dynamics(robot: Robot, q, qd, tau, *, gravity=None, loads=None, link_loads=None) -> np.ndarray:
    """q̈ = M⁻¹(τ − C q̇ − g), so that rnea(q, q̇, forward_dynamics(q, q̇, τ)) = τ.

    ``gravity``, ``loads`` and ``link_loads`` as for ``rnea`` (the loads act on the links, so they
    enter through the bias rnea(q, q̇, 0)). Raises ``numpy.linalg.LinAlgError`` when M(q) is not
    positive definite (a joint that moves no mass), where q̈ is undetermined.
    """
    q, single = _batch(robot, q)
    qd, tau = _like(q, qd, "qd"), _like(q, tau, "tau")
    bias = rnea(robot, q, qd, None, gravity=gravity, loads=loads, link_loads=link_loads)
    qdd = cholesky_solve(_crba(robot, q), tau - bias)
    return qdd[0] if single else qdd


def kinetic_energy(robot: Robot, q, qd) -> np.ndarray:
    """T = ½ q̇ᵀ M(q) q̇ (J), shape () or (N,)."""
    q, single = _batch(robot, q)
    qd = _like(q, qd, "qd")
    T = 0.5 * np.einsum("ni,nij,nj->n", qd, _crba(robot, q), qd)
    return T[0] if single else T


def potential_energy(robot: Robot, q, *, gravity=None) -> np.ndarray:
    """V = −Σ m_i g·c_i (J) with c_i the CoM in base coordinates: zero with every CoM at the base
    origin's level. Its gradient is ``gravity_torques``. Shape () or (N,)."""
    q, single = _batch(robot, q)
    g = _gravity(robot, gravity)
    V = np.zeros(q.shape[0])
    for joint, (R, p) in zip(robot.joints, body_placements(robot, q)):
        com = p + np.einsum("nij,j->ni", R, joint.com)
        V -= joint.mass * com @ g
    return V[0] if single else V


def total_energy(robot: Robot, q, qd, *, gravity=None) -> np.ndarray:
    """T + V (J)."""
    return kinetic_energy(robot, q, qd) + potential_energy(robot, q, gravity=gravity)


@dataclass(frozen=True, eq=False)
class Terms:
    """The equation of motion term by term for a batch of states, τ = M q̈ + C q̇ + g + τ_loads.

    Arrays (N, n, n) for the matrices and (N, n) for the torques; ``loads`` is what the joints need
    to hold the external loads at rest, rnea(q, 0, 0) with no gravity (zero without loads); ``tau``
    is rnea(q, q̇, q̈) with the loads, computed independently of the other terms.
    """

    M: np.ndarray
    C: np.ndarray
    inertial: np.ndarray  # M q̈
    coriolis: np.ndarray  # C q̇
    gravity: np.ndarray  # g(q)
    loads: np.ndarray  # τ for the external loads alone
    tau: np.ndarray  # rnea(q, q̇, q̈), with gravity and loads

    @property
    def sum(self) -> np.ndarray:
        return self.inertial + self.coriolis + self.gravity + self.loads


def equation_terms(robot: Robot, q, qd, qdd, *, loads=None, link_loads=None) -> Terms:
    """M, C, and the torques M q̈, C q̇, g(q), loads and τ for (N, n) states (batched)."""
    q, _ = _batch(robot, q)
    qd, qdd = _like(q, qd, "qd"), _like(q, qdd, "qdd")
    M, C = _crba(robot, q), coriolis_matrix(robot, q, qd)
    external = rnea(robot, q, None, None, gravity=0, loads=loads, link_loads=link_loads)
    return Terms(
        M=M,
        C=C,
        inertial=np.einsum("nij,nj->ni", M, qdd),
        coriolis=np.einsum("nij,nj->ni", C, qd),
        gravity=rnea(robot, q, None, None),
        loads=external,
        tau=rnea(robot, q, qd, qdd, loads=loads, link_loads=link_loads),
    )


@dataclass(frozen=True, eq=False)
class JointWrenches:
    """For every joint i, the wrench that link i−1 (the base, for i = 1) exerts on link i through it.

    Each wrench is ``[fx, fy, fz, mx, my, mz]`` (N, N·m), the moment taken about the joint's origin:
    the point of joint i's axis that moves with link i (``origin``, base coordinates, m) — for
    standard DH the origin of link frame i−1, for modified DH link frame i's origin less d_i along
    z_i, for explicit frames the joint frame's origin, and for a prismatic joint that point moved by
    q_i along the axis. Projected on the joint
    axis it is τ_i (the torque about a revolute axis, the force along a prismatic one). ``base``: components in base axes; ``link``: in link frame i's (the spec's DH frame)
    axes; with the robot's gravity, and ``…_no_gravity`` without. Arrays (N, n, 6) or (n, 6).
    """

    origin: np.ndarray
    base: np.ndarray
    link: np.ndarray
    base_no_gravity: np.ndarray
    link_no_gravity: np.ndarray


def joint_wrenches(robot: Robot, q, qd=None, qdd=None, *, loads=None, link_loads=None) -> JointWrenches:
    """The joint reaction wrenches of the motion (q, q̇, q̈): the internal forces of RNEA's backward pass."""
    from .engine import transmitted_wrenches

    q, single = _batch(robot, q)
    qd, qdd = _like(q, qd, "qd"), _like(q, qdd, "qdd")
    placements = body_placements(robot, q)
    R = np.stack([rotation for rotation, _ in placements], axis=1)  # (N, n, 3, 3) base ← body
    link_from_body = np.stack([joint.link_rotation.T for joint in robot.joints])  # (n, 3, 3)
    out = {"origin": np.stack([origin for _, origin in placements], axis=1)}
    for suffix, gravity in (("", None), ("_no_gravity", 0)):
        f, n = transmitted_wrenches(robot, q, qd, qdd, gravity=gravity, loads=loads, link_loads=link_loads)
        out["base" + suffix] = np.concatenate([np.einsum("nkij,nkj->nki", R, f), np.einsum("nkij,nkj->nki", R, n)], -1)
        out["link" + suffix] = np.concatenate([np.einsum("kij,nkj->nki", link_from_body, f),
                                               np.einsum("kij,nkj->nki", link_from_body, n)], -1)
    if single:
        out = {key: value[0] for key, value in out.items()}
    return JointWrenches(**out)


def body_placements(robot: Robot, q: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """For each body: (R (N, 3, 3) base ← body, origin (N, 3) in base coordinates), for (N, n) q."""
    N = q.shape[0]
    R = np.broadcast_to(np.eye(3), (N, 3, 3))
    origin = np.zeros((N, 3))
    out = []
    for E, p in _links(robot, q):
        origin = origin + np.einsum("nij,nj->ni", R, p)
        R = R @ E
        out.append((R, origin))
    return out


def cholesky_solve(M: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with M x = b for a batch of SPD matrices (N, n, n) and right-hand sides (N, n).

    M = L Lᵀ (raises LinAlgError unless M is positive definite), then L y = b and Lᵀ x = y.
    """
    L = np.linalg.cholesky(M)
    y = np.linalg.solve(L, b[..., None])
    return np.linalg.solve(np.swapaxes(L, -1, -2), y)[..., 0]


# --- the composite rigid body algorithm ----------------------------------------------------------

def _links(robot: Robot, q: np.ndarray):
    """Per joint: E (N, 3, 3) parent ← body rotation and p (N, 3) body origin in parent axes.

    Works for complex q too (complex-step differentiation), as long as joint_motion keeps the dtype.
    """
    for i, joint in enumerate(robot.joints):
        motion_rot, motion_shift = joint_motion(joint.kind, q[:, i])
        yield joint.rotation @ motion_rot, joint.translation + motion_shift @ joint.rotation.T


def _skew(v: np.ndarray) -> np.ndarray:
    """[v]× for (..., 3) vectors, (..., 3, 3)."""
    out = np.zeros(v.shape + (3,), dtype=v.dtype)
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def spatial_inertia(mass: float, com: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """The 6×6 inertia about the body origin, [angular; linear] ordering: [n; f] = I [ω; v]."""
    C = _skew(np.asarray(com, dtype=float))
    out = np.empty((6, 6))
    out[:3, :3] = inertia + mass * C @ C.T
    out[:3, 3:] = mass * C
    out[3:, :3] = mass * C.T
    out[3:, 3:] = mass * np.eye(3)
    return out


def _motion_transform(E: np.ndarray, p: np.ndarray) -> np.ndarray:
    """X (N, 6, 6) taking a motion vector [ω; v] from parent to child coordinates (and Xᵀ takes a
    force [n; f] from child to parent): ω' = Eᵀω, v' = Eᵀ(v + ω × p)."""
    Et = np.swapaxes(E, -1, -2)
    X = np.zeros(E.shape[:-2] + (6, 6), dtype=np.result_type(E, p))
    X[..., :3, :3] = Et
    X[..., 3:, 3:] = Et
    X[..., 3:, :3] = -Et @ _skew(p)
    return X


_CONSTANTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _constants(robot: Robot) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Each joint's motion subspace S (6,) and its body's spatial inertia (6, 6), computed once per robot."""
    if robot not in _CONSTANTS:
        S = [np.r_[joint.kind.angular, joint.kind.linear] for joint in robot.joints]
        _CONSTANTS[robot] = (S, [spatial_inertia(j.mass, j.com, j.inertia) for j in robot.joints])
    return _CONSTANTS[robot]


def _crba(robot: Robot, q: np.ndarray) -> np.ndarray:
    """M (N, n, n) for (N, n) q, real or complex."""
    N, n = q.shape
    X = [_motion_transform(E, p) for E, p in _links(robot, q)]  # X[i]: body i−1 → body i
    S, inertias = _constants(robot)
    composite = [np.broadcast_to(I, (N, 6, 6)) for I in inertias]
    for i in reversed(range(1, n)):  # the inertia of bodies i..n, moved into body i−1
        Xt = np.swapaxes(X[i], -1, -2)
        composite[i - 1] = composite[i - 1] + Xt @ composite[i] @ X[i]
    M = np.zeros((N, n, n), dtype=np.result_type(q, float))
    for i in range(n):
        F = composite[i] @ S[i]  # (N, 6): the wrench that accelerating joint i alone takes
        M[:, i, i] = F @ S[i]
        for j in reversed(range(i)):
            F = (F[:, None, :] @ X[j + 1])[:, 0]  # Xᵀ F: into body j
            M[:, i, j] = M[:, j, i] = F @ S[j]
    return M


# --- inputs ----------------------------------------------------------------------------------------

def _batch(robot: Robot, q) -> tuple[np.ndarray, bool]:
    q = np.asarray(q)
    if not np.iscomplexobj(q):
        q = q.astype(float)
    if q.ndim not in (1, 2) or q.shape[-1] != robot.n:
        raise ValueError(f"q must have shape ({robot.n},) or (N, {robot.n}); got {q.shape}")
    return np.atleast_2d(q), q.ndim == 1


def _like(q: np.ndarray, value, label: str) -> np.ndarray:
    value = np.zeros_like(q) if value is None else np.atleast_2d(np.asarray(value, dtype=float))
    if value.shape != q.shape:
        raise ValueError(f"{label} must have the shape of q, {q.shape}; got {value.shape}")
    return value
