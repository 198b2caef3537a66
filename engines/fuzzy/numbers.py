"""The numbers of a `.fis` file as MATLAB's `readfis` reads them: arithmetic allowed, never eval.

MATLAB evaluates a bracketed list such as ``Range=[-pi/4 pi/4]`` as MATLAB code. We read the part
of MATLAB that such lists use: numbers, ``pi``, ``+ - * / ^``, parentheses, and MATLAB's rule for
where one element ends and the next begins (``[1 -2]`` is two elements, ``[1 - 2]`` and ``[1 -
2]`` one; a space before an operand after an operand starts a new element; commas and semicolons
always separate). ``^`` binds tighter than a sign (``-2^2`` is -4), as in MATLAB.

``parse_numbers(text)`` returns the values or raises ValueError saying what it could not read.
"""
from __future__ import annotations

import math
import re

_TOKEN = re.compile(r"\s*(?:(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_]\w*)"
                    r"|(?P<op>[-+*/^()])|(?P<sep>[,;]))")
CONSTANTS = {"pi": math.pi}
MAX_LENGTH = 10_000  # characters in one list
MAX_DEPTH = 50  # nested parentheses and signs


class _Token:
    __slots__ = ("kind", "text", "space_before")

    def __init__(self, kind: str, text: str, space_before: bool) -> None:
        self.kind, self.text, self.space_before = kind, text, space_before

    @property
    def ends_operand(self) -> bool:
        return self.kind in ("number", "name") or self.text == ")"

    @property
    def starts_operand(self) -> bool:
        return self.kind in ("number", "name") or self.text == "("


def _tokens(text: str) -> list[_Token]:
    tokens, pos = [], 0
    while pos < len(text):
        if not text[pos:].strip():
            break
        match = _TOKEN.match(text, pos)
        if not match or match.end() == pos:
            bad = text[pos:].strip()[:1]
            raise ValueError(f"'{bad}' cannot be read (numbers, pi, + - * / ^ and parentheses only)")
        kind = match.lastgroup
        tokens.append(_Token(kind, match.group(kind), match.start(kind) > pos))
        pos = match.end()
    return tokens


def _elements(tokens: list[_Token]) -> list[list[_Token]]:
    """Split at separators and where MATLAB's whitespace rule starts a new element."""
    elements: list[list[_Token]] = [[]]
    depth = 0
    for k, token in enumerate(tokens):
        if token.kind == "sep" and depth == 0:
            elements.append([])
            continue
        current = elements[-1]
        if current and depth == 0 and current[-1].ends_operand and token.space_before:
            nxt = tokens[k + 1] if k + 1 < len(tokens) else None
            sign_starts = token.text in "+-" and token.kind == "op" and nxt is not None and not nxt.space_before
            if token.starts_operand or sign_starts:
                elements.append([])
                current = elements[-1]
        if token.text == "(":
            depth += 1
        elif token.text == ")":
            depth -= 1
        current.append(token)
    return [e for e in elements if e]


class _Parser:
    def __init__(self, tokens: list[_Token]) -> None:
        self.tokens, self.k, self.depth = tokens, 0, 0

    def peek(self) -> str | None:
        return self.tokens[self.k].text if self.k < len(self.tokens) else None

    def take(self) -> _Token:
        token = self.tokens[self.k]
        self.k += 1
        return token

    def deeper(self) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ValueError(f"the expression nests more than {MAX_DEPTH} levels deep")

    def expression(self) -> float:
        value = self.term()
        while self.peek() in ("+", "-"):
            op = self.take().text
            right = self.term()
            value = value + right if op == "+" else value - right
        return value

    def term(self) -> float:
        value = self.unary()
        while self.peek() in ("*", "/"):
            op = self.take().text
            right = self.unary()
            if op == "*":
                value *= right
            elif right == 0:
                raise ValueError("a division by zero")
            else:
                value /= right
        return value

    def unary(self) -> float:
        if self.peek() in ("+", "-"):
            self.deeper()
            sign = -1.0 if self.take().text == "-" else 1.0
            value = sign * self.unary()
            self.depth -= 1
            return value
        return self.power()

    def power(self) -> float:
        base = self.atom()
        if self.peek() == "^":
            self.take()
            self.deeper()
            exponent = self.unary()
            self.depth -= 1
            try:
                base = math.pow(base, exponent)
            except (OverflowError, ValueError):
                raise ValueError("a power that is too large or not a real number") from None
        return base

    def atom(self) -> float:
        if self.k >= len(self.tokens):
            raise ValueError("the expression ends too early")
        token = self.take()
        if token.kind == "number":
            return float(token.text)
        if token.kind == "name":
            if token.text not in CONSTANTS:
                raise ValueError(f"'{token.text[:20]}' is not a number (only pi may be named)")
            return CONSTANTS[token.text]
        if token.text == "(":
            self.deeper()
            value = self.expression()
            if self.peek() != ")":
                raise ValueError("a '(' is not closed")
            self.take()
            self.depth -= 1
            return value
        raise ValueError(f"'{token.text}' where a number should be")


def parse_numbers(text: str) -> tuple[float, ...]:
    """The values of a MATLAB list's contents (without its brackets): '-pi/4 pi/4' -> (-0.785..., 0.785...)."""
    if len(text) > MAX_LENGTH:
        raise ValueError(f"the list is longer than {MAX_LENGTH:,} characters")
    tokens = _tokens(text)
    values = []
    for element in _elements(tokens):
        parser = _Parser(element)
        value = parser.expression()
        if parser.k != len(element):
            raise ValueError(f"'{element[parser.k].text}' is out of place")
        values.append(value)
    return tuple(values)
