"""The command line, through typer's CliRunner: every format, and every class of bad input."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rnea_cli import load_spec, rnea
from rnea_cli.cli import app

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
runner = CliRunner()


def invoke(*args: str):
    return runner.invoke(app, [str(a) for a in args])


def library_torques(name: str):
    """What the library computes for a course robot's states: (names, without gravity, with gravity)."""
    spec = load_spec(ROBOTS / name)
    q, qd, qdd = (np.array([getattr(s, k) for s in spec.states]) for k in ("q", "qd", "qdd"))
    return [s.name for s in spec.states], rnea(spec.robot, q, qd, qdd, gravity=0), rnea(spec.robot, q, qd, qdd)


def test_solve_table_shows_each_state_with_its_torques():
    result = invoke("solve", ROBOTS / "rrr.yaml")
    assert result.exit_code == 0, result.output
    _, without, with_g = library_torques("rrr.yaml")
    lines = result.stdout.splitlines()
    assert lines[0].startswith("RRR arm (exercise 4)")
    assert "State 4.1" in lines
    assert "  q = [0.3491, 0.6981, 0.1745]" in lines
    assert "  q̇ = [0.2000, 0.1500, -0.2000]" in lines
    assert "  q̈ = [0.1000, 0.0850, 0.0000]" in lines
    header = next(line for line in lines if "τ without gravity" in line)
    assert [c.strip() for c in header.strip("┃").split("┃")] == [
        "joint", "type", "unit", "τ without gravity", "τ with gravity", "gravity share",
    ]
    for i, name in enumerate(["j1", "j2", "j3"]):
        row = next(line for line in lines if line.startswith(f"│ {name} "))
        cells = [c.strip() for c in row.strip("│").split("│")]
        share = with_g[0, i] - without[0, i]
        assert cells == [name, "revolute", "N·m", f"{without[0, i]:.4f}", f"{with_g[0, i]:.4f}", f"{share:.4f}"]
    # The course's RRR inertias break the triangle inequality, which robots/rrr.yaml accepts per joint.
    assert result.stderr == ""


def test_solve_table_units_for_a_prismatic_joint_and_digits():
    result = invoke("solve", ROBOTS / "rp.yaml", "--digits", "2", "--state", "3.2")
    assert result.exit_code == 0
    assert "State 3.1" not in result.stdout and "State 3.2" in result.stdout
    row = next(line for line in result.stdout.splitlines() if line.startswith("│ j2 "))
    _, without, with_g = library_torques("rp.yaml")
    assert [c.strip() for c in row.strip("│").split("│")][:5] == [
        "j2", "prismatic", "N", f"{without[1, 1]:.2f}", f"{with_g[1, 1]:.2f}",
    ]


def test_solve_csv_is_full_precision_and_matches_the_library():
    result = invoke("solve", ROBOTS / "rp.yaml", "--format", "csv")
    assert result.exit_code == 0
    names, without, with_g = library_torques("rp.yaml")
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert list(rows[0]) == ["state", "joint", "type", "unit", "no_gravity", "gravity"]
    expected = [
        (s, j, t, u, repr(float(without[k, i])), repr(float(with_g[k, i])))
        for k, s in enumerate(names)
        for i, (j, t, u) in enumerate([("j1", "revolute", "N·m"), ("j2", "prismatic", "N")])
    ]
    assert [tuple(r.values()) for r in rows] == expected


def test_solve_json_document(tmp_path):
    result = invoke("solve", ROBOTS / "rr.yaml", "--format", "json")
    assert result.exit_code == 0
    doc = json.loads(result.stdout)
    names, without, with_g = library_torques("rr.yaml")
    assert doc["robot"] == "RR planar arm (exercise 2)"
    assert [s["name"] for s in doc["states"]] == names
    first = doc["states"][0]
    assert first["q"] == [np.pi / 9, 2 * np.pi / 9] and first["qd"] == [0.2, 0.15] and first["qdd"] == [0.1, 0.085]
    assert first["torques"][1] == {
        "joint": "j2", "type": "revolute", "unit": "N·m",
        "no_gravity": float(without[0, 1]), "gravity": float(with_g[0, 1]),
    }
    rounded = json.loads(invoke("solve", ROBOTS / "rr.yaml", "-f", "json", "--digits", "3").stdout)
    assert rounded["states"][0]["torques"][0]["gravity"] == round(float(with_g[0, 0]), 3)


def test_solve_writes_csv_file_beside_the_table(tmp_path):
    target = tmp_path / "out.csv"
    result = invoke("solve", ROBOTS / "rr.yaml", "--csv", target)
    assert result.exit_code == 0
    assert "State 2.1" in result.stdout
    assert target.read_text() == invoke("solve", ROBOTS / "rr.yaml", "-f", "csv").stdout
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]  # no temporary file left behind


def test_validate_summarises_the_chain():
    result = invoke("validate", ROBOTS / "rp.yaml")
    assert result.exit_code == 0
    out = result.stdout
    assert out.splitlines()[0] == "RP planar arm (exercise 3)"
    assert "convention: standard DH" in out
    row = next(line for line in out.splitlines() if line.startswith("│ 2 "))
    assert [c.strip() for c in row.strip("│").split("│")] == ["2", "j2", "prismatic", "0", "0", "1", "0", "6", "0, 0, 0"]
    assert "states: 2 (3.1, 3.2)" in out
    assert f"OK: {ROBOTS / 'rp.yaml'} is a valid spec with 2 joints" in out.replace("\n", " ")


def test_names_are_printed_as_given_never_as_markup_or_emoji(tmp_path):
    """Names come from the user's file: rich must not read "[bold]" as a style or ":smile:" as an emoji."""
    text = (ROBOTS / "rrr.yaml").read_text()
    text = text.replace("name: j1", 'name: "[bold]x"').replace("name: j2", 'name: ":smile:"').replace('name: "4.1"', 'name: "[red]s"')
    spec = tmp_path / "names.yaml"
    spec.write_text(text)
    solved = invoke("solve", spec, "--state", "[red]s")
    assert solved.exit_code == 0
    assert "State [red]s" in solved.stdout
    cells = [line.split("│")[1].strip() for line in solved.stdout.splitlines() if line.startswith("│")]
    assert cells == ["[bold]x", ":smile:", "j3"]
    validated = invoke("validate", spec)
    assert validated.exit_code == 0
    assert [line.split("│")[2].strip() for line in validated.stdout.splitlines() if line.startswith("│")] == ["[bold]x", ":smile:", "j3"]


def _bad(tmp_path, text: str) -> str:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return str(path)


BAD_SPECS = {
    "yaml syntax": ("name: [x\n", ":2:1: YAML syntax:"),
    "unknown key": ("convention: standard\nbogus: 1\njoints: []\n", ":2:1: bogus: unknown key 'bogus'"),
    "wrong type": ("convention: 3\njoints: []\n", ":1:13: convention: got 3"),
    "bad vector length": (
        (ROBOTS / "rrr.yaml").read_text().replace("q: [pi/9, 2*pi/9, pi/18]", "q: [pi/9, 2*pi/9]"),
        ": states[0].q: has 2 values; the robot has 3 joints (j1, j2, j3)",
    ),
    "nan": ((ROBOTS / "rr.yaml").read_text().replace("mass: 22", "mass: .nan"), ": joints[0].mass: must be a finite number; got nan"),
    "bad expression": ((ROBOTS / "rr.yaml").read_text().replace("pi/9,", "pi//9,"), ": states[0].q[0]: bad expression 'pi//9'"),
    "unknown joint type": ((ROBOTS / "rr.yaml").read_text().replace("type: revolute", "type: hinge", 1), ": joints[0].type: got 'hinge'"),
    "bad inertia": ((ROBOTS / "rr.yaml").read_text().replace("[0, 0, 0.4]", "[0, 0, -0.4]"), ": joints[0].inertia: inertia is not positive semi-definite"),
}


@pytest.mark.parametrize("command", ["solve", "validate"])
@pytest.mark.parametrize("text, fragment", BAD_SPECS.values(), ids=BAD_SPECS.keys())
def test_bad_spec_is_one_line_and_exit_2(tmp_path, command, text, fragment):
    path = _bad(tmp_path, text)
    result = invoke(command, path)
    assert result.exit_code == 2
    assert result.stdout == ""
    errors = [line for line in result.stderr.splitlines() if "warning:" not in line]
    assert len(errors) == 1 and errors[0].startswith(path + ":")
    assert fragment in errors[0]
    assert "Traceback" not in result.output


def test_missing_file(tmp_path):
    result = invoke("solve", tmp_path / "nope.yaml")
    assert (result.exit_code, result.stderr) == (2, f"{tmp_path / 'nope.yaml'}: no such file\n")


def test_unknown_state_and_no_states(tmp_path):
    result = invoke("solve", ROBOTS / "rr.yaml", "--state", "9.9")
    assert result.exit_code == 2
    assert result.stderr.splitlines()[-1] == f"--state: no state named '9.9' in {ROBOTS / 'rr.yaml'} (allowed: 2.1, 2.2)"
    text = (ROBOTS / "rrr.yaml").read_text().split("states:")[0]
    path = _bad(tmp_path, text)
    result = invoke("solve", path)
    assert result.exit_code == 2
    assert result.stderr.splitlines()[-1] == f"{path}: states: no states to evaluate (add a 'states:' list to the spec)"


def test_triangle_warnings_go_to_stderr_and_strict_turns_them_into_an_error(tmp_path):
    lines = (ROBOTS / "rrr.yaml").read_text().splitlines(keepends=True)
    unjudged = tmp_path / "rrr.yaml"  # the course RRR without its accept: lines
    unjudged.write_text("".join(line for line in lines if "accept: [triangle-inequality]" not in line))
    result = invoke("solve", unjudged, "-f", "csv")
    assert result.exit_code == 0
    assert [line.split(": warning: ")[0] for line in result.stderr.splitlines()] == [
        f"{unjudged}:18:14: joints[0].inertia", f"{unjudged}:24:14: joints[1].inertia"]
    assert "warning" not in result.stdout
    result = invoke("solve", unjudged, "--strict")
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.startswith(f"{unjudged}:18:14: joints[0].inertia: principal moments (0.2, 0.2, 0.8)")
    assert result.stderr.rstrip().endswith("rejected under --strict")
    assert invoke("solve", ROBOTS / "rrr.yaml", "--strict").exit_code == 0  # accepted, so not an error either


@pytest.mark.parametrize(
    "args, message",
    [
        (["solve", "--fromat", "csv", "x.yaml"], "rnea solve: No such option: --fromat (Possible options: --format) (see 'rnea solve --help')"),
        (["solve", "ROBOT", "--format", "xml"], "rnea solve: Invalid value for '--format' / '-f': 'xml' is not one of 'table', 'csv', 'json'. (see 'rnea solve --help')"),
        (["solve"], "rnea solve: Missing argument 'ROBOT.yaml'. (see 'rnea solve --help')"),
        (["solve", "ROBOT", "--digits", "-1"], "rnea solve: Invalid value for '--digits': -1 is not in the range 0<=x<=17. (see 'rnea solve --help')"),
        (["frobnicate"], "rnea: No such command 'frobnicate'. (see 'rnea --help')"),
    ],
)
def test_command_line_mistakes_are_one_line_exit_2(args, message):
    result = runner.invoke(app, args, prog_name="rnea")
    assert result.exit_code == 2
    assert result.stderr == message + "\n"
    assert result.stdout == ""


def test_unwritable_csv_target_is_a_clean_error(tmp_path):
    target = tmp_path / "missing-folder" / "out.csv"
    result = invoke("solve", ROBOTS / "rr.yaml", "--csv", target)
    assert result.exit_code == 2
    assert result.stderr.splitlines()[-1] == f"{target}: cannot write: No such file or directory"
    assert result.stdout == ""


def test_help_lists_the_commands_in_a_reading_order():
    result = runner.invoke(app, ["--help"], prog_name="rnea")
    assert result.exit_code == 0
    listed = [line.split()[0] for line in result.stdout.split("Commands:")[1].splitlines() if line.strip()]
    assert listed == ["solve", "validate", "check", "batch", "traj", "terms", "fd", "simulate", "convert"]


def test_bare_rnea_prints_the_help_on_stderr_and_exits_2():
    result = runner.invoke(app, [], prog_name="rnea")
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr.startswith("Usage: rnea [OPTIONS] COMMAND [ARGS]...\n")
    assert "  solve " in result.stderr and "(see 'rnea --help')" not in result.stderr


def test_library_imports_neither_typer_nor_rich():
    code = "import sys, rnea_cli; rnea_cli.load_robot; print(sorted(m for m in ('typer', 'rich') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_console_script_end_to_end():
    """The installed `rnea` program, as a user runs it (process exit codes, streams)."""
    exe = Path(sys.executable).with_name("rnea")
    done = subprocess.run([exe, "solve", ROBOTS / "rr.yaml", "-f", "json"], capture_output=True, text=True)
    assert done.returncode == 0 and json.loads(done.stdout)["robot"] == "RR planar arm (exercise 2)"
    done = subprocess.run([exe, "solve", "nope.yaml"], capture_output=True, text=True)
    assert (done.returncode, done.stdout, done.stderr) == (2, "", "nope.yaml: no such file\n")


def test_results_that_overflow_are_an_error_naming_state_and_joint(tmp_path):
    path = _bad(
        tmp_path,
        "convention: standard\njoints:\n"
        "  - {name: j1, type: revolute, a: 1, mass: 1.0e300, com: [-0.5, 0, 0], inertia: [1, 1, 1]}\n"
        "states:\n  - {name: fast, q: [0], qdd: [1.0e300]}\n",
    )
    result = invoke("solve", path, "--format", "csv")
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr == (
        f"{path}:5:5: state 'fast': the torque without gravity at joint 'j1' is inf "
        "(the inputs overflow double precision; use SI units and physically sensible values)\n"
    )


def test_huge_values_are_shown_in_exponent_form(tmp_path):
    path = _bad(
        tmp_path,
        "convention: standard\njoints:\n"
        "  - {name: j1, type: revolute, a: 1, mass: 2, com: [-0.5, 0, 0], inertia: [1, 1, 1]}\n"
        "states:\n  - {name: fast, q: [0], qdd: [1.0e12]}\n",
    )
    result = invoke("solve", path)
    assert result.exit_code == 0
    assert "  q̈ = [1.0000e+12]" in result.stdout.splitlines()
    row = next(line for line in result.stdout.splitlines() if line.startswith("│ j1 "))
    assert [c.strip() for c in row.strip("│").split("│")][3] == f"{(1 + 2 * 0.25) * 1e12:.4e}"  # (Izz + m r²) q̈
