"""`rnea batch`: torques of whole tables, streamed; every bad-row class; atomic output; summary; plot."""

from __future__ import annotations

import io
import json
import os
import pty
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from batchkit import NUMBERED, ROBOT, SPEC, random_states, read_csv, states_csv
from rnea_cli import SpecError, parse_spec, rnea
from rnea_cli.cli import app
from rnea_cli.plot import Envelope
from rnea_cli.stream import batch_file

runner = CliRunner()
RNEA = Path(sys.executable).with_name("rnea")


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args], prog_name="rnea")


@pytest.fixture
def spec_file(tmp_path):
    path = tmp_path / "arm.yaml"
    path.write_text(SPEC)
    return path


def per_state(states: np.ndarray, gravity=None) -> np.ndarray:
    """The reference: one rnea call per state."""
    return np.array([rnea(ROBOT, s[0:3], s[3:6], s[6:9], gravity=gravity) for s in states])


def torques_of(text: str, columns: list[str]) -> np.ndarray:
    header, rows = read_csv(text)
    idx = [header.index(c) for c in columns]
    return np.array([[float(row[j]) for j in idx] for row in rows])


TAU = ["tau1", "tau2", "tau3"]


# --- results --------------------------------------------------------------------------------------

def test_batch_matches_one_rnea_call_per_state_and_passes_columns_through(spec_file, tmp_path):
    states = random_states(40)
    labels = [f"pose {k}, take {'two' if k % 2 else 'one'}" for k in range(40)]  # commas: quoted in the CSV
    t = [f"{k / 100:.4f}" for k in range(40)]  # "0.0100": text kept as written, not re-formatted
    (tmp_path / "states.csv").write_text(states_csv(states, extra={"t": t, "label": labels}))
    result = invoke("batch", spec_file, tmp_path / "states.csv", "-o", tmp_path / "tau.csv")
    assert result.exit_code == 0, result.output
    assert (result.stdout, result.stderr) == ("", "")  # no progress bar: not a terminal
    header, rows = read_csv((tmp_path / "tau.csv").read_text())
    assert header == ["t", "label", *TAU]
    assert [row[0] for row in rows] == t and [row[1] for row in rows] == labels
    np.testing.assert_allclose(torques_of((tmp_path / "tau.csv").read_text(), TAU), per_state(states), rtol=1e-12, atol=1e-12)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.yaml", "states.csv", "tau.csv"]


def test_full_precision_by_default_digits_rounds(spec_file, tmp_path):
    states = random_states(5)
    (tmp_path / "s.csv").write_text(states_csv(states))
    full = invoke("batch", spec_file, tmp_path / "s.csv", "-o", "-").stdout
    tau = per_state(states)
    values = torques_of(full, TAU)
    np.testing.assert_allclose(values, tau, rtol=1e-13)
    assert all(len(cell) > 12 for cell in read_csv(full)[1][0])  # repr: all the digits
    rounded = invoke("batch", spec_file, tmp_path / "s.csv", "-o", "-", "--digits", "2").stdout
    assert read_csv(rounded)[1] == [[repr(round(v, 2) + 0.0) for v in row] for row in values.tolist()]


def test_no_gravity_and_both(spec_file, tmp_path):
    states = random_states(6)
    (tmp_path / "s.csv").write_text(states_csv(states))
    without = invoke("batch", spec_file, tmp_path / "s.csv", "-o", "-", "--no-gravity").stdout
    np.testing.assert_allclose(torques_of(without, TAU), per_state(states, gravity=0), rtol=1e-12, atol=1e-12)
    both = invoke("batch", spec_file, tmp_path / "s.csv", "-o", "-", "--both").stdout
    assert read_csv(both)[0] == [*TAU, "tau1_nog", "tau2_nog", "tau3_nog"]
    np.testing.assert_allclose(torques_of(both, TAU), per_state(states), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(torques_of(both, [f"{c}_nog" for c in TAU]), per_state(states, 0), rtol=1e-12, atol=1e-12)


def test_joint_name_columns_in_any_order_and_missing_columns_are_zero(spec_file, tmp_path):
    states = random_states(12)
    states[:, 6:] = 0.0  # the named file below has no qdd columns: zero
    (tmp_path / "numbered.csv").write_text(states_csv(states))
    named = ["qd_slide", "q_base", "q_shoulder", "q_slide", "qd_base", "qd_shoulder"]
    order = [5, 0, 1, 2, 3, 4]
    (tmp_path / "named.csv").write_text(states_csv(states[:, order], names=named))
    a = invoke("batch", spec_file, tmp_path / "numbered.csv", "-o", "-").stdout
    b = invoke("batch", spec_file, tmp_path / "named.csv", "-o", "-").stdout
    assert a == b and a.count("\n") == 13


@pytest.mark.parametrize("N", [7, 8, 9, 16, 17])
def test_chunk_boundaries(tmp_path, N):
    states = random_states(N, seed=N)
    t = [repr(k * 0.5) for k in range(N)]
    (tmp_path / "s.csv").write_text(states_csv(states, extra={"t": t}))
    one = batch_file(ROBOT, tmp_path / "s.csv", tmp_path / "one.csv", summary=True)
    chunked = batch_file(ROBOT, tmp_path / "s.csv", tmp_path / "chunked.csv", chunk_rows=8, summary=True)
    assert one.rows == chunked.rows == N
    text = (tmp_path / "chunked.csv").read_text()
    assert [row[0] for row in read_csv(text)[1]] == t
    np.testing.assert_allclose(torques_of(text, TAU), per_state(states), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(torques_of(text, TAU), torques_of((tmp_path / "one.csv").read_text(), TAU), rtol=1e-13)
    for a, b in zip(one.sizing.joints, chunked.sizing.joints):  # the summary does not see the chunks either
        assert a.gravity.peak_time == b.gravity.peak_time and a.peak_qd == b.peak_qd
        np.testing.assert_allclose([a.gravity.peak, a.gravity.rms], [b.gravity.peak, b.gravity.rms], rtol=1e-13)


def test_traj_then_batch_round_trip_and_batch_traj(spec_file, tmp_path):
    assert invoke("traj", spec_file, "--rate", "50", "-o", tmp_path / "states.csv").exit_code == 0
    result = invoke("batch", spec_file, tmp_path / "states.csv", "-o", tmp_path / "tau.csv", "--chunk-rows", "16")
    assert result.exit_code == 0, result.output
    header, rows = read_csv((tmp_path / "tau.csv").read_text())
    assert header == ["t", *TAU]
    _, state_rows = read_csv((tmp_path / "states.csv").read_text())
    states = np.array(state_rows, dtype=float)[:, 1:]
    np.testing.assert_allclose(torques_of((tmp_path / "tau.csv").read_text(), TAU), per_state(states), rtol=1e-12, atol=1e-12)
    # Straight from the spec's waypoints: the trajectory's own columns, then the same torques.
    direct = invoke("batch", spec_file, "--traj", "--rate", "50", "-o", "-")
    assert direct.exit_code == 0, direct.output
    header, direct_rows = read_csv(direct.stdout)
    assert header == ["t", *NUMBERED, *TAU]
    assert direct_rows == [state + row[1:] for state, row in zip(state_rows, rows)]


def test_stdin_to_stdout(spec_file):
    states = random_states(3)
    result = runner.invoke(app, ["batch", str(spec_file), "-", "-o", "-"], input=states_csv(states))
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(torques_of(result.stdout, TAU), per_state(states), rtol=1e-12, atol=1e-12)


def test_blank_lines_are_skipped_and_quoted_fields_may_span_lines(spec_file, tmp_path):
    text = 'note,q1,q2,q3\n"two\nlines",0.1,0.2,0.3\n\nplain,0.4,0.5,0.6\n\n'
    (tmp_path / "s.csv").write_text(text)
    result = invoke("batch", spec_file, tmp_path / "s.csv", "-o", "-")
    assert result.exit_code == 0, result.output
    assert [row[0] for row in read_csv(result.stdout)[1]] == ["two\nlines", "plain"]
    (tmp_path / "s.csv").write_text(text + "bad,0.7,x,0.9\n")  # line 7: the quoted field took two lines
    result = invoke("batch", spec_file, tmp_path / "s.csv", "-o", "-", "--chunk-rows", "2")
    assert result.stderr.splitlines()[-1] == f"{tmp_path / 's.csv'}:7: q2: not a number: 'x' (expected a decimal number such as -1.25 or 3e-4)"


def test_passthrough_bytes_that_are_not_utf8_survive(spec_file, tmp_path):
    (tmp_path / "s.csv").write_bytes(b"who,q1,q2,q3\nJ\xf6rg,0.1,0.2,0.3\n")
    assert invoke("batch", spec_file, tmp_path / "s.csv", "-o", tmp_path / "o.csv").exit_code == 0
    assert (tmp_path / "o.csv").read_bytes().splitlines()[1].startswith(b"J\xf6rg,")


# --- bad input --------------------------------------------------------------------------------------

GOOD = "t,q1,q2,q3,qd1\n0,0.1,0.2,0.3,0\n0.1,0.1,0.2,0.3,0\n0.2,0.1,0.2,0.3,0\n"
BAD_ROWS = {
    "missing value": ("0.3,0.1,,0.3,0", 5, "q2: missing value (expected a number; write 0 for zero)"),
    "blank value": ("0.3,0.1, ,0.3,0", 5, "q2: missing value (expected a number; write 0 for zero)"),
    "text": ("0.3,0.1,0.2,abc,0", 5, "q3: not a number: 'abc' (expected a decimal number such as -1.25 or 3e-4)"),
    "nan": ("0.3,nan,0.2,0.3,0", 5, "q1: not finite: 'nan' (NaN and infinity are not allowed)"),
    "inf": ("0.3,0.1,0.2,0.3,-inf", 5, "qd1: not finite: '-inf' (NaN and infinity are not allowed)"),
    "too few fields": ("0.3,0.1,0.2,0.3", 5, "has 4 fields; the header has 5"),
    "too many fields": ("0.3,0.1,0.2,0.3,0,9", 5, "has 6 fields; the header has 5"),
    "first of two problems": ("0.3,0.1,x,0.3,0\n0.4,0.1", 5, "q2: not a number: 'x' (expected a decimal number such as -1.25 or 3e-4)"),
}


@pytest.fixture(params=[False, True], ids=["float", "pyarrow"])
def converter(request, monkeypatch):
    """Run a test with each way of converting CSV fields: float() and (for every chunk) pyarrow's cast."""
    from rnea_cli import states_csv

    monkeypatch.setattr(states_csv, "ARROW_MIN_VALUES", 1 if request.param else 10**12)
    return request.param


@pytest.mark.parametrize("chunk", ["2", "1000"])
@pytest.mark.parametrize("row, line, message", BAD_ROWS.values(), ids=BAD_ROWS.keys())
def test_a_bad_row_stops_the_run_and_writes_nothing(spec_file, tmp_path, row, line, message, chunk, converter):
    path = tmp_path / "s.csv"
    path.write_text(GOOD + row + "\n" + "0.9,0.1,0.2,0.3,0\n" * 5)
    target = tmp_path / "tau.csv"
    target.write_text("old results\n")
    result = invoke("batch", spec_file, path, "-o", target, "--chunk-rows", chunk)
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr == f"{path}:{line}: {message}\n"
    assert target.read_text() == "old results\n"  # untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.yaml", "s.csv", "tau.csv"]  # no temporary


def test_pyarrow_fast_path_changes_nothing(tmp_path, monkeypatch):
    from rnea_cli import states_csv as reader

    states = random_states(600)
    text = states_csv(states).splitlines(keepends=True)
    text[300] = " " + text[300].replace(",", " , ")  # spaces around numbers: float() takes them, pyarrow not
    (tmp_path / "s.csv").write_text("".join(text))
    monkeypatch.setattr(reader, "ARROW_MIN_VALUES", 1)
    fast = batch_file(ROBOT, tmp_path / "s.csv", tmp_path / "fast.csv", chunk_rows=200)
    assert callable(reader._arrow)  # the fast path was taken
    monkeypatch.setattr(reader, "_arrow", False)
    exact = batch_file(ROBOT, tmp_path / "s.csv", tmp_path / "exact.csv", chunk_rows=200)
    assert fast.rows == exact.rows == 600
    assert (tmp_path / "fast.csv").read_bytes() == (tmp_path / "exact.csv").read_bytes()
    np.testing.assert_allclose(torques_of((tmp_path / "fast.csv").read_text(), TAU), per_state(states), rtol=1e-12, atol=1e-12)


def test_the_time_column_is_checked_only_when_the_summary_needs_it(spec_file, tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("t,q1,q2,q3\nstart,0.1,0.2,0.3\n")
    assert invoke("batch", spec_file, path, "-o", "-").exit_code == 0
    result = invoke("batch", spec_file, path, "--summary")
    assert result.stderr == (
        f"{path}:2: t: not a number: 'start' (expected a decimal number such as -1.25 or 3e-4) (the summary and "
        "plot read time in s from column 't'; rename it if it holds something else)\n"
    )


BAD_HEADERS = {
    "no q column": ("t,q1,q3", "header: no column q2 (or q_shoulder): every joint needs its position; qd and qdd columns may be left out (zero)"),
    "joint number out of range": ("q1,q2,q3,qd4", "qd4: no joint 4: the robot has 3 joints, columns qd1..qd3 or qd_<name> (base, shoulder, slide)"),
    "joint zero": ("q0,q1,q2,q3", "q0: no joint 0: the robot has 3 joints, columns q1..q3 or q_<name> (base, shoulder, slide)"),
    "unknown joint name": ("q1,q2,q3,qdd_shoulderr", "qdd_shoulderr: no joint named 'shoulderr' (did you mean 'shoulder'? joints: base, shoulder, slide; a column that is not a joint state must not be named qdd_…)"),
    "joint given twice": ("q1,q2,q3,q_base", "q_base: joint 'base' is given twice, as 'q1' and 'q_base' (keep one)"),
    "column twice": ("t,q1,q2,q3,t", "t: column name appears twice (columns 1 and 5)"),
    "clash with output": ("q1,q2,q3,tau2", "tau2: would repeat a column of the output (tau1, …); rename it"),
    "semicolons": ("t;q1;q2;q3", "header: no column q1 (or q_base): every joint needs its position; qd and qdd columns may be left out (zero); the header is a single column: columns must be separated by commas"),
}


@pytest.mark.parametrize("header, message", BAD_HEADERS.values(), ids=BAD_HEADERS.keys())
def test_bad_headers(spec_file, tmp_path, header, message):
    path = tmp_path / "s.csv"
    path.write_text(f"\n{header}\n1,2,3,4,5\n")  # a blank first line: the header is on line 2
    result = invoke("batch", spec_file, path, "-o", tmp_path / "tau.csv")
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr == f"{path}:2: {message}\n"
    assert not (tmp_path / "tau.csv").exists()


def test_empty_files(spec_file, tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("")
    assert invoke("batch", spec_file, path, "-o", "-").stderr == (
        f"{path}:1: empty file (expected a header naming the columns q1..qn, qd1..qdn, qdd1..qdn)\n"
    )
    path.write_text("t,q1,q2,q3\n")  # a header and no rows: a header and no rows
    assert invoke("batch", spec_file, path, "-o", "-").stdout == "t,tau1,tau2,tau3\n"
    assert invoke("batch", spec_file, tmp_path / "nope.csv", "-o", "-").stderr == f"{tmp_path / 'nope.csv'}: no such file\n"


def test_overflow_is_an_error_at_its_row(spec_file, tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("q1,q2,q3,qd2\n0,0,0,0\n0,0,0,1e200\n")
    result = invoke("batch", spec_file, path, "-o", "-")
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{path}:3: the torque with gravity at joint ")
    assert result.stderr.endswith("(the inputs overflow double precision; use SI units and physically sensible values)\n")


@pytest.mark.parametrize(
    "args, message",
    [
        (["--no-gravity", "--both"], "--both: cannot be combined with --no-gravity (--both writes both)"),
        (["--traj"], "--traj: takes the states from the spec; drop {states} or --traj"),
        (["--via", "0:0,0,0"], "--via: only with --traj (or in 'rnea traj')"),
        (["--rate", "0"], "--rate: only with --traj (or in 'rnea traj')"),
        (["--profile", "cubic"], "--profile: only with --traj (or in 'rnea traj')"),
        (["--plot", "p.jpg"], "--plot: p.jpg: unsupported file type (allowed: .png, .pdf, .svg)"),
    ],
)
def test_bad_option_combinations(spec_file, tmp_path, args, message):
    states = tmp_path / "STATES"
    states.write_text("q1,q2,q3\n")
    result = invoke("batch", spec_file, states, "-o", "-", *args)
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr == message.format(states=states) + "\n"


def test_bad_csv_syntax_names_its_line(spec_file, tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("q1,q2,q3\n1,2,3\n1,2," + "9" * 200_000 + "\n")
    result = invoke("batch", spec_file, path, "-o", tmp_path / "o.csv")
    assert result.stderr == f"{path}:3: bad CSV: field larger than field limit (131072)\n"
    assert not (tmp_path / "o.csv").exists()


def test_nothing_to_do_and_no_states(spec_file, tmp_path):
    assert invoke("batch", spec_file, tmp_path / "s.csv").stderr == (
        "--output: nothing to do: give -o PATH (or - for stdout), --summary or --plot\n"
    )
    assert invoke("batch", spec_file, "-o", "-").stderr == (
        "STATES.csv: missing: give a states table (CSV, .parquet or - for stdin), or --traj\n"
    )
    assert invoke("batch", spec_file, tmp_path / "s.csv", "-o", tmp_path / "no" / "x.csv").stderr == (
        f"{tmp_path / 'no' / 'x.csv'}: cannot write: No such file or directory\n"
    )


# --- atomic output under kill and Ctrl-C -------------------------------------------------------------

def _temporary_being_written(pid: int, folder: Path) -> bool:
    """Whether the process holds an anonymous (O_TMPFILE) or hidden temporary file in ``folder`` with data."""
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
            size = os.stat(fd).st_size
        except OSError:
            continue
        if target.startswith(str(folder)) and ("(deleted)" in target or target.endswith(".tmp")) and size > 0:
            return True
    return False


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=lambda s: s.name)
def test_killed_mid_run_leaves_no_output_and_the_old_file(spec_file, tmp_path, sig):
    target = tmp_path / "tau.csv"
    target.write_text("old results\n")
    process = subprocess.Popen(
        [RNEA, "batch", spec_file, "-", "-o", target, "--chunk-rows", "500"],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )
    # Feed some rows and keep the pipe open: the run has written data and waits for more.
    process.stdin.write(states_csv(random_states(3000)).encode())
    process.stdin.flush()
    deadline = time.monotonic() + 30
    while not _temporary_being_written(process.pid, tmp_path):
        assert time.monotonic() < deadline and process.poll() is None, process.stderr.read()
        time.sleep(0.05)
    process.send_signal(sig)
    _, stderr = process.communicate(timeout=30)
    if sig == signal.SIGINT:
        assert (process.returncode, stderr) == (130, b"interrupted: no output written\n")
    else:
        assert process.returncode == -signal.SIGKILL
    assert target.read_text() == "old results\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.yaml", "tau.csv"]


# --- progress bar -------------------------------------------------------------------------------------

def _on_a_terminal(args) -> str:
    """Run the console script with stderr on a pseudo-terminal; what the terminal received."""
    leader, follower = pty.openpty()
    process = subprocess.Popen([RNEA, *map(str, args)], stderr=follower, stdout=subprocess.DEVNULL)
    os.close(follower)
    seen = b""
    while True:
        try:
            data = os.read(leader, 65536)
        except OSError:  # EIO: the terminal's other end is closed
            break
        if not data:
            break
        seen += data
    os.close(leader)
    assert process.wait(timeout=30) == 0
    return seen.decode()


def test_progress_bar_only_on_a_terminal(spec_file, tmp_path):
    (tmp_path / "s.csv").write_text(states_csv(random_states(2000)))
    args = ["batch", spec_file, tmp_path / "s.csv", "-o", tmp_path / "tau.csv", "--chunk-rows", "200"]
    quiet = invoke(*args)
    assert (quiet.exit_code, quiet.stderr) == (0, "")  # CliRunner's stderr is not a terminal
    # On a terminal: the bar (rows, rows/s, ETA), then a one-line report once it is gone.
    text = _on_a_terminal(args)
    assert "tau.csv" in text and "rows/s" in text and "ETA" in text
    assert f"wrote {tmp_path / 'tau.csv'}: 2,000 rows in" in text
    assert _on_a_terminal([*args, "--quiet"]) == ""


# --- Parquet ------------------------------------------------------------------------------------------

def test_parquet_in_and_out(spec_file, tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    states = random_states(30)
    table = pa.table({"t": np.arange(30) * 0.01, "run": pa.array([k // 10 for k in range(30)], pa.int32()),
                      **{name: states[:, j] for j, name in enumerate(NUMBERED)}})
    pq.write_table(table, tmp_path / "s.parquet")
    result = invoke("batch", spec_file, tmp_path / "s.parquet", "-o", tmp_path / "tau.parquet", "--chunk-rows", "7")
    assert result.exit_code == 0, result.output
    out = pq.read_table(tmp_path / "tau.parquet")
    assert out.column_names == ["t", "run", *TAU]
    assert out.schema.field("run").type == pa.int32()  # passthrough keeps its Arrow type
    np.testing.assert_array_equal(out.column("t").to_numpy(), table.column("t").to_numpy())
    got = np.column_stack([out.column(c).to_numpy() for c in TAU])
    np.testing.assert_allclose(got, per_state(states), rtol=1e-12, atol=1e-12)
    # Parquet in, CSV out: passthrough values as text (floats in repr).
    as_csv = invoke("batch", spec_file, tmp_path / "s.parquet", "-o", "-").stdout
    assert [row[:2] for row in read_csv(as_csv)[1][:2]] == [["0.0", "0"], ["0.01", "0"]]
    # CSV in, Parquet out, with a text passthrough column.
    (tmp_path / "s.csv").write_text(states_csv(states, extra={"label": [f"x{k}" for k in range(30)]}))
    assert invoke("batch", spec_file, tmp_path / "s.csv", "-o", tmp_path / "t2.parquet").exit_code == 0
    assert pq.read_table(tmp_path / "t2.parquet").column("label").to_pylist()[:2] == ["x0", "x1"]


def test_parquet_bad_rows_name_the_row(spec_file, tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns = {name: [0.1] * 10 for name in ("q1", "q2", "q3")}
    columns["q2"][6] = None
    pq.write_table(pa.table(columns), tmp_path / "null.parquet")
    columns["q2"][6], columns["q3"][8] = 0.1, float("nan")
    pq.write_table(pa.table(columns), tmp_path / "nan.parquet")
    pq.write_table(pa.table({"q1": ["a"], "q2": [1.0], "q3": [1.0]}), tmp_path / "text.parquet")
    (tmp_path / "fake.parquet").write_text("q1,q2,q3\n")
    for name, message in [
        ("null", ":7: q2: missing value (null; expected a number)"),
        ("nan", ":9: q3: not finite: nan (NaN and infinity are not allowed)"),
        ("text", ": q1: column of type string; expected numbers (float or integer)"),
        ("fake", ": not a readable Parquet file (Parquet magic bytes not found in footer. Either the file is corrupted or this is not a parquet file.)"),
    ]:
        result = invoke("batch", spec_file, tmp_path / f"{name}.parquet", "-o", tmp_path / "o.parquet", "--chunk-rows", "4")
        assert (result.exit_code, result.stderr) == (2, f"{tmp_path / name}.parquet{message}\n")
        assert not (tmp_path / "o.parquet").exists()


def test_missing_extras_are_named_before_any_work(spec_file, tmp_path, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name in ("pyarrow", "matplotlib") else real(name, *a))
    (tmp_path / "s.csv").write_text("q1,q2,q3\n")
    result = invoke("batch", spec_file, tmp_path / "s.csv", "-o", tmp_path / "tau.parquet")
    assert result.stderr == f"{tmp_path / 'tau.parquet'}: Parquet files need pyarrow: pip install 'rnea[parquet]'\n"
    result = invoke("batch", spec_file, tmp_path / "s.csv", "--plot", tmp_path / "p.png")
    assert result.stderr == "--plot: plots need matplotlib: pip install 'rnea[plot]'\n"


# --- sizing summary -----------------------------------------------------------------------------------

def _expected_stats(states, t):
    qd = states[:, 3:6]
    out = {"peak_qd": np.abs(qd).max(0), "peak_qd_time": t[np.abs(qd).argmax(0)]}
    for key, gravity in (("gravity", None), ("no_gravity", 0)):
        tau = per_state(states, gravity)
        out[key] = {
            "peak": np.abs(tau).max(0), "peak_time": t[np.abs(tau).argmax(0)], "rms": np.sqrt((tau**2).mean(0)),
            "peak_power": np.abs(tau * qd).max(0), "peak_power_time": t[np.abs(tau * qd).argmax(0)],
        }
    return out


def test_summary_json_numbers(spec_file, tmp_path):
    states = random_states(50)
    t = np.arange(50) * 0.02
    (tmp_path / "s.csv").write_text(states_csv(states, extra={"t": [repr(x) for x in t.tolist()]}))
    result = invoke("batch", spec_file, tmp_path / "s.csv", "--summary", "--format", "json", "--chunk-rows", "9")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert (doc["robot"], doc["rows"], doc["time"], doc["start"], doc["end"]) == ("Test arm", 50, "t", 0.0, 0.98)
    expected = _expected_stats(states, t)
    for i, joint in enumerate(doc["joints"]):
        assert (joint["joint"], joint["type"]) == (ROBOT.joints[i].name, ROBOT.joints[i].kind.name)
        assert (joint["unit"], joint["velocity_unit"]) == (("N·m", "rad/s") if i < 2 else ("N", "m/s"))
        assert joint["peak_qd"] == expected["peak_qd"][i] and joint["peak_qd_time"] == expected["peak_qd_time"][i]
        for key in ("gravity", "no_gravity"):
            for name, values in expected[key].items():
                assert joint[key][name] == pytest.approx(values[i], rel=1e-12), (i, key, name)


def test_summary_table_and_row_numbers_without_t(spec_file, tmp_path):
    states = random_states(20)
    (tmp_path / "s.csv").write_text(states_csv(states))
    result = invoke("batch", spec_file, tmp_path / "s.csv", "--summary")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0] == "Test arm: 20 rows (no 't' column: times are row numbers)"
    assert lines[1].rstrip() == "sizing with gravity"
    header = next(line for line in lines if "peak |τ|" in line)
    assert [c.strip() for c in header.strip("┃").split("┃")] == ["joint", "unit", "peak |τ|", "at row", "RMS τ", "peak |q̇|", "peak |τ·q̇| W"]
    expected = _expected_stats(states, np.arange(1, 21))
    row = next(line for line in lines if line.startswith("│ slide "))
    g = expected["gravity"]
    assert [c.strip() for c in row.strip("│").split("│")] == [
        "slide", "N, m/s", f"{g['peak'][2]:.4f}", str(int(g["peak_time"][2])), f"{g['rms'][2]:.4f}",
        f"{expected['peak_qd'][2]:.4f}", f"{g['peak_power'][2]:.4f}",
    ]
    assert "sizing without gravity" in result.stdout


def test_summary_goes_to_stderr_when_the_torques_are_on_stdout(spec_file, tmp_path):
    (tmp_path / "s.csv").write_text(states_csv(random_states(4)))
    result = invoke("batch", spec_file, tmp_path / "s.csv", "-o", "-", "--summary", "-f", "json")
    assert read_csv(result.stdout)[0] == TAU
    assert json.loads(result.stderr)["rows"] == 4


# --- plot ---------------------------------------------------------------------------------------------

def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_plot_is_a_png_of_sensible_size(spec_file, tmp_path):
    assert invoke("traj", spec_file, "--rate", "200", "-o", tmp_path / "s.csv").exit_code == 0
    result = invoke("batch", spec_file, tmp_path / "s.csv", "--both", "--plot", tmp_path / "plot.png")
    assert result.exit_code == 0, result.output
    assert "sizing with gravity" in result.stdout  # --plot always prints the summary
    data = (tmp_path / "plot.png").read_bytes()
    width, height = _png_size(data)
    assert 800 <= width <= 2000 and 600 <= height <= 1600
    assert 20_000 < len(data) < 5_000_000


def test_plot_of_a_decimated_run(tmp_path):
    from rnea_cli.plot import render

    states = random_states(3000)
    (tmp_path / "s.csv").write_text(states_csv(states))
    result = batch_file(ROBOT, tmp_path / "s.csv", None, plot=True, max_plot_buckets=100, chunk_rows=700)
    assert result.plot.envelope.size == 32 and len(result.plot.envelope.series()[0]) <= 100
    out = io.BytesIO()
    render(out, "png", ROBOT, result.plot, "s.csv")
    assert _png_size(out.getvalue())[0] > 800


def test_envelope_keeps_every_peak_whatever_the_chunks():
    rng = np.random.default_rng(5)
    values = rng.normal(size=(10_007, 4))
    t = np.arange(10_007) * 0.001
    whole = Envelope(4, max_buckets=64)
    whole.add(t, values)
    pieces = Envelope(4, max_buckets=64)
    edges = np.sort(rng.choice(np.arange(1, 10_007), 20, replace=False))
    for a, b in zip(np.r_[0, edges], np.r_[edges, 10_007]):
        pieces.add(t[a:b], values[a:b])
    for env in (whole, pieces):
        tt, lo, hi = env.series()
        assert len(tt) <= 64 and env.size == 256
        np.testing.assert_array_equal(lo.min(0), values.min(0))
        np.testing.assert_array_equal(hi.max(0), values.max(0))
        np.testing.assert_array_equal(tt, t[:: env.size])
    np.testing.assert_array_equal(whole.series()[1], pieces.series()[1])


# --- the library stays light ----------------------------------------------------------------------------

def test_batch_library_modules_import_no_cli_or_optional_packages():
    code = (
        "import sys, rnea_cli, rnea_cli.stream, rnea_cli.states_csv, rnea_cli.trajectory, rnea_cli.sizing, "
        "rnea_cli.plot, rnea_cli.tables; "
        "print(sorted(m for m in ('typer', 'rich', 'matplotlib', 'pyarrow') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_library_errors_are_spec_errors(tmp_path):
    (tmp_path / "s.csv").write_text("q1,q2,q3\n1,2\n")
    with pytest.raises(SpecError) as caught:
        batch_file(ROBOT, tmp_path / "s.csv", tmp_path / "o.csv")
    assert str(caught.value) == f"{tmp_path / 's.csv'}:2: has 2 fields; the header has 3"
    assert caught.value.location.line == 2


# --- ten million rows -------------------------------------------------------------------------------------

PENDULUM = """\
name: pendulum
convention: standard
joints:
  - {name: j1, type: revolute, a: 0.5, mass: 2, com: [-0.25, 0, 0], inertia: [0.01, 0.05, 0.05]}
"""
STREAM_RUN = """
import json, os, resource, sys, time
from rnea_cli import parse_spec
from rnea_cli.stream import batch_file
robot = parse_spec(sys.argv[3], "pendulum.yaml").robot
before = int(open("/proc/self/statm").read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
start = time.perf_counter()
result = batch_file(robot, sys.argv[1], sys.argv[2])
seconds = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps({"rows": result.rows, "seconds": seconds, "growth_mb": (peak - before) / 1e6, "stages": result.seconds}))
"""


@pytest.mark.slow
def test_ten_million_rows_stream_through_in_bounded_memory(tmp_path):
    """The whole pipeline (read, engine, write) on 10M rows: memory must not grow with the table."""
    rows = 10_000_000
    block = "".join(f"{(k % 2000 - 1000) * 0.001!r}\n" for k in range(10_000))  # q1 from -1 to 1 rad
    source, target = tmp_path / "ten_million.csv", tmp_path / "torques.csv"
    with open(source, "w") as f:
        f.write("q1\n")
        for _ in range(rows // 10_000):
            f.write(block)
    try:
        done = subprocess.run([sys.executable, "-c", STREAM_RUN, source, target, PENDULUM],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        report = json.loads(done.stdout)
        print(f"\n10M rows: {report['seconds']:.1f} s, {rows / report['seconds']:,.0f} rows/s, "
              f"peak RSS growth {report['growth_mb']:.0f} MB, stages {report['stages']}")
        assert report["rows"] == rows
        assert report["growth_mb"] < 500, report
        with open(target, "rb") as f:
            assert f.readline() == b"tau1\n"
            head = [float(f.readline()) for _ in range(3)]
            f.seek(-4096, os.SEEK_END)
            tail = float(f.read().splitlines()[-1])
        robot = parse_spec(PENDULUM, "pendulum.yaml").robot
        expected = rnea(robot, np.array([[-1.0], [-0.999], [-0.998], [0.999]]))[:, 0]
        np.testing.assert_allclose([*head, tail], expected, rtol=1e-12)
        with open(target, "rb") as f:
            lines = sum(piece.count(b"\n") for piece in iter(lambda: f.read(1 << 24), b""))
        assert lines == rows + 1
    finally:
        source.unlink(missing_ok=True)
        target.unlink(missing_ok=True)
