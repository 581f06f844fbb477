"""Start-up: a command imports what it uses and nothing else (issue #5; timings are in bench/bench_startup.py).

Not timed: each test runs the console script's entry point in a fresh interpreter and lists the
modules it loaded. A module on these lists costs milliseconds on every run of the command.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

_RUN = """
import sys
sys.argv = ["rnea", *sys.argv[1:]]
from rnea_cli.cli import main
try:
    main()
except SystemExit:
    pass
print("\\n".join(sorted(sys.modules)), file=sys.stderr)
"""

# Heavy or unrelated to solving a spec's states and drawing their table.
NOT_FOR_SOLVE = [
    "pydantic",  # typer 0.29 parses options through it (~110 ms): pyproject pins typer < 0.29
    "numba", "rnea_cli.jit",  # only for batches of NUMBA_MIN_BATCH states or more
    "rnea_cli.urdf", "defusedxml", "xml.etree.ElementTree",  # only for .urdf files
    "rnea_cli.atomic", "secrets",  # only when a file is written (--csv)
    "rnea_cli.output", "csv", "json",  # only for -f csv / -f json / --csv
    "concurrent.futures",  # only for batches split across threads
    "rnea_cli.stream", "rnea_cli.states_csv", "rnea_cli.dynamics",
    "rnea_cli.cli.batch", "rnea_cli.cli.check", "rnea_cli.cli.convert",  # other commands
]


def loaded(*args: str) -> set[str]:
    done = subprocess.run([sys.executable, "-c", _RUN, *args], cwd=ROOT, capture_output=True, text=True, check=True)
    return set(done.stderr.split())


def test_solve_table_imports_only_what_it_uses():
    modules = loaded("solve", "robots/rrr.yaml")
    assert {"rnea_cli.spec", "rnea_cli.engine", "rnea_cli.cli.render", "rich.table"} <= modules  # it did run
    assert sorted(m for m in NOT_FOR_SOLVE if m in modules) == []


def test_solve_csv_does_not_draw():
    modules = loaded("solve", "robots/rrr.yaml", "-f", "csv")
    assert "rnea_cli.output" in modules
    assert sorted(m for m in ("rich.console", "rich.table", "rnea_cli.cli.render", "json", "rnea_cli.atomic") if m in modules) == []


@pytest.mark.parametrize("command, module", [("check", "rnea_cli.cli.check"), ("convert", "rnea_cli.cli.convert"),
                                             ("terms", "rnea_cli.cli.dynamics"), ("traj", "rnea_cli.cli.batch")])
def test_each_command_loads_its_own_module_only(command, module):
    modules = loaded(command, "--help")
    others = {"rnea_cli.cli.check", "rnea_cli.cli.convert", "rnea_cli.cli.dynamics", "rnea_cli.cli.batch", "rnea_cli.cli.solve"} - {module}
    assert module in modules
    assert sorted(others & modules) == []
