"""The numpy fast path: the unrolled RNEA of ``tape.py`` run on structure-of-arrays batches.

Each value of the program is a (chunk,) array, one per vector *component*; every operation is one
numpy ufunc call writing into a preallocated buffer (``np.multiply(a, b, out)``), and buffers are
reused as soon as a value is dead, so a chunk of states works in a few MB of cache-resident memory
whatever N is. The program is run as data (a list of steps), never turned into code. Chunks can run on a small pool of threads (``threads=`` or ``$RNEA_THREADS``; numpy
releases the GIL inside ufuncs), but by default one thread does them all: see ``rnea_soa``.
For a handful of states the same program runs on plain floats instead, one state at a time,
which costs tens of microseconds rather than the hundreds a numpy pass costs at N = 1.

Everything here is built once per robot and cached on it (the Robot is immutable).
"""

from __future__ import annotations

import math
import operator
import os
import threading
import weakref
from dataclasses import dataclass

import numpy as np

from .model import Robot
from .tape import Program, Term, trace

CHUNK = 4096  # states per numpy pass: ~50-100 live buffers of 32 kB, about a core's L2 cache
SCALAR_BELOW = 6  # fewer states than this run one by one on floats (~30 µs each for 6 joints)


@dataclass(frozen=True, eq=False)
class Compiled:
    """The program laid out for execution: trig first, then the arithmetic, each result in a slot.

    Slots 0 .. n_inputs-1 hold the inputs, then one per constant, then the registers; a register
    is reused as soon as the value in it is dead (linear scan), so a few dozen serve a program of
    hundreds of operations. The same layout runs on floats (``scalar``) and on (chunk,) arrays
    (``bind`` + ``run_vector``). No code is generated: the steps are data.
    """

    program: Program
    n_inputs: int
    constants: tuple[float, ...]
    n_registers: int
    trig: tuple  # (kind, arg slot, out slot), kind "cos" | "sin"
    ops: tuple  # (kind, a slot, b slot, out slot), kind "add" | "sub" | "mul"
    outputs: tuple  # (slot, sign) or (None, constant)

    @property
    def n_ops(self) -> int:
        return len(self.trig) + len(self.ops)

    def scalar(self, x: list) -> list:
        """Torques of one state; ``x`` the inputs as floats, in the program's order."""
        v = x + self._scalar_rest
        for f, a, o in self._scalar_trig:
            v[o] = f(v[a])
        for f, a, b, o in self._scalar_ops:
            v[o] = f(v[a], v[b])
        return [s if i is None else v[i] * s for i, s in self.outputs]

    def __post_init__(self):
        mfun = {"cos": math.cos, "sin": math.sin}
        ofun = {"add": operator.add, "sub": operator.sub, "mul": operator.mul}
        object.__setattr__(self, "_scalar_rest", list(self.constants) + [0.0] * self.n_registers)
        object.__setattr__(self, "_scalar_trig", tuple((mfun[k], a, o) for k, a, o in self.trig))
        object.__setattr__(self, "_scalar_ops", tuple((ofun[k], a, b, o) for k, a, b, o in self.ops))
        object.__setattr__(self, "_local", threading.local())  # per-thread buffers of the numpy path

    def bind(self, inputs: list, registers: list, outputs: list):
        """The vector steps on these arrays: (ufunc, x, out) for trig, (ufunc, x, y, out) otherwise."""
        where = list(inputs) + list(self.constants) + list(registers)
        ufunc = {"cos": np.cos, "sin": np.sin, "add": np.add, "sub": np.subtract, "mul": np.multiply}
        trig = [(ufunc[k], where[a], where[o]) for k, a, o in self.trig]
        ops = [(ufunc[k], where[a], where[b], where[o]) for k, a, b, o in self.ops]
        outs = []
        for (i, sign), dest in zip(self.outputs, outputs):
            if i is None:
                outs.append((np.copyto, dest, sign))
            elif sign > 0:
                outs.append((np.copyto, dest, where[i]))
            else:
                outs.append((np.negative, where[i], dest))
        return trig, ops, outs


def run_vector(steps) -> None:
    trig, ops, outs = steps
    for f, x, o in trig:
        f(x, o)
    for f, x, y, o in ops:
        f(x, y, o)
    for f, x, y in outs:
        f(x, y)


_cache: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_cache_lock = threading.Lock()


def compiled(robot: Robot, base_loads: bool, link_loads: bool) -> Compiled:
    key = (base_loads, link_loads)
    with _cache_lock:
        per_robot = _cache.setdefault(robot, {})
        if key not in per_robot:
            program = trace(robot, base_loads, link_loads)
            per_robot[key] = _layout(program)
        return per_robot[key]


def _layout(program: Program) -> Compiled:
    n_in = len(program.inputs)
    # trig depends on inputs only, so it can go first: one pass of cos/sin, then the arithmetic
    order = [(v, op) for v, op in program.ops if op.kind in ("cos", "sin")]
    order += [(v, op) for v, op in program.ops if op.kind not in ("cos", "sin")]
    constants: dict[float, int] = {}
    for _, op in order:
        for a in op.args:
            if not isinstance(a, int) and a not in constants:
                constants[a] = len(constants)
    last: dict[int, int] = {}
    for k, (_, op) in enumerate(order):
        for a in op.args:
            if isinstance(a, int):
                last[a] = k
    for o in program.outputs:
        if isinstance(o, Term):
            last[o.id] = len(order)

    first_reg = n_in + len(constants)
    slot: dict[int, int] = {i: i for i in range(n_in)}
    free: list[int] = []
    n_regs = 0
    trig, ops = [], []
    for k, (vid, op) in enumerate(order):
        args = [slot[a] if isinstance(a, int) else n_in + constants[a] for a in op.args]
        for a in set(a for a in op.args if isinstance(a, int)):  # last read: the buffer is free again
            if last[a] == k and slot[a] >= first_reg:
                free.append(slot[a])
        if free:
            out = free.pop()
        else:
            out, n_regs = first_reg + n_regs, n_regs + 1
        slot[vid] = out
        if op.kind in ("cos", "sin"):
            trig.append((op.kind, args[0], out))
        else:
            ops.append((op.kind, args[0], args[1], out))
    outputs = tuple((slot[o.id], float(o.sign)) if isinstance(o, Term) else (None, float(o)) for o in program.outputs)
    return Compiled(program, n_in, tuple(float(c) for c in constants), n_regs, tuple(trig), tuple(ops), outputs)


# --- running it ----------------------------------------------------------------------------------

def rnea_soa(robot: Robot, q, qd, qdd, g, base_loads, link_loads, *, threads: int | None = None,
             chunk: int = CHUNK) -> np.ndarray:
    """Torques (N, n) for validated (N, n) states; loads None, (n, 6) shared, or (N, n, 6)."""
    N, n = q.shape
    comp = compiled(robot, base_loads is not None, link_loads is not None)
    if N < SCALAR_BELOW:
        return _run_scalar(comp, q, qd, qdd, g, base_loads, link_loads)
    out = np.empty((N, n))
    starts = list(range(0, N, chunk))
    # One thread unless asked: a ufunc call on a chunk spends about half its time in Python-side
    # dispatch, which holds the GIL, so a second thread gained nothing measurable on 2 cores.
    workers = min(_threads(threads, default=1), len(starts))
    if workers <= 1:
        _run_chunks(comp, starts, chunk, q, qd, qdd, g, base_loads, link_loads, out)
    else:
        pool = _pool(workers)
        jobs = [pool.submit(_run_chunks, comp, starts[k::workers], chunk, q, qd, qdd, g, base_loads, link_loads, out)
                for k in range(workers)]
        for job in jobs:
            job.result()
    return out


def _run_scalar(comp: Compiled, q, qd, qdd, g, base_loads, link_loads) -> np.ndarray:
    N, n = q.shape
    out = np.empty((N, n))
    gl = [float(x) for x in g]
    tables = [(t.ndim == 2, t.reshape(-1).tolist() if t.ndim == 2 else t.reshape(N, -1).tolist())
              for t in (base_loads, link_loads) if t is not None]
    qs, qds, qdds = q.tolist(), qd.tolist(), qdd.tolist()
    for s in range(N):
        inputs = qs[s] + qds[s] + qdds[s] + gl
        for shared, table in tables:
            inputs += table if shared else table[s]
        out[s] = comp.scalar(inputs)
    return out


def _run_chunks(comp: Compiled, starts, chunk, q, qd, qdd, g, base_loads, link_loads, out) -> None:
    """The chunks starting at ``starts``, on this thread's own buffers (kept for the next call)."""
    N, n = q.shape
    layout = tuple(None if t is None else t.ndim for t in (base_loads, link_loads))
    ws = _workspace(comp, chunk, n, layout)
    tables = [t for t in (base_loads, link_loads) if t is not None]
    shared = [g] + [t.reshape(-1) for t in tables if t.ndim == 2]
    ws.shared[:, 0] = np.concatenate(shared)
    per_state = [t for t in tables if t.ndim == 3]
    for lo in starts:
        hi = min(lo + chunk, N)
        m = hi - lo
        ws.states[0:n, :m] = q[lo:hi].T
        ws.states[n:2 * n, :m] = qd[lo:hi].T
        ws.states[2 * n:, :m] = qdd[lo:hi].T
        for k, t in enumerate(per_state):
            ws.loads[6 * n * k:6 * n * (k + 1), :m] = t[lo:hi].reshape(m, 6 * n).T
        if m not in ws.bound:
            ws.bound[m] = _bind(comp, ws, n, layout, m)
        run_vector(ws.bound[m])
        out[lo:hi] = ws.result[:, :m].T


@dataclass
class _Workspace:
    registers: np.ndarray  # (n_registers, chunk)
    states: np.ndarray  # (3n, chunk): q, q̇, q̈ transposed
    loads: np.ndarray  # (6n per per-state table, chunk)
    shared: np.ndarray  # (3 + 6n per shared table, 1): gravity and shared loads, broadcast by numpy
    result: np.ndarray  # (n, chunk)
    bound: dict  # chunk length -> steps on views of that length


def _workspace(comp: Compiled, chunk: int, n: int, layout: tuple) -> _Workspace:
    local = comp._local.__dict__
    key = (chunk, layout)
    if key not in local:
        per_state = sum(1 for d in layout if d == 3)
        shared = 3 + 6 * n * sum(1 for d in layout if d == 2)
        local[key] = _Workspace(np.empty((comp.n_registers, chunk)), np.empty((3 * n, chunk)),
                                np.empty((6 * n * per_state, chunk)), np.empty((shared, 1)), np.empty((n, chunk)), {})
    return local[key]


def _bind(comp: Compiled, ws: _Workspace, n: int, layout: tuple, m: int):
    """Input order of the program: q, q̇, q̈, gravity, then base loads, then link loads."""
    shared = iter(list(ws.shared))  # (1,) rows
    per_state = iter(range(sum(1 for d in layout if d == 3)))
    inputs = list(ws.states[:, :m]) + [next(shared) for _ in range(3)]
    for d in layout:
        if d == 2:
            inputs += [next(shared) for _ in range(6 * n)]
        elif d == 3:
            k = next(per_state)
            inputs += list(ws.loads[6 * n * k:6 * n * (k + 1), :m])
    return comp.bind(inputs, list(ws.registers[:, :m]), list(ws.result[:, :m]))


_CORES = os.cpu_count() or 1


def _threads(threads: int | None, default: int = _CORES) -> int:
    """Worker threads for a batch: the argument, else $RNEA_THREADS, else ``default``."""
    if threads is None:
        threads = int(os.environ.get("RNEA_THREADS") or default)
    return max(1, int(threads))


_pools: dict = {}


def _pool(workers: int):
    """A pool of ``workers`` threads, made on first use (concurrent.futures only for batches split across threads)."""
    if workers not in _pools:
        from concurrent.futures import ThreadPoolExecutor

        _pools[workers] = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="rnea")
    return _pools[workers]
