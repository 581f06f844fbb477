"""Fuzzing the spec loader: whatever the input, a valid Spec or a SpecError with a location.

Any other exception (KeyError, TypeError, RecursionError, a numpy warning turned error...) is a bug.
Three generators: arbitrary YAML-shaped data, arbitrary text, and mutations of the real robots in
robots/ (deleted keys, swapped types, strings for numbers, huge/tiny/NaN/inf values, wrong lengths,
deep nesting), which reach far deeper into the validation than random documents do.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from rnea_cli import Spec, SpecError, parse_spec
from rnea_cli.cli import app

ROBOTS = sorted((Path(__file__).resolve().parent.parent / "robots").glob("*.yaml"))
BASES = [yaml.safe_load(p.read_text(encoding="utf-8")) for p in ROBOTS]
FILE = "fuzz.yaml"

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([1e308, -1e308, 5e-324, 1e-300, 0.0, -0.0, 1e20, "1e400", "pi/0", "90 deg", "2*pi/9"]),
    st.text(max_size=12),
    st.sampled_from(["revolute", "prismatic", "standard", "modified", "base", "link", "j1", "yes", "~"]),
)
documents = st.recursive(
    scalars,
    lambda children: st.one_of(
        st.lists(children, max_size=6),
        st.dictionaries(
            st.sampled_from(
                ["name", "convention", "joints", "states", "q", "qd", "qdd", "mass", "com", "inertia", "type",
                 "a", "alpha", "d", "theta", "gravity", "loads", "link", "force", "expect", "tolerance", "x"]
            ),
            children,
            max_size=6,
        ),
    ),
    max_leaves=40,
)


def check_outcome(text: str) -> None:
    try:
        result = parse_spec(text, FILE)
    except SpecError as error:
        message = str(error)
        assert message.startswith(FILE), message
        assert "\n" not in message, message
        assert error.location.file == FILE
        return
    assert isinstance(result, Spec)
    for state in result.states:
        for vector in (state.q, state.qd, state.qdd):
            assert all(math.isfinite(x) for x in vector)


@given(documents)
def test_random_documents(data):
    check_outcome(yaml.safe_dump(data, allow_unicode=True))


@given(st.text(max_size=300))
def test_random_text(text):
    check_outcome(text)


# --- mutations of the real robots --------------------------------------------------------------------

def paths(node, prefix=()):
    """Every path to a value inside a document."""
    yield prefix
    if isinstance(node, dict):
        for key, value in node.items():
            yield from paths(value, prefix + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from paths(value, prefix + (i,))


def parent_of(doc, path):
    node = doc
    for part in path[:-1]:
        node = node[part]
    return node


def nested(depth: int) -> list:
    node: list = [1]
    for _ in range(depth):
        node = [node]
    return node


REPLACEMENTS = st.one_of(
    scalars,
    st.lists(scalars, max_size=5),
    st.dictionaries(st.text(max_size=5), scalars, max_size=3),
    st.builds(nested, st.integers(1, 80)),  # deep nesting (a fresh object each time)
    st.builds(lambda n: [0.1] * n, st.integers(0, 9)),  # wrong lengths
)


@st.composite
def mutated_robots(draw):
    doc = copy.deepcopy(draw(st.sampled_from(BASES)))
    for _ in range(draw(st.integers(1, 3))):
        candidates = [p for p in paths(doc) if p]
        if not candidates:
            break
        path = draw(st.sampled_from(candidates))
        parent = parent_of(doc, path)
        action = draw(st.sampled_from(["delete", "replace", "rename"]))
        if action == "delete":
            del parent[path[-1]]
        elif action == "replace":
            parent[path[-1]] = draw(REPLACEMENTS)
        elif isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=8))] = parent.pop(path[-1])
    return doc


@given(mutated_robots())
def test_mutated_robots(doc):
    check_outcome(yaml.safe_dump(doc, allow_unicode=True, sort_keys=False))


# --- through the command line: exit code 2 and one line, never a traceback -----------------------------

runner = CliRunner()


@settings(max_examples=max(50, settings().max_examples // 10))  # a process-like run each: slower
@given(mutated_robots())
def test_mutated_robots_on_the_command_line(tmp_path_factory, doc):
    path = tmp_path_factory.mktemp("fuzz") / "robot.yaml"
    path.write_text(yaml.safe_dump(doc, allow_unicode=True, sort_keys=False), encoding="utf-8")
    result = runner.invoke(app, ["solve", str(path), "--format", "json"])
    assert result.exit_code in (0, 2), result.output
    if result.exception is not None:
        assert isinstance(result.exception, SystemExit), repr(result.exception)
    if result.exit_code == 2:
        errors = [line for line in result.stderr.splitlines() if ": warning: " not in line]
        assert len(errors) == 1 and errors[0].startswith(str(path)), result.stderr
        assert result.stdout == ""
