"""Opening input files: one set of messages for every reader (spec, golden CSV, states CSV, URDF)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

from .errors import Location, SpecError


@contextlib.contextmanager
def input_errors(path: str | Path) -> Iterator[None]:
    """Turn the operating system's complaints about an input file into one-line SpecErrors."""
    name = str(path)
    try:
        yield
    except FileNotFoundError:
        raise SpecError(Location(name), "no such file") from None
    except IsADirectoryError:
        raise SpecError(Location(name), "is a directory, not a file") from None
    except UnicodeDecodeError as exc:
        raise SpecError(Location(name), f"not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise SpecError(Location(name), f"cannot read: {exc.strerror}") from None


def check_size(path: str | Path, max_bytes: int, what: str) -> None:
    size = Path(path).stat().st_size
    if size > max_bytes:
        raise SpecError(Location(str(path)), f"file is {size} bytes; {what} may be at most {max_bytes} bytes")


def read_bytes(path: str | Path, max_bytes: int, what: str) -> bytes:
    with input_errors(path):
        check_size(path, max_bytes, what)
        return Path(path).read_bytes()


def read_text(path: str | Path, max_bytes: int, what: str) -> str:
    """A UTF-8 input file, refusing what is not a sane text file, with the user's own path in errors."""
    with input_errors(path):
        check_size(path, max_bytes, what)
        return Path(path).read_text(encoding="utf-8")
