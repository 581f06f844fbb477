"""Golden torque tables: the CSV that ``rnea solve --csv`` writes, read back for ``rnea check``."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

from .errors import Location, SpecError, shorten
from .yaml_source import read_text

REQUIRED = ("state", "joint", "no_gravity", "gravity")
MAX_BYTES = 50 * 1024 * 1024


@dataclass(frozen=True)
class GoldenRow:
    line: int
    state: str
    joint: str
    type: str | None
    values: dict[str, float]  # column → expected value


def read_golden(path: str | Path) -> list[GoldenRow]:
    return parse_golden(read_text(path, MAX_BYTES, "a golden file"), str(path))


def parse_golden(text: str, name: str) -> list[GoldenRow]:
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise SpecError(Location(name, 1, 1), f"empty golden file (expected a header {','.join(REQUIRED)})")
    reader = csv.reader(lines)
    try:
        header = next(reader)
    except csv.Error as exc:
        raise SpecError(Location(name, 1), f"bad CSV: {exc}") from None
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise SpecError(
            Location(name, 1, 1),
            f"header lacks column {missing[0]!r} (a golden file is what 'rnea solve --csv' writes: "
            f"state,joint,type,unit,no_gravity,gravity)",
        )
    if len(set(header)) != len(header):
        raise SpecError(Location(name, 1, 1), "header repeats a column name")
    rows, seen = [], {}
    try:
        for fields in reader:
            if fields:
                rows.append(_row(fields, header, reader.line_num, name, seen))
    except csv.Error as exc:
        raise SpecError(Location(name, reader.line_num), f"bad CSV: {exc}") from None
    return rows


def _row(fields: list[str], header: list[str], number: int, name: str, seen: dict) -> GoldenRow:
    if len(fields) != len(header):
        raise SpecError(Location(name, number), f"has {len(fields)} fields; the header has {len(header)}")
    record = dict(zip(header, fields))
    values = {}
    for column in ("no_gravity", "gravity"):
        text = record[column].strip()
        column_number = header.index(column) + 1
        try:
            value = float(text)
        except ValueError:
            raise SpecError(Location(name, number, column_number), f"{column}: not a number: {shorten(text)}") from None
        if not math.isfinite(value):
            raise SpecError(Location(name, number, column_number), f"{column}: must be finite; got {text}")
        values[column] = value
    key = (record["state"], record["joint"])
    if key in seen:
        raise SpecError(
            Location(name, number), f"second row for state {key[0]!r}, joint {key[1]!r} (first at line {seen[key]})"
        )
    seen[key] = number
    return GoldenRow(number, record["state"], record["joint"], record.get("type"), values)
