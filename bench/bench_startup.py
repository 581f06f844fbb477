"""Start-up cost of the command line, process start to exit, against issue #5's yardstick.

    python bench/bench_startup.py           # make bench: 41 interleaved rounds
    python bench/bench_startup.py --quick   # make bench-quick: 2 rounds as the environment is, checks that it all runs

The yardstick is ``python -c "import numpy, yaml, rich, typer"``: what any command built on these
libraries pays before doing anything. Each round runs every command once, in turn, so that the
machine's drift (other load, CPU frequency) falls on all of them alike; the table gives the
median, min and max wall time over the rounds and the ratio of medians to the yardstick.

Byte code: an installed package has its modules compiled to byte code (pip does it at install
time). This checkout is an editable install and the machine may set PYTHONDONTWRITEBYTECODE=1,
which would make every run compile ``rnea_cli`` from source again (~25 ms). So the timed commands
run with a private PYTHONPYCACHEPREFIX (a temporary folder), warmed by untimed rounds, for
the yardstick and for rnea alike: both measured as installed. ``--as-is`` times them with the
environment unchanged instead, and so does ``--quick`` (a fresh private cache would first compile
numpy and the rest from source, which takes seconds).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

YARDSTICK = "python -c 'import numpy, yaml, rich, typer'"
TARGET = 1.5  # issue #5: rnea solve robots/rrr.yaml at most 1.5× the yardstick


def commands(rnea: list[str]) -> dict[str, list[str]]:
    return {
        YARDSTICK: [sys.executable, "-c", "import numpy, yaml, rich, typer"],
        "rnea solve robots/rrr.yaml": rnea + ["solve", "robots/rrr.yaml"],
        "rnea solve robots/rrr.yaml -f csv": rnea + ["solve", "robots/rrr.yaml", "-f", "csv"],
        "rnea check robots/rrr.yaml": rnea + ["check", "robots/rrr.yaml"],
        "rnea solve robots/puma560.yaml": rnea + ["solve", "robots/puma560.yaml"],
        "rnea --help": rnea + ["--help"],
    }


def rnea_command() -> list[str]:
    """The console script installed beside this interpreter (what a user runs), else the same entry point."""
    script = Path(sys.executable).with_name("rnea")
    if script.exists():
        return [sys.executable, str(script)]
    return [sys.executable, "-c", "from rnea_cli.cli import main; main()"]


def run_once(argv: list[str], env: dict[str, str]) -> float:
    started = time.perf_counter()
    done = subprocess.run(argv, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - started
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} exited with {done.returncode}: {done.stderr.decode()[-500:]}")
    return elapsed


def measure(cmds: dict[str, list[str]], rounds: int, env: dict[str, str], warmup: int) -> dict[str, list[float]]:
    for _ in range(warmup):
        for argv in cmds.values():
            run_once(argv, env)
    samples: dict[str, list[float]] = {name: [] for name in cmds}
    for _ in range(rounds):
        for name, argv in cmds.items():
            samples[name].append(run_once(argv, env))
    return samples


def summarise(samples: dict[str, list[float]]) -> list[dict]:
    base = statistics.median(samples[YARDSTICK])
    return [
        {"command": name, "median_ms": 1e3 * statistics.median(xs), "min_ms": 1e3 * min(xs),
         "max_ms": 1e3 * max(xs), "ratio": statistics.median(xs) / base}
        for name, xs in samples.items()
    ]


def markdown(rows: list[dict], info: dict, rounds: int, mode: str) -> str:
    lines = [
        "# Start-up: process start to exit",
        "",
        f"{info['cpu']}, {info['cores']} cores, {info['memory']}; Python {info['versions']['python']}, "
        f"numpy {info['versions']['numpy']}, typer {info['typer']}, rich {info['rich']}; "
        f"{rounds} interleaved rounds; byte code {mode}.",
        "",
        "| command | median ms | min ms | max ms | ratio to the yardstick (medians) |",
        "|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(f"| `{r['command']}` | {r['median_ms']:.0f} | {r['min_ms']:.0f} | {r['max_ms']:.0f} | {r['ratio']:.2f}× |")
    lines += ["", f"Target (issue #5): `rnea solve robots/rrr.yaml` at most {TARGET}× the yardstick.", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="2 rounds as the environment is: a smoke run that every command runs (rough figures)")
    parser.add_argument("--rounds", type=int, help="timed rounds (default 41; quick: 2)")
    parser.add_argument("--as-is", action="store_true", help="the environment unchanged (no private byte-code cache)")
    parser.add_argument("--out", type=Path, default=HERE / "results", help="folder for startup.md and startup.json")
    args = parser.parse_args(argv)

    from bench_rnea import machine
    from rich.console import Console
    from rich.table import Table

    rounds = args.rounds or (2 if args.quick else 41)
    env = dict(os.environ)
    cache = None
    as_is = args.as_is or args.quick  # a private cache would first compile numpy & co. from source: seconds
    if not as_is:
        cache = tempfile.mkdtemp(prefix="rnea-bench-pyc-")
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = cache
    try:
        samples = measure(commands(rnea_command()), rounds, env, warmup=0 if as_is else 2)
    finally:
        if cache:
            shutil.rmtree(cache, ignore_errors=True)
    rows = summarise(samples)
    mode = "as this environment has it" if as_is else "compiled (a private cache, as an installed package)"

    console = Console()
    table = Table(title=f"start-up, {rounds} interleaved rounds, byte code {mode}")
    for column in ("command", "median ms", "min ms", "max ms", "ratio"):
        table.add_column(column, justify="left" if column == "command" else "right")
    for r in rows:
        table.add_row(r["command"], f"{r['median_ms']:.0f}", f"{r['min_ms']:.0f}", f"{r['max_ms']:.0f}", f"{r['ratio']:.2f}×")
    console.print(table)

    from importlib.metadata import version

    info = machine() | {"typer": version("typer"), "rich": version("rich")}
    args.out.mkdir(parents=True, exist_ok=True)
    stem = "startup-as-is" if as_is else "startup"
    (args.out / f"{stem}.json").write_text(json.dumps({"machine": info, "rounds": rounds, "mode": mode, "rows": rows}, indent=1))
    (args.out / f"{stem}.md").write_text(markdown(rows, info, rounds, mode))
    solve = next(r for r in rows if r["command"] == "rnea solve robots/rrr.yaml")
    verdict = "within" if solve["ratio"] <= TARGET else "OVER"
    console.print(f"rnea solve robots/rrr.yaml: {solve['ratio']:.2f}× the yardstick ({verdict} the {TARGET}× target); "
                  f"results: {args.out / (stem + '.md')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
