"""Compare computed torques with expected ones: the logic behind ``rnea check``.

A value passes when ``|got − expected| ≤ abs + rel·|expected|`` (as ``numpy.isclose``). Tolerances
come, most specific first, from the command line, the state's ``expect.tolerance``, the file's
``tolerance`` and finally :data:`DEFAULT_TOLERANCE`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .golden import GoldenRow
from .solve import StateResult
from .spec import Spec, Tolerance

DEFAULT_TOLERANCE = Tolerance(abs=1e-6, rel=1e-6)
COLUMNS = ("no_gravity", "gravity")


@dataclass(frozen=True)
class Check:
    state: str
    joint: str
    column: str
    expected: float
    got: float
    tolerance: Tolerance

    @property
    def difference(self) -> float:
        return self.got - self.expected

    @property
    def allowed(self) -> float:
        return self.tolerance.abs + self.tolerance.rel * abs(self.expected)

    @property
    def passed(self) -> bool:
        return abs(self.difference) <= self.allowed


@dataclass
class Report:
    """The outcome for one robot file."""

    file: str
    robot: str
    checks: list[Check] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)  # expectations that match nothing: failures
    unchecked: list[str] = field(default_factory=list)  # states with no expectation
    require_all: bool = False

    @property
    def failures(self) -> list[Check]:
        return [c for c in self.checks if not c.passed]

    @property
    def passed(self) -> bool:
        return not self.failures and not self.problems and not (self.require_all and self.unchecked)


def _tolerance(spec: Spec, state_tolerance: Tolerance | None, override: Tolerance) -> Tolerance:
    chain = override.over((state_tolerance or Tolerance()).over(spec.tolerance.over(DEFAULT_TOLERANCE)))
    return chain


def check_inline(spec: Spec, results: list[StateResult], override: Tolerance, require_all: bool = False) -> Report:
    """Check each state's own ``expect:`` block."""
    report = Report(spec.document.file, spec.robot.name, require_all=require_all)
    for result in results:
        expect = result.state.expect
        if expect is None:
            report.unchecked.append(result.state.name)
            continue
        tolerance = _tolerance(spec, expect.tolerance, override)
        for column in COLUMNS:
            expected = getattr(expect, column)
            if expected is not None:
                got = getattr(result, column)
                report.checks.extend(
                    Check(result.state.name, joint, column, float(e), float(g), tolerance)
                    for joint, e, g in zip(spec.robot.joint_names, expected, got)
                )
    return report


def check_golden(
    spec: Spec, results: list[StateResult], rows: list[GoldenRow], override: Tolerance, require_all: bool = False
) -> Report:
    """Check against a golden table; rows for states or joints the model no longer has are failures."""
    report = Report(spec.document.file, spec.robot.name, require_all=require_all)
    by_state = {r.state.name: r for r in results}
    joints = {j.name: (i, j) for i, j in enumerate(spec.robot.joints)}
    covered: dict[str, set[str]] = {}
    for row in rows:
        result = by_state.get(row.state)
        if result is None:
            report.problems.append(f"golden line {row.line}: state {row.state!r} is not in the spec any more")
            continue
        if row.joint not in joints:
            report.problems.append(f"golden line {row.line}: joint {row.joint!r} is not in the robot any more")
            continue
        index, joint = joints[row.joint]
        if row.type and row.type != joint.kind.name:
            report.problems.append(f"golden line {row.line}: joint {row.joint!r} is {joint.kind.name}, golden says {row.type}")
        covered.setdefault(row.state, set()).add(row.joint)
        tolerance = _tolerance(spec, result.state.expect.tolerance if result.state.expect else None, override)
        for column in COLUMNS:
            got = float(getattr(result, column)[index])
            report.checks.append(Check(row.state, row.joint, column, row.values[column], got, tolerance))
    for result in results:
        name = result.state.name
        if name not in covered:
            report.unchecked.append(name)
        else:
            absent = [j for j in spec.robot.joint_names if j not in covered[name]]
            if absent:
                report.problems.append(f"state {name!r}: no golden row for joint {absent[0]!r}")
    return report
