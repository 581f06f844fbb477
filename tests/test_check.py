"""`rnea check`: expected torque tables guard a robot model in CI."""

from __future__ import annotations

import shutil
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rnea_cli.cli import app

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
runner = CliRunner()

# A vertical slider: with q̈ = 0.5 m/s² and g = 10 m/s² its force is exactly 2·0.5 = 1 N without
# gravity and 2·(0.5 + 10) = 21 N with it, so tolerance boundaries can be tested exactly.
SLIDER = textwrap.dedent(
    """\
    name: slider
    convention: standard
    gravity: [0, 0, -10]
    joints:
      - {name: lift, type: prismatic, mass: 2, com: [0, 0, 0], inertia: [1, 1, 1]}
    states:
      - name: up
        q: [0.3]
        qdd: [0.5]
        expect: {no_gravity: [1.0], gravity: [EXPECTED]}
    """
)


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def slider(tmp_path, expected="21.0", extra="") -> Path:
    path = tmp_path / "slider.yaml"
    path.write_text(SLIDER.replace("EXPECTED", expected) + extra)
    return path


def test_course_robots_pass():
    result = invoke("check", *sorted(ROBOTS.glob("r*.yaml")))
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert f"PASS {ROBOTS / 'rr.yaml'}: 8 values in 2 states within tolerance" in lines
    assert f"PASS {ROBOTS / 'rp.yaml'}: 8 values in 2 states within tolerance" in lines
    assert f"PASS {ROBOTS / 'rrr.yaml'}: 6 values in 1 state within tolerance" in lines
    assert lines[-1] == "3 files: 3 passed, 0 failed, 0 bad input"


def test_a_nudged_value_fails_with_its_row(tmp_path):
    path = tmp_path / "rrr.yaml"
    path.write_text((ROBOTS / "rrr.yaml").read_text().replace("104.18293021654193", "104.19293021654193"))
    result = invoke("check", path)
    assert result.exit_code == 1
    lines = result.stdout.splitlines()
    assert lines[0] == f"FAIL {path}: 1 of 6 values outside tolerance"
    row = next(line for line in lines if line.startswith(" 4.1"))
    assert [c.strip() for c in row.split("│")] == [
        "4.1", "j2", "gravity", "104.19293", "104.18293", "-1.00e-02", f"{1e-6 + 1e-6 * 104.19293021654193:.2e}",
    ]
    assert lines[-1] == "1 file: 0 passed, 1 failed, 0 bad input"


@pytest.mark.parametrize(
    "expected, args, code",
    [
        ("21.5", ["--abs", "0.5", "--rel", "0"], 0),  # |21 − 21.5| = 0.5 ≤ 0.5: on the boundary passes
        ("21.500000001", ["--abs", "0.5", "--rel", "0"], 1),
        ("24.0", ["--abs", "0", "--rel", "0.125"], 0),  # |21 − 24| = 3 = 0.125·24
        ("24.000001", ["--abs", "0", "--rel", "0.125"], 1),
        ("21.00002", [], 0),  # default 1e-6 + 1e-6·21.00002 ≈ 2.2e-5 allows 2e-5 ...
        ("21.00003", [], 1),  # ... but not 3e-5
    ],
)
def test_tolerance_boundary(tmp_path, expected, args, code):
    assert invoke("check", slider(tmp_path, expected), *args).exit_code == code


def test_tolerance_precedence_state_over_file_command_line_over_both(tmp_path):
    file_level = "tolerance: {abs: 1.0, rel: 0}\n"
    assert invoke("check", slider(tmp_path, "21.9", file_level)).exit_code == 0  # the file's abs 1.0
    assert invoke("check", slider(tmp_path, "22.1", file_level)).exit_code == 1
    state_level = SLIDER.replace("EXPECTED", "22.1").replace(
        "gravity: [22.1]}", "gravity: [22.1], tolerance: {abs: 2, rel: 0}}"
    )
    path = tmp_path / "state.yaml"
    path.write_text(state_level + file_level)
    assert invoke("check", path).exit_code == 0  # the state's abs 2 beats the file's 1
    assert invoke("check", path, "--abs", "0.5").exit_code == 1  # the command line beats both


def test_unchecked_state_is_reported_and_require_all_fails_it(tmp_path):
    path = tmp_path / "rr.yaml"
    text = (ROBOTS / "rr.yaml").read_text()
    start = text.index("    expect:", text.index('name: "2.2"'))
    path.write_text(text[:start])  # state 2.2 loses its expect block (it was the file's last lines)
    result = invoke("check", path)
    assert result.exit_code == 0
    assert result.stdout.splitlines()[:2] == [f"PASS {path}: 4 values in 1 state within tolerance", "  unchecked: 2.2"]
    assert result.stdout.splitlines()[-1] == "1 file: 1 passed, 0 failed, 0 bad input; 1 state unchecked"
    strict = invoke("check", path, "--require-all")
    assert strict.exit_code == 1
    assert "  unchecked (--require-all): 2.2" in strict.stdout.splitlines()


def test_update_then_check_passes_and_golden_is_the_solve_csv(tmp_path):
    golden = tmp_path / "golden.csv"
    result = invoke("check", ROBOTS / "rp.yaml", "--update", golden)
    assert result.exit_code == 0
    assert result.stdout == f"wrote {golden}: 4 rows, 2 states of {ROBOTS / 'rp.yaml'}\n"
    assert golden.read_text() == invoke("solve", ROBOTS / "rp.yaml", "--format", "csv").stdout
    assert [p.name for p in tmp_path.iterdir()] == ["golden.csv"]
    result = invoke("check", ROBOTS / "rp.yaml", "--expected", golden)
    assert result.exit_code == 0
    assert result.stdout.splitlines()[0] == f"PASS {ROBOTS / 'rp.yaml'}: 8 values in 2 states within tolerance"


def _golden(tmp_path, robot="rr.yaml") -> Path:
    golden = tmp_path / "golden.csv"
    assert invoke("check", ROBOTS / robot, "--update", golden).exit_code == 0
    return golden


def test_golden_row_for_a_state_that_no_longer_exists_fails(tmp_path):
    golden = _golden(tmp_path)
    golden.write_text(golden.read_text() + "9.9,j1,revolute,N·m,1.0,2.0\n")
    result = invoke("check", ROBOTS / "rr.yaml", "--expected", golden)
    assert result.exit_code == 1
    assert "  golden line 6: state '9.9' is not in the spec any more" in result.stdout.splitlines()


def test_state_missing_from_the_golden_file_is_unchecked(tmp_path):
    golden = _golden(tmp_path)
    golden.write_text("".join(line for line in golden.read_text().splitlines(True) if not line.startswith("2.2,")))
    result = invoke("check", ROBOTS / "rr.yaml", "--expected", golden)
    assert result.exit_code == 0
    assert "  unchecked: 2.2" in result.stdout.splitlines()
    assert invoke("check", ROBOTS / "rr.yaml", "--expected", golden, "--require-all").exit_code == 1


def test_golden_missing_a_joint_row_fails(tmp_path):
    golden = _golden(tmp_path)
    golden.write_text("".join(line for line in golden.read_text().splitlines(True) if not line.startswith("2.2,j2")))
    result = invoke("check", ROBOTS / "rr.yaml", "--expected", golden)
    assert result.exit_code == 1
    assert "  state '2.2': no golden row for joint 'j2'" in result.stdout.splitlines()


BAD_GOLDEN = {
    "not a number": (lambda t: t.replace("318.1936627298151", "lots"), ":2:6: gravity: not a number: 'lots'"),
    "not finite": (lambda t: t.replace("318.1936627298151", "nan"), ":2:6: gravity: must be finite; got nan"),
    "missing column": (lambda t: t.replace(",gravity\n", ",g\n", 1), ":1:1: header lacks column 'gravity'"),
    "field count": (lambda t: t.replace("2.1,j2,revolute,", "2.1,j2,"), ":3: has 5 fields; the header has 6"),
    "duplicate row": (lambda t: t + t.splitlines(True)[1], ":6: second row for state '2.1', joint 'j1' (first at line 2)"),
    "empty": (lambda t: "", ":1:1: empty golden file"),
}


@pytest.mark.parametrize("mutate, message", BAD_GOLDEN.values(), ids=BAD_GOLDEN.keys())
def test_bad_golden_file_is_exit_2(tmp_path, mutate, message):
    golden = _golden(tmp_path)
    golden.write_text(mutate(golden.read_text()))
    result = invoke("check", ROBOTS / "rr.yaml", "--expected", golden)
    assert result.exit_code == 2
    errors = [line for line in result.stderr.splitlines() if "warning:" not in line]
    assert len(errors) == 1 and errors[0].startswith(f"{golden}{message}")
    assert result.stdout == ""


def test_missing_golden_file_and_misused_options(tmp_path):
    result = invoke("check", ROBOTS / "rr.yaml", "--expected", tmp_path / "none.csv")
    assert result.exit_code == 2 and result.stderr.splitlines()[-1] == f"{tmp_path / 'none.csv'}: no such file"
    result = invoke("check", ROBOTS / "rr.yaml", ROBOTS / "rp.yaml", "--expected", tmp_path / "g.csv")
    assert result.exit_code == 2 and result.stderr.splitlines()[-1] == "--expected: takes exactly one robot spec; got 2"


def test_bad_spec_among_several_files_is_exit_2_and_the_others_still_run(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("convention: standard\njoints: []\n")
    result = invoke("check", ROBOTS / "rr.yaml", bad)
    assert result.exit_code == 2
    assert f"PASS {ROBOTS / 'rr.yaml'}: 8 values in 2 states within tolerance" in result.stdout.splitlines()
    assert f"{bad}:2:9: joints: must not be empty (at least 1 entry)" in result.stderr.splitlines()
    assert result.stdout.splitlines()[-1] == "2 files: 1 passed, 0 failed, 1 bad input"


def test_spec_expect_block_errors(tmp_path):
    path = slider(tmp_path).with_name("short.yaml")
    path.write_text(SLIDER.replace("gravity: [EXPECTED]", "gravity: [1, 2]"))
    result = invoke("check", path)
    assert result.exit_code == 2
    assert result.stderr == f"{path}:10:42: states[0].expect.gravity: has 2 values; the robot has 1 joints (lift)\n"
    path.write_text(SLIDER.replace("{no_gravity: [1.0], gravity: [EXPECTED]}", "{tolerance: {abs: 1}}"))
    result = invoke("check", path)
    assert result.exit_code == 2
    assert result.stderr == (
        f"{path}:10:13: states[0].expect: gives no expected values (allowed: no_gravity, gravity, or both, "
        "one value per joint)\n"
    )


def test_junit_report_counts_tests_and_failures(tmp_path):
    nudged = tmp_path / "rrr.yaml"
    nudged.write_text((ROBOTS / "rrr.yaml").read_text().replace("104.18293021654193", "104.3"))
    unchecked = tmp_path / "plain.yaml"
    unchecked.write_text(SLIDER.replace("    expect: {no_gravity: [1.0], gravity: [EXPECTED]}\n", ""))
    bad = tmp_path / "bad.yaml"
    bad.write_text("convention: standard\n")
    report = tmp_path / "junit.xml"
    result = invoke("check", ROBOTS / "rr.yaml", nudged, unchecked, bad, "--junit", report)
    assert result.exit_code == 2
    root = ET.parse(report).getroot()
    assert root.tag == "testsuites"
    assert {k: root.get(k) for k in ("tests", "failures", "errors", "skipped")} == {
        "tests": "8", "failures": "1", "errors": "1", "skipped": "1",
    }
    suites = {s.get("name"): s for s in root.iter("testsuite")}
    rr = suites[str(ROBOTS / "rr.yaml")]
    assert [c.get("name") for c in rr.iter("testcase")] == [
        "state 2.1: no_gravity", "state 2.1: gravity", "state 2.2: no_gravity", "state 2.2: gravity",
    ]
    failed = [c for c in suites[str(nudged)].iter("testcase") if c.find("failure") is not None]
    assert [c.get("name") for c in failed] == ["state 4.1: gravity"]
    assert failed[0].find("failure").text.startswith("j2: expected 104.3, got 104.18293021654")


def test_json_format(tmp_path):
    import json

    result = invoke("check", slider(tmp_path, "21.5"), "--format", "json")
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    (file,) = doc["files"]
    assert file["passed"] is False
    assert file["checks"][1] == {
        "state": "up", "joint": "lift", "column": "gravity", "expected": 21.5, "got": 21.0,
        "difference": -0.5, "allowed": 1e-6 + 1e-6 * 21.5, "passed": False,
    }
    assert doc["summary"] == {"files": 1, "passed": 0, "failed": 1, "bad_input": 0, "unchecked": 0}
