"""Rich rendering of results for people at a terminal."""

from __future__ import annotations

import math

import numpy as np

from rich.console import Console
from rich.table import Table
from rich.text import Text

from ..model import Robot
from ..solve import StateResult

TABLE_DIGITS = 4


def _vector(values, digits: int) -> str:
    return "[" + ", ".join(_number(v, digits) for v in values) + "]"


def _number(value: float, digits: int) -> str:
    if abs(value) >= 1e9:  # fixed point would print dozens of meaningless digits
        return f"{value:.{digits}e}"
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text  # no "-0.0000"


def torque_tables(console: Console, robot: Robot, results: list[StateResult], digits: int | None) -> None:
    digits = TABLE_DIGITS if digits is None else digits
    g = robot.gravity
    console.print(Text(f"{robot.name}", style="bold"), Text(f"  gravity {_vector(g, 3)} m/s²", style="dim"), soft_wrap=True)
    for result in results:
        state = result.state
        console.print()
        console.print(Text(f"State {state.name}", style="bold cyan"), soft_wrap=True)
        for label, values in (("q", state.q), ("q̇", state.qd), ("q̈", state.qdd)):
            console.print(f"  {label} = {_vector(values, digits)}")
        if state.loads is not None or state.link_loads is not None:
            console.print("  external loads applied (see the spec)")
        table = Table(show_edge=True, header_style="bold")
        for heading in ("joint", "type", "unit"):
            table.add_column(heading, overflow="fold")
        for heading in ("τ without gravity", "τ with gravity", "gravity share"):
            table.add_column(heading, justify="right", overflow="fold")  # fold, never cut a number
        for i, joint in enumerate(robot.joints):
            share = result.gravity[i] - result.no_gravity[i]
            table.add_row(
                joint.name,
                joint.kind.name,
                joint.kind.effort_unit,
                *(_number(v, digits) for v in (result.no_gravity[i], result.gravity[i], share)),
            )
        console.print(table)


def chain_summary(console: Console, spec_path: str, spec) -> None:
    robot = spec.robot
    console.print(Text(robot.name, style="bold"), soft_wrap=True)
    if robot.source:
        console.print(Text(f"source: {robot.source}", style="dim"), soft_wrap=True)
    console.print(f"convention: {robot.convention} DH    gravity: {_vector(robot.gravity, 3)} m/s²")
    table = Table(header_style="bold", caption="lengths in m (CoM in the link frame), angles in degrees, mass in kg")
    for heading in ("#", "joint", "type", "a", "α", "d", "θ", "mass", "CoM"):
        table.add_column(heading, justify="left" if heading in ("joint", "type", "CoM") else "right")
    for i, (joint, row) in enumerate(zip(robot.joints, robot.dh), start=1):
        com_link = joint.link_rotation.T @ (joint.com - joint.link_translation)
        table.add_row(
            str(i), joint.name, joint.kind.name,
            f"{row.a:g}", f"{math.degrees(row.alpha):g}", f"{row.d:g}", f"{math.degrees(row.theta):g}",
            f"{joint.mass:g}", ", ".join(f"{c:g}" for c in np.round(com_link, 12) + 0.0),
        )
    console.print(table)
    names = ", ".join(s.name for s in spec.states) or "none"
    console.print(f"states: {len(spec.states)} ({names})")
    console.print(Text(f"OK: {spec_path} is a valid spec with {robot.n} joints", style="green"), soft_wrap=True)


def check_report(console: Console, report) -> None:
    """One line per file; for a failing file, a table of what moved and the stale expectations."""
    values = len(report.checks)
    states = len({c.state for c in report.checks})
    if report.passed and not report.checks:
        console.print(Text(f"UNCHECKED {report.file}: no expected values", style="yellow"), soft_wrap=True)
    elif report.passed:
        noun = "state" if states == 1 else "states"
        console.print(Text(f"PASS {report.file}: {values} values in {states} {noun} within tolerance", style="green"), soft_wrap=True)
    else:
        failures = report.failures
        what = f"{len(failures)} of {values} values outside tolerance" if failures else "expectations do not match the model"
        console.print(Text(f"FAIL {report.file}: {what}", style="bold red"), soft_wrap=True)
    if report.failures:
        table = Table(header_style="bold", show_edge=False)  # fits 80 columns
        for heading in ("state", "joint", "column", "expected", "got", "difference", "tolerance"):
            justify = "left" if heading in ("state", "joint", "column") else "right"
            table.add_column(heading, justify=justify, overflow="fold", min_width=len(heading))  # never cut a number
        for c in report.failures:
            table.add_row(
                c.state, c.joint, c.column, f"{c.expected:.9g}", f"{c.got:.9g}",
                Text(f"{c.difference:+.2e}", style="red"), f"{c.allowed:.2e}",
            )
        console.print(table)
    for problem in report.problems:
        console.print(Text(f"  {problem}", style="red"), soft_wrap=True)
    if report.unchecked:
        style = "red" if report.require_all else "yellow"
        label = "unchecked (--require-all)" if report.require_all else "unchecked"
        console.print(Text(f"  {label}: {', '.join(report.unchecked)}", style=style), soft_wrap=True)


def check_summary(console: Console, reports, errors) -> None:
    passed = sum(r.passed for r in reports)
    unchecked = sum(len(r.unchecked) for r in reports)
    files = len(reports) + len(errors)
    line = f"{files} file{'s' if files != 1 else ''}: {passed} passed, {len(reports) - passed} failed, {len(errors)} bad input"
    if unchecked:
        line += f"; {unchecked} state{'s' if unchecked != 1 else ''} unchecked"
    style = "green" if passed == len(reports) and not errors else "bold red"
    console.print(Text(line, style=style), soft_wrap=True)
