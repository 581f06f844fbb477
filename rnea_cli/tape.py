"""The RNEA of one robot, unrolled into a flat list of scalar operations with the robot's constants folded in.

The reference engine (``engine.rnea_reference``) applies 3×3 matrices and cross products to (N, 3)
arrays. For a *given* robot most of that arithmetic is known before any state arrives: DH rotations
are full of zeros and ones, many centres of mass and inertia products are zero, a massless link
exerts no force, and every joint moves about or along its own z axis. This module runs the same
recursion once on *symbols* (one per component of q, q̇, q̈, gravity and loads), folds every
operation whose result is known (``0·x``, ``1·x``, ``x + 0``, signs), shares repeated
sub-expressions, drops whatever does not reach a torque, and records what is left: a straight-line
program of ``add``/``sub``/``mul``/``cos``/``sin`` on scalars, the structure-of-arrays form of the
recursion (one value per vector *component*, not per vector).

``soa.py`` turns the program into Python code twice: on floats (one state, no numpy overhead) and on
(chunk,) numpy arrays with preallocated buffers (many states). Both compute exactly the recursion
of the reference engine, in a different order of floating-point operations (agreement ~1e-15).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .model import Robot

SNAP = 1e-15  # |x| below SNAP·scale is an exact zero (cos(π/2) = 6e-17), |x ∓ 1| below SNAP is ±1


@dataclass(frozen=True)
class Op:
    kind: str  # "add" | "sub" | "mul" | "cos" | "sin" | "neg"
    args: tuple  # each an int (value id) or a float constant


@dataclass(frozen=True)
class Term:
    """A non-constant value: ``sign × value #id``. Constants are plain floats."""

    id: int
    sign: float = 1.0


@dataclass
class Program:
    """The straight-line program: inputs, operations in order, and the torque of each joint."""

    inputs: list[str]  # input names by id (ids 0 .. len(inputs)-1)
    ops: list[tuple[int, Op]]  # (result id, operation), in execution order
    outputs: list  # per joint: a Term or a float constant
    n_values: int = 0
    input_ids: dict[str, int] = field(default_factory=dict)

    def last_use(self) -> dict[int, int]:
        """Index of the last operation reading each value id (len(ops) for the outputs)."""
        last: dict[int, int] = {}
        for k, (_, op) in enumerate(self.ops):
            for a in op.args:
                if isinstance(a, int):
                    last[a] = k
        for out in self.outputs:
            if isinstance(out, Term):
                last[out.id] = len(self.ops)
        return last


class Tracer:
    """Builds a Program while folding constants, signs and common sub-expressions."""

    def __init__(self):
        self.inputs: list[str] = []
        self.ops: list[tuple[int, Op]] = []
        self._next = 0
        self._memo: dict[Op, int] = {}

    def input(self, name: str) -> Term:
        self.inputs.append(name)
        return Term(self._new())

    def _new(self) -> int:
        self._next += 1
        return self._next - 1

    def _emit(self, kind: str, *args) -> int:
        if kind in ("add", "mul"):  # commutative: one canonical order for sharing
            args = tuple(sorted(args, key=lambda a: (isinstance(a, float), a)))
        op = Op(kind, args)
        if op not in self._memo:
            vid = self._new()
            self.ops.append((vid, op))
            self._memo[op] = vid
        return self._memo[op]

    # --- arithmetic on Terms and floats ----------------------------------------------------------

    def add(self, x, y):
        if not isinstance(x, Term):
            x, y = y, x
        if not isinstance(x, Term):
            return float(x + y)
        if not isinstance(y, Term):
            if y == 0:
                return x
            # s·x + c = s·(x + s·c)
            return Term(self._emit("add", x.id, float(x.sign * y)), x.sign)
        if x.sign == y.sign:
            return Term(self._emit("add", x.id, y.id), x.sign)
        # s·x − s·y = s·(x − y)
        return Term(self._emit("sub", x.id, y.id), x.sign)

    def neg(self, x):
        return Term(x.id, -x.sign) if isinstance(x, Term) else -float(x)

    def sub(self, x, y):
        return self.add(x, self.neg(y))

    def mul(self, x, y):
        if not isinstance(x, Term):
            x, y = y, x
        if not isinstance(x, Term):
            return float(x * y)
        if not isinstance(y, Term):
            if y == 0:
                return 0.0
            if abs(y) == 1:
                return Term(x.id, x.sign * y)
            return Term(self._emit("mul", x.id, float(abs(y))), x.sign * np.sign(y))
        return Term(self._emit("mul", x.id, y.id), x.sign * y.sign)

    def cos(self, x: Term):
        assert x.sign == 1
        return Term(self._emit("cos", x.id))

    def sin(self, x: Term):
        assert x.sign == 1
        return Term(self._emit("sin", x.id))

    def sum(self, *terms):
        total = 0.0
        for t in terms:
            total = self.add(total, t)
        return total

    # --- 3-vectors (tuples) and constant 3×3 matrices (numpy arrays) -----------------------------

    def vadd(self, u, v):
        return tuple(self.add(a, b) for a, b in zip(u, v))

    def vsub(self, u, v):
        return tuple(self.sub(a, b) for a, b in zip(u, v))

    def vscale(self, k, v):
        return tuple(self.mul(k, a) for a in v)

    def cross(self, u, v):
        return (
            self.sub(self.mul(u[1], v[2]), self.mul(u[2], v[1])),
            self.sub(self.mul(u[2], v[0]), self.mul(u[0], v[2])),
            self.sub(self.mul(u[0], v[1]), self.mul(u[1], v[0])),
        )

    def matvec(self, M, v):
        """M v for a matrix of constants or symbols (a 3×3 array or nested tuples)."""
        return tuple(self.sum(*(self.mul(M[r][k], v[k]) for k in range(3))) for r in range(3))

    def matTvec(self, M, v):
        return tuple(self.sum(*(self.mul(M[k][r], v[k]) for k in range(3))) for r in range(3))

    def program(self, outputs: list) -> Program:
        """The program that computes ``outputs``, without the operations none of them needs."""
        needed = {o.id for o in outputs if isinstance(o, Term)}
        kept = []
        for vid, op in reversed(self.ops):
            if vid in needed:
                kept.append((vid, op))
                needed.update(a for a in op.args if isinstance(a, int))
        kept.reverse()
        return Program(list(self.inputs), kept, outputs, self._next, {n: i for i, n in enumerate(self.inputs)})


def snapped(values, scale: float | None = None, unit: bool = False) -> np.ndarray:
    """Constants as the program sees them: tiny entries (round-off of cos(π/2) and the like) are zeros,
    and for rotations entries within SNAP of ±1 are ±1."""
    a = np.array(values, dtype=float)
    scale = float(np.abs(a).max()) if scale is None else scale
    a[np.abs(a) <= SNAP * max(scale, 0.0)] = 0.0
    if unit:
        a[np.abs(a - 1) <= SNAP] = 1.0
        a[np.abs(a + 1) <= SNAP] = -1.0
    return a


class Unsupported(ValueError):
    """A joint whose motion is not a rotation about, or a translation along, its own z axis."""


def _motion(kind) -> bool:
    """True for rotation about z, False for translation along z (the motion subspace decides)."""
    z, zero = (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)
    if tuple(kind.angular) == z and tuple(kind.linear) == zero:
        return True
    if tuple(kind.angular) == zero and tuple(kind.linear) == z:
        return False
    raise Unsupported(f"joint kind {kind.name!r}: only motion about or along the joint's z axis is unrolled")


def supported(robot: Robot) -> bool:
    try:
        for joint in robot.joints:
            _motion(joint.kind)
    except Unsupported:
        return False
    return True


def trace(robot: Robot, base_loads: bool, link_loads: bool) -> Program:
    """The RNEA of ``robot`` (same recursion as engine.rnea_reference) as a straight-line program.

    Inputs, by name: ``q{i}``, ``qd{i}``, ``qdd{i}`` per joint; ``g0..g2`` (gravity, base axes); if
    ``base_loads``, ``L{i}_{k}`` (k = 0..5: force, moment at the CoM, base axes); if ``link_loads``,
    ``K{i}_{k}`` (the same in link axes).
    """
    T = Tracer()
    n = robot.n
    q = [T.input(f"q{i}") for i in range(n)]
    qd = [T.input(f"qd{i}") for i in range(n)]
    qdd = [T.input(f"qdd{i}") for i in range(n)]
    g = tuple(T.input(f"g{k}") for k in range(3))
    L = [[T.input(f"L{i}_{k}") for k in range(6)] for i in range(n)] if base_loads else None
    K = [[T.input(f"K{i}_{k}") for k in range(6)] for i in range(n)] if link_loads else None

    w = dw = (0.0, 0.0, 0.0)
    a = T.vscale(-1.0, g)  # the base accelerates up
    base_from_body = np.eye(3).tolist()  # symbols, only needed for loads in base axes
    links, forces, moments = [], [], []
    for i, joint in enumerate(robot.joints):
        R = snapped(joint.rotation, 1.0, unit=True)
        t = snapped(joint.translation)
        revolute = _motion(joint.kind)
        if revolute:  # Rz(q): the only motion a revolute joint has
            c, s = T.cos(q[i]), T.sin(q[i])
            p = tuple(float(x) for x in t)
        else:  # Tz(q) in the joint frame: the origin moves along R's third column
            c, s = 1.0, 0.0
            p = tuple(T.add(float(t[r]), T.mul(float(R[r, 2]), q[i])) for r in range(3))

        def to_body(v):  # Rz(q)ᵀ Rᵀ v: parent axes → body axes
            u = T.matTvec(R, v)
            return (T.add(T.mul(c, u[0]), T.mul(s, u[1])), T.sub(T.mul(c, u[1]), T.mul(s, u[0])), u[2])

        a_parent = T.vadd(T.vadd(a, T.cross(dw, p)), T.cross(w, T.cross(w, p)))
        w_in, dw_in, a = to_body(w), to_body(dw), to_body(a_parent)
        if revolute:  # S = (0, 0, 1) angular
            w = (w_in[0], w_in[1], T.add(w_in[2], qd[i]))
            dw = (T.add(dw_in[0], T.mul(w_in[1], qd[i])), T.sub(dw_in[1], T.mul(w_in[0], qd[i])), T.add(dw_in[2], qdd[i]))
        else:  # S = (0, 0, 1) linear: Coriolis 2 ω × v_rel and the sliding acceleration
            w, dw = w_in, dw_in
            two_qd = T.mul(2.0, qd[i])
            a = (T.add(a[0], T.mul(w[1], two_qd)), T.sub(a[1], T.mul(w[0], two_qd)), T.add(a[2], qdd[i]))

        # Body forces at the CoM, less the external loads.
        com = tuple(float(x) for x in snapped(joint.com))
        inertia = snapped(joint.inertia)
        a_com = T.vadd(T.vadd(a, T.cross(dw, com)), T.cross(w, T.cross(w, com)))
        F = T.vscale(float(joint.mass), a_com)
        M = T.vadd(T.matvec(inertia, dw), T.cross(w, T.matvec(inertia, w)))
        if L is not None:  # base ← body rotation B_i = B_{i-1} R Rz(q), row by row, to bring the loads in
            BR = [[T.sum(*(T.mul(base_from_body[r][k], float(R[k, m])) for k in range(3))) for m in range(3)]
                  for r in range(3)]
            base_from_body = [[T.add(T.mul(row[0], c), T.mul(row[1], s)), T.sub(T.mul(row[1], c), T.mul(row[0], s)), row[2]]
                              for row in BR]
            F = T.vsub(F, T.matTvec(base_from_body, L[i][:3]))
            M = T.vsub(M, T.matTvec(base_from_body, L[i][3:]))
        if K is not None:
            Rl = snapped(joint.link_rotation, 1.0, unit=True)
            F = T.vsub(F, T.matvec(Rl, K[i][:3]))
            M = T.vsub(M, T.matvec(Rl, K[i][3:]))
        forces.append(F)
        moments.append(M)
        links.append((R, c, s, p, com))

    # Backward pass, tip to base.
    tau = [0.0] * n
    f_child = n_child = None
    for i in reversed(range(n)):
        R, c, s, p, com = links[i]
        f = forces[i]
        m = T.vadd(moments[i], T.cross(com, forces[i]))
        if f_child is not None:
            Rc, cc, sc, pc, _ = links[i + 1]

            def to_parent(v):  # R Rz(q) v: child body axes → this body's axes
                u = (T.sub(T.mul(cc, v[0]), T.mul(sc, v[1])), T.add(T.mul(sc, v[0]), T.mul(cc, v[1])), v[2])
                return T.matvec(Rc, u)

            f_from_child = to_parent(f_child)
            f = T.vadd(f, f_from_child)
            m = T.vadd(T.vadd(m, to_parent(n_child)), T.cross(pc, f_from_child))
        tau[i] = m[2] if _motion(robot.joints[i].kind) else f[2]  # Sᵀ [n; f] with S along z
        f_child, n_child = f, m
    return T.program(tau)
