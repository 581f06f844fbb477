"""The one error type that bad input produces, and the warnings the loader collects.

Every message names the file and the place in it, so that a user (or an editor jumping to
``FILE:LINE:COL``) can go straight to the problem.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Location:
    file: str
    line: int | None = None  # 1-based
    column: int | None = None  # 1-based

    def __str__(self) -> str:
        parts = [self.file]
        if self.line is not None:
            parts.append(str(self.line))
            if self.column is not None:
                parts.append(str(self.column))
        return ":".join(parts)


class SpecError(ValueError):
    """Bad input: a spec, a states file or a command-line value. ``str()`` is the one-line message."""

    def __init__(self, location: Location, message: str, field: str | None = None):
        self.location = location
        self.field = field
        self.message = message
        super().__init__(format_issue(location, message, field))


@dataclass(frozen=True)
class SpecWarning:
    """Something suspicious but legal (e.g. a textbook planar link's inertia)."""

    location: Location
    message: str
    field: str | None = None

    def __str__(self) -> str:
        return format_issue(self.location, "warning: " + self.message, self.field)


def format_issue(location: Location, message: str, field: str | None) -> str:
    where = f"{field}: " if field else ""
    return f"{location}: {where}{message}"


def shorten(value: object, limit: int = 60) -> str:
    """A bad value quoted in a message, cut to a sane length."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"
