"""Machine-readable results (CSV, JSON). No terminal styling here; files are written by ``atomic.py``."""

from __future__ import annotations

import csv
import io
from collections.abc import Callable

from .solve import StateResult

CSV_COLUMNS = ("state", "joint", "type", "unit", "no_gravity", "gravity")


def _json_text(document) -> str:
    import json  # only for --format json: start-up time

    return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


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
    return _json_text(document)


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
    return _json_text(document)


# --- dynamics beyond τ: rnea terms, rnea fd, motor-side torque (cli/dynamics.py, cli/solve.py) -------

MOTOR_COLUMNS = ("motor_no_gravity", "motor_gravity")  # N·m on the motor shaft (drives.py)


def _csv(fieldnames, rows) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fieldnames, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def _document(document: dict) -> str:
    return _json_text(document)


WRENCH_COMPONENTS = ("fx", "fy", "fz", "mx", "my", "mz")
ORIGIN_COLUMNS = ("origin_x", "origin_y", "origin_z")  # m, base coordinates: where the moments are taken


def wrench_columns() -> tuple[str, ...]:
    """``base_fx..base_mz, link_fx..link_mz`` (with gravity), the same ``…_no_gravity``, then the origin."""
    return tuple(f"{frame}_{c}{suffix}" for suffix in ("", "_no_gravity") for frame in ("base", "link")
                 for c in WRENCH_COMPONENTS) + ORIGIN_COLUMNS


def _wrench_values(wrenches, k: int, i: int) -> list[float]:
    return [*wrenches.base[k, i], *wrenches.link[k, i], *wrenches.base_no_gravity[k, i],
            *wrenches.link_no_gravity[k, i], *wrenches.origin[k, i]]


def extended_results_csv(robot, results: list[StateResult], motor=None, wrenches=None, digits: int | None = None) -> str:
    """``results_csv`` with more columns: the motor-side torques (``motor``: no_gravity, gravity, each
    (N, n)) and the joint reaction wrenches (``wrenches``: dynamics.JointWrenches of the N states)."""
    r = _rounder(digits)
    rows = results_rows(robot, results, digits)
    columns = CSV_COLUMNS + (MOTOR_COLUMNS if motor is not None else ()) + (wrench_columns() if wrenches is not None else ())
    for index, row in enumerate(rows):
        k, i = divmod(index, robot.n)
        if motor is not None:
            row.update({column: r(values[k, i]) for column, values in zip(MOTOR_COLUMNS, motor)})
        if wrenches is not None:
            row.update(zip(wrench_columns(), map(r, _wrench_values(wrenches, k, i))))
    return _csv(columns, rows)


def extended_results_json(robot, results: list[StateResult], motor=None, wrenches=None, digits: int | None = None) -> str:
    """``results_json`` with, in every torque entry, ``"motor": {"unit": "N·m", "no_gravity", "gravity"}``
    and ``"wrench": {"origin", "gravity": {"base": {"force", "moment"}, "link": …}, "no_gravity": …}``."""
    import json

    document = json.loads(results_json(robot, results, digits))
    r = _rounder(digits)
    for k, state in enumerate(document["states"]):
        for i, entry in enumerate(state["torques"]):
            if motor is not None:
                entry["motor"] = {"unit": "N·m", "no_gravity": r(motor[0][k, i]), "gravity": r(motor[1][k, i])}
            if wrenches is not None:
                def split(w):
                    return {"force": [r(x) for x in w[:3]], "moment": [r(x) for x in w[3:]]}

                entry["wrench"] = {
                    "origin": [r(x) for x in wrenches.origin[k, i]],
                    "gravity": {"base": split(wrenches.base[k, i]), "link": split(wrenches.link[k, i])},
                    "no_gravity": {"base": split(wrenches.base_no_gravity[k, i]),
                                   "link": split(wrenches.link_no_gravity[k, i])},
                }
    return _document(document)


def _terms_rows(robot, states, terms, r) -> list[dict]:
    rows = []
    for k, state in enumerate(states):
        for i, joint in enumerate(robot.joints):
            row = {"state": state.name, "joint": joint.name, "type": joint.kind.name, "unit": joint.kind.effort_unit}
            row.update({f"M_{j + 1}": r(terms.M[k, i, j]) for j in range(robot.n)})
            row.update(inertial=r(terms.inertial[k, i]), coriolis=r(terms.coriolis[k, i]), gravity=r(terms.gravity[k, i]),
                       loads=r(terms.loads[k, i]), sum=r(terms.sum[k, i]), tau=r(terms.tau[k, i]))
            rows.append(row)
    return rows


def terms_csv(robot, states, terms, digits: int | None = None) -> str:
    """One row per (state, joint): row i of M as ``M_1..M_n``, then M q̈, C q̇, g, loads, their sum, τ."""
    fields = ["state", "joint", "type", "unit", *(f"M_{j + 1}" for j in range(robot.n)),
              "inertial", "coriolis", "gravity", "loads", "sum", "tau"]
    return _csv(fields, _terms_rows(robot, states, terms, _rounder(digits)))


def terms_json(robot, states, terms, digits: int | None = None) -> str:
    r = _rounder(digits)
    rows = _terms_rows(robot, states, terms, r)
    document = {"robot": robot.name, "states": []}
    for k, state in enumerate(states):
        document["states"].append({
            "name": state.name,
            "q": [float(x) for x in state.q],
            "qd": [float(x) for x in state.qd],
            "qdd": [float(x) for x in state.qdd],
            "mass_matrix": [[r(x) for x in row] for row in terms.M[k]],
            "coriolis_matrix": [[r(x) for x in row] for row in terms.C[k]],
            "terms": [{key: value for key, value in row.items() if key != "state" and not key.startswith("M_")}
                      for row in rows[k * robot.n:(k + 1) * robot.n]],
        })
    return _document(document)


def _fd_rows(robot, states, qdd, r) -> list[dict]:
    return [
        {"state": state.name, "joint": joint.name, "type": joint.kind.name, "tau": r(state.tau[i]),
         "tau_unit": joint.kind.effort_unit, "qdd": r(qdd[k, i]), "qdd_unit": f"{joint.kind.variable_unit}/s²"}
        for k, state in enumerate(states) for i, joint in enumerate(robot.joints)
    ]


def fd_csv(robot, states, qdd, digits: int | None = None) -> str:
    """One row per (state, joint): the torque given and the acceleration it produces."""
    return _csv(("state", "joint", "type", "tau", "tau_unit", "qdd", "qdd_unit"), _fd_rows(robot, states, qdd, _rounder(digits)))


def fd_json(robot, states, qdd, digits: int | None = None) -> str:
    r = _rounder(digits)
    rows = _fd_rows(robot, states, qdd, r)
    return _document({
        "robot": robot.name,
        "states": [
            {
                "name": state.name,
                "q": [float(x) for x in state.q],
                "qd": [float(x) for x in state.qd],
                "tau": [float(x) for x in state.tau],
                "qdd": [r(x) for x in qdd[k]],
                "accelerations": [{key: v for key, v in row.items() if key != "state"}
                                  for row in rows[k * robot.n:(k + 1) * robot.n]],
            }
            for k, state in enumerate(states)
        ],
    })
