"""Physical validity of a link's mass properties."""

from __future__ import annotations

import numpy as np


def inertia_matrix(values: list[float]) -> np.ndarray:
    """[Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] (Corke's order) or 3×3 rows → 3×3 tensor."""
    if len(values) == 3 and all(isinstance(row, (list, tuple)) for row in values):
        return np.array(values, dtype=float)
    if len(values) == 3:
        return np.diag(values).astype(float)
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = values
    return np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]], dtype=float)


def _tolerance(inertia: np.ndarray) -> float:
    return 1e-12 * max(1.0, float(np.abs(inertia).max()))


def inertia_problem(inertia: np.ndarray) -> str | None:
    """Why this tensor cannot be a rigid body's inertia (always an error), or None."""
    if not np.allclose(inertia, inertia.T, rtol=0, atol=_tolerance(inertia)):
        return "inertia matrix is not symmetric"
    moments = np.linalg.eigvalsh(inertia)
    if moments[0] < -_tolerance(inertia):
        return f"inertia is not positive semi-definite (principal moments {_fmt(moments)})"
    return None


def triangle_violation(inertia: np.ndarray) -> str | None:
    """Principal moments of a real 3-D body satisfy I1 + I2 ≥ I3; planar textbook links do not."""
    moments = np.linalg.eigvalsh(inertia)
    if moments[0] + moments[1] < moments[2] - _tolerance(inertia):
        return (
            f"principal moments {_fmt(moments)} violate the triangle inequality I1 + I2 >= I3 "
            "(no real body has them; fine for a planar textbook link: 'accept: [triangle-inequality]' on the joint says so)"
        )
    return None


def _fmt(moments: np.ndarray) -> str:
    return "(" + ", ".join(f"{m:.6g}" for m in moments) + ")"
