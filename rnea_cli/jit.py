"""The numba fast path (optional extra ``fast``): the robot's unrolled RNEA compiled to machine code.

``tape.py`` turns the recursion of one robot into a straight-line program of scalar operations with
the robot's constants folded in. Here that program becomes the body of a loop over states, compiled
by numba: every intermediate value is a register, nothing is allocated, and the only (N, n) arrays
are the caller's inputs and the output, so memory stays bounded for any N. cos and sin of each
joint angle come from one shared range reduction and two short polynomials (fdlibm's kernels,
within an ulp or two of libm for |q| < 1e5 rad; larger angles take libm's ``sin``/``cos``).

The kernel releases the GIL, so batches are split over threads (both cores by default). numba is
imported only when this module is, and ``engine.py`` imports it only for batches large enough to be
worth it (or when asked to), so ``import rnea_cli`` stays cheap. The generated source is written to
a cache folder and compiled with numba's on-disk cache. Name the folder with ``$RNEA_CACHE_DIR`` and a
robot is compiled once per machine (seconds), then loaded in milliseconds; without it the folder is
private to the process and removed at exit (the tool writes no file the user did not name), so
each process compiles again.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
import threading
import weakref
from pathlib import Path

import numpy as np

from .model import Robot
from .soa import _pool, _threads, compiled
from .tape import Program, Term

MIN_PER_THREAD = 2048  # states; below 2 × this one thread does it all
TRIG_LIMIT = 1e5  # |q| up to this uses the inline sin/cos (3-part Cody–Waite reduction is exact there)

_SINCOS = """\
        x = {arg}
        if abs(x) < {limit!r}:
            k = np.rint(x * 0.6366197723675814)
            r = ((x - k * 1.57079632673412561417e+00) - k * 6.07710050630396597660e-11) - k * 2.02226624871116645580e-21
            z = r * r
            sr = r + r * z * (-1.66666666666666324348e-01 + z * (8.33333333332248946124e-03 + z * (-1.98412698298579493134e-04 + z * (2.75573137070700676789e-06 + z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))))
            cr = 1.0 - 0.5 * z + z * z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 + z * (2.48015872894767294178e-05 + z * (-2.75573143513906633035e-07 + z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))))
            m = np.int64(k) & 3
            swap = (m & 1) == 1  # branch-free quadrant selection (selects, not jumps)
            a = cr if swap else sr
            b = sr if swap else cr
            {sin} = -a if (m & 2) == 2 else a
            {cos} = -b if ((m + 1) & 2) == 2 else b
        else:
            {sin}, {cos} = np.sin(x), np.cos(x)
"""


def kernel_source(program: Program, n: int, per_state: tuple[bool, ...]) -> str:
    """Python/numba source of ``kernel(lo, hi, q, qd, qdd, L, K, P, out)`` for one program.

    ``per_state`` says, for the program's base loads and link loads (in that order, those present),
    whether they come per state (``L[s, i, k]``, ``K[s, i, k]``) or shared (in ``P``).
    """
    names = program.inputs
    source_of: dict[int, str] = {}
    shared: list[str] = []  # P[j] hoisted out of the loop
    tables = {"L": None, "K": None}
    flags = iter(per_state)
    for prefix in ("L", "K"):
        if any(nm.startswith(prefix) for nm in names):
            tables[prefix] = next(flags)
    for vid, name in enumerate(names):
        if name.startswith("qdd"):
            source_of[vid] = f"qdd[s, {int(name[3:])}]"
        elif name.startswith("qd"):
            source_of[vid] = f"qd[s, {int(name[2:])}]"
        elif name.startswith("q"):
            source_of[vid] = f"q[s, {int(name[1:])}]"
        elif name[0] in "LK" and tables[name[0]]:
            i, k = name[1:].split("_")
            source_of[vid] = f"{name[0]}[s, {int(i)}, {int(k)}]"
        else:  # gravity and shared loads
            source_of[vid] = f"p{len(shared)}"
            shared.append(name)

    lines = [
        "import numpy as np",
        "from numba import njit",
        "",
        "",
        '@njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"}, error_model="numpy")',
        "def kernel(lo, hi, q, qd, qdd, L, K, P, out):",
    ]
    lines += [f"    p{j} = P[{j}]" for j in range(len(shared))]
    lines.append("    for s in range(lo, hi):")
    used_inputs = sorted({a for _, op in program.ops for a in op.args if isinstance(a, int) and a < len(names)}
                         | {o.id for o in program.outputs if isinstance(o, Term) and o.id < len(names)})
    for vid in used_inputs:
        lines.append(f"        v{vid} = {source_of[vid]}")
    trig = {}
    for vid, op in program.ops:
        if op.kind in ("cos", "sin"):
            trig.setdefault(op.args[0], {})[op.kind] = vid
    done = set()
    infix = {"add": "+", "sub": "-", "mul": "*"}
    for vid, op in program.ops:
        if op.kind in ("cos", "sin"):
            arg = op.args[0]
            if arg not in done:
                done.add(arg)
                pair = trig[arg]
                sin_name = f"v{pair['sin']}" if "sin" in pair else "_"
                cos_name = f"v{pair['cos']}" if "cos" in pair else "_"
                lines.append(_SINCOS.format(arg=f"v{arg}", limit=TRIG_LIMIT, sin=sin_name, cos=cos_name).rstrip())
            continue
        a = [f"v{x}" if isinstance(x, int) else repr(float(x)) for x in op.args]
        lines.append(f"        v{vid} = {a[0]} {infix[op.kind]} {a[1]}")
    for j, o in enumerate(program.outputs):
        if isinstance(o, Term):
            lines.append(f"        out[s, {j}] = {'-' if o.sign < 0 else ''}v{o.id}")
        else:
            lines.append(f"        out[s, {j}] = {float(o)!r}")
    header = [f"# generated by rnea_cli.jit for a {n}-joint robot; shared inputs P = {shared}"]
    return "\n".join(header + lines) + "\n"


_private: Path | None = None


def cache_dir() -> Path:
    """Where kernels are kept: ``$RNEA_CACHE_DIR`` if the user names one (kept across runs), else a
    private temporary folder removed when the process exits — the tool writes no file the user did
    not name, at the price of compiling again in each process."""
    global _private
    base = os.environ.get("RNEA_CACHE_DIR")
    if base:
        return Path(base)
    if _private is None:
        import atexit
        import shutil

        _private = Path(tempfile.mkdtemp(prefix="rnea-kernels-"))
        atexit.register(shutil.rmtree, _private, ignore_errors=True)
    return _private


def _load(source: str):
    """The compiled ``kernel`` of a generated source, imported from a file so numba can cache it.

    The file is named by the hash of its text and rewritten if it differs (so a stale or damaged
    file is never run). No writable cache folder: a private temporary folder, for this process.
    """
    digest = hashlib.sha256(source.encode()).hexdigest()[:20]
    name = f"rnea_kernel_{digest}"
    if name in sys.modules:
        return sys.modules[name].kernel
    try:
        path = _write(cache_dir(), name, source)
    except OSError:  # the named cache folder is not writable: fall back to the private one
        os.environ.pop("RNEA_CACHE_DIR", None)
        path = _write(cache_dir(), name, source)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[name] = module
    return module.kernel


def _write(folder: Path, name: str, source: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.py"
    if not path.exists() or path.read_text(encoding="utf-8") != source:
        with tempfile.NamedTemporaryFile("w", dir=folder, suffix=".tmp", delete=False, encoding="utf-8") as tmp:
            tmp.write(source)
        os.replace(tmp.name, path)
    return path


_kernels: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_lock = threading.Lock()


def _layout(base_loads, link_loads) -> tuple:
    present = [t for t in (base_loads, link_loads) if t is not None]
    return (base_loads is not None, link_loads is not None, tuple(t.ndim == 3 for t in present))


def loaded(robot: Robot, base_loads, link_loads) -> bool:
    """Whether this robot's kernel for this layout of loads is already compiled or loaded here."""
    return _layout(base_loads, link_loads) in _kernels.get(robot, {})


def kernel_for(robot: Robot, base_loads, link_loads):
    """The compiled kernel for this robot and this layout of loads (cached on the robot)."""
    key = _layout(base_loads, link_loads)
    with _lock:
        per_robot = _kernels.setdefault(robot, {})
        if key not in per_robot:
            program = compiled(robot, key[0], key[1]).program
            per_robot[key] = _load(kernel_source(program, robot.n, key[2]))
        return per_robot[key]


_EMPTY = np.zeros((1, 1, 6))


def rnea_numba(robot: Robot, q, qd, qdd, g, base_loads, link_loads, *, threads: int | None = None) -> np.ndarray:
    """Torques (N, n) for validated (N, n) float arrays, g a float (3,) array; loads None, (n, 6)
    shared, or (N, n, 6) float arrays (as engine.rnea hands them over)."""
    kernel = kernel_for(robot, base_loads, link_loads)
    q, qd, qdd = np.ascontiguousarray(q), np.ascontiguousarray(qd), np.ascontiguousarray(qdd)
    P = g
    L = K = _EMPTY
    if base_loads is not None or link_loads is not None:
        shared = [g]
        per_state = []
        for t in (base_loads, link_loads):
            if t is None:
                per_state.append(_EMPTY)
            elif t.ndim == 2:
                shared.append(t.reshape(-1))
                per_state.append(_EMPTY)
            else:
                per_state.append(np.ascontiguousarray(t))
        P = np.concatenate(shared)
        L, K = per_state
    N = q.shape[0]
    out = np.empty(q.shape)
    workers = 1 if N < 2 * MIN_PER_THREAD else min(_threads(threads), N // MIN_PER_THREAD)
    if workers <= 1:
        kernel(0, N, q, qd, qdd, L, K, P, out)
    else:  # equal shares, one per thread (the kernel holds no GIL)
        bounds = np.linspace(0, N, workers + 1).astype(int)
        jobs = [_pool(workers).submit(kernel, int(bounds[k]), int(bounds[k + 1]), q, qd, qdd, L, K, P, out)
                for k in range(workers)]
        for job in jobs:
            job.result()
    return out
