"""``rnea terms``, ``rnea fd`` and ``rnea simulate`` through typer's CliRunner: formats and bad input."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import rnea_cli
from rnea_cli.cli import app
from rnea_cli.simulate import energy_drift, simulate

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
runner = CliRunner()

SPEC = """name: two links
convention: standard
gravity: [0, -9.81, 0]
joints:
  - {name: shoulder, type: revolute, a: 1.0, alpha: pi/2, mass: 22, com: [-0.5, 0, 0], inertia: [0.1, 0.4, 0.4]}
  - {name: slide, type: prismatic, mass: 5, com: [0, 0, -0.1], inertia: [0.05, 0.05, 0.02]}
states:
  - name: moving
    q: [0.3, 0.2]
    qd: [0.4, -0.1]
    qdd: [1.0, 0.5]
  - name: pushed
    q: [0.3, 0.2]
    qd: [0.4, -0.1]
    tau: [250, -30]
  - name: loaded
    q: [-0.2, 0.1]
    qd: [0.1, 0.2]
    qdd: [0.3, -0.4]
    loads: [{link: slide, force: [0, -20, 0]}]
"""


@pytest.fixture
def spec_file(tmp_path):
    path = tmp_path / "arm.yaml"
    path.write_text(SPEC, encoding="utf-8")
    return path


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args], prog_name="rnea")


def fmt(value: float, digits: int) -> str:
    text = f"{value:.{digits}f}"
    return text.lstrip("-") if float(text) == 0 else text  # tables print no "-0.000"


def library_terms(path):
    spec = rnea_cli.load_spec(path)
    q, qd, qdd = (np.array([getattr(s, k) for s in spec.states]) for k in ("q", "qd", "qdd"))
    loads = np.array([np.zeros((2, 6)) if s.loads is None else s.loads for s in spec.states])
    return spec, rnea_cli.dynamics.equation_terms(spec.robot, q, qd, qdd, loads=loads)


# --- rnea terms ----------------------------------------------------------------------------------

def test_terms_csv_is_the_library_in_full_precision_and_sums_to_tau(spec_file):
    result = invoke("terms", spec_file, "--format", "csv")
    assert result.exit_code == 0, result.output
    spec, terms = library_terms(spec_file)
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert list(rows[0]) == ["state", "joint", "type", "unit", "M_1", "M_2", "inertial", "coriolis", "gravity",
                             "loads", "sum", "tau"]
    assert [(r["state"], r["joint"], r["unit"]) for r in rows] == [
        (s, j, u) for s in ("moving", "pushed", "loaded") for j, u in (("shoulder", "N·m"), ("slide", "N"))
    ]
    for index, row in enumerate(rows):
        k, i = divmod(index, 2)
        assert [float(row[f"M_{j + 1}"]) for j in range(2)] == list(terms.M[k, i])
        for column, values in (("inertial", terms.inertial), ("coriolis", terms.coriolis), ("gravity", terms.gravity),
                               ("loads", terms.loads), ("tau", terms.tau)):
            assert row[column] == repr(float(values[k, i])), column
        assert float(row["sum"]) == pytest.approx(float(row["tau"]), rel=1e-12, abs=1e-12)
    # the state given by tau: has that τ back; the loaded state's load torque is not zero
    assert [float(rows[2][c]) for c in ("tau",)] == pytest.approx([250.0]) and float(rows[3]["tau"]) == pytest.approx(-30)
    assert float(rows[4]["loads"]) != 0 and float(rows[5]["loads"]) != 0 and float(rows[0]["loads"]) == 0


def test_terms_json_has_both_matrices(spec_file):
    result = invoke("terms", spec_file, "--format", "json", "--state", "moving")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    spec, terms = library_terms(spec_file)
    (state,) = document["states"]
    assert state["name"] == "moving" and state["q"] == [0.3, 0.2] and state["qdd"] == [1.0, 0.5]
    assert state["mass_matrix"] == terms.M[0].tolist()
    assert state["coriolis_matrix"] == terms.C[0].tolist()
    assert [t["joint"] for t in state["terms"]] == ["shoulder", "slide"]
    assert state["terms"][1] == {
        "joint": "slide", "type": "prismatic", "unit": "N", "inertial": terms.inertial[0, 1],
        "coriolis": terms.coriolis[0, 1], "gravity": terms.gravity[0, 1], "loads": 0.0,
        "sum": terms.sum[0, 1], "tau": terms.tau[0, 1],
    }


def test_terms_table_shows_the_matrix_and_the_terms(spec_file):
    result = invoke("terms", spec_file, "--state", "loaded", "--digits", "3")
    assert result.exit_code == 0, result.output
    spec, terms = library_terms(spec_file)
    lines = result.stdout.splitlines()
    assert "State loaded" in lines and "  external loads applied (see the spec)" in lines
    assert "  M(q), kg·m² (revolute rows and columns), kg·m (mixed), kg (prismatic):" in lines
    header = next(line for line in lines if "M q̈" in line)
    assert [c.strip() for c in header.strip("┃").split("┃")] == ["joint", "unit", "M q̈", "C q̇", "g", "loads", "sum", "τ (RNEA)"]
    matrix_row = next(line for line in lines if line.startswith("│ shoulder │") and line.count("│") == 4)
    assert [c.strip() for c in matrix_row.strip("│").split("│")] == ["shoulder", *(fmt(v, 3) for v in terms.M[2, 0])]
    row = [line for line in lines if line.startswith("│ slide ")][-1]
    values = (terms.inertial, terms.coriolis, terms.gravity, terms.loads, terms.sum, terms.tau)
    assert [c.strip() for c in row.strip("│").split("│")] == ["slide", "N", *(fmt(v[2, 1], 3) for v in values)]


def test_terms_shows_the_given_torque_and_what_it_produces(spec_file):
    result = invoke("terms", spec_file, "--state", "pushed")
    assert "  τ = [250.0000, -30.0000]" in result.stdout.splitlines()
    assert any(line.startswith("  q̈ (from τ) = [") for line in result.stdout.splitlines())
    assert "loads" not in result.stdout.split("M q̈")[1].splitlines()[0]  # no loads column without loads


# --- rnea fd -------------------------------------------------------------------------------------

def test_fd_evaluates_the_states_that_give_tau(spec_file):
    spec = rnea_cli.load_spec(spec_file)
    pushed = spec.states[1]
    expected = rnea_cli.forward_dynamics(spec.robot, pushed.q, pushed.qd, pushed.tau)
    result = invoke("fd", spec_file, "--format", "csv")
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert [tuple(r.values()) for r in rows] == [
        ("pushed", "shoulder", "revolute", "250.0", "N·m", repr(float(expected[0])), "rad/s²"),
        ("pushed", "slide", "prismatic", "-30.0", "N", repr(float(expected[1])), "m/s²"),
    ]
    np.testing.assert_allclose(rnea_cli.rnea(spec.robot, pushed.q, pushed.qd, expected), [250, -30], rtol=1e-12)

    document = json.loads(invoke("fd", spec_file, "--format", "json").stdout)
    assert document["states"][0]["qdd"] == expected.tolist()
    assert document["states"][0]["accelerations"][1]["qdd_unit"] == "m/s²"

    table = invoke("fd", spec_file).stdout.splitlines()
    row = next(line for line in table if line.startswith("│ shoulder "))
    assert [c.strip() for c in row.strip("│").split("│")] == [
        "shoulder", "revolute", "250.0000", "N·m", f"{expected[0]:.4f}", "rad/s²"]


def test_fd_errors(spec_file):
    result = invoke("fd", ROBOTS / "rr.yaml")
    assert result.exit_code == 2
    assert result.stderr.splitlines()[-1] == (
        f"{ROBOTS / 'rr.yaml'}: states: no state gives 'tau:' (rnea fd needs the torques: give a state "
        "'tau: [...]' instead of 'qdd:')")
    result = invoke("fd", spec_file, "--state", "moving")
    assert result.exit_code == 2
    assert result.stderr == "--state: state 'moving' gives no 'tau:' (rnea fd needs the torques; states with tau: pushed)\n"


@pytest.mark.parametrize("change, message", [
    (("    tau: [250, -30]\n", "    tau: [250, -30]\n    qdd: [0, 0]\n"),
     "arm.yaml:15:5: states[1].tau: give either 'qdd' or 'tau', not both (with 'tau' the accelerations are computed)"),
    (("    tau: [250, -30]\n", "    tau: [250]\n"),
     "arm.yaml:15:10: states[1].tau: has 1 values; the robot has 2 joints (shoulder, slide)"),
    (("    tau: [250, -30]\n", "    tau: [250, yes]\n"),
     "arm.yaml:15:16: states[1].tau[1]: expected a number, or an expression of numbers, pi, + - * / ( ) with an "
     "optional 'deg' suffix; got True"),
    (("mass: 5,", "mass: 0, "), None),  # replaced below: a massless slide
])
def test_bad_tau_states(tmp_path, change, message):
    text = SPEC.replace(*change)
    if message is None:
        text = text.replace("inertia: [0.05, 0.05, 0.02]", "inertia: [0, 0, 0]")
        message = ("arm.yaml:15:10: states[1].tau: the accelerations are undetermined: the mass matrix is singular "
                   "in this state (a joint moves no mass)")
    path = tmp_path / "arm.yaml"
    path.write_text(text, encoding="utf-8")
    for command in ("fd", "terms", "solve", "validate"):
        result = invoke(command, path)
        assert result.exit_code == 2, command
        assert result.stderr == f"{path.parent}/{message}\n", command


def test_solve_uses_the_accelerations_a_tau_state_produces(spec_file):
    result = invoke("solve", spec_file, "--format", "json", "--state", "pushed")
    torques = json.loads(result.stdout)["states"][0]["torques"]
    assert [t["gravity"] for t in torques] == pytest.approx([250.0, -30.0], rel=1e-12)


# --- rnea simulate --------------------------------------------------------------------------------

def test_simulate_writes_the_trajectory_and_reports_the_energy_drift(spec_file, tmp_path):
    out = tmp_path / "traj.csv"
    result = invoke("simulate", spec_file, "--state", "moving", "--duration", "0.2", "--dt", "0.01", "-o", out)
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    spec = rnea_cli.load_spec(spec_file)
    traj = simulate(spec.robot, spec.states[0].q, spec.states[0].qd, 0.2, 0.01)
    rows = list(csv.reader(io.StringIO(out.read_text())))
    assert rows[0] == ["t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2"]
    np.testing.assert_array_equal(np.array(rows[1:], dtype=float), np.column_stack([traj.t, traj.q, traj.qd, traj.qdd]))
    absolute, relative = energy_drift(spec.robot, traj)
    assert result.stderr == (
        f"simulated state 'moving': 20 RK4 steps of 0.01 s to t = 0.2 s, torque zero; total energy T + V (passive "
        f"motion) drifts by max |E(t) − E(0)| = {absolute:.3e} J, relative {relative:.3e}\n")
    assert relative < 1e-6


def test_simulate_to_stdout_with_gravity_compensation(spec_file):
    result = invoke("simulate", spec_file, "-s", "moving", "--duration", "0.1", "--dt", "0.05", "-o", "-",
                    "--torque", "gravity-comp")
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[0] == "t,q1,q2,qd1,qd2,qdd1,qdd2" and len(result.stdout.splitlines()) == 4
    assert "kinetic energy T (gravity compensation: the robot moves as without gravity) drifts" in result.stderr


@pytest.mark.parametrize("args, message", [
    (("--duration", "1", "--dt", "0.3"), "--dt: must divide --duration into whole steps; 1 / 0.3 = 3.33333"),
    (("--duration", "-1", "--dt", "0.1"), "--duration: must be a positive number of seconds; got -1.0"),
    (("--duration", "inf", "--dt", "0.1"), "--duration: must be a positive number of seconds; got inf"),
    (("--duration", "1", "--dt", "0"), "--dt: must be a positive number of seconds; got 0.0"),
    (("--duration", "1", "--dt", "nan"), "--dt: must be a positive number of seconds; got nan"),
    (("--duration", "100", "--dt", "1e-5"), "--dt: 10000000 steps; at most 1000000 (a larger --dt or a shorter --duration)"),
    (("--duration", "1", "--dt", "0.1", "--torque", "hold"),
     "rnea simulate: Invalid value for '--torque': 'hold' is not one of 'zero', 'gravity-comp'. "
     "(see 'rnea simulate --help')"),
])
def test_simulate_bad_options(spec_file, tmp_path, args, message):
    result = invoke("simulate", spec_file, "-s", "moving", "-o", tmp_path / "t.csv", *args)
    assert result.exit_code == 2
    assert result.stderr == message + "\n"
    assert not (tmp_path / "t.csv").exists()


def test_simulate_bad_states_and_outputs(spec_file, tmp_path):
    base = ("simulate", spec_file, "--duration", "0.1", "--dt", "0.05")
    cases = [
        ((*base, "-s", "nope", "-o", "-"), f"--state: no state named 'nope' in {spec_file} (allowed: moving, pushed, loaded)"),
        ((*base, "-s", "loaded", "-o", "-"), f"{spec_file}:16:5: state 'loaded': has external loads; rnea simulate "
                                             "integrates the robot without loads (pick a state without them)"),
        ((*base, "-s", "moving", "-o", tmp_path / "missing" / "t.csv"),
         f"{tmp_path / 'missing' / 't.csv'}: cannot write: No such file or directory"),
        ((*base, "-o", "-"), "rnea simulate: Missing option '--state' / '-s'. (see 'rnea simulate --help')"),
        ((*base, "-s", "moving"), "rnea simulate: Missing option '--output' / '-o'. (see 'rnea simulate --help')"),
    ]
    for args, message in cases:
        result = invoke(*args)
        assert result.exit_code == 2, args
        assert result.stderr == message + "\n", args
        assert result.stdout == "", args


def test_simulate_reports_a_diverging_motion(tmp_path):
    path = tmp_path / "fast.yaml"
    path.write_text(SPEC.replace("qd: [0.4, -0.1]\n    qdd: [1.0, 0.5]", "qd: [1e200, -1e200]\n    qdd: [1.0, 0.5]"))
    result = invoke("simulate", path, "-s", "moving", "--duration", "1", "--dt", "0.5", "-o", "-")
    assert result.exit_code == 2
    assert result.stderr == (f"{path}:8:5: state 'moving': simulation stopped at t = 0.5 s: the motion diverged (the "
                             "state overflows; try a smaller step)\n")


@pytest.mark.parametrize("torque", ["zero", "gravity-comp"])
def test_rnea_batch_reads_the_trajectory_back_to_the_applied_torque(spec_file, tmp_path, torque):
    out = tmp_path / "traj.csv"
    result = invoke("simulate", spec_file, "-s", "moving", "--duration", "0.3", "--dt", "0.01", "-o", out,
                    "--torque", torque)
    assert result.exit_code == 0, result.output
    batch = invoke("batch", spec_file, out, "-o", "-")
    assert batch.exit_code == 0, batch.output
    rows = list(csv.DictReader(io.StringIO(batch.stdout)))
    assert len(rows) == 31 and list(rows[0])[-2:] == ["tau1", "tau2"]
    tau = np.array([[float(r["tau1"]), float(r["tau2"])] for r in rows])
    spec = rnea_cli.load_spec(spec_file)
    traj = simulate(spec.robot, spec.states[0].q, spec.states[0].qd, 0.3, 0.01, torque)
    np.testing.assert_allclose(tau, traj.tau, rtol=0, atol=1e-9 * max(1.0, np.abs(traj.tau).max()))


def test_terms_reports_an_overflow_at_the_state(tmp_path):
    path = tmp_path / "fast.yaml"
    path.write_text(SPEC.replace("qd: [0.4, -0.1]\n    qdd: [1.0, 0.5]", "qd: [1e200, -1e200]\n    qdd: [1.0, 0.5]"))
    result = invoke("terms", path, "--state", "moving")
    assert result.exit_code == 2
    assert result.stderr == (f"{path}:8:5: state 'moving': τ at joint 'shoulder' is not finite (the inputs overflow "
                             "double precision; use SI units and physically sensible values)\n")


# --- rnea solve --wrenches ------------------------------------------------------------------------

def test_solve_wrenches_csv_json_and_table(spec_file):
    spec = rnea_cli.load_spec(spec_file)
    states = [s for s in spec.states]
    q, qd, qdd = (np.array([getattr(s, k) for s in states]) for k in ("q", "qd", "qdd"))
    loads = np.array([np.zeros((2, 6)) if s.loads is None else s.loads for s in states])
    W = rnea_cli.joint_wrenches(spec.robot, q, qd, qdd, loads=loads)

    result = invoke("solve", spec_file, "--wrenches", "--format", "csv")
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    components = ("fx", "fy", "fz", "mx", "my", "mz")
    expected_columns = ["state", "joint", "type", "unit", "no_gravity", "gravity",
                        *(f"{frame}_{c}{suffix}" for suffix in ("", "_no_gravity") for frame in ("base", "link")
                          for c in components), "origin_x", "origin_y", "origin_z"]
    assert list(rows[0]) == expected_columns
    for index, row in enumerate(rows):
        k, i = divmod(index, 2)
        assert [float(row[f"base_{c}"]) for c in components] == list(W.base[k, i])
        assert [float(row[f"link_{c}_no_gravity"]) for c in components] == list(W.link_no_gravity[k, i])
        assert [float(row[f"origin_{a}"]) for a in "xyz"] == list(W.origin[k, i])

    document = json.loads(invoke("solve", spec_file, "--wrenches", "--format", "json").stdout)
    wrench = document["states"][2]["torques"][1]["wrench"]
    assert wrench["gravity"]["base"] == {"force": list(W.base[2, 1, :3]), "moment": list(W.base[2, 1, 3:])}
    assert wrench["no_gravity"]["link"]["moment"] == list(W.link_no_gravity[2, 1, 3:])
    assert "motor" not in document["states"][0]["torques"][0]

    lines = invoke("solve", spec_file, "--wrenches", "--state", "moving").stdout.splitlines()
    assert "State moving: joint reactions, with gravity" in lines
    assert "  link i−1 on link i through joint i; moments about the joint's origin" in lines
    row = next(line for line in lines if line.startswith("shoulder") and "base" in line)
    assert row.split() == ["shoulder", "base", *(fmt(v, 4) for v in W.base[0, 0])]
    assert max(len(line) for line in lines) <= 80
