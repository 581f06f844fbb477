"""Bad specs: each gets one exact FILE:LINE:COL message naming the field, the problem and what is allowed."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from rnea_cli import SpecError, load_spec, parse_spec

GOOD = textwrap.dedent(
    """\
    name: one link
    convention: standard
    joints:
      - name: j1
        type: revolute
        a: 1
        mass: 2
        com: [0, 0, 0]
        inertia: [1, 1, 1]
    states:
      - name: s
        q: [0.1]
    """
)


def edit(old: str, new: str) -> str:
    assert old in GOOD
    return GOOD.replace(old, new, 1)


ALLOWED_EXPR = "a number, or an expression of numbers, pi, + - * / ( ) with an optional 'deg' suffix"

CASES = {
    "yaml syntax": ("name: [x\nconvention: standard\n", "2:11: YAML syntax: expected ',' or ']', but got ':'"),
    "tab": ("name: x\n\tconvention: standard\n", "2:1: YAML syntax: found character '\\t' that cannot start any token"),
    "control character": ("name: x\nsource: a\x1fb\n", "2:10: YAML: character #x001f is not allowed in YAML text"),  # found by fuzzing
    "odd key": (GOOD + '"a\\rb": 1\n', "13:1: ['a\\rb']: unknown key 'a\\rb' (allowed: schema, name, source, convention, gravity, joints, states, tolerance, waypoints)"),  # found by fuzzing: a CR in a key
    "empty file": ("", "1:1: the file is empty (expected a robot spec mapping)"),
    "not a mapping": ("- 1\n", "1:1: a robot spec must be a mapping of keys to values; got [1]"),
    "missing mass": (edit("    mass: 2\n", ""), "4:5: joints[0].mass: missing required key 'mass'"),
    "missing convention": (edit("convention: standard\n", ""), "1:1: convention: missing required key 'convention'"),
    "unknown key": (
        edit("    mass: 2\n", "    mas: 2\n"),
        "7:5: joints[0].mas: unknown key 'mas' (did you mean 'mass'? allowed: name, type, a, alpha, d, theta, "
        "mass, com, inertia, drive, accept)",
    ),
    "unknown top key": (
        GOOD + "gravty: [0, 0, -9.81]\n",
        "13:1: gravty: unknown key 'gravty' (did you mean 'gravity'? allowed: schema, name, source, convention, "
        "gravity, joints, states, tolerance, waypoints)",
    ),
    "duplicate key": (edit("    mass: 2\n", "    mass: 2\n    mass: 3\n"), "8:5: joints[0].mass: duplicate key 'mass' (first given at line 7)"),
    "unknown joint type": (
        edit("revolute", "revolut"),
        "5:11: joints[0].type: got 'revolut' (did you mean 'revolute'? allowed: 'revolute' or 'prismatic')",
    ),
    "unknown convention": (edit("convention: standard", "convention: craig"), "2:13: convention: got 'craig' (allowed: 'standard' or 'modified' or 'frames')"),
    "boolean mass": (edit("mass: 2", "mass: yes"), f"7:11: joints[0].mass: expected {ALLOWED_EXPR}; got True"),
    "nan mass": (edit("mass: 2", "mass: .nan"), "7:11: joints[0].mass: must be a finite number; got nan"),
    "inf length": (edit("a: 1", "a: -.inf"), "6:8: joints[0].a: must be a finite number; got -inf"),
    "negative mass": (edit("mass: 2", "mass: -2"), "7:11: joints[0].mass: must be >= 0; got -2.0"),
    "bad expression": (
        edit("a: 1", "a: pi*/2"),
        f"6:8: joints[0].a: bad expression 'pi*/2': unexpected '/' (allowed: {ALLOWED_EXPR})",
    ),
    "unknown name in expression": (
        edit("q: [0.1]", "q: [abc]"),
        f"12:9: states[0].q[0]: bad expression 'abc': unknown name 'abc' (only 'pi' and the suffix 'deg') (allowed: {ALLOWED_EXPR})",
    ),
    "python in expression": (
        edit("q: [0.1]", "q: [\"__import__('os')\"]"),
        f"12:9: states[0].q[0]: bad expression \"__import__('os')\": unexpected character \"'\" (allowed: {ALLOWED_EXPR})",
    ),
    "division by zero": (edit("a: 1", "a: 1/0"), f"6:8: joints[0].a: bad expression '1/0': division by zero (allowed: {ALLOWED_EXPR})"),
    "short com": (edit("com: [0, 0, 0]", "com: [0, 0]"), "8:10: joints[0].com: must have 3 values; got 2"),
    "gravity scalar": (edit("convention: standard\n", "convention: standard\ngravity: 9.81\n"), "3:10: gravity: must be a list; got 9.81"),
    "wrong state length": (edit("q: [0.1]", "q: [0.1, 0.2]"), "12:8: states[0].q: has 2 values; the robot has 1 joints (j1)"),
    "wrong qd length": (edit("q: [0.1]", "q: [0.1]\n    qd: []"), "13:9: states[0].qd: has 0 values; the robot has 1 joints (j1)"),
    "indefinite inertia": (
        edit("inertia: [1, 1, 1]", "inertia: [1, -1, 1]"),
        "9:14: joints[0].inertia: inertia is not positive semi-definite (principal moments (-1, 1, 1)); "
        "expected a symmetric positive semi-definite tensor about the CoM",
    ),
    "asymmetric inertia": (
        edit("inertia: [1, 1, 1]", "inertia: [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]"),
        "9:14: joints[0].inertia: inertia matrix is not symmetric; expected a symmetric positive semi-definite "
        "tensor about the CoM",
    ),
    "inertia of 4": (
        edit("inertia: [1, 1, 1]", "inertia: [1, 1, 1, 0]"),
        "9:14: joints[0].inertia: expected [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3×3 matrix of "
        "numbers, kg·m²; got [1, 1, 1, 0]",
    ),
    "numeric state name": (edit('name: s', 'name: 4.1'), '11:11: states[0].name: must be text; got 4.1 (quote it in YAML: "4.1")'),
    "duplicate joint name": (
        edit("states:", "  - {name: j1, type: revolute, mass: 1, com: [0, 0, 0], inertia: [1, 1, 1]}\nstates:"),
        "10:12: joints[1].name: duplicate name 'j1' (also joints[0])",
    ),
    "load on unknown link": (
        edit("q: [0.1]", "q: [0.1]\n    loads:\n      - link: j2\n        force: [0, 0, 1]"),
        "14:15: states[0].loads[0].link: no joint named 'j2' (allowed: j1)",
    ),
    "no joints": ("convention: standard\njoints: []\n", "2:9: joints: must not be empty (at least 1 entry)"),
}


@pytest.mark.parametrize("text, expected", CASES.values(), ids=CASES.keys())
def test_bad_spec_gives_one_exact_line(text, expected):
    with pytest.raises(SpecError) as caught:
        parse_spec(text, "bad.yaml")
    message = str(caught.value)
    assert message == f"bad.yaml:{expected}"
    assert "\n" not in message


def test_alias_bomb_is_refused_quickly():
    lines = ['a: &a ["x","x","x","x","x","x","x","x","x"]']
    for prev, name in zip("abcdefgh", "bcdefghi"):
        lines.append(f"{name}: &{name} [" + ",".join([f"*{prev}"] * 9) + "]")
    with pytest.raises(SpecError, match="has more than 200000 values, counting what aliases repeat"):
        parse_spec("\n".join(lines), "bomb.yaml")


def test_deep_nesting_is_an_error_not_a_recursion_error():
    with pytest.raises(SpecError, match="nested too deeply|nested deeper"):
        parse_spec("a: " + "[" * 5000 + "]" * 5000, "deep.yaml")


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(SpecError) as caught:
        load_spec(tmp_path / "nope.yaml")
    assert str(caught.value) == f"{tmp_path / 'nope.yaml'}: no such file"
    with pytest.raises(SpecError, match="is a directory"):
        load_spec(tmp_path)


def test_triangle_inequality_is_a_warning_by_default_and_an_error_when_strict():
    planar = edit("inertia: [1, 1, 1]", "inertia: [0, 0, 0.4]")
    spec = parse_spec(planar, "planar.yaml")
    assert [str(w) for w in spec.warnings] == [
        "planar.yaml:9:14: joints[0].inertia: warning: principal moments (0, 0, 0.4) violate the triangle "
        "inequality I1 + I2 >= I3 (no real body has them; fine for a planar textbook link: "
        "'accept: [triangle-inequality]' on the joint says so)"
    ]
    with pytest.raises(SpecError, match=r"^planar.yaml:9:14: joints\[0\].inertia: .*rejected under --strict$"):
        parse_spec(planar, "planar.yaml", strict=True)
    assert parse_spec(GOOD, "good.yaml").warnings == ()


def test_a_joint_accepts_the_triangle_warning_for_itself_only():
    two = edit("inertia: [1, 1, 1]", "inertia: [0, 0, 0.4]")
    accepted = two.replace("inertia: [0, 0, 0.4]", "inertia: [0, 0, 0.4]\n    accept: [triangle-inequality]")
    spec = parse_spec(accepted, "planar.yaml", strict=True)  # accepted: not a warning, so not an error either
    assert spec.warnings == ()
    assert np.array_equal(spec.robot.joints[0].inertia, parse_spec(two, "planar.yaml").robot.joints[0].inertia)
    with pytest.raises(SpecError) as caught:
        parse_spec(accepted.replace("[triangle-inequality]", "[triangle-inequalty]"), "planar.yaml")
    assert str(caught.value) == (
        "planar.yaml:10:14: joints[0].accept[0]: got 'triangle-inequalty' (did you mean 'triangle-inequality'? "
        "allowed: 'triangle-inequality')"
    )


def test_expressions_and_defaults():
    text = edit("a: 1", "a: 2*pi/9\n    alpha: 90 deg\n    d: -(1 + 2) / 4\n    theta: 1.5e-3").replace(
        "q: [0.1]", "q: [pi/18]"
    )
    spec = parse_spec(text, "expr.yaml")
    row = spec.robot.dh[0]
    assert (row.a, row.alpha, row.d, row.theta) == (2 * np.pi / 9, np.pi / 2, -0.75, 1.5e-3)
    state = spec.states[0]
    assert state.q.tolist() == [np.pi / 18] and state.qd.tolist() == [0.0] and state.qdd.tolist() == [0.0]
    assert spec.robot.gravity.tolist() == [0.0, 0.0, -9.81]


def test_inertia_forms_agree():
    # Corke's 6-vector order is [Ixx, Iyy, Izz, Ixy, Iyz, Ixz].
    six = parse_spec(edit("inertia: [1, 1, 1]", "inertia: [1, 2, 3, 0.1, 0.2, 0.3]"), "a.yaml").robot
    matrix = parse_spec(
        edit("inertia: [1, 1, 1]", "inertia: [[1, 0.1, 0.3], [0.1, 2, 0.2], [0.3, 0.2, 3]]"), "b.yaml"
    ).robot
    assert np.array_equal(six.joints[0].inertia, matrix.joints[0].inertia)


def test_model_is_immutable():
    robot = parse_spec(GOOD, "good.yaml").robot
    with pytest.raises(ValueError):
        robot.joints[0].com[0] = 1.0
    with pytest.raises(AttributeError):
        robot.joints[0].mass = 3.0  # type: ignore[misc]


def test_waypoints_are_read_and_checked():
    text = GOOD + "waypoints:\n  - {t: 0, q: [0]}\n  - {t: 1.5, q: [pi/2]}\n"
    spec = parse_spec(text, "wp.yaml")
    assert [(w.t, w.q.tolist()) for w in spec.waypoints] == [(0.0, [0.0]), (1.5, [np.pi / 2])]
    with pytest.raises(SpecError) as caught:
        parse_spec(text + "  - {t: 1.5, q: [0]}\n", "wp.yaml")
    assert str(caught.value) == "wp.yaml:16:9: waypoints[2].t: times must increase; 1.5 follows 1.5"
    with pytest.raises(SpecError, match=r"^wp.yaml:14:15: waypoints\[0\].q: has 2 values; the robot has 1 joints"):
        parse_spec(GOOD + "waypoints:\n  - {t: 0, q: [0, 1]}\n  - {t: 1, q: [0]}\n", "wp.yaml")
    assert parse_spec(GOOD, "good.yaml").waypoints == ()


def test_limits_are_refused_with_the_limit_named(tmp_path):
    import resource
    import time

    lines = ['a: &a ["x","x","x","x","x","x","x","x","x"]']
    for prev, name in zip("abcdefgh", "bcdefghi"):
        lines.append(f"{name}: &{name} [" + ",".join([f"*{prev}"] * 9) + "]")
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    with pytest.raises(SpecError, match="more than 200000 values"):
        parse_spec("\n".join(lines), "bomb.yaml")  # 9**9 = 387 million values if expanded
    assert time.perf_counter() - start < 1.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 200_000  # kB: bounded memory

    big = tmp_path / "big.yaml"
    big.write_text(GOOD + "#" * (10 * 1024 * 1024) + "\n")
    with pytest.raises(SpecError) as caught:
        load_spec(big)
    assert str(caught.value) == f"{big}: file is {big.stat().st_size} bytes; a spec may be at most 10485760 bytes"

    joint = "  - {name: jNAME, type: revolute, mass: 1, com: [0, 0, 0], inertia: [1, 1, 1]}\n"
    many = "convention: standard\njoints:\n" + "".join(joint.replace("NAME", str(i)) for i in range(201))
    with pytest.raises(SpecError, match=r"^many.yaml:3:3: joints: too many entries: 201 \(at most 200\)$"):
        parse_spec(many, "many.yaml")
    states = GOOD.split("states:")[0] + "states:\n" + "  - {q: [0]}\n" * 10_001
    with pytest.raises(SpecError, match=r"states: too many entries: 10001 \(at most 10000\)$"):
        parse_spec(states, "states.yaml")
