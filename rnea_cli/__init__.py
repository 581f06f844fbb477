"""rnea: robot inverse dynamics with the Recursive Newton–Euler Algorithm.

The library: ``load_robot`` / ``load_spec`` read a YAML spec into an immutable :class:`Robot`;
``rnea`` computes joint torques for one state or a batch of states. It never imports typer or rich.
"""

from .drives import Drive, motor_torques
from .dynamics import (
    JointWrenches, bias_torques, coriolis_matrix, forward_dynamics, gravity_torques, joint_wrenches, kinetic_energy,
    mass_matrix, potential_energy, total_energy,
)
from .engine import rnea
from .errors import Location, SpecError, SpecWarning
from .model import Joint, Robot
from .solve import StateResult, solve_states
from .spec import Spec, State, load_robot, load_spec, parse_spec
from .urdf import load_any, load_urdf, parse_urdf

__all__ = [
    "Joint", "Location", "Robot", "Spec", "SpecError", "SpecWarning", "State", "StateResult",
    "load_robot", "load_spec", "parse_spec", "rnea", "solve_states",
    # dynamics beyond τ (dynamics.py, drives.py; integration: rnea_cli.simulate.simulate)
    "Drive", "JointWrenches", "bias_torques", "coriolis_matrix", "forward_dynamics", "gravity_torques",
    "joint_wrenches", "kinetic_energy",
    "mass_matrix", "motor_torques", "potential_energy", "total_energy",
    # URDF input (urdf.py): a .urdf file's serial chain as a Spec; load_any picks by suffix
    "load_any", "load_urdf", "parse_urdf",
]
__version__ = "0.1.0"
