"""`rnea batch` end to end on a long trajectory, against the I/O it cannot avoid, and its peak memory.

    python bench/bench_batch.py                 # 1 000 000 rows of the Puma 560 (6 joints), best of 3
    python bench/bench_batch.py --rows 100000   # a quicker look

The states CSV (t, q1..q6, qd1..qd6, qdd1..qdd6, full precision, ~370 MB for 1M rows) is generated
once with `rnea traj`'s library code. Then each contender runs in its own process, ``--repeats``
times, best wall time kept; its peak RSS comes from os.wait4 (this driver imports neither numpy
nor rnea_cli, since a child's figure also counts the parent's memory at the fork):

  copy          csv.reader over the input, every row written back with str.join: the text I/O
                floor (tokenising and writing), no number converted
  numeric I/O   the tool without the engine: the same reader converts the 18 state columns to
                floats and the same writer formats 6 float columns (q1..q6 standing in for
                torques) after the passthrough t: what any tool reading and writing these
                numbers as CSV in Python pays
  rnea batch    the installed console script, `rnea batch ROBOT STATES -o OUT` (+ --both --summary)

The ratios say what the tool adds on top of its I/O; "engine share" is the time spent in
engine.rnea within an in-process run (the rest is reading, converting, formatting, writing).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROBOT = ROOT / "robots" / "puma560.yaml"
RNEA = Path(sys.executable).with_name("rnea")

COPY = textwrap.dedent(
    """
    import csv, sys
    from itertools import islice
    with open(sys.argv[1], newline="") as f, open(sys.argv[2], "w", newline="") as out:
        reader = csv.reader(f)
        out.write(",".join(next(reader)) + "\\n")
        while True:
            rows = list(islice(reader, 40000))
            if not rows:
                break
            out.write("\\n".join(map(",".join, rows)))
            out.write("\\n")
    """
)
NUMERIC_IO = textwrap.dedent(
    """
    import io, sys, warnings
    warnings.simplefilter("ignore")
    from rnea_cli import load_robot
    from rnea_cli.stream import open_states
    from rnea_cli.states_csv import CsvTable
    robot = load_robot(sys.argv[3])
    with open_states(sys.argv[1], robot) as states, open(sys.argv[2], "wb") as binary:
        text = io.TextIOWrapper(binary, encoding="utf-8", errors="surrogateescape", newline="")
        table = CsvTable(text, list(states.names) + [f"tau{i}" for i in range(1, 7)])
        for chunk in states.chunks():
            table.write(chunk.passthrough + list(chunk.q.T))
        text.flush()
    """
)
IN_PROCESS = textwrap.dedent(
    """
    import json, sys, warnings
    warnings.simplefilter("ignore")
    from rnea_cli import load_robot
    from rnea_cli.stream import batch_file
    result = batch_file(load_robot(sys.argv[3]), sys.argv[1], sys.argv[2])
    print(json.dumps(result.seconds))
    """
)


GENERATE = textwrap.dedent(
    """
    import sys, warnings
    import numpy as np
    warnings.simplefilter("ignore")
    from rnea_cli import load_robot
    from rnea_cli.spec import Waypoint
    from rnea_cli.stream import write_table
    from rnea_cli.trajectory import TrajectoryStates, make_trajectory
    robot, rows = load_robot(sys.argv[2]), int(sys.argv[3])
    duration = (rows - 1) / 1000  # 1 kHz
    poses = [np.zeros(6), np.array([1.5, -0.8, 0.8, 1.0, 0.5, -1.0]), np.array([-1.0, 0.4, -0.6, -1.5, 1.0, 2.0]), np.zeros(6)]
    waypoints = [Waypoint(duration * k / 3, q) for k, q in enumerate(poses)]
    write_table(TrajectoryStates(make_trajectory(waypoints), 1000.0, robot), sys.argv[1])
    """
)


def measure(command: list[str]) -> tuple[float, float, str]:
    """(wall s, peak RSS MB, stdout) of one run in its own process."""
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - start
    out = process.stdout.read()
    process.stdout.close()
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        raise SystemExit(f"failed ({process.returncode}): {' '.join(map(str, command))}")
    return wall, usage.ru_maxrss / 1024, out


def best(command: list[str], repeats: int) -> tuple[float, float, str]:
    runs = [measure(command) for _ in range(repeats)]
    return min(r[0] for r in runs), max(r[1] for r in runs), runs[-1][2]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", type=int, default=1_000_000, help="rows of the trajectory (default 1 000 000)")
    parser.add_argument("--repeats", type=int, default=3, help="runs per contender, best wall time kept (default 3)")
    parser.add_argument("--workdir", type=Path, help="folder for the CSV files (default: a temporary folder)")
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(dir=args.workdir) as folder:
        folder = Path(folder)
        states, out = folder / "states.csv", folder / "out.csv"
        tick = time.perf_counter()
        subprocess.run([sys.executable, "-c", GENERATE, str(states), str(ROBOT), str(args.rows)], check=True)
        size = states.stat().st_size / 1e6
        print(f"{args.rows:,} rows × 6 joints, {size:.0f} MB CSV (generated in {time.perf_counter() - tick:.1f} s); "
              f"best of {args.repeats}, each run in its own process", flush=True)
        python = [sys.executable, "-c"]
        results = {}
        contenders = [
            ("copy", [*python, COPY, states, out]),
            ("numeric I/O", [*python, NUMERIC_IO, states, out, ROBOT]),
            ("rnea batch", [RNEA, "batch", ROBOT, states, "-o", out]),
            ("rnea batch --both --summary", [RNEA, "batch", ROBOT, states, "-o", out, "--both", "--summary"]),
        ]
        for name, command in contenders:
            wall, rss, _ = best([str(c) for c in command], args.repeats)
            results[name] = {"seconds": wall, "rows_per_second": args.rows / wall, "peak_rss_mb": rss}
            print(f"  {name:28s} {wall:7.2f} s  {args.rows / wall:>10,.0f} rows/s  peak RSS {rss:6.0f} MB", flush=True)
        _, _, seconds = measure([str(c) for c in [*python, IN_PROCESS, states, out, ROBOT]])
        stages = json.loads(seconds)
    tool = results["rnea batch"]["seconds"]
    summary = {
        "rows": args.rows,
        "csv_mb": size,
        "results": results,
        "ratio_vs_copy": tool / results["copy"]["seconds"],
        "ratio_vs_numeric_io": tool / results["numeric I/O"]["seconds"],
        "stages_in_process_s": stages,
        "engine_share": stages["engine"] / stages["total"],
    }
    print(f"rnea batch / copy: {summary['ratio_vs_copy']:.2f}×   rnea batch / numeric I/O: {summary['ratio_vs_numeric_io']:.2f}×")
    print("in-process stages: " + ", ".join(f"{k} {v:.2f} s" for k, v in stages.items())
          + f"  (engine {100 * summary['engine_share']:.1f}% of the run)")
    if args.json:
        args.json.write_text(json.dumps(summary, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
