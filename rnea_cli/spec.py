"""The robot spec (YAML, schema version 1): validated once at the boundary, then turned into a model.

pydantic checks the document's shape and types strictly (a boolean is not a number, a number is
not a name); our own validators parse scalar expressions and inertias; every failure is reported
as one ``FILE:LINE:COL: field: problem (what is allowed)`` line via :class:`SpecError`.
"""

from __future__ import annotations

import difflib
import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, StrictStr, ValidationError

from . import dh
from .errors import SpecError, SpecWarning, shorten
from .expr import ALLOWED as EXPRESSION_ALLOWED
from .expr import ExpressionError, parse_scalar
from .inertia import inertia_matrix, inertia_problem, triangle_violation
from .joint_kinds import KINDS
from .model import DHRow, Joint, Robot, frozen_array
from .yaml_source import Document, dotted, parse_yaml, read_text

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
MAX_JOINTS = 200
MAX_STATES = 100_000


# --- field types -------------------------------------------------------------------------------

def _scalar(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ValueError(f"expected {EXPRESSION_ALLOWED}; got {shorten(value)}")
    if isinstance(value, str):
        try:
            return parse_scalar(value)
        except ExpressionError as exc:
            raise ValueError(f"bad expression {shorten(value)}: {exc} (allowed: {EXPRESSION_ALLOWED})") from None
    if not math.isfinite(value):
        raise ValueError(f"must be a finite number; got {value}")
    return float(value)


def _length(n: int):
    def check(values: list[float]) -> list[float]:
        if len(values) != n:
            raise ValueError(f"must have {n} values; got {len(values)}")
        return values

    return check


def _non_negative(value: float) -> float:
    if value < 0:
        raise ValueError(f"must be >= 0; got {value}")
    return value


def _inertia(value: Any) -> tuple:
    allowed = "[Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3×3 matrix of numbers, kg·m²"
    if not isinstance(value, list) or len(value) not in (3, 6):
        raise ValueError(f"expected {allowed}; got {shorten(value)}")
    nested = [isinstance(item, list) for item in value]
    if any(nested):
        if len(value) != 3 or not all(nested) or any(len(row) != 3 for row in value):
            raise ValueError(f"a matrix inertia must be 3 rows of 3 numbers; got {shorten(value)}")
        rows = [[_element(x, f"[{r}][{c}]") for c, x in enumerate(row)] for r, row in enumerate(value)]
        matrix = inertia_matrix(rows)
    else:
        matrix = inertia_matrix([_element(x, f"[{i}]") for i, x in enumerate(value)])
    problem = inertia_problem(matrix)
    if problem:
        raise ValueError(f"{problem}; expected a symmetric positive semi-definite tensor about the CoM")
    return tuple(map(tuple, matrix))


def _element(value: Any, where: str) -> float:
    try:
        return _scalar(value)
    except ValueError as exc:
        raise ValueError(f"element {where}: {exc}") from None


Scalar = Annotated[float, BeforeValidator(_scalar)]
Vector = list[Scalar]
Vec3 = Annotated[list[Scalar], AfterValidator(_length(3))]
Mass = Annotated[float, BeforeValidator(_scalar), AfterValidator(_non_negative)]
Inertia = Annotated[tuple, BeforeValidator(_inertia)]


# --- the schema ----------------------------------------------------------------------------------

class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, populate_by_name=False)


class LoadSpec(_Strict):
    link: StrictStr
    force: Vec3 = [0.0, 0.0, 0.0]
    moment: Vec3 = [0.0, 0.0, 0.0]
    frame: Literal["base", "link"] = "base"


NonNegative = Annotated[float, BeforeValidator(_scalar), AfterValidator(_non_negative)]


class ToleranceSpec(_Strict):
    abs: NonNegative | None = None
    rel: NonNegative | None = None


class ExpectSpec(_Strict):
    no_gravity: Vector | None = None
    gravity: Vector | None = None
    tolerance: ToleranceSpec | None = None


class StateSpec(_Strict):
    name: StrictStr | None = None
    q: Vector
    qd: Vector | None = None
    qdd: Vector | None = None
    loads: list[LoadSpec] = []
    expect: ExpectSpec | None = None


class JointSpec(_Strict):
    name: StrictStr
    type: Literal["revolute", "prismatic"]
    a: Scalar = 0.0
    alpha: Scalar = 0.0
    d: Scalar = 0.0
    theta: Scalar = 0.0
    mass: Mass
    com: Vec3
    inertia: Inertia


class RobotSpec(_Strict):
    schema_version: Literal[1] = Field(1, alias="schema")
    name: StrictStr | None = None
    source: StrictStr = ""
    convention: Literal["standard", "modified"]
    gravity: Vec3 = list(DEFAULT_GRAVITY)
    joints: Annotated[list[JointSpec], Field(min_length=1, max_length=MAX_JOINTS)]
    states: Annotated[list[StateSpec], Field(max_length=MAX_STATES)] = []
    tolerance: ToleranceSpec | None = None  # for `rnea check`, every state of the file


# Which model a mapping at a path belongs to (list indices dropped), for "did you mean" hints.
_MODEL_AT = {
    (): RobotSpec,
    ("joints",): JointSpec,
    ("states",): StateSpec,
    ("states", "loads"): LoadSpec,
    ("states", "expect"): ExpectSpec,
    ("states", "expect", "tolerance"): ToleranceSpec,
    ("tolerance",): ToleranceSpec,
}


def _keys_of(model: type[BaseModel]) -> list[str]:
    return [field.alias or name for name, field in model.model_fields.items()]


def _suggest(word: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(str(word), choices, n=1, cutoff=0.6)
    return f"did you mean {close[0]!r}? " if close else ""


def _describe(error: dict) -> str:
    kind, value, loc = error["type"], error.get("input"), error["loc"]
    if kind == "missing":
        return f"missing required key {loc[-1]!r}"
    if kind == "extra_forbidden":
        allowed = _keys_of(_MODEL_AT.get(tuple(p for p in loc[:-1] if isinstance(p, str)), RobotSpec))
        return f"unknown key {loc[-1]!r} ({_suggest(loc[-1], allowed)}allowed: {', '.join(allowed)})"
    if kind == "literal_error":
        expected = error["ctx"]["expected"]
        hint = _suggest(value, [c.strip(" '") for c in expected.replace(" or ", ",").split(",")])
        return f"got {shorten(value)} ({hint}allowed: {expected})"
    if kind == "string_type":
        return f"must be text; got {shorten(value)} (quote it in YAML: \"{value}\")"
    if kind == "list_type":
        return f"must be a list; got {shorten(value)}"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return f"must be a mapping of keys to values; got {shorten(value)}"
    if kind == "too_short":
        return f"must not be empty (at least {error['ctx']['min_length']} entry)"
    if kind == "too_long":
        return f"too many entries: {error['ctx']['actual_length']} (at most {error['ctx']['max_length']})"
    if kind == "value_error":
        return str(error["ctx"]["error"])
    return error["msg"]


def _first_error(exc: ValidationError, doc: Document) -> SpecError:
    def position(error):
        # An unknown key usually explains a missing one (a typo), so it is reported first.
        loc = doc.where(error["loc"], key=error["type"] == "extra_forbidden")
        return (error["type"] == "missing", loc.line or 0, loc.column or 0)

    errors = sorted(exc.errors(include_url=False), key=position)
    error = errors[0]
    loc = tuple(error["loc"])
    if error["type"] == "missing":  # point at the mapping that lacks the key
        return SpecError(doc.where(loc[:-1]), _describe(error), dotted(loc))
    return doc.error(loc, _describe(error), key=error["type"] == "extra_forbidden")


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


@dataclass(frozen=True, eq=False)
class Spec:
    """A loaded spec: the robot model, the states to evaluate, and the warnings found on the way."""

    robot: Robot
    states: tuple[State, ...]
    warnings: tuple[SpecWarning, ...]
    document: Document
    tolerance: Tolerance = Tolerance()  # the file's own, for `rnea check`


def parse_spec(text: str, file: str = "<spec>", *, strict: bool = False) -> Spec:
    doc = parse_yaml(text, file)
    if not isinstance(doc.data, dict):
        raise doc.error((), f"a robot spec must be a mapping of keys to values; got {shorten(doc.data)}")
    try:
        spec = RobotSpec.model_validate(doc.data)
    except ValidationError as exc:
        raise _first_error(exc, doc) from None
    found: list[SpecWarning] = []
    robot = _build_robot(spec, doc, Path(file).stem, found, strict)
    states = tuple(_build_state(spec.states[i], i, robot, doc) for i in range(len(spec.states)))
    _unique([s.name for s in states], "states", doc)
    return Spec(robot, states, tuple(found), doc, _tolerance(spec.tolerance))


def _tolerance(ts: ToleranceSpec | None) -> Tolerance:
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


def _build_robot(spec: RobotSpec, doc: Document, default_name: str, found: list, strict: bool) -> Robot:
    _unique([j.name for j in spec.joints], "joints", doc)
    rows = [(j.a, j.alpha, j.d, j.theta) for j in spec.joints]
    joints = []
    for i, (js, (tree, post)) in enumerate(zip(spec.joints, dh.chain_transforms(spec.convention, rows))):
        inertia = np.array(js.inertia)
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


def _build_state(ss: StateSpec, index: int, robot: Robot, doc: Document) -> State:
    n, where = robot.n, ("states", index)
    vectors = {}
    for key in ("q", "qd", "qdd"):
        values = getattr(ss, key)
        vectors[key] = frozen_array([0.0] * n if values is None else _per_joint(values, where + (key,), robot, doc))
    tables = {"base": np.zeros((n, 6)), "link": np.zeros((n, 6))}
    for k, load in enumerate(ss.loads):
        if load.link not in robot.joint_names:
            names = list(robot.joint_names)
            raise doc.error(where + ("loads", k, "link"), f"no joint named {load.link!r} ({_suggest(load.link, names)}allowed: {', '.join(names)})")
        tables[load.frame][robot.index(load.link)] += np.r_[load.force, load.moment]
    return State(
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


def _expectation(es: ExpectSpec | None, path: tuple, robot: Robot, doc: Document) -> Expectation | None:
    if es is None:
        return None
    if es.no_gravity is None and es.gravity is None:
        raise doc.error(path, "gives no expected values (allowed: no_gravity, gravity, or both, one value per joint)")
    columns = {
        key: None if getattr(es, key) is None else frozen_array(_per_joint(getattr(es, key), path + (key,), robot, doc))
        for key in ("no_gravity", "gravity")
    }
    return Expectation(tolerance=_tolerance(es.tolerance), **columns)
