"""Joint drives (rnea_cli.drives): the spec's drive: record and the motor-side torque in rnea solve.

τ_m = τ/G + J_m·G·q̈ + B·G·q̇ + T_c·sign(q̇). Checked: the identity drive gives τ_m = τ exactly; the
formula term by term on random drives; the power balance of the gear and motor (what the motor puts
in is what the joint takes, plus the rotor's kinetic energy rate and the friction losses); the
spec's validation messages; and the columns rnea solve adds, only when a drive is declared.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import rnea_cli
from rnea_cli import SpecError, drives, parse_spec
from rnea_cli.cli import app
from robotgen import random_robot

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
runner = CliRunner()

ARM = """name: geared arm
convention: standard
gravity: [0, -9.81, 0]
joints:
  - name: shoulder
    type: revolute
    a: 1.0
    mass: 22
    com: [-0.5, 0, 0]
    inertia: [0.1, 0.4, 0.4]
    drive: {gear_ratio: 100, motor_inertia: 1.2e-4, viscous: 2e-4, coulomb: 0.05}
  - name: slide
    type: prismatic
    mass: 5
    com: [0, 0, -0.1]
    inertia: [0.05, 0.05, 0.02]
    drive: {gear_ratio: 2*pi/0.01, motor_inertia: 3e-5}   # ball screw, 10 mm lead
  - name: wrist
    type: revolute
    mass: 1
    com: [0, 0.05, 0]
    inertia: [0.01, 0.01, 0.01]
states:
  - name: moving
    q: [0.3, 0.2, 0.5]
    qd: [0.4, -0.1, 0.0]
    qdd: [1.0, 0.5, -2.0]
  - name: held
    q: [0.3, 0.2, 0.5]
"""


def robot_with_drives(rng, n=5, direct=False):
    rr = random_robot(rng, n)
    spec = rr.spec_dict()
    for joint in spec["joints"]:
        joint["drive"] = {} if direct else {
            "gear_ratio": float(rng.uniform(1, 200)), "motor_inertia": float(rng.uniform(0, 1e-3)),
            "viscous": float(rng.uniform(0, 1e-2)), "coulomb": float(rng.uniform(0, 0.2)),
        }
    import yaml

    return rr, parse_spec(yaml.safe_dump(spec, sort_keys=False), "drives.yaml").robot, spec


def test_identity_drive_gives_the_joint_torque():
    rng = np.random.default_rng(1)
    rr, robot, _ = robot_with_drives(rng, direct=True)  # drive: {} is G = 1 and no motor terms
    assert all(j.drive == drives.Drive() for j in robot.joints)
    q, qd, qdd = rr.states(rng, 6)
    tau = rnea_cli.rnea(robot, q, qd, qdd)
    np.testing.assert_array_equal(rnea_cli.motor_torques(robot, tau, qd, qdd), tau)
    plain = rr.robot()  # no drive: at all is direct drive too
    np.testing.assert_array_equal(rnea_cli.motor_torques(plain, tau, qd, qdd), tau)


def test_motor_torque_term_by_term():
    rng = np.random.default_rng(2)
    rr, robot, spec = robot_with_drives(rng)
    q, qd, qdd = rr.states(rng, 4)
    qd[0, 0] = 0.0  # at rest the Coulomb term is 0
    tau = rnea_cli.rnea(robot, q, qd, qdd)
    got = rnea_cli.motor_torques(robot, tau, qd, qdd)
    for k in range(4):
        for i, joint in enumerate(spec["joints"]):
            d = joint["drive"]
            G = d["gear_ratio"]
            expected = (tau[k, i] / G + d["motor_inertia"] * G * qdd[k, i] + d["viscous"] * G * qd[k, i]
                        + d["coulomb"] * np.sign(qd[k, i]))
            assert got[k, i] == pytest.approx(expected, rel=1e-14, abs=1e-14)
    assert got.shape == tau.shape and rnea_cli.motor_torques(robot, tau[0], qd[0], qdd[0]).shape == tau[0].shape


def test_motor_power_is_joint_power_plus_rotor_energy_rate_plus_friction_losses():
    rng = np.random.default_rng(3)
    rr, robot, _ = robot_with_drives(rng)
    q, qd, qdd = rr.states(rng, 5)
    tau = rnea_cli.rnea(robot, q, qd, qdd)
    G, J, B, Tc = drives.drive_parameters(robot)
    w = rnea_cli.drives.motor_speeds(robot, qd)  # rad/s of each motor shaft
    dw = G * qdd
    motor_power = rnea_cli.motor_torques(robot, tau, qd, qdd) * w
    # joint power + d/dt(½ J_m ω²) + viscous loss B ω² + Coulomb loss T_c |ω|  (each ≥ 0 loss)
    expected = tau * qd + J * w * dw + B * w**2 + Tc * np.abs(w)
    np.testing.assert_allclose(motor_power, expected, rtol=1e-12, atol=1e-12)


def test_drive_record_in_the_spec():
    robot = parse_spec(ARM, "arm.yaml").robot
    shoulder, slide, wrist = robot.joints
    assert shoulder.drive == drives.Drive(100.0, 1.2e-4, 2e-4, 0.05)
    assert slide.drive == drives.Drive(gear_ratio=2 * np.pi / 0.01, motor_inertia=3e-5)
    assert wrist.drive is None
    assert drives.has_drives(robot) and not drives.has_drives(rnea_cli.load_spec(ROBOTS / "rp.yaml").robot)


def _with_drive(drive_text: str) -> str:
    return ARM.replace("drive: {gear_ratio: 2*pi/0.01, motor_inertia: 3e-5}   # ball screw, 10 mm lead", drive_text)


@pytest.mark.parametrize("drive, message", [
    ("drive: {gear_ratio: 0}", "arm.yaml:17:25: joints[1].drive.gear_ratio: must be > 0; got 0.0"),
    ("drive: {gear_ratio: -5}", "arm.yaml:17:25: joints[1].drive.gear_ratio: must be > 0; got -5.0"),
    ("drive: {motor_inertia: -1e-4}", "arm.yaml:17:28: joints[1].drive.motor_inertia: must be >= 0; got -0.0001"),
    ("drive: {viscous: -1}", "arm.yaml:17:22: joints[1].drive.viscous: must be >= 0; got -1.0"),
    ("drive: {coulomb: -0.5}", "arm.yaml:17:22: joints[1].drive.coulomb: must be >= 0; got -0.5"),
    ("drive: {ratio: 50}", "arm.yaml:17:13: joints[1].drive.ratio: unknown key 'ratio' (did you mean 'gear_ratio'? allowed: gear_ratio, "
                           "motor_inertia, viscous, coulomb)"),
    ("drive: {coulomb: yes}", "arm.yaml:17:22: joints[1].drive.coulomb: expected a number, or an expression of "
                              "numbers, pi, + - * / ( ) with an optional 'deg' suffix; got True"),
    ("drive: 100", "arm.yaml:17:12: joints[1].drive: must be a mapping of keys to values; got 100"),
])
def test_bad_drives_give_one_exact_line(drive, message):
    with pytest.raises(SpecError) as caught:
        parse_spec(_with_drive(drive), "arm.yaml")
    assert str(caught.value) == message


# --- rnea solve -----------------------------------------------------------------------------------

def _solve(tmp_path, text, *args):
    path = tmp_path / "arm.yaml"
    path.write_text(text, encoding="utf-8")
    return runner.invoke(app, ["solve", str(path), *args])


def _expected_motor(text):
    spec = parse_spec(text, "arm.yaml")
    q, qd, qdd = (np.array([getattr(s, k) for s in spec.states]) for k in ("q", "qd", "qdd"))
    return tuple(rnea_cli.motor_torques(spec.robot, rnea_cli.rnea(spec.robot, q, qd, qdd, gravity=g), qd, qdd)
                 for g in (0, None))


def test_solve_csv_and_json_add_motor_torques_when_drives_are_declared(tmp_path):
    without, with_g = _expected_motor(ARM)
    result = _solve(tmp_path, ARM, "--format", "csv")
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert list(rows[0]) == ["state", "joint", "type", "unit", "no_gravity", "gravity", "motor_no_gravity", "motor_gravity"]
    for index, row in enumerate(rows):
        k, i = divmod(index, 3)
        assert (row["motor_no_gravity"], row["motor_gravity"]) == (repr(float(without[k, i])), repr(float(with_g[k, i])))
    assert rows[2]["motor_gravity"] == rows[2]["gravity"]  # the wrist has no drive: τ_m = τ

    document = json.loads(_solve(tmp_path, ARM, "--format", "json", "--digits", "6").stdout)
    motor = document["states"][0]["torques"][0]["motor"]
    assert motor == {"unit": "N·m", "no_gravity": round(float(without[0, 0]), 6), "gravity": round(float(with_g[0, 0]), 6)}


def test_solve_table_adds_a_motor_column(tmp_path):
    _, with_g = _expected_motor(ARM)
    result = _solve(tmp_path, ARM, "--state", "moving")
    assert result.exit_code == 0, result.output
    row = next(line for line in result.stdout.splitlines() if line.startswith("│ shoulder "))
    assert row.strip("│").split("│")[-1].strip() == f"{with_g[0, 0]:.4f}"
    assert "motor τ_m" in result.stdout


def test_without_drives_solve_output_is_unchanged(tmp_path):
    plain = ARM.replace("    drive: {gear_ratio: 100, motor_inertia: 1.2e-4, viscous: 2e-4, coulomb: 0.05}\n", "")
    plain = plain.replace("    drive: {gear_ratio: 2*pi/0.01, motor_inertia: 3e-5}   # ball screw, 10 mm lead\n", "")
    assert "drive" not in plain
    spec = parse_spec(plain, "arm.yaml")
    results = rnea_cli.solve_states(spec.robot, spec.states)
    from rnea_cli import output

    assert _solve(tmp_path, plain, "--format", "csv").stdout == output.results_csv(spec.robot, results)
    assert _solve(tmp_path, plain, "--format", "json").stdout == output.results_json(spec.robot, results)
    assert "motor" not in _solve(tmp_path, plain).stdout
