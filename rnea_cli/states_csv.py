"""States tables in, torque tables out, as CSV: streamed in chunks, validated at the boundary.

A states table names its columns in a header: ``q1..qn`` (1-based joint index) or ``q_<joint name>``
for the positions, and the same with ``qd`` / ``qdd`` for velocities and accelerations, which may be
left out (zero). Every other column passes through to the output as text, unchanged and in order.

Reading is built for files of millions of rows: each chunk of rows is split by the csv module (C),
its numeric fields gathered by one ``itemgetter`` per row and converted in one vectorised pass
(``float`` over the whole chunk, or pyarrow's cast when it is installed), so Python does no per-value
work of its own on the good path. Only when a chunk fails does a row-by-row pass run,
to name the first bad row (by its line in the file) and column in a one-line ``SpecError``. Writing
is the mirror image: floats are formatted with ``repr`` (shortest text that reads back to the same
double) and rows joined with ``str.join``, falling back to ``csv.writer`` only for a chunk whose
text columns need quoting.
"""

from __future__ import annotations

import csv
import importlib.util
import io
import math
import os
import re
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from itertools import chain, islice
from operator import itemgetter
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from . import files
from .errors import Location, SpecError, shorten
from .model import Robot
from .schema import suggest

PREFIXES = ("q", "qd", "qdd")
TIME_COLUMN = "t"
STDIN = "<stdin>"
MAX_CHUNK_ROWS = 65_536
# A chunk holds its fields as Python strings (~70 bytes each) until they are converted: bounding the
# fields per chunk bounds its memory (~60 MB) however wide the rows are.
FIELDS_PER_CHUNK = 800_000
MIN_CHUNK_ROWS = 1_024
ARROW_MIN_VALUES = 50_000  # smaller chunks convert with float(): importing pyarrow (~0.3 s) would not pay
use_arrow = True  # tests switch the pyarrow fast path off to compare it with float()
_STATE_COLUMN = re.compile(r"(qdd|qd|q)(?:(\d+)|_(.+))", re.DOTALL)
_TIME_NOTE = " (the summary and plot read time in s from column 't'; rename it if it holds something else)"


def default_chunk_rows(width: int) -> int:
    """Rows per chunk for a table ``width`` columns wide."""
    return max(MIN_CHUNK_ROWS, min(MAX_CHUNK_ROWS, FIELDS_PER_CHUNK // max(width, 1)))


@dataclass(eq=False)
class Chunk:
    """A run of consecutive rows of a states table, converted and checked."""

    start: int  # 0-based index of the chunk's first row among all data rows
    q: np.ndarray  # (N, n)
    qd: np.ndarray  # (N, n), zeros where the table has no column
    qdd: np.ndarray  # (N, n)
    passthrough: list  # one column per passthrough name: tuple of str, float array or pyarrow array
    time: np.ndarray | None  # (N,) s, from the 't' column when the reader was asked for it
    locate: Callable[[int], Location]  # where row k of this chunk is in the input, for later errors

    def __len__(self) -> int:
        return self.q.shape[0]


# --- the header --------------------------------------------------------------------------------

@dataclass(frozen=True)
class Layout:
    """Which column of a table holds what."""

    names: tuple[str, ...]  # every column, as written in the header
    state: dict[str, tuple[int | None, ...]]  # "q"/"qd"/"qdd" → column per joint (None: absent, zero)
    passthrough: tuple[int, ...]  # the other columns, in order
    time: int | None  # the 't' column (one of the passthrough columns), if any

    @property
    def passthrough_names(self) -> tuple[str, ...]:
        return tuple(self.names[j] for j in self.passthrough)


def resolve_columns(names: Sequence[str], robot: Robot, where: Location, reserved: Sequence[str] = ()) -> Layout:
    """Match a header to the robot's joints; ``reserved`` names are the columns the output adds."""
    _no_repeats(names, where)
    state: dict[str, list[int | None]] = {prefix: [None] * robot.n for prefix in PREFIXES}
    passthrough = []
    for j, written in enumerate(names):
        name = written.strip()
        match = _STATE_COLUMN.fullmatch(name)
        if match is None:
            if name in reserved:
                raise SpecError(where, f"would repeat a column of the output ({reserved[0]}, …); rename it", name)
            passthrough.append(j)
            continue
        prefix, number, joint_name = match.groups()
        i = _joint_index(robot, prefix, number, joint_name, where, name)
        if state[prefix][i] is not None:
            first = names[state[prefix][i]].strip()
            raise SpecError(where, f"joint {robot.joints[i].name!r} is given twice, as {first!r} and {name!r} (keep one)", name)
        state[prefix][i] = j
    _require_positions(state["q"], robot, names, where)
    time = next((j for j in passthrough if names[j].strip() == TIME_COLUMN), None)
    return Layout(tuple(names), {p: tuple(cols) for p, cols in state.items()}, tuple(passthrough), time)


def _no_repeats(names: Sequence[str], where: Location) -> None:
    seen: dict[str, int] = {}
    for j, written in enumerate(names):
        name = written.strip()
        if name in seen:
            raise SpecError(where, f"column name appears twice (columns {seen[name] + 1} and {j + 1})", name or "''")
        seen[name] = j


def _joint_index(robot: Robot, prefix: str, number: str | None, joint_name: str | None, where: Location, column: str) -> int:
    joints = ", ".join(robot.joint_names)
    if number is not None:
        k = int(number)
        if not 1 <= k <= robot.n:
            raise SpecError(
                where,
                f"no joint {k}: the robot has {robot.n} joints, columns {prefix}1..{prefix}{robot.n} "
                f"or {prefix}_<name> ({joints})",
                column,
            )
        return k - 1
    if joint_name not in robot.joint_names:
        raise SpecError(
            where,
            f"no joint named {joint_name!r} ({suggest(joint_name, list(robot.joint_names))}joints: {joints}; "
            f"a column that is not a joint state must not be named {prefix}_…)",
            column,
        )
    return robot.index(joint_name)


def _require_positions(q_columns: list[int | None], robot: Robot, names: Sequence[str], where: Location) -> None:
    missing = [i for i, j in enumerate(q_columns) if j is None]
    if not missing:
        return
    i = missing[0]
    hint = ""
    if len(names) == 1 and any(sep in names[0] for sep in ";\t|"):
        hint = "; the header is a single column: columns must be separated by commas"
    raise SpecError(
        where,
        f"no column q{i + 1} (or q_{robot.joints[i].name}): every joint needs its position; qd and qdd "
        f"columns may be left out (zero){hint}",
        "header",
    )


# --- reading ------------------------------------------------------------------------------------

def open_text(path: str | Path) -> tuple[TextIO, str, int | None]:
    """(stream, name for messages, size in bytes or None) of a UTF-8 text input; ``-`` is stdin.

    Undecodable bytes are kept as surrogates rather than refused: in a passthrough column they are
    written back byte for byte, in a numeric column they make the value "not a number" at its row.
    """
    options = dict(encoding="utf-8-sig", errors="surrogateescape", newline="")
    if str(path) == "-":
        return io.TextIOWrapper(sys.stdin.buffer, **options), STDIN, None
    with files.input_errors(path):
        stream = open(path, **options)  # noqa: SIM115 (closed by the reader)
        size = os.fstat(stream.fileno()).st_size
    return stream, str(path), size


class CsvStates:
    """A states CSV read chunk by chunk: ``with CsvStates(...) as s: for chunk in s.chunks(): ...``.

    ``time=True`` also converts the 't' column (when there is one) for the summary and the plot.
    ``reserved``: column names the output will add, which the input must not have.
    """

    def __init__(self, path: str | Path, robot: Robot, *, chunk_rows: int | None = None, time: bool = False,
                 reserved: Sequence[str] = ()):
        self._stream, self.file, self._size = open_text(path)
        self._stdin = self.file == STDIN
        try:
            self._reader = csv.reader(self._stream)
            header = self._header()
            self.layout = resolve_columns(header, robot, Location(self.file, self._reader.line_num), reserved)
        except BaseException:
            self.close()
            raise
        self.robot = robot
        self.names = self.layout.passthrough_names
        self.time_name = TIME_COLUMN if time and self.layout.time is not None else None
        self.chunk_rows = chunk_rows or default_chunk_rows(len(header))
        self.rows = 0
        self._width = len(header)
        self._numeric = sorted({j for cols in self.layout.state.values() for j in cols if j is not None}
                               | ({self.layout.time} if self.time_name else set()))
        self._numeric_fields = itemgetter(*self._numeric)  # one row's numeric fields, in column order

    def __enter__(self) -> CsvStates:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        if self._stdin:
            self._stream.detach()  # leave stdin itself open
            self._stdin = False
        elif not self._stream.closed:
            self._stream.close()

    def fraction(self) -> float | None:
        """How much of the input has been read (for a progress bar), if that can be known."""
        if not self._size:
            return None
        return min(1.0, os.lseek(self._stream.fileno(), 0, os.SEEK_CUR) / self._size)

    def _header(self) -> list[str]:
        while True:
            row = self._read(1)
            if not row:
                raise SpecError(Location(self.file, 1), "empty file (expected a header naming the columns q1..qn, qd1..qdn, qdd1..qdn)")
            if row[0]:
                return row[0]

    def _read(self, rows: int) -> list[list[str]]:
        try:
            return list(islice(self._reader, rows))
        except csv.Error as exc:
            raise SpecError(Location(self.file, self._reader.line_num), f"bad CSV: {exc}") from None  # the line it stopped on
        except OSError as exc:
            raise SpecError(Location(self.file), f"cannot read: {exc.strerror}") from None

    def chunks(self) -> Iterator[Chunk]:
        """Every data row, in chunks of at most ``chunk_rows``; an empty table gives one empty chunk."""
        yielded = False
        while True:
            first_line = self._reader.line_num + 1
            raw = self._read(self.chunk_rows)
            if not raw:
                break
            chunk = self._chunk(raw, first_line)
            del raw  # a chunk's strings are most of its memory: drop them before reading the next
            if chunk is not None:
                yielded = True
                self.rows += len(chunk)
                yield chunk
                chunk = None
        if not yielded:
            yield self._chunk_of([], lambda k: Location(self.file))

    def _chunk(self, raw: list[list[str]], first_line: int) -> Chunk | None:
        one_line_each = self._reader.line_num - first_line + 1 == len(raw)
        lengths = set(map(len, raw))
        rows = raw
        if 0 in lengths:  # blank lines are skipped
            rows = [row for row in raw if row]
            lengths.discard(0)
            one_line_each = False
            if not rows:
                return None
        if lengths != {self._width}:
            self._raise_first_problem(raw, first_line)
        if one_line_each:
            def locate(k: int, file=self.file, first=first_line) -> Location:
                return Location(file, first + k)
        else:  # blank lines or quoted line breaks: map rows to lines once, now
            lines = _row_lines(raw, first_line)
            def locate(k: int, file=self.file) -> Location:
                return Location(file, lines[k])
        try:
            return self._chunk_of(rows, locate)
        except ValueError:
            self._raise_first_problem(raw, first_line)

    def _chunk_of(self, rows: list[list[str]], locate) -> Chunk:
        """Convert the numeric fields (ValueError if any is bad) and split off the passthrough columns.

        The numeric fields of all rows go through one float map into an (N, k) array; the
        joint-state arrays are then column selections of it.
        """
        N, k = len(rows), len(self._numeric)
        fields = map(self._numeric_fields, rows)
        values = parse_floats(list(chain.from_iterable(fields) if k > 1 else fields)).reshape(N, k)
        if not np.isfinite(values).all():
            raise ValueError("not finite")
        arrays = {prefix: self._state_array(values, prefix) for prefix in PREFIXES}
        return Chunk(
            start=self.rows,
            passthrough=[list(map(itemgetter(j), rows)) for j in self.layout.passthrough],
            time=values[:, self._numeric.index(self.layout.time)].copy() if self.time_name else None,
            locate=locate,
            **arrays,
        )

    def _state_array(self, values: np.ndarray, prefix: str) -> np.ndarray:
        columns = self.layout.state[prefix]
        if all(j is not None for j in columns):
            return values[:, [self._numeric.index(j) for j in columns]]  # a contiguous copy
        out = np.zeros((values.shape[0], len(columns)))
        for i, j in enumerate(columns):
            if j is not None:
                out[:, i] = values[:, self._numeric.index(j)]
        return out

    def _raise_first_problem(self, raw: list[list[str]], first_line: int) -> None:
        """The slow path: find the first bad row of a chunk that failed, and say what is wrong."""
        for row, line in zip(raw, _row_lines(raw, first_line, keep_blank=True)):
            if row:
                problem = self._row_problem(row)
                if problem:
                    raise SpecError(Location(self.file, line), problem[1], problem[0])
        raise AssertionError("a chunk failed to convert, yet no row of it has a problem")

    def _row_problem(self, row: list[str]) -> tuple[str | None, str] | None:
        if len(row) != self._width:
            return None, f"has {len(row)} fields; the header has {self._width}"
        for j in self._numeric:
            problem = value_problem(row[j])
            if problem:
                note = _TIME_NOTE if j == self.layout.time else ""
                return self.layout.names[j].strip(), problem + note
        return None


def parse_floats(fields: list[str]) -> np.ndarray:
    """``float()`` of every field, as an array; ValueError if any is not a number.

    Big chunks go through pyarrow's string-to-double cast when pyarrow is installed: ~3× faster, and
    correctly rounded like float(), but stricter (no surrounding spaces, no "1_000"). When it refuses
    a chunk, float() decides, so what is accepted, and every value, never depends on pyarrow.
    """
    if len(fields) >= ARROW_MIN_VALUES and _arrow_cast() is not None:
        try:
            return _arrow_cast()(fields)
        except (ValueError, TypeError):  # pyarrow.ArrowInvalid, or text that is not UTF-8
            pass
    return np.fromiter(map(float, fields), float, count=len(fields))


_arrow: Any = None  # the cast function once looked up; False when pyarrow is not installed


def _arrow_cast():
    global _arrow
    if _arrow is None:
        _arrow = False
        if use_arrow and importlib.util.find_spec("pyarrow") is not None:
            import pyarrow as pa
            import pyarrow.compute as pc

            _arrow = lambda fields: pc.cast(pa.array(fields, pa.string()), pa.float64()).to_numpy()  # noqa: E731
    return _arrow or None


def value_problem(text: str) -> str | None:
    """What is wrong with one numeric field, or None."""
    if not text.strip():
        return "missing value (expected a number; write 0 for zero)"
    try:
        value = float(text)
    except ValueError:
        return f"not a number: {shorten(text)} (expected a decimal number such as -1.25 or 3e-4)"
    if not math.isfinite(value):
        return f"not finite: {shorten(text)} (NaN and infinity are not allowed)"
    return None


def _row_lines(raw: list[list[str]], first_line: int, keep_blank: bool = False) -> list[int]:
    """The file line each row starts on (a quoted field may hold line breaks; blank rows are lines too)."""
    lines, line = [], first_line
    for row in raw:
        if row or keep_blank:
            lines.append(line)
        line += 1 + _line_breaks(row)
    return lines


def _line_breaks(row: list[str]) -> int:
    joined = "\x00".join(row)  # a separator, so that "…\r" + "\n…" across two fields is not one break
    if "\n" not in joined and "\r" not in joined:
        return 0
    return joined.count("\n") + joined.count("\r") - joined.count("\r\n")


# --- writing ------------------------------------------------------------------------------------

_QUOTE_TRIGGERS = (",", '"', "\n", "\r")


class CsvTable:
    """Writes a table as CSV to a text stream: the header now, then one ``write`` per chunk.

    A column is a float array (formatted with ``repr``, or rounded to ``digits`` decimals first), a
    sequence of strings (written as they are) or a pyarrow array (its values as text).
    """

    def __init__(self, stream: TextIO, names: Sequence[str], digits: int | None = None):
        self._out = stream
        self._digits = digits
        csv.writer(stream, lineterminator="\n").writerow(names)

    def write(self, columns: Sequence[Any]) -> None:
        cells = [self._cells(column) for column in columns]
        if not cells or not len(cells[0]):
            return
        texts = [c for c, column in zip(cells, columns) if not isinstance(column, np.ndarray)]
        lines = zip(*cells)
        if any(_needs_quotes(c) for c in texts):
            csv.writer(self._out, lineterminator="\n").writerows(lines)
        else:
            self._out.write("\n".join(map(",".join, lines)))
            self._out.write("\n")

    def _cells(self, column: Any) -> Sequence[str]:
        if isinstance(column, np.ndarray):
            if self._digits is not None:
                column = np.round(column, self._digits) + 0.0  # no "-0.0" for a value rounded to zero
            return list(map(repr, column.tolist()))
        if hasattr(column, "to_pylist"):  # pyarrow, from a Parquet input
            return ["" if v is None else repr(v) if isinstance(v, float) else str(v) for v in column.to_pylist()]
        return column


def _needs_quotes(cells: Sequence[str]) -> bool:
    joined = "\x00".join(cells)
    return any(trigger in joined for trigger in _QUOTE_TRIGGERS)
