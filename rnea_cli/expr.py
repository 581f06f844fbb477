"""A small safe parser for scalar expressions in specs: ``pi/2``, ``90 deg``, ``-2*pi/9``, ``1e-3``.

Grammar (no names other than ``pi``, no calls, never ``eval``)::

    expr   := term (('+' | '-') term)*
    term   := factor (('*' | '/') factor)*
    factor := ('+' | '-') factor | atom
    atom   := NUMBER | 'pi' | '(' expr ')'
    scalar := expr ['deg']

``deg`` applies to the whole expression (``2*45 deg`` is 90°), since that is how people write it.
"""

from __future__ import annotations

import math
import re

_TOKEN = re.compile(
    r"\s*(?:(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_]\w*)|(?P<op>[-+*/()]))"
)
_NAMES = {"pi": math.pi}
ALLOWED = "a number, or an expression of numbers, pi, + - * / ( ) with an optional 'deg' suffix"
MAX_LENGTH = 200
MAX_NESTING = 20


class ExpressionError(ValueError):
    pass


def _tokens(text: str) -> list[tuple[str, str]]:
    tokens, pos = [], 0
    text = text.rstrip()
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match:
            raise ExpressionError(f"unexpected character {text[pos:].strip()[0]!r}")
        kind = match.lastgroup
        tokens.append((kind, match.group(kind)))
        pos = match.end()
    return tokens


class _Parser:
    def __init__(self, tokens: list[tuple[str, str]]):
        self.tokens = tokens
        self.pos = 0

    def peek(self) -> tuple[str, str] | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self) -> tuple[str, str]:
        token = self.peek()
        if token is None:
            raise ExpressionError("expression ends too early")
        self.pos += 1
        return token

    def expr(self) -> float:
        value = self.term()
        while self.peek() in (("op", "+"), ("op", "-")):
            value = value + self.term() if self.take()[1] == "+" else value - self.term()
        return value

    def term(self) -> float:
        value = self.factor()
        while self.peek() in (("op", "*"), ("op", "/")):
            if self.take()[1] == "*":
                value *= self.factor()
            else:
                divisor = self.factor()
                if divisor == 0:
                    raise ExpressionError("division by zero")
                value /= divisor
        return value

    def factor(self) -> float:
        if self.peek() in (("op", "+"), ("op", "-")):
            return -self.factor() if self.take()[1] == "-" else self.factor()
        return self.atom()

    def atom(self) -> float:
        kind, text = self.take()
        if kind == "number":
            return float(text)
        if kind == "name":
            if text in _NAMES:
                return _NAMES[text]
            raise ExpressionError(f"unknown name {text!r} (only 'pi' and the suffix 'deg')")
        if text == "(":
            value = self.expr()
            if self.take() != ("op", ")"):
                raise ExpressionError("missing ')'")
            return value
        raise ExpressionError(f"unexpected {text!r}")


def parse_scalar(text: str) -> float:
    """Evaluate one scalar expression; raises ExpressionError with a short reason."""
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression longer than {MAX_LENGTH} characters")
    tokens = _tokens(text)
    if text.count("(") > MAX_NESTING:
        raise ExpressionError(f"more than {MAX_NESTING} parentheses")
    degrees = bool(tokens) and tokens[-1] == ("name", "deg")
    if degrees:
        tokens = tokens[:-1]
    if not tokens:
        raise ExpressionError("empty expression")
    parser = _Parser(tokens)
    value = parser.expr()
    if parser.peek() is not None:
        raise ExpressionError(f"unexpected {parser.peek()[1]!r}")
    if not math.isfinite(value):
        raise ExpressionError("value is not finite")
    return math.radians(value) if degrees else value
