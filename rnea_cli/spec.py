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

from . import dh, frames
from .errors import Location, SpecError, SpecWarning, shorten
from .inertia import inertia_matrix, inertia_problem, triangle_violation
from .joint_kinds import KINDS
from .drives import Drive
from .model import DHRow, Joint, Robot, frozen_array
from .schema import Invalid, Key, choice, list_of, non_negative, positive, record, scalar, suggest, text, vector
from .yaml_source import Document, dotted, parse_yaml, read_text

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
MAX_JOINTS = 200
MAX_STATES = 10_000  # a spec lists cases; trajectories belong in a CSV for rnea batch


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
    Key("tau", vector(), None),  # instead of qdd: the accelerations these torques produce
    Key("loads", list_of(_LOAD), []),
    Key("expect", _EXPECT, None),
)
_ORIGIN = record(Key("xyz", vector(3), _ZERO3), Key("rpy", vector(3), _ZERO3))


def _axis(value: Any, path: tuple) -> list[float]:
    try:
        return frames.unit_axis(vector(3)(value, path))
    except ValueError as exc:
        raise Invalid(path, f"{exc}; expected a direction in the joint frame, e.g. [0, 0, 1]") from None


CONVENTIONS = (*dh.CONVENTIONS, frames.CONVENTION)
_DH_KEYS = ("a", "alpha", "d", "theta")
_FRAME_KEYS = ("origin", "axis")
_DRIVE = record(  # drives.py: motor-side torque
    Key("gear_ratio", positive, 1.0),
    Key("motor_inertia", non_negative, 0.0),
    Key("viscous", non_negative, 0.0),
    Key("coulomb", non_negative, 0.0),
)
ACCEPTABLE = ("triangle-inequality",)  # warnings a joint may accept (``accept:``), silencing them
_JOINT_KEYS = (  # per convention, _joint() leaves out the other family's placement keys
    Key("name", text),
    Key("type", choice(*KINDS)),
    Key("a", scalar, 0.0),
    Key("alpha", scalar, 0.0),
    Key("d", scalar, 0.0),
    Key("theta", scalar, 0.0),
    Key("origin", _ORIGIN, _ORIGIN({}, ())),  # convention: frames
    Key("axis", _axis, [0.0, 0.0, 1.0]),  # convention: frames
    Key("mass", non_negative),
    Key("com", vector(3)),
    Key("inertia", _inertia),
    Key("drive", _DRIVE, None),
    Key("accept", list_of(choice(*ACCEPTABLE)), []),  # plausibility warnings the spec's author has judged
)
_WAYPOINT = record(Key("t", scalar), Key("q", vector()))


def _joint(convention: str | None) -> Any:
    """A joint of this convention: DH rows (a, alpha, d, theta) or explicit frames (origin, axis), never both.

    ``None`` (no valid convention given) accepts either family, so that the convention's own error is
    the one reported.
    """
    foreign = () if convention is None else _DH_KEYS if convention == frames.CONVENTION else _FRAME_KEYS
    keys = [key for key in _JOINT_KEYS if key.name not in foreign]
    parse_record, allowed = record(*keys), ", ".join(key.name for key in keys)

    def parse(value: Any, path: tuple) -> Any:
        try:
            return parse_record(value, path)
        except Invalid as exc:
            name = exc.path[-1] if exc.at_key and exc.path[:-1] == path else None
            if name not in foreign:
                raise
            if convention == frames.CONVENTION:
                why = (f"{name!r} is a DH key (conventions standard and modified: {', '.join(_DH_KEYS)}); "
                       "with convention 'frames' a joint is placed by origin and axis")
            else:
                why = (f"{name!r} is an explicit-frame key (convention frames: {', '.join(_FRAME_KEYS)}); "
                       f"with convention {convention!r} a joint is placed by its DH row {', '.join(_DH_KEYS)}")
            raise Invalid(exc.path, f"{why} (allowed: {allowed})", True) from None

    return parse


def _robot_spec(joint) -> Any:
    return record(
        Key("schema", choice(1), 1),
        Key("name", text, None),
        Key("source", text, ""),
        Key("convention", choice(*CONVENTIONS)),
        Key("gravity", vector(3), list(DEFAULT_GRAVITY)),
        Key("joints", list_of(joint, 1, MAX_JOINTS)),
        Key("states", list_of(_STATE, 0, MAX_STATES), []),
        Key("tolerance", _TOLERANCE, None),  # for `rnea check`: every state of the file
        Key("waypoints", list_of(_WAYPOINT, 2), None),  # for `rnea traj` / `rnea batch --traj`
    )


ROBOT_SPECS = {convention: _robot_spec(_joint(convention)) for convention in CONVENTIONS}
ROBOT_SPEC = _robot_spec(_joint(None))  # when the convention is missing or wrong: its error is reported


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
    tau: np.ndarray | None = None  # (n,) when the state gives torques; qdd is then what they produce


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
    return spec_from_document(parse_yaml(text, file), Path(file).stem, strict=strict)


def spec_from_document(doc: Document, default_name: str, *, strict: bool = False) -> Spec:
    """Validate a document's data (parsed YAML, or what ``urdf.py`` builds from a URDF) into a Spec."""
    if not isinstance(doc.data, dict):
        raise doc.error((), f"a robot spec must be a mapping of keys to values; got {shorten(doc.data)}")
    convention = doc.data.get("convention")
    schema = ROBOT_SPECS.get(convention, ROBOT_SPEC) if isinstance(convention, str) else ROBOT_SPEC
    try:
        spec = schema(doc.data, ())
    except Invalid as exc:
        raise doc.error(exc.path, exc.message, key=exc.at_key) from None
    found: list[SpecWarning] = []
    robot = _build_robot(spec, doc, default_name, found, strict)
    states = tuple(_build_state(spec.states[i], i, robot, doc) for i in range(len(spec.states)))
    states = _accelerations(states, robot, doc)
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


def is_urdf(path: str | Path) -> bool:
    return Path(path).suffix.lower() == ".urdf"


def load_any(path: str | Path, *, strict: bool = False, tip: str | None = None) -> Spec:
    """A robot file by its suffix: ``.urdf`` is read as URDF (its chain to ``tip``), anything else as a YAML spec."""
    if is_urdf(path):
        from .urdf import load_urdf  # the XML reader only for URDF files: start-up time

        return load_urdf(path, tip=tip, strict=strict)
    if tip is not None:
        raise SpecError(Location("--tip"), f"{path} is a YAML spec, whose joints form one chain already (--tip selects a chain of a URDF)")
    return load_spec(path, strict=strict)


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
    if spec.convention == frames.CONVENTION:
        rows = []
        transforms = frames.chain_transforms([(j.origin.xyz, j.origin.rpy, j.axis) for j in spec.joints])
    else:
        rows = [(j.a, j.alpha, j.d, j.theta) for j in spec.joints]
        transforms = dh.chain_transforms(spec.convention, rows)
    joints = []
    for i, (js, (tree, post)) in enumerate(zip(spec.joints, transforms)):
        inertia = js.inertia
        violation = None if "triangle-inequality" in js.accept else triangle_violation(inertia)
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
                drive=None if js.drive is None else Drive(**vars(js.drive)),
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
    if ss.tau is not None and ss.qdd is not None:
        raise doc.error(where + ("tau",), "give either 'qdd' or 'tau', not both (with 'tau' the accelerations are computed)", key=True)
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
        tau=None if ss.tau is None else frozen_array(_per_joint(ss.tau, where + ("tau",), robot, doc)),
    )


def _accelerations(states: tuple[State, ...], robot: Robot, doc: Document) -> tuple[State, ...]:
    """States that give ``tau`` get ``qdd`` = the forward dynamics of those torques (with their loads)."""
    given = [k for k, s in enumerate(states) if s.tau is not None]
    if not given:
        return states
    import dataclasses

    from numpy.linalg import LinAlgError

    from .dynamics import forward_dynamics, mass_matrix

    def solve(ks):
        none = np.zeros((robot.n, 6))
        pick = lambda key: np.array([getattr(states[k], key) for k in ks])  # noqa: E731
        loads = [np.array([none if getattr(states[k], key) is None else getattr(states[k], key) for k in ks])
                 for key in ("loads", "link_loads")]
        return forward_dynamics(robot, pick("q"), pick("qd"), pick("tau"), loads=loads[0], link_loads=loads[1])

    overflow = "the accelerations overflow double precision (use SI units and physically sensible values)"
    with np.errstate(all="ignore"):  # overflow is reported below, per state
        try:
            qdd = solve(given)
        except LinAlgError:
            for k in given:  # the first state whose mass matrix is not positive definite
                try:
                    solve([k])
                except LinAlgError:
                    singular = ("the accelerations are undetermined: the mass matrix is singular in this state "
                                "(a joint moves no mass)")
                    finite = np.isfinite(mass_matrix(robot, states[k].q)).all()
                    raise doc.error(("states", k, "tau"), singular if finite else overflow) from None
            raise
    for row, k in enumerate(given):
        if not np.isfinite(qdd[row]).all():
            raise doc.error(("states", k, "tau"), overflow)
    out = list(states)
    for row, k in enumerate(given):
        out[k] = dataclasses.replace(states[k], qdd=frozen_array(qdd[row]))
    return tuple(out)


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
