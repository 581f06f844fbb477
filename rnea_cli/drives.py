"""Joint drives: from the link-side torque RNEA computes to the torque the motor must produce.

A drive is a motor behind a gear of ratio G (motor turns per joint unit: rad/rad for a revolute
joint, rad/m for a prismatic one, e.g. 2π/lead for a ball screw), with rotor inertia J_m (kg·m²,
about the motor shaft), viscous friction B (N·m·s/rad) and Coulomb friction T_c (N·m), both on the
motor shaft. The motor turns at G·q̇, and must supply

    τ_m = τ / G + J_m·G·q̈ + B·G·q̇ + T_c·sign(q̇)          (N·m, for either joint type)

where τ is the joint torque (or force) from RNEA: the gear divides it, the rotor needs J_m·(G·q̈) to
accelerate, the friction acts against the motor's motion (sign(0) = 0: at rest the Coulomb term is
undetermined between ±T_c and reported as 0). A joint without a drive is taken as direct drive,
G = 1 and no motor terms, so τ_m = τ. The rigid-body functions (mass matrix, forward dynamics,
simulation) model the links only: drives do not enter them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Drive:
    """A motor and gear on one joint (all SI; see the module docstring)."""

    gear_ratio: float = 1.0  # > 0, motor rad per joint rad (or per joint m)
    motor_inertia: float = 0.0  # kg·m², rotor about its shaft, >= 0
    viscous: float = 0.0  # N·m·s/rad on the motor shaft, >= 0
    coulomb: float = 0.0  # N·m on the motor shaft, >= 0


DIRECT = Drive()


def drive_parameters(robot) -> np.ndarray:
    """(4, n): gear ratio, motor inertia, viscous and Coulomb friction per joint (direct drive if none)."""
    drives = [joint.drive or DIRECT for joint in robot.joints]
    return np.array([[d.gear_ratio, d.motor_inertia, d.viscous, d.coulomb] for d in drives]).T


def has_drives(robot) -> bool:
    return any(joint.drive is not None for joint in robot.joints)


def motor_torques(robot, tau, qd=None, qdd=None) -> np.ndarray:
    """τ_m = τ/G + J_m·G·q̈ + B·G·q̇ + T_c·sign(q̇) per joint (N·m); shapes (n,) or (N, n) like ``tau``."""
    tau = np.asarray(tau, dtype=float)
    qd = np.zeros_like(tau) if qd is None else np.asarray(qd, dtype=float)
    qdd = np.zeros_like(tau) if qdd is None else np.asarray(qdd, dtype=float)
    if tau.shape[-1:] != (robot.n,) or qd.shape != tau.shape or qdd.shape != tau.shape:
        raise ValueError(f"tau, qd and qdd must share a shape (n,) or (N, n) with n = {robot.n}; "
                         f"got {tau.shape}, {qd.shape}, {qdd.shape}")
    G, J, B, Tc = drive_parameters(robot)
    return tau / G + J * G * qdd + B * G * qd + Tc * np.sign(qd)


def motor_speeds(robot, qd) -> np.ndarray:
    """Motor shaft speed G·q̇ (rad/s)."""
    return np.asarray(qd, dtype=float) * drive_parameters(robot)[0]
