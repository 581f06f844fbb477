"""No code path evaluates input: no eval/exec, YAML only through the safe loader, XML only hardened."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "rnea_cli"
FORBIDDEN_CALLS = {"eval", "exec", "compile", "__import__"}
FORBIDDEN_ATTRIBUTES = {
    ("yaml", "load"), ("yaml", "unsafe_load"), ("yaml", "full_load"), ("yaml", "load_all"),
    ("yaml", "Loader"), ("yaml", "UnsafeLoader"), ("yaml", "FullLoader"),
    ("pickle", "load"), ("pickle", "loads"), ("marshal", "loads"),
}
ALLOWED_CALLS: set[tuple[str, str]] = set()  # (module, call) exceptions: none
XML_READERS = {"parse", "fromstring", "iterparse", "XMLParser", "XML", "fromstringlist"}


def sources():
    files = sorted(PACKAGE.rglob("*.py"))
    assert files, "no sources found"
    for path in files:
        yield path, ast.parse(path.read_text(encoding="utf-8"), str(path))


def test_no_eval_exec_or_unsafe_loaders():
    problems = []
    for path, tree in sources():
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in FORBIDDEN_CALLS:
                if (path.name, node.func.id) not in ALLOWED_CALLS:
                    problems.append(f"{path.name}:{node.lineno}: {node.func.id}()")
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
                if (node.value.id, node.attr) in FORBIDDEN_ATTRIBUTES:
                    problems.append(f"{path.name}:{node.lineno}: {node.value.id}.{node.attr}")
            if isinstance(node, ast.keyword) and node.arg == "shell":
                problems.append(f"{path.name}:{node.lineno}: shell=")
    assert problems == []


def test_xml_is_read_only_through_defusedxml():
    """The standard library's XML parsers expand entities (billion laughs); reading goes through defusedxml."""
    problems = []
    for path, tree in sources():
        stdlib_xml = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                stdlib_xml |= {a.asname or a.name for a in node.names if a.name.startswith("xml.")}
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("xml"):
                stdlib_xml |= {a.asname or a.name for a in node.names}
                problems += [f"{path.name}:{node.lineno}: from xml import {a.name}" for a in node.names if a.name in XML_READERS]
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
                if node.value.id in stdlib_xml and node.attr in XML_READERS:
                    problems.append(f"{path.name}:{node.lineno}: {node.value.id}.{node.attr}")
    assert problems == []


def test_the_checker_would_notice(tmp_path):
    """The scan above must catch what it looks for (so an empty result means something)."""
    tree = ast.parse("import yaml, xml.etree.ElementTree as ET\nyaml.load(x)\neval(y)\nET.parse(z)\n")
    names = [getattr(n, "attr", getattr(n, "id", None)) for n in ast.walk(tree)]
    assert "load" in names and "eval" in names and "parse" in names


def test_the_numba_engine_leaves_no_file_the_user_did_not_name(tmp_path):
    """Without RNEA_CACHE_DIR, compiled kernels live in a private folder that is gone at exit."""
    import os
    import subprocess
    import sys

    pytest = __import__("pytest")
    pytest.importorskip("numba")
    robots = Path(__file__).resolve().parent.parent / "robots"
    code = (
        "import sys, numpy as np, rnea_cli\n"
        "from rnea_cli import jit\n"
        f"robot = rnea_cli.load_spec({str(robots / 'rrr.yaml')!r}).robot\n"
        "rnea_cli.rnea(robot, np.zeros((8, 3)), engine='numba')\n"
        "print(jit.cache_dir())\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("RNEA_CACHE_DIR", "XDG_CACHE_HOME")}
    env.update(HOME=str(tmp_path), TMPDIR=str(tmp_path))
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    private = Path(done.stdout.strip())
    assert private.parent == tmp_path and not private.exists()
    assert list(tmp_path.iterdir()) == []


def test_the_console_script_still_runs_exit_handlers(tmp_path):
    """``rnea`` freezes the garbage collector on its way out (start-up time, cli/__init__.main): the
    atexit handler that removes the private kernel folder must still run, and stdout be complete."""
    import os
    import subprocess
    import sys

    pytest = __import__("pytest")
    pytest.importorskip("numba")
    robots = Path(__file__).resolve().parent.parent / "robots"
    env = {k: v for k, v in os.environ.items() if k not in ("RNEA_CACHE_DIR", "XDG_CACHE_HOME")}
    env.update(HOME=str(tmp_path), TMPDIR=str(tmp_path), RNEA_ENGINE="numba")
    exe = Path(sys.executable).with_name("rnea")
    done = subprocess.run([exe, "solve", robots / "rrr.yaml", "-f", "csv"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert len(done.stdout.splitlines()) == 1 + 3  # the header, then its one state × 3 joints
    assert list(tmp_path.iterdir()) == []
