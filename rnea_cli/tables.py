"""Parquet states and torque tables: the same columns as the CSV ones, for people with big trajectories.

pyarrow is an optional extra (``pip install 'rnea[parquet]'``), imported only when a ``.parquet``
file is read or written. Rows are streamed in record batches, so memory is bounded by the chunk
size and the input's row-group size; the tables written here use one row group per chunk.
Passthrough columns keep their Arrow type; a row's location in messages is its 1-based row number.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from .errors import Location, SpecError
from .model import Robot
from .states_csv import PREFIXES, TIME_COLUMN, Chunk, default_chunk_rows, resolve_columns

SUFFIX = ".parquet"


def is_parquet(path: str | Path | None) -> bool:
    return path is not None and str(path).lower().endswith(SUFFIX)


def require_pyarrow(where: str) -> None:
    """Fail early, before any work, when a Parquet file is asked for and pyarrow is missing."""
    if importlib.util.find_spec("pyarrow") is None:
        raise SpecError(Location(where), "Parquet files need pyarrow: pip install 'rnea[parquet]'")


class ParquetStates:
    """A states table in a Parquet file, read in record batches (the interface of CsvStates)."""

    def __init__(self, path: str | Path, robot: Robot, *, chunk_rows: int | None = None, time: bool = False,
                 reserved: Sequence[str] = ()):
        self.file = str(path)
        require_pyarrow(self.file)
        import pyarrow.parquet as pq

        try:
            self._parquet = pq.ParquetFile(path)
        except FileNotFoundError:
            raise SpecError(Location(self.file), "no such file") from None
        except (OSError, ValueError) as exc:  # pyarrow.ArrowInvalid is a ValueError
            raise SpecError(Location(self.file), f"not a readable Parquet file ({exc})") from None
        schema = self._parquet.schema_arrow
        self.layout = resolve_columns(schema.names, robot, Location(self.file), reserved)
        self.robot = robot
        self.names = self.layout.passthrough_names
        self.time_name = TIME_COLUMN if time and self.layout.time is not None else None
        self._numeric = sorted({j for cols in self.layout.state.values() for j in cols if j is not None}
                               | ({self.layout.time} if self.time_name else set()))
        for j in self._numeric:
            _require_numbers(schema.field(j), self.file)
        self.chunk_rows = chunk_rows or default_chunk_rows(len(schema.names))
        self._total = self._parquet.metadata.num_rows
        self._schema = schema
        self.rows = 0

    def __enter__(self) -> ParquetStates:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        self._parquet.close()

    def fraction(self) -> float | None:
        return self.rows / self._total if self._total else None

    def chunks(self) -> Iterator[Chunk]:
        yielded = False
        try:
            for batch in self._parquet.iter_batches(batch_size=self.chunk_rows):
                if batch.num_rows:
                    yielded = True
                    chunk = self._chunk(batch)
                    self.rows += len(chunk)
                    yield chunk
            if not yielded:
                yield self._chunk(_empty_batch(self._schema))
        except OSError as exc:
            raise SpecError(Location(self.file), f"cannot read: {exc}") from None

    def _chunk(self, batch) -> Chunk:
        values = {j: self._values(batch.column(j), j) for j in self._numeric}
        N, n = batch.num_rows, self.robot.n
        arrays = {}
        for prefix in PREFIXES:
            out = np.zeros((N, n))
            for i, j in enumerate(self.layout.state[prefix]):
                if j is not None:
                    out[:, i] = values[j]
            arrays[prefix] = out
        start = self.rows
        return Chunk(
            start=start,
            passthrough=[batch.column(j) for j in self.layout.passthrough],
            time=values[self.layout.time] if self.time_name else None,
            locate=lambda k: Location(self.file, start + k + 1),
            **arrays,
        )

    def _values(self, column, j: int) -> np.ndarray:
        name = self.layout.names[j]
        if column.null_count:
            k = int(np.argmax(column.is_null().to_numpy(zero_copy_only=False)))
            raise SpecError(self._where(k), "missing value (null; expected a number)", name)
        values = column.to_numpy(zero_copy_only=False).astype(float, copy=False)
        finite = np.isfinite(values)
        if not finite.all():
            k = int(np.argmin(finite))
            raise SpecError(self._where(k), f"not finite: {values[k]} (NaN and infinity are not allowed)", name)
        return values

    def _where(self, k: int) -> Location:
        return Location(self.file, self.rows + k + 1)


def _empty_batch(schema):
    import pyarrow as pa

    return pa.RecordBatch.from_pylist([], schema=schema)


def _require_numbers(field, file: str) -> None:
    import pyarrow.types as types

    if not (types.is_floating(field.type) or types.is_integer(field.type) or types.is_decimal(field.type)):
        raise SpecError(Location(file), f"column of type {field.type}; expected numbers (float or integer)", field.name)


class ParquetTable:
    """Writes a table as Parquet, one row group per ``write`` (the interface of CsvTable)."""

    def __init__(self, binary: BinaryIO, names: Sequence[str], digits: int | None = None):
        self._out = binary
        self._names = list(names)
        self._digits = digits
        self._writer = None

    def write(self, columns: Sequence[Any]) -> None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_arrays([self._array(c) for c in columns], names=self._names)
        if self._writer is None:
            self._writer = pq.ParquetWriter(self._out, table.schema)
        self._writer.write_table(table)

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()  # writes the footer; the file itself stays open (it is not ours)

    def _array(self, column: Any):
        import pyarrow as pa

        if isinstance(column, np.ndarray):
            rounded = column if self._digits is None else np.round(column, self._digits) + 0.0
            return pa.array(np.ascontiguousarray(rounded))
        if isinstance(column, (tuple, list)):
            return pa.array(column, type=pa.string())
        return column
