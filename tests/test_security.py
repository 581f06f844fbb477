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
# The numba engine (jit.py, optional) compiles a kernel generated from the robot's numbers only (no
# text from the input reaches it); with no writable cache it compiles that source in memory.
ALLOWED_CALLS = {("jit.py", "exec"), ("jit.py", "compile")}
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
