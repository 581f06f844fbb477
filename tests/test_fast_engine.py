"""Every engine path against the textbook reference, on random robots, loads, gravities and chunk edges.

``rnea_cli.rnea`` runs the unrolled program of ``tape.py`` either on numpy structure-of-arrays chunks
(``soa.py``, always available) or compiled by numba (``jit.py``, optional extra ``fast``). Both
must give the reference recursion's torques (``engine.rnea_reference``) to 1e-12 relative on robots
of both DH conventions and both joint types, with and without external loads (base and link axes,
shared and per state), gravity None/0/vector, and batch sizes on both sides of every internal
boundary (scalar loop vs numpy chunks, chunk size, thread split). The numba tests are skipped when
numba is not installed; the numpy path needs nothing beyond the core dependencies.
"""

from __future__ import annotations

import dataclasses
import functools
import subprocess
import sys
import tracemalloc

import numpy as np
import pytest

import rnea_cli
from rnea_cli import engine, soa
from rnea_cli.engine import rnea_reference
from rnea_cli.joint_kinds import JointKind
from robotgen import random_robot

RTOL = 1e-12
HAVE_NUMBA = engine.numba_available()
needs_numba = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed (optional extra 'fast')")
PATHS = ["numpy"] + (["numba"] if HAVE_NUMBA else [])


def rel_err(ours, ref) -> float:
    ours, ref = np.asarray(ours), np.asarray(ref)
    assert ours.shape == ref.shape, (ours.shape, ref.shape)
    return float(np.max(np.abs(ours - ref) / np.maximum(1.0, np.abs(ref)), initial=0.0))


@functools.cache
def robots(count: int = 24):
    """Seeded random robots; the first four pin down both conventions × (all revolute, mixed)."""
    out = []
    fixed = [("standard", ["revolute"] * 6), ("modified", ["revolute"] * 7),
             ("standard", ["prismatic", "revolute", "prismatic"]), ("modified", ["revolute", "prismatic", "revolute", "prismatic"])]
    for k, (convention, types) in enumerate(fixed):
        rr = random_robot(np.random.default_rng([77, k]), len(types), convention, types)
        out.append((rr, rr.robot()))
    for seed in range(count - len(fixed)):
        rr = random_robot(np.random.default_rng([78, seed]))
        out.append((rr, rr.robot()))
    return out


def states(rr, N: int, salt: int = 0):
    return rr.states(np.random.default_rng([N, salt, rr.n]), N)


def test_robots_cover_conventions_and_joint_types():
    rrs = [rr for rr, _ in robots()]
    for convention in ("standard", "modified"):
        assert any(rr.convention == convention and "prismatic" in rr.types for rr in rrs)
        assert any(rr.convention == convention and set(rr.types) == {"revolute"} for rr in rrs)
    assert any(rr.types[0] == "prismatic" for rr in rrs)


# --- the numpy path: always available -----------------------------------------------------------

@pytest.mark.parametrize("index", range(24))
def test_numpy_path_matches_reference(index):
    rr, robot = robots()[index]
    other_g = np.array([1.5, -4.0, 7.25])
    for N in (1, 3, soa.SCALAR_BELOW - 1, soa.SCALAR_BELOW, 37):
        q, qd, qdd = states(rr, N)
        for gravity in (None, 0, other_g):
            ref = rnea_reference(robot, q, qd, qdd, gravity=gravity)
            got = rnea_cli.rnea(robot, q, qd, qdd, gravity=gravity, engine="numpy")
            assert rel_err(got, ref) <= RTOL, (index, N, gravity)


@pytest.mark.parametrize("index", range(0, 24, 3))
def test_numpy_path_with_loads(index):
    rr, robot = robots()[index]
    rng = np.random.default_rng([index, 5])
    for N in (1, 4, 25):
        q, qd, qdd = states(rr, N, 1)
        base, own = rng.normal(0, 20, (N, rr.n, 6)), rng.normal(0, 20, (N, rr.n, 6))
        cases = [(base, None), (None, own), (base, own), (base[0], None), (None, own[0]), (base[0], own), (base, own[0])]
        for loads, link_loads in cases:
            ref = rnea_reference(robot, q, qd, qdd, loads=loads, link_loads=link_loads)
            got = rnea_cli.rnea(robot, q, qd, qdd, loads=loads, link_loads=link_loads, engine="numpy")
            assert rel_err(got, ref) <= RTOL, (index, N, np.ndim(loads), np.ndim(link_loads))


@pytest.mark.parametrize("chunk", [7, 64])
def test_numpy_chunk_boundaries(chunk, monkeypatch):
    """N = k·chunk ± 1 on one thread and on two (chunks dealt out to threads)."""
    rr, robot = robots()[3]
    rng = np.random.default_rng(chunk)
    for N in (chunk - 1, chunk, chunk + 1, 2 * chunk - 1, 2 * chunk + 1, 5 * chunk + 3):
        if N < soa.SCALAR_BELOW:
            continue
        q, qd, qdd = states(rr, N, 2)
        loads = rng.normal(0, 10, (N, rr.n, 6))
        ref = rnea_reference(robot, q, qd, qdd, loads=loads, link_loads=loads[0])
        for threads in (1, 2):
            got = soa.rnea_soa(robot, q, qd, qdd, robot.gravity, loads, loads[0], threads=threads, chunk=chunk)
            assert rel_err(got, ref) <= RTOL, (N, threads)


def test_numpy_default_chunk_boundaries():
    rr, robot = robots()[0]
    for N in (soa.CHUNK - 1, soa.CHUNK, soa.CHUNK + 1, 2 * soa.CHUNK + 1):
        q, qd, qdd = states(rr, N, 3)
        ref = rnea_reference(robot, q, qd, qdd)
        assert rel_err(rnea_cli.rnea(robot, q, qd, qdd, engine="numpy"), ref) <= RTOL, N


def test_numpy_memory_is_bounded_by_chunks():
    """Peak allocation for a large batch: the output plus a few chunk-sized buffers, not O(N·program)."""
    rr, robot = robots()[0]
    N = 60_000
    q, qd, qdd = states(rr, N, 4)
    rnea_cli.rnea(robot, q[:100], qd[:100], qdd[:100], engine="numpy")  # build the program first
    tracemalloc.start()
    try:
        tau = soa.rnea_soa(robot, q, qd, qdd, robot.gravity, None, None, threads=2)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert tau.shape == (N, rr.n)
    assert peak < tau.nbytes + 16e6, f"peak {peak / 1e6:.1f} MB for an output of {tau.nbytes / 1e6:.1f} MB"


# --- the numba path: optional ---------------------------------------------------------------------

NUMBA_ROBOTS = [0, 2, 3, 5]  # each robot × layout of loads is one numba compilation (~1-2 s cold)


@needs_numba
@pytest.mark.parametrize("index", NUMBA_ROBOTS)
def test_numba_path_matches_reference(index):
    rr, robot = robots()[index]
    other_g = np.array([1.5, -4.0, 7.25])
    for N in (1, 2, 33):
        q, qd, qdd = states(rr, N)
        for gravity in (None, 0, other_g):
            ref = rnea_reference(robot, q, qd, qdd, gravity=gravity)
            got = rnea_cli.rnea(robot, q, qd, qdd, gravity=gravity, engine="numba")
            assert rel_err(got, ref) <= RTOL, (index, N, gravity)
            numpy = rnea_cli.rnea(robot, q, qd, qdd, gravity=gravity, engine="numpy")
            assert rel_err(got, numpy) <= RTOL, (index, N, gravity)


@needs_numba
@pytest.mark.parametrize("index", [2, 3])
def test_numba_path_with_loads(index):
    rr, robot = robots()[index]
    rng = np.random.default_rng([index, 6])
    N = 17
    q, qd, qdd = states(rr, N, 1)
    base, own = rng.normal(0, 20, (N, rr.n, 6)), rng.normal(0, 20, (N, rr.n, 6))
    for loads, link_loads in [(base, own), (base[0], None), (None, own[0]), (base, own[0])]:
        ref = rnea_reference(robot, q, qd, qdd, loads=loads, link_loads=link_loads)
        got = rnea_cli.rnea(robot, q, qd, qdd, loads=loads, link_loads=link_loads, engine="numba")
        assert rel_err(got, ref) <= RTOL, (index, np.ndim(loads), np.ndim(link_loads))


@needs_numba
def test_numba_thread_split_boundaries():
    from rnea_cli import jit

    rr, robot = robots()[0]
    edge = 2 * jit.MIN_PER_THREAD
    for N in (edge - 1, edge, edge + 1, 3 * edge + 1):
        q, qd, qdd = states(rr, N, 5)
        ref = rnea_reference(robot, q, qd, qdd)
        for threads in (1, 2):
            got = jit.rnea_numba(robot, q, qd, qdd, robot.gravity, None, None, threads=threads)
            assert rel_err(got, ref) <= RTOL, (N, threads)


@needs_numba
def test_numba_trig_beyond_the_inline_range():
    """Angles past the inline sin/cos range fall back to libm; right at and around every quadrant too."""
    from rnea_cli import jit

    rr, robot = robots()[0]
    quadrants = np.arange(-8, 9) * (np.pi / 4)
    q = np.concatenate([quadrants, quadrants + 1e-9, [jit.TRIG_LIMIT * 0.999, jit.TRIG_LIMIT * 1.001, -3e7, 1e12]])
    q = np.resize(q, (len(q), rr.n))
    qd = np.ones_like(q)
    ref = rnea_reference(robot, q, qd, qd)
    assert rel_err(rnea_cli.rnea(robot, q, qd, qd, engine="numba"), ref) <= RTOL


# --- dispatch ------------------------------------------------------------------------------------

def test_single_state_shapes_and_every_path_agree():
    rr, robot = robots()[1]
    q, qd, qdd = states(rr, 1)
    ref = rnea_reference(robot, q[0], qd[0], qdd[0])
    assert ref.shape == (rr.n,)
    for path in PATHS + ["reference", "auto"]:
        got = rnea_cli.rnea(robot, q[0], qd[0], qdd[0], engine=path)
        assert got.shape == (rr.n,)
        assert rel_err(got, ref) <= RTOL, path
        got = rnea_cli.rnea(robot, q, qd, qdd, engine=path)
        assert got.shape == (1, rr.n)


def test_engine_choice(monkeypatch):
    _, robot = robots()[0]
    monkeypatch.delenv("RNEA_ENGINE", raising=False)
    for path in ("numpy", "reference"):
        assert engine.engine_for(robot, 10, path) == path
    monkeypatch.setenv("RNEA_ENGINE", "reference")
    assert engine.engine_for(robot, 10) == "reference"
    assert engine.engine_for(robot, 10, "numpy") == "numpy"  # the keyword wins
    monkeypatch.setenv("RNEA_ENGINE", "bogus")
    with pytest.raises(ValueError, match="unknown engine 'bogus'"):
        rnea_cli.rnea(robot, np.zeros(robot.n))
    monkeypatch.delenv("RNEA_ENGINE")

    monkeypatch.setattr(engine, "_numba_found", False)
    assert engine.engine_for(robot, 10**7) == "numpy"
    with pytest.raises(ImportError, match="fast"):
        engine.engine_for(robot, 10, "numba")
    monkeypatch.setattr(engine, "_numba_found", True)
    assert engine.engine_for(robot, engine.NUMBA_MIN_BATCH) == "numba"


@needs_numba
def test_small_batches_use_numba_only_where_a_kernel_is_loaded(monkeypatch):
    """A loaded kernel serves small batches of its robot; a new robot (or layout of loads) never
    costs a compilation for a small batch, even once numba is imported."""
    monkeypatch.delenv("RNEA_ENGINE", raising=False)
    rr, robot = robots()[2]
    q, qd, qdd = states(rr, 3)
    rnea_cli.rnea(robot, q, qd, qdd, engine="numba")  # loads (or compiles) its kernel
    assert engine.engine_for(robot, 1) == "numba"
    fresh = random_robot(np.random.default_rng(4242), 3, "standard", ["revolute"] * 3).robot()
    assert engine.engine_for(fresh, 1) == "numpy"
    assert engine.engine_for(fresh, engine.NUMBA_MIN_BATCH) == "numba"
    shared = np.ones((rr.n, 6))
    assert engine.engine_for(robot, 1, None, shared, shared) == "numpy"  # a layout of loads not loaded yet


def test_unsupported_joint_kind_falls_back_to_reference():
    """A joint moving about another axis is not unrolled: auto takes the reference, numpy refuses."""
    rr, robot = robots()[0]
    tilted = JointKind("about-x", (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), "rad", "N·m", "theta", "torque")
    joints = (dataclasses.replace(robot.joints[0], kind=tilted),) + robot.joints[1:]
    odd = dataclasses.replace(robot, joints=joints)
    assert engine.engine_for(odd, 10**6) == "reference"
    q, qd, qdd = states(rr, 3)
    assert rel_err(rnea_cli.rnea(odd, q, qd, qdd), rnea_reference(odd, q, qd, qdd)) == 0
    with pytest.raises(ValueError, match="about-x"):
        rnea_cli.rnea(odd, q, qd, qdd, engine="numpy")


def test_all_zero_loads_are_no_loads():
    rr, robot = robots()[2]
    q, qd, qdd = states(rr, 12)
    zeros = np.zeros((12, rr.n, 6))
    ref = rnea_reference(robot, q, qd, qdd)
    for path in PATHS:
        assert rel_err(rnea_cli.rnea(robot, q, qd, qdd, loads=zeros, link_loads=zeros[0], engine=path), ref) <= RTOL


def test_bad_shapes_are_rejected_by_every_path():
    _, robot = robots()[0]
    for path in PATHS + ["reference"]:
        with pytest.raises(ValueError, match="q must have shape"):
            rnea_cli.rnea(robot, np.zeros(robot.n + 1), engine=path)
        with pytest.raises(ValueError, match="loads must have shape"):
            rnea_cli.rnea(robot, np.zeros(robot.n), loads=np.zeros((robot.n, 5)), engine=path)


def test_import_does_not_load_numba():
    code = (
        "import sys, numpy as np, rnea_cli\n"
        "r = rnea_cli.load_robot('robots/rrr.yaml')\n"
        "rnea_cli.rnea(r, np.zeros((100, 3)))\n"
        "assert 'numba' not in sys.modules, 'numba imported for a small batch'\n"
    )
    root = __file__.rsplit("/tests/", 1)[0]
    subprocess.run([sys.executable, "-W", "ignore", "-c", code], check=True, cwd=root)
