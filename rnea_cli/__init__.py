"""rnea: robot inverse dynamics with the Recursive Newton–Euler Algorithm.

The library: ``load_robot`` / ``load_spec`` read a YAML spec into an immutable :class:`Robot`;
``rnea`` computes joint torques for one state or a batch of states. It never imports typer or rich.
"""

from .engine import rnea
from .errors import Location, SpecError, SpecWarning
from .model import Joint, Robot
from .solve import StateResult, solve_states
from .spec import Spec, State, load_robot, load_spec, parse_spec

__all__ = [
    "Joint", "Location", "Robot", "Spec", "SpecError", "SpecWarning", "State", "StateResult",
    "load_robot", "load_spec", "parse_spec", "rnea", "solve_states",
]
__version__ = "0.1.0"
