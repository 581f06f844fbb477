"""The robot spec (YAML, schema version 1): validated once at the boundary, then turned into a model.

The schema below checks the document's shape and types strictly (a boolean is not a number, a
number is not a name), parses scalar expressions and inertias, and every failure is reported as one
``FILE:LINE:COL: field: problem (what is allowed)`` line via :class:`SpecError`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import dh
from .errors import Location, SpecError, SpecWarning, shorten
from .inertia import inertia_matrix, inertia_problem, triangle_violation
from .joint_kinds import KINDS
from .model import DHRow, Joint, Robot, frozen_array
from .schema import Invalid, Key, choice, list_of, non_negative, record, scalar, suggest, text, vector
from .yaml_source import Document, dotted, parse_yaml, read_text

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
MAX_JOINTS = 200
MAX_STATES = 100_000


def _inertia(value: Any, path: tuple) -> np.ndarray:
    allowed = "[Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3×3 matrix of numbers, kg·m²"
    if not isinstance(value, list) or len(value) not in (3, 6):
        raise Invalid(path, f"expected {allowed}; got {shorten(value)}")
    nested = [isinstance(item, list) for item in value]
    if any(nested):
        if len(value) != 3 or not all(nested) or any(len(row) != 3 for row in value):
            raise Invalid(path, f"a matrix inertia must be 3 rows of 3 numbers; got {shorten(value)}")
        matrix = inertia_matrix([[scalar(x, path + (r, c)) for c, x in enumerate(row)] for r, row in enumerate(value)])
    else:
        matrix = inertia_matrix([scalar(x, path + (i,)) for i, x in enumerate(value)])
    problem = inertia_problem(matrix)
    if problem:
        raise Invalid(path, f"{problem}; expected a symmetric positive semi-definite tensor about the CoM")
    return matrix


_ZERO3 = [0.0, 0.0, 0.0]
_TOLERANCE = record(Key("abs", non_negative, None), Key("rel", non_negative, None))
_EXPECT = record(Key("no_gravity", vector(), None), Key("gravity", vector(), None), Key("tolerance", _TOLERANCE, None))
_LOAD = record(
    Key("link", text),
    Key("force", vector(3), _ZERO3),
    Key("moment", vector(3), _ZERO3),
    Key("frame", choice("base", "link"), "base"),
)
_STATE = record(
    Key("name", text, None),
    Key("q", vector()),
    Key("qd", vector(), None),
    Key("qdd", vector(), None),
    Key("loads", list_of(_LOAD), []),
    Key("expect", _EXPECT, None),
)
_JOINT = record(
    Key("name", text),
    Key("type", choice(*KINDS)),
    Key("a", scalar, 0.0),
    Key("alpha", scalar, 0.0),
    Key("d", scalar, 0.0),
    Key("theta", scalar, 0.0),
    Key("mass", non_negative),
    Key("com", vector(3)),
    Key("inertia", _inertia),
)
_WAYPOINT = record(Key("t", scalar), Key("q", vector()))
ROBOT_SPEC = record(
    Key("schema", choice(1), 1),
    Key("name", text, None),
    Key("source", text, ""),
    Key("convention", choice(*dh.CONVENTIONS)),
    Key("gravity", vector(3), list(DEFAULT_GRAVITY)),
    Key("joints", list_of(_JOINT, 1, MAX_JOINTS)),
    Key("states", list_of(_STATE, 0, MAX_STATES), []),
    Key("tolerance", _TOLERANCE, None),  # for `rnea check`: every state of the file
    Key("waypoints", list_of(_WAYPOINT, 2), None),  # for `rnea traj` / `rnea batch --traj`
)


# --- from spec to model -------------------------------------------------------------------------

@dataclass(frozen=True)
class Tolerance:
    """|got − expected| ≤ abs + rel·|expected| (numpy.isclose); None means "not set here"."""

    abs: float | None = None
    rel: float | None = None

    def over(self, fallback: "Tolerance") -> "Tolerance":
        """This tolerance, with what it leaves unset taken from ``fallback``."""
        return Tolerance(
            fallback.abs if self.abs is None else self.abs, fallback.rel if self.rel is None else self.rel
        )


@dataclass(frozen=True, eq=False)
class Expectation:
    """Expected torques of one state (for `rnea check`), each (n,) or None when not given."""

    no_gravity: np.ndarray | None
    gravity: np.ndarray | None
    tolerance: Tolerance


@dataclass(frozen=True, eq=False)
class State:
    """One joint state to evaluate, with the external loads acting on the links."""

    name: str
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    loads: np.ndarray | None = None  # (n, 6) base axes
    link_loads: np.ndarray | None = None  # (n, 6) link axes
    expect: Expectation | None = None
    location: Location | None = None  # where the state stands in its file, for error messages


@dataclass(frozen=True, eq=False)
class Waypoint:
    t: float  # s, strictly increasing along the list
    q: np.ndarray  # (n,) rad or m


@dataclass(frozen=True, eq=False)
class Spec:
    """A loaded spec: the robot model, the states to evaluate, and the warnings found on the way."""

    robot: Robot
    states: tuple[State, ...]
    warnings: tuple[SpecWarning, ...]
    document: Document
    tolerance: Tolerance = Tolerance()  # the file's own, for `rnea check`
    waypoints: tuple[Waypoint, ...] = ()  # for trajectory generation; empty when the spec has none


def parse_spec(text: str, file: str = "<spec>", *, strict: bool = False) -> Spec:
    doc = parse_yaml(text, file)
    if not isinstance(doc.data, dict):
        raise doc.error((), f"a robot spec must be a mapping of keys to values; got {shorten(doc.data)}")
    try:
        spec = ROBOT_SPEC(doc.data, ())
    except Invalid as exc:
        raise doc.error(exc.path, exc.message, key=exc.at_key) from None
    found: list[SpecWarning] = []
    robot = _build_robot(spec, doc, Path(file).stem, found, strict)
    states = tuple(_build_state(spec.states[i], i, robot, doc) for i in range(len(spec.states)))
    _unique([s.name for s in states], "states", doc)
    waypoints = _waypoints(spec.waypoints or [], robot, doc)
    return Spec(robot, states, tuple(found), doc, _tolerance(spec.tolerance), waypoints)


def _waypoints(raw: list, robot: Robot, doc: Document) -> tuple[Waypoint, ...]:
    out = []
    for i, wp in enumerate(raw):
        q = frozen_array(_per_joint(wp.q, ("waypoints", i, "q"), robot, doc))
        if out and wp.t <= out[-1].t:
            raise doc.error(("waypoints", i, "t"), f"times must increase; {wp.t} follows {out[-1].t}")
        out.append(Waypoint(wp.t, q))
    return tuple(out)


def _tolerance(ts) -> Tolerance:
    return Tolerance() if ts is None else Tolerance(ts.abs, ts.rel)


def load_spec(path: str | Path, *, strict: bool = False) -> Spec:
    """Read and validate a spec file. Raises SpecError; warnings are in ``Spec.warnings``."""
    return parse_spec(read_text(path), str(path), strict=strict)


def load_robot(path: str | Path, *, strict: bool = False) -> Robot:
    """The validated, immutable robot of a spec file; spec warnings are issued as Python warnings."""
    spec = load_spec(path, strict=strict)
    for warning in spec.warnings:
        warnings.warn(str(warning), UserWarning, stacklevel=2)
    return spec.robot


def _unique(names: list[str], section: str, doc: Document) -> None:
    seen: dict[str, int] = {}
    for i, name in enumerate(names):
        if name in seen:
            raise doc.error((section, i, "name"), f"duplicate name {name!r} (also {section}[{seen[name]}])")
        seen[name] = i


def _build_robot(spec, doc: Document, default_name: str, found: list, strict: bool) -> Robot:
    _unique([j.name for j in spec.joints], "joints", doc)
    rows = [(j.a, j.alpha, j.d, j.theta) for j in spec.joints]
    joints = []
    for i, (js, (tree, post)) in enumerate(zip(spec.joints, dh.chain_transforms(spec.convention, rows))):
        inertia = js.inertia
        violation = triangle_violation(inertia)
        if violation:
            if strict:
                raise doc.error(("joints", i, "inertia"), violation + "; rejected under --strict")
            found.append(SpecWarning(doc.where(("joints", i, "inertia")), violation, dotted(("joints", i, "inertia"))))
        R_post, p_post = post[:3, :3], post[:3, 3]
        joints.append(
            Joint(
                name=js.name,
                kind=KINDS[js.type],
                rotation=frozen_array(tree[:3, :3]),
                translation=frozen_array(tree[:3, 3]),
                mass=js.mass,
                com=frozen_array(R_post @ np.array(js.com) + p_post),
                inertia=frozen_array(R_post @ inertia @ R_post.T),
                link_rotation=frozen_array(R_post),
                link_translation=frozen_array(p_post),
            )
        )
    return Robot(
        name=spec.name if spec.name is not None else default_name,
        joints=tuple(joints),
        gravity=frozen_array(spec.gravity),
        source=spec.source,
        convention=spec.convention,
        dh=tuple(DHRow(*row) for row in rows),
    )


def _build_state(ss, index: int, robot: Robot, doc: Document) -> State:
    n, where = robot.n, ("states", index)
    vectors = {}
    for key in ("q", "qd", "qdd"):
        values = getattr(ss, key)
        vectors[key] = frozen_array([0.0] * n if values is None else _per_joint(values, where + (key,), robot, doc))
    tables = {"base": np.zeros((n, 6)), "link": np.zeros((n, 6))}
    for k, load in enumerate(ss.loads):
        if load.link not in robot.joint_names:
            names = list(robot.joint_names)
            raise doc.error(where + ("loads", k, "link"), f"no joint named {load.link!r} ({suggest(load.link, names)}allowed: {', '.join(names)})")
        tables[load.frame][robot.index(load.link)] += np.r_[load.force, load.moment]
    return State(
        location=doc.where(where),
        expect=_expectation(ss.expect, where + ("expect",), robot, doc),
        name=ss.name if ss.name is not None else str(index + 1),
        q=vectors["q"],
        qd=vectors["qd"],
        qdd=vectors["qdd"],
        loads=frozen_array(tables["base"]) if ss.loads and tables["base"].any() else None,
        link_loads=frozen_array(tables["link"]) if ss.loads and tables["link"].any() else None,
    )


def _per_joint(values: list[float], path: tuple, robot: Robot, doc: Document) -> list[float]:
    if len(values) != robot.n:
        raise doc.error(path, f"has {len(values)} values; the robot has {robot.n} joints ({', '.join(robot.joint_names)})")
    return values


def _expectation(es, path: tuple, robot: Robot, doc: Document) -> Expectation | None:
    if es is None:
        return None
    if es.no_gravity is None and es.gravity is None:
        raise doc.error(path, "gives no expected values (allowed: no_gravity, gravity, or both, one value per joint)")
    columns = {
        key: None if getattr(es, key) is None else frozen_array(_per_joint(getattr(es, key), path + (key,), robot, doc))
        for key in ("no_gravity", "gravity")
    }
    return Expectation(tolerance=_tolerance(es.tolerance), **columns)
