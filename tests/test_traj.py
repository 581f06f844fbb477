"""Trajectory generation: the segment math analytically, sampling, --via parsing, and `rnea traj`."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from typer.testing import CliRunner

from batchkit import ROBOT, SPEC
from rnea_cli import SpecError, parse_spec
from rnea_cli.cli import app
from rnea_cli.spec import Waypoint
from rnea_cli.trajectory import PROFILES, Trajectory, make_trajectory, parse_via

runner = CliRunner()


def trajectory(profile: str) -> Trajectory:
    times = [0.0, 0.4, 1.0, 1.7]
    q = [[0.0, 1.0, -0.5], [1.2, -0.3, 0.5], [0.2, 0.4, 0.5], [-0.6, 0.0, 1.5]]
    return make_trajectory([Waypoint(t, np.array(p)) for t, p in zip(times, q)], profile)


@pytest.mark.parametrize("profile", PROFILES)
def test_profiles_go_from_rest_at_0_to_rest_at_1(profile):
    s, ds, dds = PROFILES[profile](np.array([0.0, 1.0]))
    assert s.tolist() == [0.0, 1.0]
    assert ds.tolist() == [0.0, 0.0]
    if profile == "quintic":
        assert dds.tolist() == [0.0, 0.0]
    else:  # a cubic has no coefficients left for the end accelerations
        assert dds.tolist() == [6.0, -6.0]


@pytest.mark.parametrize("profile", PROFILES)
def test_profile_derivatives_by_finite_differences(profile):
    tau, h = np.linspace(0.05, 0.95, 19), 1e-6
    s, ds, dds = PROFILES[profile](tau)
    plus, minus = PROFILES[profile](tau + h), PROFILES[profile](tau - h)
    np.testing.assert_allclose((plus[0] - minus[0]) / (2 * h), ds, atol=1e-8)
    np.testing.assert_allclose((plus[1] - minus[1]) / (2 * h), dds, atol=1e-7)


@pytest.mark.parametrize("profile", PROFILES)
def test_trajectory_passes_through_the_waypoints_at_rest(profile):
    traj = trajectory(profile)
    q, qd, qdd = traj.evaluate(traj.times)
    np.testing.assert_array_equal(q, traj.positions)
    np.testing.assert_array_equal(qd, np.zeros_like(qd))
    if profile == "quintic":
        np.testing.assert_array_equal(qdd, np.zeros_like(qdd))


@pytest.mark.parametrize("profile", PROFILES)
def test_trajectory_derivatives_by_finite_differences(profile):
    traj = trajectory(profile)
    t = np.random.default_rng(3).uniform(0.01, 1.69, 200)
    t = t[np.min(np.abs(t[:, None] - traj.times[None, :]), axis=1) > 1e-3]  # not across a waypoint
    h = 1e-6
    q, qd, qdd = traj.evaluate(t)
    q_plus, qd_plus, _ = traj.evaluate(t + h)
    q_minus, qd_minus, _ = traj.evaluate(t - h)
    np.testing.assert_allclose((q_plus - q_minus) / (2 * h), qd, atol=1e-6)
    np.testing.assert_allclose((qd_plus - qd_minus) / (2 * h), qdd, atol=1e-4)


@pytest.mark.parametrize("profile", PROFILES)
def test_continuity_at_inner_waypoints(profile):
    traj = trajectory(profile)
    eps = 1e-9
    for k in (1, 2):
        before = traj.evaluate(np.array([traj.times[k] - eps]))
        after = traj.evaluate(np.array([traj.times[k] + eps]))
        np.testing.assert_allclose(before[0], after[0], atol=1e-7)  # q
        np.testing.assert_allclose(before[1], after[1], atol=1e-6)  # q̇: zero on both sides
        if profile == "quintic":
            np.testing.assert_allclose(before[2], after[2], atol=1e-5)
        else:  # the jump is exactly the two segments' end accelerations: +6Δ⁺/T⁺² − (−6Δ⁻/T⁻²)
            T_in, T_out = np.diff(traj.times)[k - 1], np.diff(traj.times)[k]
            d_in = traj.positions[k] - traj.positions[k - 1]
            d_out = traj.positions[k + 1] - traj.positions[k]
            np.testing.assert_allclose((after[2] - before[2])[0], 6 * d_out / T_out**2 + 6 * d_in / T_in**2, rtol=1e-6)


def test_outside_the_waypoints_the_robot_rests_at_the_ends():
    traj = trajectory("quintic")
    q, qd, qdd = traj.evaluate(np.array([-1.0, 5.0]))
    np.testing.assert_array_equal(q, traj.positions[[0, -1]])
    assert not qd.any() and not qdd.any()


def test_sample_grid_includes_the_end_when_it_is_on_the_grid():
    traj = trajectory("quintic")  # 0 … 1.7 s
    assert traj.sample_count(1000) == 1701
    assert traj.sample_count(3) == 6  # 0, 1/3, …, 5/3 = 1.667 ≤ 1.7 < 2
    t = traj.sample_times(1000, 0, 1701)
    assert t[0] == 0.0 and t[-1] == 1.7 and t[1] == 0.001 and t[1234] == 1.234


def test_bad_trajectories_are_refused():
    with pytest.raises(ValueError, match="at least 2 waypoints"):
        Trajectory(np.array([0.0, 0.0]), np.zeros((2, 1)))
    with pytest.raises(ValueError, match="unknown profile 'linear'"):
        Trajectory(np.array([0.0, 1.0]), np.zeros((2, 1)), "linear")


def test_parse_via_accepts_expressions():
    waypoints = parse_via(["0:0,0,0", "1.5 : pi/2, -30 deg, 0.1", "2*1.5:0,0,1e-3"], ROBOT)
    assert [w.t for w in waypoints] == [0.0, 1.5, 3.0]
    np.testing.assert_allclose(waypoints[1].q, [np.pi / 2, -np.pi / 6, 0.1])


@pytest.mark.parametrize(
    "texts, message",
    [
        (["0:0,0,0"], "--via: needs at least 2 waypoints (give --via T:q1,...,q3 for each); got 1"),
        (["0:0,0,0", "1:0,0"], "--via: '1:0,0': has 2 positions; the robot has 3 joints (base, shoulder, slide)"),
        (["0:0,0,0", "1 0,0,0"], "--via: '1 0,0,0': expected T:q1,...,q3 (time in s, a colon, then one position per joint)"),
        (["1:0,0,0", "1:1,1,1"], "--via: '1:1,1,1': time 1 s does not follow 1 s (times must increase)"),
        (["0:0,0,0", "1:0,pi//2,0"], "--via: '1:0,pi//2,0': unexpected '/' (expected numbers or expressions such as pi/2 or 30 deg)"),
        (["0:0,0,0", "x:0,0,0"], "--via: 'x:0,0,0': unknown name 'x' (only 'pi' and the suffix 'deg') (expected numbers or expressions such as pi/2 or 30 deg)"),
    ],
)
def test_parse_via_errors(texts, message):
    with pytest.raises(SpecError) as caught:
        parse_via(texts, ROBOT)
    assert str(caught.value) == message


# --- the command ----------------------------------------------------------------------------------

@pytest.fixture
def spec_file(tmp_path):
    path = tmp_path / "arm.yaml"
    path.write_text(SPEC)
    return path


def read_csv(text: str):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array(rows[1:], dtype=float)


def test_traj_from_the_spec_waypoints(spec_file, tmp_path):
    target = tmp_path / "states.csv"
    result = runner.invoke(app, ["traj", str(spec_file), "--rate", "100", "-o", str(target)])
    assert result.exit_code == 0, result.output
    assert (result.stdout, result.stderr) == ("", "")
    header, data = read_csv(target.read_text())
    assert header == ["t", "q1", "q2", "q3", "qd1", "qd2", "qd3", "qdd1", "qdd2", "qdd3"]
    assert len(data) == 121 and data[0, 0] == 0.0 and data[-1, 0] == 1.2
    np.testing.assert_array_equal(data[:, 0], np.arange(121) / 100)
    spec_traj = make_trajectory(parse_spec(SPEC, "arm.yaml").waypoints)
    q, qd, qdd = spec_traj.evaluate(data[:, 0])
    np.testing.assert_array_equal(data[:, 1:], np.hstack([q, qd, qdd]))  # full precision, exactly
    np.testing.assert_allclose(data[50, 1:4], [np.pi / 2, -np.pi / 4, 0.2])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.yaml", "states.csv"]


def test_traj_via_cubic_to_stdout(spec_file):
    result = runner.invoke(app, ["traj", str(spec_file), "--via", "0:0,0,0", "--via", "2:pi,0,0.5", "--profile", "cubic",
                                 "--rate", "4", "-o", "-"])
    assert result.exit_code == 0, result.output
    header, data = read_csv(result.stdout)
    assert data[:, 0].tolist() == [0, 0.25, 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2]
    assert data[0, 7] == 6 * np.pi / 4  # a cubic starts with acceleration 6Δ/T²
    assert data[4, 1] == np.pi / 2 and data[4, 4] == 1.5 * np.pi / 2  # half-way: q̇ = 1.5 Δ/T


def test_traj_digits_and_parquet(spec_file, tmp_path):
    import pyarrow.parquet as pq

    result = runner.invoke(app, ["traj", str(spec_file), "--rate", "10", "--digits", "3", "-o", "-"])
    _, rounded = read_csv(result.stdout)
    assert np.all(np.round(rounded, 3) == rounded)
    target = tmp_path / "states.parquet"
    assert runner.invoke(app, ["traj", str(spec_file), "--rate", "10", "-o", str(target)]).exit_code == 0
    table = pq.read_table(target)
    assert table.column_names[:2] == ["t", "q1"] and table.num_rows == 13
    _, full = read_csv(runner.invoke(app, ["traj", str(spec_file), "--rate", "10", "-o", "-"]).stdout)
    np.testing.assert_array_equal(np.column_stack([c.to_numpy() for c in table.columns]), full)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--rate", "0"], "--rate: must be a positive number of samples per second; got 0"),
        (["--rate", "nan"], "--rate: must be a positive number of samples per second; got nan"),
        (["--via", "0:0,0,0"], "--via: needs at least 2 waypoints (give --via T:q1,...,q3 for each); got 1"),
        (["--profile", "linear"], "rnea traj: Invalid value for '--profile': 'linear' is not one of 'quintic', 'cubic'. (see 'rnea traj --help')"),
    ],
)
def test_traj_bad_command_line(spec_file, extra, message):
    result = runner.invoke(app, ["traj", str(spec_file), "-o", "-", *extra], prog_name="rnea")
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr == message + "\n"


def test_traj_without_waypoints_says_how_to_give_them(tmp_path):
    path = tmp_path / "nowp.yaml"
    path.write_text(SPEC.split("waypoints:")[0])
    result = runner.invoke(app, ["traj", str(path), "-o", "-"])
    assert result.exit_code == 2
    assert result.stderr == (
        f"{path}: waypoints: no waypoints: give --via T:q1,...,q3 at least twice, or a 'waypoints:' list "
        "(each with t and q) in the spec\n"
    )
