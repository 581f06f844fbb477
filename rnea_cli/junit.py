"""JUnit XML for ``rnea check --junit``: one test case per (state, column), so CI test reporters
(GitLab, Jenkins, GitHub) show each robot model's results."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import defaultdict

from .check import COLUMNS, Report


def junit_xml(reports: list[Report], errors: list[tuple[str, str]]) -> str:
    suites = ET.Element("testsuites", name="rnea check")
    for report in reports:
        _suite(suites, report)
    for file, message in errors:
        suite = ET.SubElement(suites, "testsuite", name=file, tests="1", failures="0", errors="1", skipped="0")
        case = ET.SubElement(suite, "testcase", classname=file, name="load spec")
        ET.SubElement(case, "error", message=message, type="bad input").text = message
    totals = {key: sum(int(s.get(key)) for s in suites) for key in ("tests", "failures", "errors", "skipped")}
    for key, value in totals.items():
        suites.set(key, str(value))
    ET.indent(suites)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(suites, encoding="unicode") + "\n"


def _suite(parent: ET.Element, report: Report) -> None:
    suite = ET.SubElement(parent, "testsuite", name=report.file)
    counts = defaultdict(int)
    grouped = defaultdict(list)
    for check in report.checks:
        grouped[(check.state, check.column)].append(check)
    for (state, column), checks in sorted(grouped.items(), key=lambda kv: (kv[0][0], COLUMNS.index(kv[0][1]))):
        case = ET.SubElement(suite, "testcase", classname=report.file, name=f"state {state}: {column}")
        counts["tests"] += 1
        failed = [c for c in checks if not c.passed]
        if failed:
            counts["failures"] += 1
            text = "\n".join(
                f"{c.joint}: expected {c.expected!r}, got {c.got!r}, difference {c.difference:.3e} > {c.allowed:.3e}"
                for c in failed
            )
            ET.SubElement(case, "failure", message=f"{len(failed)} joint(s) outside tolerance", type="mismatch").text = text
    for problem in report.problems:
        case = ET.SubElement(suite, "testcase", classname=report.file, name="expectations match the model")
        counts["tests"] += 1
        counts["failures"] += 1
        ET.SubElement(case, "failure", message=problem, type="stale expectation").text = problem
    for state in report.unchecked:
        case = ET.SubElement(suite, "testcase", classname=report.file, name=f"state {state}")
        counts["tests"] += 1
        if report.require_all:
            counts["failures"] += 1
            ET.SubElement(case, "failure", message="no expected values (--require-all)", type="unchecked")
        else:
            counts["skipped"] += 1
            ET.SubElement(case, "skipped", message="no expected values")
    for key in ("tests", "failures", "errors", "skipped"):
        suite.set(key, str(counts[key]))
