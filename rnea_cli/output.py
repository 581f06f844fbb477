"""Machine-readable results (CSV, JSON) and atomic file writing. No terminal styling here."""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from .errors import Location, SpecError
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


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` so that readers see the old file or the whole new one, never half.

    The temporary file lives in the target folder (so the rename is atomic on one file system), is
    fsynced before the rename, and is removed if anything fails.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise SpecError(Location(str(path)), f"cannot write: {exc.strerror}") from None
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="") as out:
            out.write(text)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, target)
    except BaseException as exc:
        Path(temporary).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise SpecError(Location(str(path)), f"cannot write: {exc.strerror}") from None
        raise
