"""Inverse dynamics with the Recursive Newton–Euler Algorithm: the textbook reference and the public entry.

``rnea_reference`` is the recursion as written in the textbooks (Craig §6.5, Siciliano §7.5). Every
quantity is expressed in the frame of the body it belongs to, and every array carries a leading
batch axis of states, so a whole trajectory runs through one pass of the recursion. Gravity enters
as an upward acceleration of the base (Luh, Walker & Paul's trick), so the torques without gravity
are the same call with zero gravity.

``rnea`` is what users call: the same inputs and results, computed by the fastest path available —

* ``"numba"``: ``jit.py``, the robot's unrolled recursion compiled to a loop over states and run
  on both cores (optional extra ``fast``; numba is imported only for batches of at least
  ``NUMBA_MIN_BATCH`` states, so ``import rnea_cli`` and small batches stay cheap; once a robot's
  kernel is loaded, smaller batches of that robot use it too);
* ``"numpy"``: ``soa.py``, the recursion unrolled for the robot (``tape.py``) and run on
  structure-of-arrays chunks — always available;
* ``"reference"``: ``rnea_reference`` itself.

The keyword ``engine=`` or the environment variable ``RNEA_ENGINE`` forces one; ``"auto"`` (the
default) picks numba if it is installed and the batch is worth it, else numpy. Every path agrees
with the reference to ~1e-15 relative (tests/test_fast_engine.py checks 1e-12).
"""

from __future__ import annotations

import importlib.util
import os
import sys
import weakref

import numpy as np

from .joint_kinds import joint_motion
from .model import Robot

ENGINES = ("auto", "numba", "numpy", "reference")
NUMBA_MIN_BATCH = 50_000  # smaller batches never import numba (~0.6 s with a warm kernel cache)


def rnea(robot: Robot, q, qd=None, qdd=None, *, gravity=None, loads=None, link_loads=None,
         engine: str | None = None) -> np.ndarray:
    """Joint torques (N·m, revolute) and forces (N, prismatic) that produce motion (q, q̇, q̈).

    ``q``, ``qd``, ``qdd``: shape ``(n,)`` for one state or ``(N, n)`` for N states (qd and qdd
    default to zero). ``gravity``: ``None`` for the robot's own, ``0`` for none, or a 3-vector in
    base axes. ``loads`` / ``link_loads``: external wrenches ``[fx, fy, fz, mx, my, mz]`` acting on
    each link at its centre of mass, shape ``(n, 6)`` or ``(N, n, 6)``, written in base axes /
    in the link's own (DH) frame. Returns an array shaped like ``q``.

    ``engine``: ``"auto"`` (default, or ``$RNEA_ENGINE``), ``"numba"``, ``"numpy"`` or
    ``"reference"``; all give the same torques to ~1e-15 relative.
    """
    q, qd, qdd, single = _states(robot, q, qd, qdd)
    g = _gravity(robot, gravity)
    N = q.shape[0]
    base_loads, own_loads = _compact_loads(robot, loads, N), _compact_loads(robot, link_loads, N)
    path = engine_for(robot, N, engine, base_loads, own_loads)
    if path == "reference":
        tau = _recursion(robot, q, qd, qdd, g, _broadcast(robot, base_loads, N), _broadcast(robot, own_loads, N))
    elif path == "numba":
        from .jit import rnea_numba

        tau = rnea_numba(robot, q, qd, qdd, g, base_loads, own_loads)
    else:
        from .soa import rnea_soa

        tau = rnea_soa(robot, q, qd, qdd, g, base_loads, own_loads)
    return tau[0] if single else tau


def rnea_reference(robot: Robot, q, qd=None, qdd=None, *, gravity=None, loads=None, link_loads=None) -> np.ndarray:
    """The textbook recursion on (N, 3) arrays: the definition every faster path is tested against."""
    q, qd, qdd, single = _states(robot, q, qd, qdd)
    g = _gravity(robot, gravity)
    base_loads, own_loads = _loads(robot, loads, q.shape[0]), _loads(robot, link_loads, q.shape[0])
    tau = _recursion(robot, q, qd, qdd, g, base_loads, own_loads)
    return tau[0] if single else tau


def engine_for(robot: Robot, N: int, engine: str | None = None, loads=None, link_loads=None) -> str:
    """Which path ``rnea`` takes for ``N`` states of ``robot`` (loads: None, (n, 6) or (N, n, 6)).

    ``auto``: numba if it is installed and either the batch has ``NUMBA_MIN_BATCH`` states or more,
    or this robot's kernel for this layout of loads is already loaded in the process (then even
    one state is cheaper there); else numpy. A new robot costs a compilation (seconds, once per
    machine: kernels are cached on disk) or a load from the cache (~0.3 s, once per process), which
    only a large batch repays.
    """
    choice = (engine or os.environ.get("RNEA_ENGINE") or "auto").strip().lower()
    if choice not in ENGINES:
        raise ValueError(f"unknown engine {choice!r}; expected one of {', '.join(ENGINES)}")
    if choice == "numba" and not numba_available():
        raise ImportError("engine 'numba' needs numba: pip install 'rnea[fast]'")
    if choice != "auto":
        return choice
    if not _supported(robot):
        return "reference"
    if not numba_available():
        return "numpy"
    if N >= NUMBA_MIN_BATCH:
        return "numba"
    jit = sys.modules.get("rnea_cli.jit")
    if jit is not None and jit.loaded(robot, loads, link_loads):
        return "numba"
    return "numpy"


_numba_found: bool | None = None
_unrollable: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _supported(robot: Robot) -> bool:
    """Whether the fast paths can unroll this robot (every joint moves about or along its z)."""
    if robot not in _unrollable:
        from .tape import supported  # a small module; no numba

        _unrollable[robot] = supported(robot)
    return _unrollable[robot]


def numba_available() -> bool:
    """Whether numba is installed (looked up once, without importing it)."""
    global _numba_found
    if _numba_found is None:
        _numba_found = importlib.util.find_spec("numba") is not None
    return _numba_found


def transmitted_wrenches(robot: Robot, q, qd=None, qdd=None, *, gravity=None, loads=None, link_loads=None):
    """(f, n): the force and moment that link i−1 exerts on link i through joint i, for every joint.

    Each (N, n, 3) or (n, 3), in body i's axes, the moment about body i's origin (on joint i's axis):
    the internal forces of the reference recursion's backward pass, whose projections on the joint
    axes are ``rnea_reference``'s torques. Inputs as for ``rnea``.
    """
    q, qd, qdd, single = _states(robot, q, qd, qdd)
    g = _gravity(robot, gravity)
    base_loads, own_loads = _loads(robot, loads, q.shape[0]), _loads(robot, link_loads, q.shape[0])
    f, n = _wrenches(robot, q, qd, qdd, g, base_loads, own_loads)
    return (f[0], n[0]) if single else (f, n)


def _recursion(robot, q, qd, qdd, g, base_loads, own_loads) -> np.ndarray:
    """τ: each joint's transmitted wrench projected on its motion subspace."""
    f, n = _wrenches(robot, q, qd, qdd, g, base_loads, own_loads)
    S_lin = np.array([joint.kind.linear for joint in robot.joints])  # (n, 3)
    S_ang = np.array([joint.kind.angular for joint in robot.joints])
    return np.einsum("nij,ij->ni", f, S_lin) + np.einsum("nij,ij->ni", n, S_ang)


def _wrenches(robot, q, qd, qdd, g, base_loads, own_loads) -> tuple[np.ndarray, np.ndarray]:
    """The textbook recursion: for every joint i, the force f_i and moment n_i (about body i's origin)
    that link i−1 exerts on link i, in body i's axes, (N, n, 3) each."""
    N = q.shape[0]
    w = np.zeros((N, 3))  # angular velocity of the parent body, its own axes
    dw = np.zeros((N, 3))  # angular acceleration
    a = np.broadcast_to(-g, (N, 3))  # linear acceleration of the body origin: the base "accelerates up"
    base_from_body = np.broadcast_to(np.eye(3), (N, 3, 3))
    links, forces, moments = [], [], []

    # Forward pass: velocities and accelerations, base to tip.
    for i, joint in enumerate(robot.joints):
        motion_rot, motion_shift = joint_motion(joint.kind, q[:, i])
        E = joint.rotation @ motion_rot  # parent ← body
        p = joint.translation + motion_shift @ joint.rotation.T  # body origin in parent axes
        s_ang, s_lin = np.asarray(joint.kind.angular), np.asarray(joint.kind.linear)
        w_in = _to_child(E, w)
        a = _to_child(E, a + np.cross(dw, p) + np.cross(w, np.cross(w, p)))
        w_new = w_in + s_ang * qd[:, i, None]
        dw = _to_child(E, dw) + np.cross(w_in, s_ang * qd[:, i, None]) + s_ang * qdd[:, i, None]
        a = a + 2 * np.cross(w_new, s_lin * qd[:, i, None]) + s_lin * qdd[:, i, None]
        w = w_new
        base_from_body = base_from_body @ E

        # Body forces: Newton and Euler at the centre of mass, less the external loads.
        c, inertia = joint.com, joint.inertia
        a_com = a + np.cross(dw, c) + np.cross(w, np.cross(w, c))
        f_ext, n_ext = _external(joint, base_from_body, base_loads, own_loads, i)
        forces.append(joint.mass * a_com - f_ext)
        moments.append(dw @ inertia.T + np.cross(w, w @ inertia.T) - n_ext)
        links.append((E, p))

    # Backward pass: wrenches transmitted through the joints, tip to base.
    f_joint = np.empty((N, robot.n, 3))
    n_joint = np.empty((N, robot.n, 3))
    f_child = np.zeros((N, 3))
    n_child = np.zeros((N, 3))
    E_child = p_child = None
    for i in reversed(range(robot.n)):
        joint = robot.joints[i]
        f_from_child = _to_parent(E_child, f_child) if E_child is not None else f_child
        n_from_child = _to_parent(E_child, n_child) if E_child is not None else n_child
        f = forces[i] + f_from_child
        n = moments[i] + n_from_child + np.cross(joint.com, forces[i])
        if p_child is not None:
            n = n + np.cross(p_child, f_from_child)
        f_joint[:, i], n_joint[:, i] = f, n
        f_child, n_child = f, n
        E_child, p_child = links[i]
    return f_joint, n_joint


def _to_child(E: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Coordinates in the parent frame → child frame: Eᵀ v, batched."""
    return np.einsum("nji,nj->ni", E, v)


def _to_parent(E: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("nij,nj->ni", E, v)


def _external(joint, base_from_body, base_loads, own_loads, i):
    """External force and moment on link i at its CoM, in body axes."""
    wrench = np.zeros((base_from_body.shape[0], 6))
    if base_loads is not None:
        wrench[:, :3] += _to_child(base_from_body, base_loads[:, i, :3])
        wrench[:, 3:] += _to_child(base_from_body, base_loads[:, i, 3:])
    if own_loads is not None:
        wrench += own_loads[:, i] @ np.kron(np.eye(2), joint.link_rotation).T
    return wrench[:, :3], wrench[:, 3:]


def _states(robot: Robot, q, qd, qdd):
    q = np.asarray(q, dtype=float)
    if q.ndim not in (1, 2) or q.shape[-1] != robot.n:
        raise ValueError(f"q must have shape ({robot.n},) or (N, {robot.n}); got {q.shape}")
    single = q.ndim == 1
    q = np.atleast_2d(q)
    out = [q]
    for label, value in (("qd", qd), ("qdd", qdd)):
        value = np.zeros_like(q) if value is None else np.atleast_2d(np.asarray(value, dtype=float))
        if value.shape != q.shape:
            raise ValueError(f"{label} must have the shape of q, {q.shape}; got {value.shape}")
        out.append(value)
    return (*out, single)


def _gravity(robot: Robot, gravity) -> np.ndarray:
    if gravity is None:
        return robot.gravity
    g = np.asarray(gravity, dtype=float)
    if g.ndim == 0:
        if g != 0:
            raise ValueError("gravity must be None, 0 or a 3-vector")
        return np.zeros(3)
    if g.shape != (3,):
        raise ValueError(f"gravity must be a 3-vector; got shape {g.shape}")
    return g


def _loads(robot: Robot, loads, N: int):
    if loads is None:
        return None
    loads = np.asarray(loads, dtype=float)
    if loads.shape not in ((robot.n, 6), (N, robot.n, 6)):
        raise ValueError(f"loads must have shape ({robot.n}, 6) or ({N}, {robot.n}, 6); got {loads.shape}")
    return np.broadcast_to(loads, (N, robot.n, 6))


def _compact_loads(robot: Robot, loads, N: int):
    """Validated loads as None (none, or all zero), (n, 6) shared by every state, or (N, n, 6)."""
    if loads is None:
        return None
    loads = np.asarray(loads, dtype=float)
    _loads(robot, loads, N)  # the same checks and messages
    if loads.ndim == 3 and N == 1:
        loads = loads[0]
    if not loads.any():
        return None
    return loads


def _broadcast(robot: Robot, loads, N: int):
    return None if loads is None else np.broadcast_to(loads, (N, robot.n, 6))
