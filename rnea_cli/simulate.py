"""Integrating the equation of motion: fixed-step classical Runge–Kutta (RK4) on x = (q, q̇).

    ẋ = f(x) = (q̇, forward_dynamics(q, q̇, τ(q, q̇)))

with τ = 0 (``"zero"``: passive motion, the total energy T + V is conserved) or τ = g(q)
(``"gravity-comp"``: gravity compensation, the robot moves as if without gravity, so its kinetic
energy T is conserved). RK4's global error is O(h⁴), and so is the drift of the conserved energy:
halving the step divides it by about 16. Batched like the rest of the library: several initial
states integrate side by side, each exactly as it would alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dynamics import forward_dynamics, gravity_torques, kinetic_energy, total_energy
from .model import Robot

TORQUES = ("zero", "gravity-comp")
MAX_STEPS = 1_000_000


class SimulationError(ArithmeticError):
    """The integration cannot go on at time ``t`` (s): ``str()`` says why."""

    def __init__(self, t: float, message: str):
        super().__init__(message)
        self.t, self.message = t, message


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Samples at t = 0, h, 2h, …, T: arrays (K+1,) and (K+1, n), or (K+1, N, n) for N initial states."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray  # the applied joint torques
    torque: str  # which policy produced them

    @property
    def conserved_name(self) -> str:
        return "total energy T + V" if self.torque == "zero" else "kinetic energy T"


def steps_for(duration: float, dt: float) -> int:
    """The number of fixed steps of size dt that make up duration; ValueError unless dt divides it."""
    if not (dt > 0 and np.isfinite(dt)):
        raise ValueError(f"the step must be a positive number; got {dt}")
    if not (duration > 0 and np.isfinite(duration)):
        raise ValueError(f"the duration must be a positive number; got {duration}")
    steps = round(duration / dt)
    if steps < 1 or abs(steps * dt - duration) > 1e-9 * duration:
        raise ValueError(f"the step must divide the duration; {duration} / {dt} = {duration / dt:.6g}")
    if steps > MAX_STEPS:
        raise ValueError(f"{steps} steps; at most {MAX_STEPS} (use a larger step or a shorter duration)")
    return steps


def applied_torques(robot: Robot, torque: str, q: np.ndarray) -> np.ndarray:
    if torque == "zero":
        return np.zeros_like(q)
    if torque == "gravity-comp":
        return gravity_torques(robot, q)
    raise ValueError(f"unknown torque {torque!r}; expected one of {', '.join(TORQUES)}")


def simulate(robot: Robot, q0, qd0, duration: float, dt: float, torque: str = "zero") -> Trajectory:
    """RK4 with fixed step ``dt`` from (q0, q̇0) over ``duration`` seconds; q0, qd0 (n,) or (N, n)."""
    steps = steps_for(duration, dt)
    q = np.array(q0, dtype=float)
    qd = np.array(qd0, dtype=float)
    if qd.shape != q.shape:
        raise ValueError(f"qd0 must have the shape of q0, {q.shape}; got {qd.shape}")

    applied_torques(robot, torque, q)  # an unknown policy fails here, before any work
    zero = np.zeros_like(q)
    # τ = g(q) cancels gravity exactly: M q̈ = g − (C q̇ + g) = −C q̇, the motion without gravity
    gravity = 0 if torque == "gravity-comp" else None

    def f(q, qd):
        return qd, forward_dynamics(robot, q, qd, zero, gravity=gravity)

    qs, qds = [q], [qd]
    with np.errstate(all="ignore"):  # a diverging motion is reported as SimulationError, not warnings
        for step in range(steps):
            try:
                k1q, k1v = f(q, qd)
                k2q, k2v = f(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v)
                k3q, k3v = f(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v)
                k4q, k4v = f(q + dt * k3q, qd + dt * k3v)
            except np.linalg.LinAlgError:
                raise SimulationError(step * dt, "the mass matrix is not positive definite (a joint moves no "
                                      "mass, or the motion diverged)") from None
            q = q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            qd = qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            if not (np.isfinite(q).all() and np.isfinite(qd).all()):
                raise SimulationError((step + 1) * dt, "the motion diverged (the state overflows; try a smaller step)")
            qs.append(q)
            qds.append(qd)
        Q, QD = np.array(qs), np.array(qds)
        flat_q, flat_qd = Q.reshape(-1, robot.n), QD.reshape(-1, robot.n)  # every sample in one batch
        tau = applied_torques(robot, torque, flat_q)
        qdd = forward_dynamics(robot, flat_q, flat_qd, tau).reshape(Q.shape)
    if not np.isfinite(qdd).all():
        first = int(np.argwhere(~np.isfinite(qdd.reshape(len(Q), -1)))[0, 0])
        raise SimulationError(first * dt, "the accelerations overflow double precision")
    t = np.arange(steps + 1) * dt
    return Trajectory(t, Q, QD, qdd, tau.reshape(Q.shape), torque)


def conserved_energy(robot: Robot, trajectory: Trajectory) -> np.ndarray:
    """The quantity the motion conserves, at every sample: T + V when passive, T with gravity compensation."""
    q, qd = trajectory.q.reshape(-1, robot.n), trajectory.qd.reshape(-1, robot.n)
    E = total_energy(robot, q, qd) if trajectory.torque == "zero" else kinetic_energy(robot, q, qd)
    return E.reshape(trajectory.q.shape[:-1])


def energy_drift(robot: Robot, trajectory: Trajectory) -> tuple[float, float]:
    """(max |E(t) − E(0)|, relative drift) of the conserved energy, for one initial state.

    Relative to max(|E(0)|, max_t T(t)): the kinetic energy's range is the energy the motion moves
    around, so a start near V = 0 does not blow the ratio up. 0 when nothing moves at all.
    """
    E = conserved_energy(robot, trajectory)
    if E.ndim != 1:
        raise ValueError("energy_drift takes the trajectory of one initial state")
    T = kinetic_energy(robot, trajectory.q, trajectory.qd)
    absolute = float(np.max(np.abs(E - E[0])))
    scale = max(abs(float(E[0])), float(np.max(T)))
    return absolute, (absolute / scale if scale > 0 else 0.0)


def trajectory_csv(robot: Robot, trajectory: Trajectory, digits: int | None = None) -> str:
    """``t,q1..qn,qd1..qdn,qdd1..qddn``: the columns ``rnea batch`` reads; full precision (repr)."""
    if trajectory.q.ndim != 2:
        raise ValueError("trajectory_csv takes the trajectory of one initial state")
    n = robot.n
    header = ["t", *(f"q{i}" for i in range(1, n + 1)), *(f"qd{i}" for i in range(1, n + 1)),
              *(f"qdd{i}" for i in range(1, n + 1))]
    table = np.column_stack([trajectory.t, trajectory.q, trajectory.qd, trajectory.qdd])
    if digits is not None:
        table = np.round(table, digits)
    lines = [",".join(header)]
    lines += [",".join(repr(float(x)) for x in row) for row in table]
    return "\n".join(lines) + "\n"
