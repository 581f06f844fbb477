"""rnea: robot inverse dynamics with the Recursive Newton–Euler Algorithm.

The library: ``load_robot`` / ``load_spec`` read a YAML spec (``load_urdf`` a URDF, ``load_any``
either) into an immutable :class:`Robot`; ``rnea`` computes joint torques for one state or a batch
of states; ``dynamics`` gives the other terms of the equation of motion. It never imports typer or
rich. Names are imported on first use, so that a command pays only for what it uses.
"""

from __future__ import annotations

import importlib

_WHERE = {
    # model, reading, torques
    "Joint": "model", "Robot": "model",
    "Location": "errors", "SpecError": "errors", "SpecWarning": "errors",
    "Spec": "spec", "State": "spec", "load_any": "spec", "load_robot": "spec", "load_spec": "spec", "parse_spec": "spec",
    "rnea": "engine",
    "StateResult": "solve", "solve_states": "solve",
    # dynamics beyond τ (integration: rnea_cli.simulate.simulate)
    "Drive": "drives", "motor_torques": "drives",
    "JointWrenches": "dynamics", "bias_torques": "dynamics", "coriolis_matrix": "dynamics",
    "forward_dynamics": "dynamics", "gravity_torques": "dynamics", "joint_wrenches": "dynamics",
    "kinetic_energy": "dynamics", "mass_matrix": "dynamics", "potential_energy": "dynamics",
    "total_energy": "dynamics",
    # URDF input: a .urdf file's serial chain as a Spec (load_any picks by suffix)
    "load_urdf": "urdf", "parse_urdf": "urdf",
}
__all__ = sorted(_WHERE)
__version__ = "0.1.0"


def __getattr__(name: str):
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'rnea_cli' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
