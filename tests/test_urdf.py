"""URDF input: the peer cross-check against Pinocchio's own URDF loader, fixed-joint merging, trees and
``--tip``, ``rnea convert`` round trips, the CLI, and the exact one-line message of every class of bad URDF.

Pinocchio reads each URDF with its own parser (``buildModelFromUrdf``, which also merges fixed joints),
so agreement to 1e-9 relative checks our reading of origins, rpy, axes, inertial frames and the merge
independently. Off-chain joints of a tree are locked at q = 0 on both sides (``buildReducedModel``).
The real robots are the URDFs the ``example-robot-data`` package ships (a test extra, like Pinocchio:
missing, these tests fail rather than skip).
"""

from __future__ import annotations

import csv
import importlib.metadata
import io
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from typer.testing import CliRunner

from rnea_cli import SpecError, load_any, load_urdf, parse_spec, parse_urdf, rnea
from rnea_cli.cli import app
from rnea_cli.urdf import chain, convert, read_tree

DATA = Path(__file__).resolve().parent / "data"
RTOL = 1e-9  # |ours - pin| <= RTOL * max(1, |pin|)
STATES = 25


def example_robot_data() -> Path:
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.fail("the test extra needs example-robot-data (pip install -e '.[test]')")
    return Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))


ERD = {  # (path under example-robot-data's robots/, tip)
    "panda to the hand": ("panda_description/urdf/panda.urdf", "panda_hand"),
    "panda to link 5": ("panda_description/urdf/panda.urdf", "panda_link5"),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", None),
    "ur5 with gripper": ("ur_description/urdf/ur5_gripper.urdf", None),
    "kinova": ("kinova_description/robots/kinova.urdf", None),
    "double pendulum": ("double_pendulum_description/urdf/double_pendulum.urdf", None),
    "double pendulum, continuous": ("double_pendulum_description/urdf/double_pendulum_continuous.urdf", None),
    "double pendulum, simple": ("double_pendulum_description/urdf/double_pendulum_simple.urdf", None),
    "talos left arm": ("talos_data/robots/talos_left_arm.urdf", None),
}
OURS = {  # tests/data
    "arm3": ("arm3.urdf", None),
    "fixed tool": ("fixed_tool.urdf", None),
    "fixed tool, merged by hand": ("fixed_tool_merged.urdf", None),
    "gripper to the left finger": ("gripper.urdf", "left_finger"),
    "gripper to the camera": ("gripper.urdf", "camera"),
}


# --- Pinocchio, from the same file --------------------------------------------------------------

def pinocchio_model(path: Path, joint_names: tuple[str, ...]) -> pin.Model:
    """Pinocchio's model of the URDF, with every joint not on our chain locked at its neutral (q = 0)."""
    model = pin.buildModelFromUrdf(str(path))
    lock = [k for k in range(1, model.njoints) if model.names[k] not in joint_names]
    if lock:
        model = pin.buildReducedModel(model, lock, pin.neutral(model))
    assert tuple(model.names[k] for k in range(1, model.njoints)) == joint_names
    return model


def pinocchio_q(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """Joint angles as Pinocchio's configuration (a continuous joint is (cos q, sin q))."""
    config = pin.neutral(model)
    for k in range(1, model.njoints):
        joint = model.joints[k]
        if joint.nq == 2:
            config[joint.idx_q:joint.idx_q + 2] = np.cos(q[k - 1]), np.sin(q[k - 1])
        else:
            config[joint.idx_q] = q[k - 1]
    return config


def worst_against_pinocchio(path: Path, tip: str | None, seed: int) -> float:
    robot = load_urdf(path, tip=tip).robot
    model = pinocchio_model(path, robot.joint_names)
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (STATES, robot.n))
    qd, qdd = rng.normal(0, 1.5, (STATES, robot.n)), rng.normal(0, 2.0, (STATES, robot.n))
    ours = {"gravity": rnea(robot, q, qd, qdd), "none": rnea(robot, q, qd, qdd, gravity=0)}
    worst = 0.0
    for key, gravity in (("gravity", model.gravity.linear.copy()), ("none", np.zeros(3))):
        model.gravity.linear = gravity
        data = model.createData()
        for k in range(STATES):
            theirs = pin.rnea(model, data, pinocchio_q(model, q[k]), qd[k], qdd[k])
            worst = max(worst, float(np.max(np.abs(ours[key][k] - theirs) / np.maximum(1.0, np.abs(theirs)))))
    return worst


@pytest.mark.parametrize("name", ERD)
def test_real_robots_agree_with_pinocchio(name):
    file, tip = ERD[name]
    assert worst_against_pinocchio(example_robot_data() / file, tip, seed=7) <= RTOL


@pytest.mark.parametrize("name", OURS)
def test_test_robots_agree_with_pinocchio(name):
    file, tip = OURS[name]
    assert worst_against_pinocchio(DATA / file, tip, seed=11) <= RTOL


# --- merging, inertial frames, trees ------------------------------------------------------------

def test_fixed_joints_merge_like_the_robot_merged_by_hand():
    merged, by_hand = load_urdf(DATA / "fixed_tool.urdf").robot, load_urdf(DATA / "fixed_tool_merged.urdf").robot
    assert merged.joint_names == by_hand.joint_names == ("j1", "j2")
    for a, b in zip(merged.joints, by_hand.joints):
        assert a.mass == pytest.approx(b.mass, abs=1e-15)
        for key in ("rotation", "translation", "com", "inertia"):
            assert np.allclose(getattr(a, key), getattr(b, key), rtol=0, atol=1e-15), key
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.normal(size=(3, 50, 2))
    assert np.allclose(rnea(merged, q, qd, qdd), rnea(by_hand, q, qd, qdd), rtol=1e-12, atol=1e-12)


def test_inertial_origin_rotates_the_inertia_into_the_link_frame():
    # fore's inertial frame is Ry(90°): its x axis is the link's -z, its z the link's x.
    data = chain(read_tree((DATA / "arm3.urdf").read_bytes(), "arm3.urdf")).data
    fore = data["joints"][1]
    assert fore["mass"] == 1.2 and fore["com"] == [0.18, 0.0, 0.01]
    assert np.allclose(fore["inertia"], [0.0105, 0.011, 0.002, 0, 0, 0], rtol=0, atol=1e-17)


def test_a_tree_needs_a_tip_and_the_error_lists_the_leaves():
    with pytest.raises(SpecError) as caught:
        load_urdf(DATA / "gripper.urdf")
    assert str(caught.value) == (
        f"{DATA / 'gripper.urdf'}:27: the robot branches at link 'palm' into joints 'left_joint', 'right_joint', "
        "each with movable joints on its side; the engine needs one serial chain: choose it with --tip LINK "
        "(leaf links: left_finger, right_finger, camera)"
    )


def test_tip_selects_the_chain_and_folds_the_rest_in():
    spec = load_urdf(DATA / "gripper.urdf", tip="left_finger")
    assert spec.robot.joint_names == ("turn", "wrist", "left_joint")
    assert [j.kind.name for j in spec.robot.joints] == ["revolute", "revolute", "prismatic"]
    assert [str(w) for w in spec.warnings] == [
        f"{DATA / 'gripper.urdf'}:48: warning: joints off the chain to link 'left_finger', locked at q = 0 and "
        "carried as rigid bodies: right_joint"
    ]
    # the palm carries the right finger and the camera: 0.6 + 0.07 + 0.1 kg
    assert spec.robot.joints[1].mass == pytest.approx(0.77, abs=1e-15)
    assert spec.robot.source == f"{DATA / 'gripper.urdf'} (URDF, chain to link 'left_finger')"
    camera = load_urdf(DATA / "gripper.urdf", tip="camera")
    assert camera.robot.joint_names == ("turn", "wrist")
    assert camera.robot.joints[1].mass == pytest.approx(0.6 + 0.05 + 0.07 + 0.1, abs=1e-15)


def test_tip_errors():
    with pytest.raises(SpecError) as caught:
        load_urdf(DATA / "gripper.urdf", tip="left_fingr")
    assert str(caught.value) == (
        f"--tip: no link named 'left_fingr' in {DATA / 'gripper.urdf'} (did you mean 'left_finger'? "
        "leaf links: left_finger, right_finger, camera)"
    )
    with pytest.raises(SpecError) as caught:
        load_urdf(DATA / "gripper.urdf", tip="base")
    assert str(caught.value) == (
        f"{DATA / 'gripper.urdf'}:5: no movable joint between the root link 'base' and link 'base' (a chain "
        "needs at least one revolute, continuous or prismatic joint)"
    )
    with pytest.raises(SpecError) as caught:
        load_any(Path(__file__).resolve().parent.parent / "robots" / "rr.yaml", tip="x")
    assert str(caught.value).startswith("--tip: ") and "is a YAML spec" in str(caught.value)


def test_mimic_joints_off_the_chain_are_locked_but_not_when_they_follow_the_chain():
    panda = example_robot_data() / "panda_description/urdf/panda.urdf"
    assert load_urdf(panda, tip="panda_hand").robot.n == 7
    with pytest.raises(SpecError) as caught:
        load_urdf(panda, tip="panda_leftfinger")
    where, message = str(caught.value).split(": ", 1)
    assert where.startswith(f"{panda}:")  # the line of its <mimic> (that depends on the package's version)
    assert message == (
        "joint 'panda_finger_joint2' mimics joint 'panda_finger_joint1', which is on the chain to "
        "link 'panda_leftfinger' (allowed: revolute, continuous, prismatic and fixed joints; floating, planar and "
        "mimic joints are not supported; off the chain, joints are locked at q = 0)"
    )


def test_problems_where_they_cannot_matter_are_not_errors():
    # an impossible inertia on the fixed base (whose mass never enters), a mimic of no joint off the chain
    text = edit('<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>', '<inertia ixx="1" ixy="5" ixz="0" iyy="1" iyz="0" izz="1"/>')
    text = text.replace("</robot>", (
        '  <joint name="spare" type="revolute">\n    <parent link="upper"/>\n    <child link="spare_link"/>\n'
        '    <mimic joint="nothing"/>\n  </joint>\n  <link name="spare_link"/>\n</robot>'
    ))
    spec = parse_urdf(text, "ok.urdf", tip="rod")
    assert spec.robot.joint_names == ("shoulder", "elbow", "slide")
    assert [str(w) for w in spec.warnings] == [
        "ok.urdf:63: warning: joints off the chain to link 'rod', locked at q = 0 and carried as rigid bodies: spare"
    ]


# --- convert: URDF → YAML → the same robot ------------------------------------------------------

@pytest.mark.parametrize("file, tip", [
    (DATA / "arm3.urdf", None), (DATA / "fixed_tool.urdf", None), (DATA / "gripper.urdf", "left_finger"),
    ("panda_description/urdf/panda.urdf", "panda_hand"), ("talos_data/robots/talos_left_arm.urdf", None),
])
def test_convert_round_trips_to_identical_torques(file, tip):
    path = file if isinstance(file, Path) else example_robot_data() / file
    text, spec = convert(path, tip=tip)
    again = parse_spec(text, "converted.yaml")
    assert again.robot.name == spec.robot.name and again.robot.source == spec.robot.source
    rng = np.random.default_rng(9)
    q, qd, qdd = rng.normal(size=(3, 20, spec.robot.n))
    assert np.array_equal(rnea(again.robot, q, qd, qdd), rnea(spec.robot, q, qd, qdd))  # bit for bit
    data = yaml.safe_load(text)
    assert data["convention"] == "frames" and data["source"].startswith(f"{path} (URDF")


def test_convert_notes_what_was_merged():
    text, _ = convert(DATA / "gripper.urdf", tip="left_finger")
    assert "# From the URDF " in text
    assert "# Folded into the link they are fixed to (mass, CoM, inertia combined): right_finger, camera." in text
    assert "# Of those, hanging by movable joints off the chain, locked at q = 0: right_joint." in text
    assert "fixed base, whose mass fixed-base inverse dynamics ignores" in text


# --- the command line ---------------------------------------------------------------------------

runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def states_csv(tmp_path: Path, header: str, rows: list[list[float]]) -> Path:
    path = tmp_path / "states.csv"
    path.write_text(header + "\n" + "\n".join(",".join(repr(x) for x in row) for row in rows) + "\n", encoding="utf-8")
    return path


def test_cli_solve_a_urdf_with_states_named_by_joint(tmp_path):
    rng = np.random.default_rng(12)
    q, qd, qdd = rng.normal(size=(3, 4, 3))
    table = states_csv(tmp_path, "q_shoulder,q_elbow,q_slide,qd1,qd2,qd3,qdd_shoulder,qdd_elbow,qdd_slide",
                       np.hstack([q, qd, qdd]).tolist())
    result = invoke("solve", DATA / "arm3.urdf", "--states", table, "--format", "csv")
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert [r["state"] for r in rows] == [str(k) for k in (1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4)]
    assert [r["joint"] for r in rows[:3]] == ["shoulder", "elbow", "slide"]
    assert [r["unit"] for r in rows[:3]] == ["N·m", "N·m", "N"]
    robot = load_urdf(DATA / "arm3.urdf").robot
    got = np.array([float(r["gravity"]) for r in rows]).reshape(4, 3)
    assert np.array_equal(got, rnea(robot, q, qd, qdd))
    assert result.stderr == ""


def test_cli_solve_urdf_without_states_and_with_tip(tmp_path):
    result = invoke("solve", DATA / "arm3.urdf")
    assert result.exit_code == 2
    assert result.stderr == (
        f"{DATA / 'arm3.urdf'}: a URDF has no states: give them with --states STATES.csv (columns q1..qn or "
        "q_<joint name>, optional qd… and qdd…, as for rnea batch)\n"
    )
    table = states_csv(tmp_path, "name,q1,q2,q3", [[0.1, 0.2, 0.01]]).read_text().replace("0.1,", "grip,0.1,", 1)
    (tmp_path / "named.csv").write_text(table.replace("0.1,0.2", "0.1,0.2", 1), encoding="utf-8")
    result = invoke("solve", DATA / "gripper.urdf", "--tip", "left_finger", "--states", tmp_path / "named.csv")
    assert result.exit_code == 0, result.output
    assert "State grip" in result.stdout and "left_joint" in result.stdout
    assert result.stderr.startswith(f"{DATA / 'gripper.urdf'}:48: warning: joints off the chain")


def test_cli_batch_reads_a_urdf(tmp_path):
    table = states_csv(tmp_path, "q1,q2", [[0.1, 0.2], [0.3, -0.4]])
    result = invoke("batch", DATA / "fixed_tool.urdf", table, "-o", "-")
    assert result.exit_code == 0, result.output
    rows = list(csv.reader(io.StringIO(result.stdout)))
    robot = load_urdf(DATA / "fixed_tool.urdf").robot
    assert rows[0] == ["tau1", "tau2"]
    assert np.array_equal(np.array(rows[1:], float), rnea(robot, [[0.1, 0.2], [0.3, -0.4]]))


def test_cli_convert_writes_a_spec_that_loads_the_same(tmp_path):
    out = tmp_path / "arm3.yaml"
    result = invoke("convert", DATA / "arm3.urdf", "-o", out)
    assert result.exit_code == 0, result.output
    assert result.stderr == f"wrote {out}: 3 joints (shoulder, elbow, slide)\n"
    q = np.random.default_rng(13).normal(size=(5, 3))
    assert np.array_equal(rnea(load_any(out).robot, q), rnea(load_urdf(DATA / "arm3.urdf").robot, q))
    printed = invoke("convert", DATA / "arm3.urdf")
    assert printed.exit_code == 0 and printed.stdout == out.read_text(encoding="utf-8")
    validated = invoke("validate", out)
    assert validated.exit_code == 0, validated.output


def test_cli_bad_urdf_is_one_line_and_exit_code_2(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text((DATA / "arm3.urdf").read_text().replace('type="prismatic"', 'type="prismatc"'), encoding="utf-8")
    for command in (["solve", bad, "--states", tmp_path / "none.csv"], ["convert", bad], ["validate", bad]):
        result = invoke(*command)
        assert result.exit_code == 2
        assert result.stderr == (
            f"{bad}:49: joint 'slide': unknown type 'prismatc' (did you mean 'prismatic'? allowed: revolute, "
            "continuous, prismatic, fixed, floating, planar)\n"
        )
        assert result.stdout == ""
    result = invoke("convert", DATA / "gripper.urdf")
    assert result.exit_code == 2 and "choose it with --tip LINK (leaf links: left_finger, right_finger, camera)" in result.stderr


# --- every class of bad URDF ----------------------------------------------------------------------

GOOD = (DATA / "arm3.urdf").read_text(encoding="utf-8")
SLIDE = """  <joint name="slide" type="prismatic">
    <parent link="fore"/>
    <child link="rod"/>
    <origin xyz="0.35 0 0" rpy="0 0 0.5"/>
    <axis xyz="3 0 -4"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
"""
FORE_INERTIAL = """    <inertial>
      <origin xyz="0.18 0 0.01" rpy="0 1.5707963267948966 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.011" iyz="0" izz="0.0105"/>
    </inertial>
"""
SUPPORTED = "revolute, continuous, prismatic and fixed joints; floating, planar and mimic joints are not supported"
JOINT_TYPES = "revolute, continuous, prismatic, fixed, floating, planar"


def edit(old: str, new: str) -> str:
    assert GOOD.count(old) == 1, old
    return GOOD.replace(old, new)


BAD = {
    "xml syntax": (edit('<axis xyz="3 0 -4"/>', '<axis xyz="3 0 -4">'), "55: XML syntax: mismatched tag"),
    "empty file": ("", "1: XML syntax: no element found"),
    "entity expansion": (
        '<?xml version="1.0"?>\n<!DOCTYPE robot [\n <!ENTITY a "aaaaaaaaaa">\n <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;">\n]>\n'
        '<robot name="&b;"/>\n',
        "3: an entity declaration (refused: a URDF needs no entities or external references, and they can expand "
        "without bound or read other files)",
    ),
    "external entity": (
        '<?xml version="1.0"?>\n<!DOCTYPE robot [\n <!ENTITY secret SYSTEM "file:///etc/passwd">\n]>\n<robot name="&secret;"/>\n',
        "3: an entity declaration (refused: a URDF needs no entities or external references, and they can expand "
        "without bound or read other files)",
    ),
    "not a robot": (
        GOOD.replace('<robot name="arm3">', '<model name="arm3">').replace("</robot>", "</model>"),
        "5: the root element is <model> (a URDF has <robot> at its root)",
    ),
    "no links": ('<?xml version="1.0"?>\n<robot name="empty">\n</robot>\n', "2: the robot has no <link> (a URDF is a tree of links joined by joints)"),
    "no movable joint": (
        '<robot name="r">\n  <link name="a"/>\n  <joint name="j" type="fixed">\n    <parent link="a"/>\n'
        '    <child link="b"/>\n  </joint>\n  <link name="b"/>\n</robot>\n',
        "1: the robot has no movable joint (a chain needs at least one revolute, continuous or prismatic joint)",
    ),
    "link without a name": (edit('<link name="rod">', "<link>"), "56: <link> has no name= attribute (every link needs a unique name)"),
    "duplicate link": (edit('<link name="rod">', '<link name="fore">'), "56: duplicate link name 'fore' (first at line 37)"),
    "duplicate joint": (edit('<joint name="slide"', '<joint name="elbow"'), "49: duplicate joint name 'elbow' (first at line 30)"),
    "missing inertial": (
        edit(FORE_INERTIAL, ""),
        "37: link 'fore' has no <inertial>, nor has any link fixed to it (the link that joint 'elbow' moves needs "
        'its mass, CoM and inertia; for a massless link write <mass value="0"/> and a zero <inertia>)',
    ),
    "inertial without mass": (edit('      <mass value="1.2"/>\n', ""), "38: link 'fore': <inertial> has no <mass value=\"...\"/> (kg, >= 0)"),
    "inertial without inertia": (
        edit('      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.011" iyz="0" izz="0.0105"/>\n', ""),
        "38: link 'fore': <inertial> has no <inertia ixx ixy ixz iyy iyz izz/> (kg·m² about the CoM)",
    ),
    "inertia without iyz": (
        edit(' iyz="0" izz="0.0105"', ' izz="0.0105"'),
        "41: link 'fore': <inertia> has no iyz= attribute (an <inertia> has all of ixx, ixy, ixz, iyy, iyz, izz: "
        "kg·m² about the CoM)",
    ),
    "negative mass": (edit('<mass value="1.2"/>', '<mass value="-1.2"/>'), "40: link 'fore': <mass value=\"-1.2\">: must be >= 0"),
    "indefinite inertia": (
        edit('ixx="0.002" ixy="0"', 'ixx="0.002" ixy="0.5"'),
        "41: link 'fore': <inertia>: inertia is not positive semi-definite (principal moments (-0.49352, 0.0105, "
        "0.50652)) (expected a symmetric positive semi-definite tensor about the CoM)",
    ),
    "two numbers for three": (edit('xyz="0.35 0 0"', 'xyz="0.35 0"'), "52: joint 'slide': <origin xyz=\"0.35 0\">: expected 3 numbers separated by spaces"),
    "not a number": (edit('xyz="0.35 0 0"', 'xyz="0.35 nan 0"'), "52: joint 'slide': <origin xyz=\"0.35 nan 0\">: expected 3 numbers separated by spaces"),
    "infinite number": (edit('xyz="0.35 0 0"', 'xyz="0.35 1e999 0"'), "52: joint 'slide': <origin xyz=\"0.35 1e999 0\">: numbers must be finite"),
    "unknown joint type": (
        edit('type="prismatic"', 'type="prismatc"'),
        f"49: joint 'slide': unknown type 'prismatc' (did you mean 'prismatic'? allowed: {JOINT_TYPES})",
    ),
    "joint without type": (edit(' type="prismatic"', ""), f"49: joint 'slide': no type= attribute (allowed: {JOINT_TYPES})"),
    "planar joint": (edit('type="prismatic"', 'type="planar"'), f"49: joint 'slide' on the chain to link 'rod' is planar (allowed: {SUPPORTED})"),
    "floating joint": (edit('type="continuous"', 'type="floating"'), f"12: joint 'shoulder' on the chain to link 'rod' is floating (allowed: {SUPPORTED})"),
    "mimic joint": (
        edit('    <axis xyz="3 0 -4"/>\n', '    <axis xyz="3 0 -4"/>\n    <mimic joint="elbow" multiplier="2"/>\n'),
        f"54: joint 'slide' on the chain to link 'rod' mimics joint 'elbow' (allowed: {SUPPORTED})",
    ),
    "mimic of no joint": (
        edit('    <axis xyz="3 0 -4"/>\n', '    <axis xyz="3 0 -4"/>\n    <mimic joint="elbo"/>\n'),
        f"54: joint 'slide' on the chain to link 'rod' mimics joint 'elbo' (allowed: {SUPPORTED})",
    ),
    "zero axis": (
        edit('<axis xyz="3 0 -4"/>', '<axis xyz="0 0 0"/>'),
        "53: joint 'slide': <axis xyz=\"0 0 0\"> has zero length (a direction in the joint frame, e.g. \"0 0 1\")",
    ),
    "missing parent link": (
        edit('<parent link="fore"/>', '<parent link="forearm"/>'),
        "49: joint 'slide': parent link 'forearm' is not defined (did you mean 'fore'? a joint joins two <link> elements of the file)",
    ),
    "missing child link": (
        edit('<child link="rod"/>', '<child link="rods"/>'),
        "49: joint 'slide': child link 'rods' is not defined (did you mean 'rod'? a joint joins two <link> elements of the file)",
    ),
    "joint without parent": (edit('    <parent link="fore"/>\n', ""), "49: joint 'slide': no <parent link=\"...\"/> (a joint joins a parent link to a child link)"),
    "cycle": (edit('<parent link="upper"/>', '<parent link="rod"/>'), "49: joints 'slide', 'elbow' form a cycle ('fore' → 'rod' → 'fore'); a URDF is a tree"),
    "link its own child": (edit('<parent link="fore"/>', '<parent link="rod"/>'), "49: joint 'slide' makes link 'rod' its own child; a URDF is a tree"),
    "two parents": (
        edit('<child link="rod"/>', '<child link="fore"/>'),
        "49: joint 'slide': link 'fore' is already the child of joint 'elbow' (line 30); a URDF is a tree (one parent joint per link)",
    ),
    "two roots": (edit(SLIDE, ""), "49: several root links, links that are no joint's child: 'base' (line 6), 'rod' (line 49) (a URDF has exactly one root)"),
}


@pytest.mark.parametrize("text, expected", BAD.values(), ids=BAD.keys())
def test_bad_urdf_gives_one_exact_line(text, expected):
    with pytest.raises(SpecError) as caught:
        parse_urdf(text, "bad.urdf")
    message = str(caught.value)
    assert message == f"bad.urdf:{expected}"
    assert "\n" not in message


def test_missing_and_oversized_files(tmp_path):
    with pytest.raises(SpecError) as caught:
        load_urdf(tmp_path / "nope.urdf")
    assert str(caught.value) == f"{tmp_path / 'nope.urdf'}: no such file"


def test_a_massless_link_is_fine_when_it_says_so_and_fixed_children_count():
    massless = edit(FORE_INERTIAL, '    <inertial>\n      <mass value="0"/>\n      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>\n    </inertial>\n')
    assert parse_urdf(massless, "m.urdf").robot.joints[1].mass == 0.0
    # no <inertial> on the moved link, but a link fixed to it has one: that is its mass
    carried = edit(FORE_INERTIAL, "").replace(
        "</robot>",
        '  <joint name="weld" type="fixed">\n    <parent link="fore"/>\n    <child link="weight"/>\n'
        '    <origin xyz="0.1 0 0"/>\n  </joint>\n  <link name="weight">\n    <inertial>\n      <mass value="2"/>\n'
        '      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>\n    </inertial>\n  </link>\n</robot>',
    )
    robot = parse_urdf(carried, "c.urdf").robot
    assert robot.joints[1].mass == 2.0
