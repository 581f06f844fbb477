"""Inverse dynamics for many states: rnea_cli against Pinocchio and the Robotics Toolbox, side by side.

    python bench/bench_rnea.py            # full run (make bench): N = 1 … 1 000 000, plot, memory
    python bench/bench_rnea.py --quick    # smoke run (make bench-quick): small N, seconds

Every contender runs in this process, on the same seeded random states. Before anything is timed,
each contender's torques are checked against rnea_cli's and against the textbook reference engine
(to 1e-9 relative); a disagreement stops the run with exit code 1. Then each contender is timed
``repeats`` times per N (each sample long enough to be above the timer's noise) and the table
reports µs per state (min / median / max over the samples) and the ratio of medians peer / ours.

Contenders:
  rnea_cli (2 cores)   rnea_cli.rnea on the (N, n) arrays, the path it picks by itself (after one
                       large batch has loaded numba, as in any process that does large batches)
  rnea_cli (1 core)    the same with RNEA_THREADS=1
  rnea_cli numpy       engine="numpy": what runs without the optional numba (its default: 1 thread)
  rnea_cli reference   the textbook recursion, engine.rnea_reference (N ≤ 10 000 only: it is slow)
  Pinocchio loop       pinocchio.rnea once per state in a Python loop
  RTB rne (matrix)     Robotics Toolbox for Python's DHRobot.rne on the (N, n) matrix (compiled frne)

Peers come from the ``bench`` extra; a missing one is reported as unavailable, not an error.
Quick mode uses neither the Robotics Toolbox nor matplotlib.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import rnea_cli  # noqa: E402
from rnea_cli import engine as rnea_engine  # noqa: E402
from rnea_cli.engine import rnea_reference  # noqa: E402

import peers  # noqa: E402

AGREE = 1e-9
FULL_SIZES = [1, 100, 10_000, 100_000, 1_000_000]
QUICK_SIZES = [1, 100, 2_000]
FULL_ROBOTS = ["puma560", "rrr", "panda"]
QUICK_ROBOTS = ["puma560", "rrr"]
MIN_SAMPLE_SECONDS = 0.02  # a sample repeats the call until it has run this long (small N)


@dataclass
class Row:
    robot: str
    n: int
    N: int
    contender: str
    path: str
    samples_us: list[float] = field(default_factory=list)  # µs per state, one per repeat
    note: str = ""

    @property
    def available(self) -> bool:
        return bool(self.samples_us)

    def stat(self, what: str) -> float:
        return float(getattr(np, what)(self.samples_us)) if self.samples_us else float("nan")


def states(n: int, N: int, seed: int = 2024):
    rng = np.random.default_rng([seed, n, N])
    return rng.uniform(-np.pi, np.pi, (N, n)), rng.normal(0, 1.5, (N, n)), rng.normal(0, 2.0, (N, n))


def rel_err(ours, ref) -> float:
    return float(np.max(np.abs(ours - ref) / np.maximum(1.0, np.abs(ref)), initial=0.0))


def time_per_state(fn, N: int, repeats: int) -> list[float]:
    """µs per state, one sample per repeat; small N are looped inside a sample."""
    fn()
    start = time.perf_counter()
    fn()
    once = max(time.perf_counter() - start, 1e-7)
    inner = max(1, int(MIN_SAMPLE_SECONDS / once)) if once < MIN_SAMPLE_SECONDS else 1
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(inner):
            fn()
        samples.append((time.perf_counter() - start) / inner / N * 1e6)
    return samples


class Threads:
    """RNEA_THREADS for the duration of a block (rnea_cli reads it on every call)."""

    def __init__(self, count: int | None):
        self.count = count

    def __enter__(self):
        self.saved = os.environ.get("RNEA_THREADS")
        if self.count is not None:
            os.environ["RNEA_THREADS"] = str(self.count)

    def __exit__(self, *exc):
        if self.saved is None:
            os.environ.pop("RNEA_THREADS", None)
        else:
            os.environ["RNEA_THREADS"] = self.saved


_warmed: set[str] = set()
first_calls: dict[str, float | None] = {}


def bench_robot(name: str, sizes: list[int], repeats: int, quick: bool, console) -> list[Row]:
    path = ROOT / "robots" / f"{name}.yaml"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the Puma's published inertias warn; that is expected
        robot = rnea_cli.load_robot(path)
    raw = peers.read_raw(path)
    n = robot.n
    pin_peer, pin_note = peers.build_pinocchio(raw)
    if quick:
        rtb_peer, rtb_note = None, "skipped in --quick mode"
    else:
        rtb_peer, rtb_note = peers.build_rtb(raw)

    load_seconds = None
    if rnea_engine.numba_available() and name not in _warmed:
        # One large batch first, as a user's first large call would: imports numba and loads (or,
        # the first time on a machine, compiles) this robot's kernel. Timed, and reported.
        q, qd, qdd = states(n, rnea_engine.NUMBA_MIN_BATCH)
        start = time.perf_counter()
        rnea_cli.rnea(robot, q, qd, qdd)
        load_seconds = time.perf_counter() - start
        _warmed.add(name)
        if console:
            console.print(f"  {name}: first call with N = {rnea_engine.NUMBA_MIN_BATCH:,} took {load_seconds:.2f} s "
                          f"(path {rnea_engine.engine_for(robot, rnea_engine.NUMBA_MIN_BATCH)}: import, load or compile)")
    first_calls[name] = load_seconds

    rows: list[Row] = []
    for N in sizes:
        q, qd, qdd = states(n, N)
        path_auto = rnea_engine.engine_for(robot, N)
        contenders = [
            ("rnea_cli (2 cores)", 2, lambda: rnea_cli.rnea(robot, q, qd, qdd)),
            ("rnea_cli (1 core)", 1, lambda: rnea_cli.rnea(robot, q, qd, qdd)),
            ("rnea_cli numpy", None, lambda: rnea_cli.rnea(robot, q, qd, qdd, engine="numpy")),
        ]
        if N <= 10_000:
            contenders.append(("rnea_cli reference", None, lambda: rnea_reference(robot, q, qd, qdd)))
        ours = rnea_cli.rnea(robot, q, qd, qdd)
        check = slice(0, min(N, 2_000))
        err = rel_err(ours[check], rnea_reference(robot, q[check], qd[check], qdd[check]))
        if err > AGREE:
            raise SystemExit(f"{name} N={N}: rnea_cli.rnea disagrees with the reference engine ({err:.2e})")

        for label, threads, fn in contenders:
            with Threads(threads):
                paths = {"rnea_cli (2 cores)": path_auto, "rnea_cli (1 core)": path_auto,
                         "rnea_cli numpy": "numpy", "rnea_cli reference": "reference"}
                got = fn()
                err = rel_err(got, ours)
                if err > AGREE:
                    raise SystemExit(f"{name} N={N}: {label} disagrees with rnea_cli.rnea ({err:.2e})")
                rows.append(Row(name, n, N, label, paths[label], time_per_state(fn, N, repeats)))
        for label, peer, note, call in (
            ("Pinocchio loop", pin_peer, pin_note, peers.pinocchio_loop),
            ("RTB rne (matrix)", rtb_peer, rtb_note, peers.rtb_matrix),
        ):
            if peer is None:
                rows.append(Row(name, n, N, label, "unavailable", note=note))
                continue
            fn = (lambda peer=peer, call=call: call(peer, q, qd, qdd))
            got = fn()
            err = rel_err(got, ours)
            if err > AGREE:
                raise SystemExit(f"{name} N={N}: {label} disagrees with rnea_cli.rnea ({err:.2e})")
            reps = repeats if N < 1_000_000 else max(3, repeats // 2)
            rows.append(Row(name, n, N, label, "peer", time_per_state(fn, N, reps), note=note))
        if console:
            console.print(f"  {name}: N = {N:>9,} done (auto path: {path_auto}; all contenders agree to {AGREE:g})")
    return rows


# --- peak memory ---------------------------------------------------------------------------------

MEMORY_SCRIPT = """
import sys, warnings, json
import numpy as np

def peak_mb():  # VmHWM: this process's peak resident set (ru_maxrss would include the forking parent's)
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024

warnings.simplefilter("ignore")
import rnea_cli
robot = rnea_cli.load_robot(sys.argv[1])
N, engine = int(sys.argv[2]), sys.argv[3]
rng = np.random.default_rng(1)
q, qd, qdd = (rng.normal(size=(N, robot.n)) for _ in range(3))
rnea_cli.rnea(robot, q[:10], qd[:10], qdd[:10], engine=engine)  # load/compile outside the measurement
before = peak_mb()
tau = rnea_cli.rnea(robot, q, qd, qdd, engine=engine)
after = peak_mb()
print(json.dumps({"peak_mb": after, "before_mb": before, "inputs_mb": 3 * q.nbytes / 2**20,
                  "output_mb": tau.nbytes / 2**20}))
"""


def peak_memory(robot: str, N: int, engine: str) -> dict:
    out = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT, str(ROOT / "robots" / f"{robot}.yaml"), str(N), engine],
                         capture_output=True, text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout.strip().splitlines()[-1])


# --- reporting ------------------------------------------------------------------------------------

def machine() -> dict:
    cpu = platform.processor() or ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    from importlib.metadata import PackageNotFoundError, version

    versions = {"python": platform.python_version(), "numpy": np.__version__}
    for dist, label in (("numba", "numba"), ("pin", "pinocchio"), ("roboticstoolbox-python", "roboticstoolbox-python")):
        try:  # from the installed metadata: importing them would cost seconds (bench_startup.py calls this too)
            versions[label] = version(dist)
        except PackageNotFoundError:
            versions[label] = "not installed"
    mem = ""
    try:
        kb = int(next(l for l in Path("/proc/meminfo").read_text().splitlines() if l.startswith("MemTotal")).split()[1])
        mem = f"{kb / 2**20:.0f} GiB"
    except (OSError, StopIteration, ValueError):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "memory": mem, "os": platform.platform(), "versions": versions,
            "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE", "")}


OURS = "rnea_cli (2 cores)"


def ratio(rows: list[Row], row: Row) -> str:
    ours = next(r for r in rows if r.robot == row.robot and r.N == row.N and r.contender == OURS)
    if row.contender == OURS or not row.available:
        return ""
    return f"{row.stat('median') / ours.stat('median'):.1f}×"


def render_table(rows: list[Row], console) -> None:
    from rich.table import Table

    table = Table(title="Inverse dynamics, µs per state (lower is better); ratio = contender / rnea_cli.rnea (2 cores)")
    for col, justify in (("robot", "left"), ("N", "right"), ("contender", "left"), ("path", "left"), ("min", "right"),
                         ("median", "right"), ("max", "right"), ("ratio", "right")):
        table.add_column(col, justify=justify)
    last = None
    for row in rows:
        if last is not None and (row.robot, row.N) != last:
            table.add_section()
        last = (row.robot, row.N)
        if row.available:
            cells = [f"{row.stat(s):.3f}" for s in ("min", "median", "max")]
        else:
            cells = ["—", "—", "—"]
        table.add_row(f"{row.robot} ({row.n})", f"{row.N:,}", row.contender, row.path if row.available else row.note,
                      *cells, ratio(rows, row))
    console.print(table)


SUMMARY = [("rnea_cli (2 cores)", "ours, 2 cores"), ("rnea_cli (1 core)", "ours, 1 core"),
           ("rnea_cli numpy", "ours, numpy path"), ("Pinocchio loop", "Pinocchio loop"),
           ("RTB rne (matrix)", "RTB rne (matrix)")]


def summary_markdown(rows: list[Row]) -> str:
    """One line per robot and N: the medians side by side, and peer / ours (2 cores) ratios."""
    head = "| robot | N | path | " + " | ".join(label for _, label in SUMMARY)
    head += " | Pinocchio / ours | RTB / ours | Pinocchio / ours, 1 core | RTB / ours, 1 core |"
    lines = [head, "|---|---:|---|" + "---:|" * (len(SUMMARY) + 4)]
    keys = list(dict.fromkeys((r.robot, r.N) for r in rows))
    for robot, N in keys:
        sel = {r.contender: r for r in rows if (r.robot, r.N) == (robot, N)}
        cells = []
        for contender, _ in SUMMARY:
            r = sel.get(contender)
            cells.append(f"{r.stat('median'):.3f}" if r and r.available else "—")

        def over(peer, ours):
            a, b = sel.get(peer), sel.get(ours)
            return f"{a.stat('median') / b.stat('median'):.1f}×" if a and b and a.available and b.available else "—"

        ratios = [over("Pinocchio loop", OURS), over("RTB rne (matrix)", OURS),
                  over("Pinocchio loop", "rnea_cli (1 core)"), over("RTB rne (matrix)", "rnea_cli (1 core)")]
        n = sel[OURS].n
        lines.append(f"| {robot} ({n}) | {N:,} | {sel[OURS].path} | " + " | ".join(cells + ratios) + " |")
    return "\n".join(lines) + "\n"


def markdown(rows: list[Row], info: dict, memory: list[dict]) -> str:
    lines = ["µs per state, medians; ratios are medians of the same run.", "", summary_markdown(rows),
             "All samples: min / median / max over the repeats.", "",
             "| robot | N | contender | path | µs/state min | median | max | contender / ours |",
             "|---|---:|---|---|---:|---:|---:|---:|"]
    for row in rows:
        if row.available:
            stats = " | ".join(f"{row.stat(s):.3f}" for s in ("min", "median", "max"))
        else:
            stats = "— | — | —"
        path = row.path if row.available else f"unavailable: {row.note}"
        lines.append(f"| {row.robot} ({row.n}) | {row.N:,} | {row.contender} | {path} | {stats} | {ratio(rows, row)} |")
    text = "\n".join(lines) + "\n"
    if memory:
        text += "\n| peak memory, N = 1 000 000 | path | process peak | before the call | inputs | output |\n"
        text += "|---|---|---:|---:|---:|---:|\n"
        for m in memory:
            text += (f"| {m['robot']} | {m['engine']} | {m['peak_mb']:.0f} MB | {m['before_mb']:.0f} MB "
                     f"| {m['inputs_mb']:.0f} MB | {m['output_mb']:.0f} MB |\n")
    return text


def plot(rows: list[Row], path: Path, info: dict) -> str | None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        return f"matplotlib not importable ({exc}); no plot"
    robots = list(dict.fromkeys(r.robot for r in rows))
    fig, axes = plt.subplots(1, len(robots), figsize=(5.2 * len(robots), 4.4), squeeze=False, sharey=True)
    styles = {OURS: ("C0", "o", "-"), "rnea_cli (1 core)": ("C0", "o", "--"), "rnea_cli numpy": ("C2", "s", "-"),
              "rnea_cli reference": ("C7", "x", ":"), "Pinocchio loop": ("C3", "^", "-"),
              "RTB rne (matrix)": ("C1", "v", "-")}
    for ax, name in zip(axes[0], robots):
        for contender, (color, marker, line) in styles.items():
            sel = [r for r in rows if r.robot == name and r.contender == contender and r.available]
            if sel:
                ax.plot([r.N for r in sel], [r.stat("median") for r in sel], line, color=color, marker=marker, label=contender)
        n = next(r.n for r in rows if r.robot == name)
        ax.set(xscale="log", yscale="log", xlabel="N (states per call)", title=f"{name} ({n} joints)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].set_ylabel("µs per state (median)")
    axes[0][-1].legend(fontsize=8)
    fig.suptitle(f"RNEA inverse dynamics: {info['cpu']}, {info['cores']} cores", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small N, few repeats, no Robotics Toolbox, no plot")
    parser.add_argument("--robots", nargs="+", help=f"robots/<name>.yaml (default {' '.join(FULL_ROBOTS)})")
    parser.add_argument("--sizes", nargs="+", type=int, help="numbers of states (default 1 100 10000 100000 1000000)")
    parser.add_argument("--repeats", type=int, help="timed samples per contender and N (default 7; quick: 3)")
    parser.add_argument("--out", type=Path, default=HERE / "results", help="folder for results.json, results.md, the plot")
    parser.add_argument("--no-memory", action="store_true", help="skip the peak-memory runs at N = 1 000 000")
    args = parser.parse_args(argv)

    from rich.console import Console

    console = Console()
    if not console.is_terminal:
        console = Console(width=150)
    sizes = args.sizes or (QUICK_SIZES if args.quick else FULL_SIZES)
    robots = args.robots or (QUICK_ROBOTS if args.quick else FULL_ROBOTS)
    repeats = args.repeats or (3 if args.quick else 7)
    info = machine()
    console.print(f"machine: {info['cpu']}, {info['cores']} cores, {info['memory']}; "
                  + ", ".join(f"{k} {v}" for k, v in info["versions"].items()))
    console.print(f"rnea_cli engine: numba {'available' if rnea_engine.numba_available() else 'not installed'}; "
                  f"auto picks numba from N = {rnea_engine.NUMBA_MIN_BATCH:,} on (or once it is loaded), else numpy")

    started = time.perf_counter()
    rows: list[Row] = []
    for name in robots:
        rows += bench_robot(name, sizes, repeats, args.quick, console)

    memory = []
    if not args.quick and not args.no_memory:
        for eng in (["numba"] if rnea_engine.numba_available() else []) + ["numpy"]:
            m = peak_memory("puma560", 1_000_000, eng)
            memory.append({"robot": "puma560", "engine": eng, **m})
            console.print(f"peak memory, puma560, N = 1,000,000, {eng} path: {m['peak_mb']:.0f} MB process peak "
                          f"({m['before_mb']:.0f} MB before the call: interpreter, libraries, inputs)")

    render_table(rows, console)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "results.json").write_text(json.dumps(
        {"machine": info, "quick": args.quick, "first_call_seconds": first_calls, "rows": [asdict(r) | {"median": r.stat("median")} for r in rows],
         "memory": memory}, indent=1))
    (args.out / "results.md").write_text(markdown(rows, info, memory))
    if not args.quick:
        problem = plot(rows, args.out / "rnea_bench.png", info)
        console.print(problem or f"plot: {args.out / 'rnea_bench.png'}")
    console.print(f"results: {args.out / 'results.md'}, {args.out / 'results.json'} "
                  f"({time.perf_counter() - started:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
