"""Explicit joint frames (``convention: frames``): the rotation algebra, the schema, and equivalence with DH.

The same robot written as DH rows and as explicit frames must give the same torques; a joint whose
axis is not z must equal the same joint written with its frame turned so that the axis is z.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml

from rnea_cli import SpecError, parse_spec, rnea
from rnea_cli.frames import align_z, frames_data, frames_yaml, rpy_from_matrix, rpy_matrix, unit_axis
from rnea_cli.urdf import convert
from robotgen import random_robot


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# --- rotations ----------------------------------------------------------------------------------

def test_rpy_is_urdf_fixed_axis_roll_pitch_yaw():
    rng = np.random.default_rng(0)
    for r, p, y in rng.uniform(-math.pi, math.pi, (200, 3)):
        assert np.allclose(rpy_matrix(r, p, y), rz(y) @ ry(p) @ rx(r), rtol=0, atol=1e-15)
    assert np.array_equal(rpy_matrix(0.0, 0.0, 0.0), np.eye(3))


def test_rpy_round_trip_also_at_and_near_gimbal_lock():
    rng = np.random.default_rng(1)
    worst = 0.0
    for k in range(3000):
        r, p, y = rng.uniform(-math.pi, math.pi, 3)
        if k % 2:
            p = math.copysign(math.pi / 2, p) + rng.choice([0.0, 1e-15, -1e-12, 1e-9, -1e-7, 1e-4])
        R = rpy_matrix(r, p, y)
        roll, pitch, yaw = rpy_from_matrix(R)
        assert -math.pi / 2 <= pitch <= math.pi / 2
        worst = max(worst, float(np.abs(rpy_matrix(roll, pitch, yaw) - R).max()))
    assert worst < 2e-15


def test_align_z_turns_z_onto_the_axis_exactly_for_the_coordinate_axes():
    for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]):
        A = align_z(axis)
        assert np.array_equal(A @ [0, 0, 1], np.array(axis, float))
        assert np.array_equal(A @ A.T, np.eye(3))
    assert np.array_equal(align_z([0, 0, 1]), np.eye(3))
    rng = np.random.default_rng(2)
    for axis in [*rng.normal(size=(200, 3)), [1e-9, 0, -1], [0, 1e-9, 1], [1e-300, 0, -1]]:
        a = np.array(unit_axis(axis))
        A = align_z(a)
        assert np.allclose(A @ [0, 0, 1], a, rtol=0, atol=1e-15)
        assert np.allclose(A.T @ A, np.eye(3), rtol=0, atol=1e-15)
        assert np.linalg.det(A) == pytest.approx(1.0, abs=1e-15)


def test_unit_axis():
    assert unit_axis([0, 0, 1]) == [0.0, 0.0, 1.0]
    assert unit_axis([3, 0, -4]) == [0.6, 0.0, -0.8]
    assert unit_axis([1e300, 1e300, 0]) == pytest.approx([math.sqrt(0.5), math.sqrt(0.5), 0.0])
    for bad in ([0, 0, 0], [1e-13, 0, 0], [math.nan, 0, 1]):
        with pytest.raises(ValueError, match="zero length"):
            unit_axis(bad)


# --- the schema ---------------------------------------------------------------------------------

FRAMES = textwrap.dedent(
    """\
    name: two links
    convention: frames
    joints:
      - name: shoulder
        type: revolute
        origin: {xyz: [0, 0, 0.333], rpy: [0, 0, 0]}
        axis: [0, 0, 1]
        mass: 4
        com: [0.01, 0.02, -0.1]
        inertia: [0.3, 0.3, 0.01, 0.001, 0.002, 0.003]
      - name: elbow
        type: prismatic
        origin: {xyz: [0.1, 0, 0.2], rpy: [pi/2, 0, 30 deg]}
        axis: [0, 3, 4]
        mass: 1
        com: [0.1, 0, 0]
        inertia: [0.01, 0.02, 0.02]
    states:
      - name: s
        q: [0.3, 0.1]
        qd: [0.5, -0.2]
        qdd: [1, 2]
    """
)


def edit(old: str, new: str) -> str:
    assert old in FRAMES
    return FRAMES.replace(old, new, 1)


def test_frames_spec_loads_with_axis_normalised_and_defaults():
    spec = parse_spec(FRAMES, "frames.yaml")
    robot = spec.robot
    assert robot.convention == "frames" and robot.dh == ()
    assert robot.joint_names == ("shoulder", "elbow")
    # axis +z: the numbers pass through untouched.
    assert np.array_equal(robot.joints[0].rotation, np.eye(3))
    assert robot.joints[0].translation.tolist() == [0.0, 0.0, 0.333]
    assert robot.joints[0].com.tolist() == [0.01, 0.02, -0.1]
    # origin and axis default to no offset and +z.
    minimal = parse_spec(
        "convention: frames\njoints:\n  - {name: j, type: revolute, mass: 1, com: [0, 0, 0], inertia: [1, 1, 1]}\n", "m.yaml"
    ).robot
    assert np.array_equal(minimal.joints[0].rotation, np.eye(3)) and not minimal.joints[0].translation.any()


FRAME_ERRORS = {
    "DH key in a frames spec": (
        edit("    axis: [0, 0, 1]\n", "    axis: [0, 0, 1]\n    alpha: 90 deg\n"),
        "8:5: joints[0].alpha: 'alpha' is a DH key (conventions standard and modified: a, alpha, d, theta); with "
        "convention 'frames' a joint is placed by origin and axis (allowed: name, type, origin, axis, mass, com, "
        "inertia, drive, accept)",
    ),
    "frames key in a DH spec": (
        "convention: modified\njoints:\n  - name: j1\n    type: revolute\n    d: 0.3\n    axis: [0, 0, 1]\n"
        "    mass: 1\n    com: [0, 0, 0]\n    inertia: [1, 1, 1]\n",
        "6:5: joints[0].axis: 'axis' is an explicit-frame key (convention frames: origin, axis); with convention "
        "'modified' a joint is placed by its DH row a, alpha, d, theta (allowed: name, type, a, alpha, d, theta, "
        "mass, com, inertia, drive, accept)",
    ),
    "zero axis": (
        edit("axis: [0, 3, 4]", "axis: [0, 0, 0]"),
        "14:11: joints[1].axis: has zero length; expected a direction in the joint frame, e.g. [0, 0, 1]",
    ),
    "short axis": (edit("axis: [0, 3, 4]", "axis: [0, 1]"), "14:11: joints[1].axis: must have 3 values; got 2"),
    "unknown origin key": (
        edit("rpy: [0, 0, 0]", "rpz: [0, 0, 0]"),
        "6:34: joints[0].origin.rpz: unknown key 'rpz' (did you mean 'rpy'? allowed: xyz, rpy)",
    ),
    "origin not a record": (
        edit("origin: {xyz: [0, 0, 0.333], rpy: [0, 0, 0]}", "origin: [0, 0, 0.333]"),
        "6:13: joints[0].origin: must be a mapping of keys to values; got [0, 0, 0.333]",
    ),
    "bad rpy expression": (
        edit("rpy: [pi/2, 0, 30 deg]", "rpy: [pi/2, 0, yaw]"),
        "13:49: joints[1].origin.rpy[2]: bad expression 'yaw': unknown name 'yaw' (only 'pi' and the suffix 'deg') "
        "(allowed: a number, or an expression of numbers, pi, + - * / ( ) with an optional 'deg' suffix)",
    ),
}


@pytest.mark.parametrize("text, expected", FRAME_ERRORS.values(), ids=FRAME_ERRORS.keys())
def test_bad_frames_spec_gives_one_exact_line(text, expected):
    with pytest.raises(SpecError) as caught:
        parse_spec(text, "bad.yaml")
    assert str(caught.value) == f"bad.yaml:{expected}"


def test_a_tilted_axis_equals_the_same_joint_turned_onto_z():
    """axis a in frame J is the z axis of J·A: write that frame out by hand and compare torques."""
    turned = textwrap.dedent(
        """\
        convention: frames
        joints:
          - name: j1
            type: revolute
            origin: {xyz: [0.1, -0.2, 0.3], rpy: [0.2, -0.4, 0.7]}
            axis: %s
            mass: 3
            com: %s
            inertia: %s
          - name: j2
            type: prismatic
            origin: {xyz: [0.4, 0.1, 0], rpy: %s}
            axis: [0, 0, 1]
            mass: 1.5
            com: [0.05, 0.1, -0.2]
            inertia: [0.02, 0.03, 0.04, 0.001, -0.002, 0.003]
        """
    )
    rng = np.random.default_rng(3)
    axis = np.array(unit_axis(rng.normal(size=3)))
    com = np.array([0.1, 0.2, -0.05])
    inertia = np.array([[0.05, 0.002, -0.001], [0.002, 0.04, 0.003], [-0.001, 0.003, 0.03]])
    tilted = turned % (axis.tolist(), com.tolist(), inertia.tolist(), [0.3, 0.0, -0.2])
    # The same robot with joint 1's frame turned by A (A e_z = axis): origin rpy·A, mass properties in
    # the turned frame, and joint 2's origin seen from the turned frame.
    A = align_z(axis)
    R1 = rpy_matrix(0.2, -0.4, 0.7) @ A
    R2 = A.T @ rpy_matrix(0.3, 0.0, -0.2)
    p2 = A.T @ np.array([0.4, 0.1, 0.0])
    by_hand = textwrap.dedent(
        f"""\
        convention: frames
        joints:
          - name: j1
            type: revolute
            origin: {{xyz: [0.1, -0.2, 0.3], rpy: {list(rpy_from_matrix(R1))}}}
            mass: 3
            com: {(A.T @ com).tolist()}
            inertia: {(A.T @ inertia @ A).tolist()}
          - name: j2
            type: prismatic
            origin: {{xyz: {p2.tolist()}, rpy: {list(rpy_from_matrix(R2))}}}
            mass: 1.5
            com: [0.05, 0.1, -0.2]
            inertia: [0.02, 0.03, 0.04, 0.001, -0.002, 0.003]
        """
    )
    a, b = parse_spec(tilted, "tilted.yaml").robot, parse_spec(by_hand, "by_hand.yaml").robot
    q, qd, qdd = rng.normal(size=(3, 20, 2))
    assert np.allclose(rnea(a, q, qd, qdd), rnea(b, q, qd, qdd), rtol=1e-12, atol=1e-12)


# --- DH robots as explicit frames ---------------------------------------------------------------

@pytest.mark.parametrize("seed", range(20))
def test_dh_robot_converted_to_frames_gives_the_same_torques(seed):
    rng = np.random.default_rng(1000 + seed)
    rr = random_robot(rng)
    spec = parse_spec(rr.spec_text(), "random.yaml")
    converted = parse_spec(frames_yaml(frames_data(spec)), "converted.yaml")
    assert converted.robot.convention == "frames" and converted.robot.joint_names == spec.robot.joint_names
    q, qd, qdd = rr.states(rng, 10)
    for gravity in (None, 0):
        ours, theirs = rnea(spec.robot, q, qd, qdd, gravity=gravity), rnea(converted.robot, q, qd, qdd, gravity=gravity)
        assert np.allclose(theirs, ours, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(ours).max()))


def test_converting_a_dh_spec_keeps_its_states_and_turns_link_loads(tmp_path):
    text = textwrap.dedent(
        """\
        name: loaded arm
        source: a test
        convention: standard
        joints:
          - {name: j1, type: revolute, a: 0.5, alpha: 90 deg, d: 0.1, mass: 2, com: [-0.2, 0, 0.05], inertia: [0.1, 0.2, 0.3]}
          - {name: j2, type: prismatic, a: 0.3, theta: pi/5, mass: 1, com: [0.1, 0.02, 0], inertia: [0.01, 0.02, 0.03, 0.001, 0, 0]}
        states:
          - name: loaded
            q: [0.4, 0.2]
            qd: [0.3, -0.1]
            qdd: [1, 0.5]
            loads:
              - {link: j2, force: [1, -2, 3], moment: [0.1, 0.2, -0.3], frame: link}
              - {link: j1, force: [0, 0, -5]}
            expect:
              gravity: [1, 2]
        """
    )
    path = tmp_path / "arm.yaml"
    path.write_text(text, encoding="utf-8")
    converted, spec = convert(path)
    again = parse_spec(converted, "frames.yaml")
    data = yaml.safe_load(converted)
    assert data["name"] == "loaded arm" and data["convention"] == "frames"
    assert data["source"] == f"a test; as explicit frames from {path} (standard DH)"
    assert list(data["joints"][0]) == ["name", "type", "origin", "axis", "mass", "com", "inertia"]
    assert data["states"][0]["expect"] == {"gravity": [1, 2]}
    from rnea_cli import solve_states

    before, after = solve_states(spec.robot, spec.states)[0], solve_states(again.robot, again.states)[0]
    assert np.allclose(after.gravity, before.gravity, rtol=1e-12, atol=1e-12)
    assert np.allclose(after.no_gravity, before.no_gravity, rtol=1e-12, atol=1e-12)


def test_a_frames_spec_converts_to_itself(tmp_path):
    path = tmp_path / "frames.yaml"
    path.write_text(FRAMES, encoding="utf-8")
    text, spec = convert(path)
    again = parse_spec(text, "again.yaml")
    q, qd, qdd = np.random.default_rng(4).normal(size=(3, 5, 2))
    assert np.array_equal(rnea(again.robot, q, qd, qdd), rnea(spec.robot, q, qd, qdd))


def test_converting_keeps_what_a_joint_accepts(tmp_path):
    """robots/puma560.yaml accepts two published links' triangle-inequality; the converted spec too."""
    robots = Path(__file__).resolve().parent.parent / "robots"
    text, spec = convert(robots / "puma560.yaml")
    accepted = [j.get("accept") for j in yaml.safe_load(text)["joints"]]
    assert accepted == [["triangle-inequality"], None, ["triangle-inequality"], None, None, None]
    assert spec.warnings == () and parse_spec(text, "puma.yaml", strict=True).warnings == ()
