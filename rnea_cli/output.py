"""Machine-readable results (CSV, JSON) and atomic file writing. No terminal styling here."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable

from .atomic import write_atomic  # noqa: F401  (re-exported: writers import it from here)
from .solve import StateResult

CSV_COLUMNS = ("state", "joint", "type", "unit", "no_gravity", "gravity")


def _rounder(digits: int | None) -> Callable[[float], float]:
    return (lambda x: float(x)) if digits is None else (lambda x: round(float(x), digits))


def _torques(robot, result: StateResult, r: Callable[[float], float]) -> list[dict]:
    return [
        {
            "joint": joint.name,
            "type": joint.kind.name,
            "unit": joint.kind.effort_unit,
            "no_gravity": r(result.no_gravity[i]),
            "gravity": r(result.gravity[i]),
        }
        for i, joint in enumerate(robot.joints)
    ]


def results_rows(robot, results: list[StateResult], digits: int | None = None) -> list[dict]:
    r = _rounder(digits)
    return [{"state": res.state.name, **entry} for res in results for entry in _torques(robot, res, r)]


def results_csv(robot, results: list[StateResult], digits: int | None = None) -> str:
    """One row per (state, joint); floats in full precision (their repr) unless rounded."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(results_rows(robot, results, digits))
    return buffer.getvalue()


def results_json(robot, results: list[StateResult], digits: int | None = None) -> str:
    r = _rounder(digits)
    document = {
        "robot": robot.name,
        "states": [
            {
                "name": res.state.name,
                "q": [float(x) for x in res.state.q],
                "qd": [float(x) for x in res.state.qd],
                "qdd": [float(x) for x in res.state.qdd],
                "torques": _torques(robot, res, r),
            }
            for res in results
        ],
    }
    return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


CHECK_COLUMNS = ("file", "state", "joint", "column", "expected", "got", "difference", "allowed", "passed")


def _check_records(report) -> list[dict]:
    return [
        {
            "file": report.file, "state": c.state, "joint": c.joint, "column": c.column,
            "expected": c.expected, "got": c.got, "difference": c.difference, "allowed": c.allowed,
            "passed": c.passed,
        }
        for c in report.checks
    ]


def check_csv(reports) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CHECK_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for report in reports:
        writer.writerows(_check_records(report))
    return buffer.getvalue()


def check_json(reports, errors: list[tuple[str, str]]) -> str:
    document = {
        "files": [
            {
                "file": r.file,
                "robot": r.robot,
                "passed": r.passed,
                "checks": [{k: v for k, v in rec.items() if k != "file"} for rec in _check_records(r)],
                "problems": r.problems,
                "unchecked": r.unchecked,
            }
            for r in reports
        ],
        "errors": [{"file": file, "message": message} for file, message in errors],
        "summary": {
            "files": len(reports) + len(errors),
            "passed": sum(r.passed for r in reports),
            "failed": sum(not r.passed for r in reports),
            "bad_input": len(errors),
            "unchecked": sum(len(r.unchecked) for r in reports),
        },
    }
    return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
