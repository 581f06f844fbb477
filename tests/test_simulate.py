"""Fixed-step RK4 integration of the equation of motion (rnea_cli.simulate).

References independent of the library's dynamics: the closed-form 2R arm of test_closed_form.py
integrated by a plain RK4 written here, Pinocchio's aba integrated the same way, the integrator's
own convergence order, and the conserved energies (computed from the independent DH kinematics of
test_identities.py).
"""

from __future__ import annotations

import csv
import io

import numpy as np
import pinocchio as pin
import pytest

import rnea_cli
import test_identities as indep
import test_pinocchio as peer
from rnea_cli import simulate as sim
from robotgen import random_robot
from test_closed_form import COURSE_RR, RR, rr_closed_form, rr_spec

RR_ROBOT = rnea_cli.parse_spec(rr_spec(COURSE_RR), "rr.yaml").robot
Q0, QD0 = np.array([0.3, 0.7]), np.array([1.5, -2.0])


def rk4(accel, q, qd, dt, steps):
    """The textbook RK4 on (q, q̇), one state, for the references."""
    out = [(q, qd)]
    for _ in range(steps):
        k1 = qd, accel(q, qd)
        k2 = qd + dt / 2 * k1[1], accel(q + dt / 2 * k1[0], qd + dt / 2 * k1[1])
        k3 = qd + dt / 2 * k2[1], accel(q + dt / 2 * k2[0], qd + dt / 2 * k2[1])
        k4 = qd + dt * k3[1], accel(q + dt * k3[0], qd + dt * k3[1])
        q = q + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        qd = qd + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        out.append((q, qd))
    return np.array([s[0] for s in out]), np.array([s[1] for s in out])


def rr_accel(p: RR, g: float):
    """q̈ of the closed-form 2R arm with τ = 0: solve M q̈ = −(C q̇ + g) from its τ(q, q̇, q̈)."""
    def accel(q, qd):
        bias = rr_closed_form(p, q, qd, np.zeros(2), g)
        M = np.column_stack([rr_closed_form(p, q, np.zeros(2), e, 0.0) for e in np.eye(2)])
        return np.linalg.solve(M, -bias)
    return accel


def test_passive_2r_arm_follows_the_closed_form_model():
    traj = sim.simulate(RR_ROBOT, Q0, QD0, 1.0, 0.01)
    q_ref, qd_ref = rk4(rr_accel(COURSE_RR, 9.81), Q0, QD0, 0.01, 100)
    np.testing.assert_allclose(traj.q, q_ref, rtol=0, atol=1e-11)
    np.testing.assert_allclose(traj.qd, qd_ref, rtol=0, atol=1e-10)
    np.testing.assert_allclose(traj.t, np.arange(101) * 0.01, rtol=0, atol=1e-15)
    # the q̈ column is the dynamics at each sample, and the applied torque is zero
    for k in (0, 50, 100):
        np.testing.assert_allclose(traj.qdd[k], rr_accel(COURSE_RR, 9.81)(traj.q[k], traj.qd[k]), rtol=0, atol=1e-10)
    assert not traj.tau.any()


def test_passive_2r_arm_conserves_energy_to_fourth_order():
    drifts = []
    for dt in (0.01, 0.005, 0.0025):
        traj = sim.simulate(RR_ROBOT, Q0, QD0, 1.0, dt)
        absolute, relative = sim.energy_drift(RR_ROBOT, traj)
        # the conserved quantity, from the independent kinematics at a few samples
        for k in (0, len(traj.t) // 2, -1):
            E = indep_energy(traj.q[k], traj.qd[k])
            assert abs(sim.conserved_energy(RR_ROBOT, traj)[k] - E) <= 1e-9 * max(1.0, abs(E))
        drifts.append(absolute)
        assert relative < 1e-2
    order = np.log2(drifts[0] / drifts[2]) / 2  # the drift is a maximum over time, so fit it over two halvings
    assert 3.5 < order < 4.5, f"energy drift {drifts} J at steps 10, 5, 2.5 ms: order {order:.2f} (RK4: 4)"
    assert sim.energy_drift(RR_ROBOT, traj)[1] < 1e-4  # at 2.5 ms, relative to the ~60 J the motion moves around


def indep_energy(q, qd):
    rr = rr_random_robot()
    return indep.kinetic_energy(rr, q, qd) + indep.potential_energy(rr, q)


def rr_random_robot():
    """The 2R arm as a robotgen.RandomRobot, for test_identities' independent kinematics."""
    p = COURSE_RR
    return peer.RandomRobot(
        "standard", ["revolute", "revolute"], np.array([[p.l1, 0, 0, 0], [p.l2, 0, 0, 0.0]]),
        np.array([p.m1, p.m2]), np.array([[-p.l1 + p.lc1, 0, 0], [-p.l2 + p.lc2, 0, 0]]),
        np.array([np.diag([0, 0, p.I1]), np.diag([0, 0, p.I2])]), np.array([0, -p.g, 0]),
    )


def test_integration_error_is_fourth_order():
    # |q_h − q_{h/2}| ≈ (1 − 2⁻⁴) c h⁴ at t = 0.5 s, so successive differences shrink 16-fold
    ends = [sim.simulate(RR_ROBOT, Q0, QD0, 0.5, dt).q[-1] for dt in (0.01, 0.005, 0.0025)]
    differences = [np.abs(ends[0] - ends[1]).max(), np.abs(ends[1] - ends[2]).max()]
    assert 12 < differences[0] / differences[1] < 20, differences


def test_gravity_compensation_moves_as_without_gravity_and_keeps_kinetic_energy():
    comp = sim.simulate(RR_ROBOT, Q0, QD0, 1.0, 0.01, torque="gravity-comp")
    q_ref, qd_ref = rk4(rr_accel(COURSE_RR, 0.0), Q0, QD0, 0.01, 100)
    np.testing.assert_allclose(comp.q, q_ref, rtol=0, atol=1e-11)
    np.testing.assert_allclose(comp.tau, rnea_cli.gravity_torques(RR_ROBOT, comp.q), rtol=0, atol=1e-12)
    # each sample's q̈ is what the applied τ = g(q) produces: inverse dynamics gives τ back
    np.testing.assert_allclose(rnea_cli.rnea(RR_ROBOT, comp.q, comp.qd, comp.qdd), comp.tau, rtol=0, atol=1e-9)
    assert comp.conserved_name == "kinetic energy T"
    T = [indep.kinetic_energy(rr_random_robot(), q, qd) for q, qd in zip(comp.q, comp.qd)]
    assert np.ptp(T) < 1e-6 * T[0]  # RK4 at 10 ms: ~8e-8
    assert sim.energy_drift(RR_ROBOT, comp)[1] < 1e-6


def test_random_robot_follows_pinocchio_aba():
    rr = random_robot(np.random.default_rng(11), 4, "modified", ["revolute", "prismatic", "revolute", "revolute"])
    robot, pr = rr.robot(), peer.pin_from_random(rr)
    pr.model.gravity = pin.Motion(rr.gravity, np.zeros(3))
    q0, qd0, _ = rr.states(np.random.default_rng(12), 1)
    traj = sim.simulate(robot, q0[0], qd0[0], 0.5, 0.01)
    q_ref, _ = rk4(lambda q, qd: np.array(pin.aba(pr.model, pr.data, q, qd, np.zeros(4))), q0[0], qd0[0], 0.01, 50)
    np.testing.assert_allclose(traj.q, q_ref, rtol=0, atol=1e-9)


def test_batched_initial_states_integrate_as_each_alone():
    q0 = np.array([Q0, [1.0, -0.5], [-2.0, 0.1]])
    qd0 = np.array([QD0, [0.0, 0.0], [3.0, 1.0]])
    batch = sim.simulate(RR_ROBOT, q0, qd0, 0.2, 0.01)
    assert batch.q.shape == (21, 3, 2)
    for k in range(3):
        alone = sim.simulate(RR_ROBOT, q0[k], qd0[k], 0.2, 0.01)
        np.testing.assert_allclose(batch.q[:, k], alone.q, rtol=0, atol=1e-14)
        np.testing.assert_allclose(batch.qdd[:, k], alone.qdd, rtol=0, atol=1e-12)


def test_rest_in_equilibrium_stays_there():
    hanging = np.array([-np.pi / 2, 0.0])  # gravity along −y: both links straight down
    traj = sim.simulate(RR_ROBOT, hanging, np.zeros(2), 0.5, 0.05)
    np.testing.assert_allclose(traj.q, np.tile(hanging, (11, 1)), rtol=0, atol=1e-12)
    absolute, relative = sim.energy_drift(RR_ROBOT, traj)
    assert absolute < 1e-9 and relative < 1e-9


def test_trajectory_csv_has_the_batch_columns_in_full_precision():
    traj = sim.simulate(RR_ROBOT, Q0, QD0, 0.05, 0.01)
    text = sim.trajectory_csv(RR_ROBOT, traj)
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2"]
    table = np.array(rows[1:], dtype=float)
    assert table.shape == (6, 7)
    np.testing.assert_array_equal(table, np.column_stack([traj.t, traj.q, traj.qd, traj.qdd]))  # repr round-trips


@pytest.mark.parametrize("duration, dt, message", [
    (1.0, 0.0, "the step must be a positive number; got 0.0"),
    (1.0, float("nan"), "the step must be a positive number; got nan"),
    (-1.0, 0.1, "the duration must be a positive number; got -1.0"),
    (1.0, 0.3, "the step must divide the duration; 1.0 / 0.3 = 3.33333"),
    (1.0, 1e-7, "10000000 steps; at most 1000000 (use a larger step or a shorter duration)"),
])
def test_bad_steps_are_value_errors(duration, dt, message):
    with pytest.raises(ValueError) as caught:
        sim.simulate(RR_ROBOT, Q0, QD0, duration, dt)
    assert str(caught.value) == message


def test_unknown_torque_policy():
    with pytest.raises(ValueError, match="unknown torque 'hold'; expected one of zero, gravity-comp"):
        sim.simulate(RR_ROBOT, Q0, QD0, 0.1, 0.01, torque="hold")


def test_a_diverging_motion_stops_with_the_time():
    with pytest.raises(sim.SimulationError) as caught:
        sim.simulate(RR_ROBOT, Q0, np.array([1e150, -1e150]), 1.0, 0.01)
    assert caught.value.t == pytest.approx(0.01) and "diverged" in caught.value.message
