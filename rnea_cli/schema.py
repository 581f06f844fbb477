"""A small strict validator for YAML data: typed keys, no coercion, one precise error.

Why not pydantic (which the first version used): the spec models cost about 60 ms of imports,
class building and schema compilation at every start of the command, even with pydantic itself
already imported (measured: ~60 ms against ~4 ms for this module), and every pydantic error still
had to be translated into our messages and YAML positions; now that no command imports pydantic at
all (typer < 0.29), it would cost more still. This module is the few rules the spec needs, each
failure naming its path and what is allowed.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, Callable

from .errors import shorten
from .expr import ALLOWED as EXPRESSION_ALLOWED
from .expr import ExpressionError, parse_scalar

Parser = Callable[[Any, tuple], Any]


class Invalid(Exception):
    """A value at ``path`` breaks the schema; ``at_key`` points the message at the key, not the value."""

    def __init__(self, path: tuple, message: str, at_key: bool = False):
        super().__init__(message)
        self.path, self.message, self.at_key = path, message, at_key


def suggest(word: object, choices: list[str]) -> str:
    close = difflib.get_close_matches(str(word), choices, n=1, cutoff=0.6)
    return f"did you mean {close[0]!r}? " if close else ""


def scalar(value: Any, path: tuple) -> float:
    """A finite number, or an expression string (never a boolean: YAML's `yes` is not 1.0)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise Invalid(path, f"expected {EXPRESSION_ALLOWED}; got {shorten(value)}")
    if isinstance(value, str):
        try:
            return parse_scalar(value)
        except ExpressionError as exc:
            raise Invalid(path, f"bad expression {shorten(value)}: {exc} (allowed: {EXPRESSION_ALLOWED})") from None
    if not math.isfinite(value):
        raise Invalid(path, f"must be a finite number; got {value}")
    return float(value)


def non_negative(value: Any, path: tuple) -> float:
    number = scalar(value, path)
    if number < 0:
        raise Invalid(path, f"must be >= 0; got {number}")
    return number


def positive(value: Any, path: tuple) -> float:
    number = scalar(value, path)
    if number <= 0:
        raise Invalid(path, f"must be > 0; got {number}")
    return number


def text(value: Any, path: tuple) -> str:
    if not isinstance(value, str):
        raise Invalid(path, f"must be text; got {shorten(value)} (quote it in YAML: \"{value}\")")
    return value


def choice(*options: object) -> Parser:
    allowed = " or ".join(repr(o) for o in options)

    def parse(value: Any, path: tuple) -> object:
        # type() too, so that True does not pass for 1
        if not any(type(value) is type(o) and value == o for o in options):
            hint = suggest(value, [str(o) for o in options]) if isinstance(value, str) else ""
            raise Invalid(path, f"got {shorten(value)} ({hint}allowed: {allowed})")
        return value

    return parse


def list_of(item: Parser, min_length: int = 0, max_length: int | None = None) -> Parser:
    def parse(value: Any, path: tuple) -> list:
        if not isinstance(value, list):
            raise Invalid(path, f"must be a list; got {shorten(value)}")
        if len(value) < min_length:
            raise Invalid(path, f"must not be empty (at least {min_length} entry)")
        if max_length is not None and len(value) > max_length:
            raise Invalid(path, f"too many entries: {len(value)} (at most {max_length})")
        return [item(v, path + (i,)) for i, v in enumerate(value)]

    return parse


def vector(length: int | None = None) -> Parser:
    """A list of scalars, of exactly ``length`` values when given."""
    numbers = list_of(scalar)

    def parse(value: Any, path: tuple) -> list[float]:
        values = numbers(value, path)
        if length is not None and len(values) != length:
            raise Invalid(path, f"must have {length} values; got {len(values)}")
        return values

    return parse


_REQUIRED = object()


@dataclass(frozen=True)
class Key:
    name: str
    parse: Parser
    default: Any = _REQUIRED


def record(*keys: Key) -> Parser:
    """A mapping with exactly these keys (unknown ones are errors); gives a namespace of parsed values."""
    by_name = {k.name: k for k in keys}
    names = list(by_name)

    def parse(value: Any, path: tuple) -> SimpleNamespace:
        if not isinstance(value, dict):
            raise Invalid(path, f"must be a mapping of keys to values; got {shorten(value)}")
        out = {}
        for name, item in value.items():  # in file order, so the first problem in the file is reported
            if name not in by_name:
                raise Invalid(path + (name,), f"unknown key {name!r} ({suggest(name, names)}allowed: {', '.join(names)})", True)
            out[name] = by_name[name].parse(item, path + (name,))
        for key in keys:
            if key.name not in out:
                if key.default is _REQUIRED:
                    raise Invalid(path + (key.name,), f"missing required key {key.name!r}")
                out[key.name] = key.default
        return SimpleNamespace(**out)

    return parse
