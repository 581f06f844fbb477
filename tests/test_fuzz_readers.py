"""Fuzzing the other readers: the states CSV of `rnea batch`, the golden CSV of `rnea check`, URDF.

The property is the same as for specs: a valid result, or a SpecError that names the file and a
place in it — any other exception is a bug. Inputs are random text and mutations of valid files.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rnea_cli import SpecError, load_spec
from rnea_cli.golden import parse_golden
from rnea_cli.stream import batch_file
from rnea_cli.urdf import parse_urdf

HERE = Path(__file__).resolve().parent
ROBOT = load_spec(HERE.parent / "robots" / "rrr.yaml").robot
URDFS = {p.name: p.read_text(encoding="utf-8") for p in sorted((HERE / "data").glob("*.urdf"))}

CELLS = st.one_of(
    st.sampled_from(["0", "1.5", "-2e-3", "nan", "inf", "-inf", "", " ", "abc", "1e400", "0x10", "1_000", '"', "1,2"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.text(max_size=6),
)
HEADERS = st.lists(
    st.sampled_from(["t", "q1", "q2", "q3", "qd1", "qd2", "qd3", "qdd1", "q_j1", "q_j2", "q_j3", "label", "q4", "tau1", ""]),
    min_size=1, max_size=8,
)


def _mutate(text: str, data) -> str:
    """Insert, delete or replace a few characters of a valid document."""
    for _ in range(data.draw(st.integers(1, 4))):
        if not text:
            break
        at = data.draw(st.integers(0, len(text) - 1))
        action = data.draw(st.sampled_from(["insert", "delete", "replace"]))
        piece = data.draw(st.sampled_from(list('<>/"=\n,-0.9 xa') + ["nan", "inf", "<joint", "</link>", "&amp;", "]]>"]))
        if action == "insert":
            text = text[:at] + piece + text[at:]
        elif action == "delete":
            text = text[:at] + text[at + 1:]
        else:
            text = text[:at] + piece + text[at + 1:]
    return text


def _expect_location(error: SpecError, name: str) -> None:
    message = str(error)
    assert message.startswith(name), message
    assert "\n" not in message, message


# --- states CSV ----------------------------------------------------------------------------------------

@st.composite
def states_tables(draw):
    header = draw(HEADERS)
    rows = draw(st.lists(st.lists(CELLS, min_size=len(header) - 1, max_size=len(header) + 1), max_size=6))
    lines = [",".join(header)] + [",".join(row) for row in rows]
    return "\n".join(lines) + draw(st.sampled_from(["\n", "", "\n\n"]))


@settings(max_examples=max(100, settings().max_examples // 3))  # each example writes and reads files
@given(states_tables())
def test_states_csv(tmp_path_factory, text):
    folder = tmp_path_factory.mktemp("states")
    source, target = folder / "states.csv", folder / "out.csv"
    source.write_text(text, encoding="utf-8")
    try:
        batch_file(ROBOT, source, target, chunk_rows=2)
    except SpecError as error:
        _expect_location(error, str(source))
        assert not target.exists()  # nothing half-written
        return
    out = target.read_text(encoding="utf-8").splitlines()
    assert out[0].endswith("tau1,tau2,tau3")
    for line in out[1:]:
        assert all(math.isfinite(float(x)) for x in line.split(",")[-3:])


# --- golden CSV ---------------------------------------------------------------------------------------

GOLDEN = "state,joint,type,unit,no_gravity,gravity\n4.1,j1,revolute,N·m,5.11,5.11\n4.1,j2,revolute,N·m,1.37,104.18\n"


@given(st.data())
def test_golden_csv(data):
    text = data.draw(st.one_of(st.text(max_size=200), st.just(GOLDEN).map(lambda t: t)))
    text = _mutate(text, data) if data.draw(st.booleans()) else text
    try:
        rows = parse_golden(text, "golden.csv")
    except SpecError as error:
        _expect_location(error, "golden.csv")
        return
    for row in rows:
        assert all(math.isfinite(v) for v in row.values.values())


# --- URDF -----------------------------------------------------------------------------------------------

@given(st.sampled_from(sorted(URDFS)), st.data())
def test_urdf(name, data):
    text = _mutate(URDFS[name], data)
    tip = data.draw(st.sampled_from([None, "tool", "link2", "finger_left", "nope"]))
    try:
        spec = parse_urdf(text, name, tip=tip)
    except SpecError as error:
        if error.location.file.startswith("--"):  # an option's value (--tip) is the problem
            return
        _expect_location(error, name)
        return
    robot = spec.robot
    assert robot.n >= 1
    q = np.zeros(robot.n)
    from rnea_cli import rnea

    assert np.all(np.isfinite(rnea(robot, q, q, q)))


@given(st.text(max_size=300))
def test_urdf_random_text(text):
    try:
        parse_urdf(text, "random.urdf")
    except SpecError as error:
        _expect_location(error, "random.urdf")
