"""C constant expressions: :func:`evaluate_tokens` evaluates numbers, names, casts, unary
and binary operators over a token list, bounded in depth and magnitude, and raises only
:class:`EvalError` or :class:`Unknown`, never a Python error. Knows no GL name itself.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence

from ..errors import clip
from .c_tokens import Token

MAX_DEPTH = 32
"""Nested parentheses, signs and casts one expression may hold."""
MAX_INT = 2**64
"""The largest integer magnitude an expression may reach (GL's values are 32-bit)."""


class Unknown(Exception):
    """An identifier with no value: a variable, named in the error."""

    def __init__(self, name: str, token: Token | None = None) -> None:
        super().__init__(name)
        self.name, self.token = name, token


_BINARY = {"||": 1, "&&": 2, "|": 3, "^": 4, "&": 5, "==": 6, "!=": 6, "<": 7, ">": 7,
           "<=": 7, ">=": 7, "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10}
_INTEGER_TYPES = frozenset({"GLenum", "GLint", "GLuint", "GLboolean", "GLsizei", "GLshort",
                            "GLushort", "GLbyte", "GLubyte", "GLbitfield", "int", "unsigned",
                            "signed", "long", "short", "char", "bool", "size_t"})
_FLOAT_TYPES = frozenset({"GLfloat", "GLdouble", "GLclampf", "GLclampd", "float", "double"})
TYPE_WORDS = _INTEGER_TYPES | _FLOAT_TYPES | {"const", "volatile", "static"}
_INT_LITERAL = re.compile(r"(0[xX][0-9A-Fa-f]+|0[0-7]*|[1-9][0-9]*)(?:[uU](?:ll|LL|[lL])?|"
                          r"(?:ll|LL|[lL])[uU]?)?")
_FLOAT_LITERAL = re.compile(r"((?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|"
                            r"[0-9]+[eE][-+]?[0-9]+)[fFlL]?")


def _literal(token: Token) -> int | float:
    text = token.text
    if _INT_LITERAL.fullmatch(text):
        digits = _INT_LITERAL.fullmatch(text).group(1)  # type: ignore[union-attr]
        if len(digits) > 24:
            raise EvalError(token, f"the integer {clip(text, 40)} is beyond ±2**64")
        if digits[:2] in ("0x", "0X"):
            value = int(digits, 16)
        else:
            value = int(digits, 8) if digits.startswith("0") else int(digits)
        return _checked(value, token)
    if _FLOAT_LITERAL.fullmatch(text):
        return _checked(float(_FLOAT_LITERAL.fullmatch(text).group(1)), token)  # type: ignore
    raise EvalError(token, f"{clip(text, 40)!r} is not a C number (write 1.0f, 0.5f or 1)")


class EvalError(Exception):
    """What C rejects or what overflows (``syntax``: not an expression at all)."""

    def __init__(self, token: Token | None, message: str, syntax: bool = False) -> None:
        super().__init__(message)
        self.token, self.message, self.syntax = token, message, syntax


def _checked(value: int | float, token: Token | None) -> int | float:
    if isinstance(value, int):
        if abs(value) > MAX_INT:
            raise EvalError(token, "an integer beyond ±2**64")
    elif math.isnan(value):
        raise EvalError(token, "a result that is not a number (NaN)")
    elif math.isinf(value):
        raise EvalError(token, "a number too large for a float (infinite)")
    return value


def _truncate(value: int | float, token: Token | None) -> int:
    if isinstance(value, float):
        if abs(value) >= 2.0**63:
            raise EvalError(token, f"{value:g} does not fit an integer type")
        return int(value)
    return value


def _apply(op: str, a: int | float, b: int | float, token: Token) -> int | float:
    if op in ("/", "%") and b == 0:
        raise EvalError(token, "a division by zero")
    if op == "+":
        return _checked(a + b, token)
    if op == "-":
        return _checked(a - b, token)
    if op == "*":
        return _checked(a * b, token)
    if op == "/":
        if isinstance(a, int) and isinstance(b, int):  # C truncates toward zero
            q = abs(a) // abs(b)
            return q if (a < 0) == (b < 0) else -q
        return _checked(a / b, token)
    if op in ("==", "!=", "<", ">", "<=", ">="):
        return int({"==": a == b, "!=": a != b, "<": a < b, ">": a > b, "<=": a <= b,
                    ">=": a >= b}[op])
    if op == "&&":
        return int(bool(a) and bool(b))
    if op == "||":
        return int(bool(a) or bool(b))
    if not (isinstance(a, int) and isinstance(b, int)):
        raise EvalError(token, f"'{op}' needs integers")
    if op == "%":
        q = abs(a) // abs(b)
        return a - b * (q if (a < 0) == (b < 0) else -q)
    if op in ("<<", ">>"):
        if not 0 <= b < 64:
            raise EvalError(token, f"a shift by {b} (0..63 allowed)")
        return _checked(a << b if op == "<<" else a >> b, token)
    return {"&": a & b, "|": a | b, "^": a ^ b}[op]


def evaluate_tokens(tokens: Sequence[Token],
                    lookup: Callable[[str], float | None]) -> int | float:
    """A C constant expression: numbers, names (``lookup``; None: unknown → ``Unknown``),
    unary ``- + ! ~``, casts, ``* / % + - << >> < > <= >= == != & ^ | && ||`` and
    parentheses, nested at most :data:`MAX_DEPTH` deep. Raises ``EvalError`` (token,
    message) for arithmetic that C rejects or that overflows, never a Python error."""
    if len(tokens) == 1:  # the common case, a name or a number: no parser needed
        only = tokens[0]
        if only.kind == "num":
            return _literal(only)
        if only.kind == "id":
            value = lookup(only.text)
            if value is None:
                raise Unknown(only.text, only)
            return value
    pos = 0
    n = len(tokens)

    def peek() -> Token | None:
        return tokens[pos] if pos < n else None

    def error(message: str) -> EvalError:
        tok = peek() or (tokens[-1] if tokens else None)
        return EvalError(tok, message, syntax=True)

    def is_cast() -> bool:
        j = pos + 1
        if j >= n or tokens[j].text not in TYPE_WORDS:
            return False
        while j < n and (tokens[j].text in TYPE_WORDS or tokens[j].text == "*"):
            j += 1
        return j < n and tokens[j].text == ")"

    def unary(depth: int) -> int | float:
        nonlocal pos
        ops: list[tuple[str, Token]] = []
        while True:
            tok = peek()
            if tok is None:
                raise error("an expression that ends too early")
            if len(ops) + depth > MAX_DEPTH:
                raise EvalError(tok, f"more than {MAX_DEPTH} nested parentheses, signs or "
                                      "casts")
            if tok.kind == "op" and tok.text in ("-", "+", "!", "~"):
                ops.append((tok.text, tok))
                pos += 1
            elif tok.text == "(" and is_cast():
                pos += 1
                words = []
                while tokens[pos].text != ")":
                    words.append(tokens[pos].text)
                    pos += 1
                pos += 1
                cast = "*" if "*" in words else (
                    "int" if any(w in _INTEGER_TYPES for w in words) else "float")
                ops.append((cast, tok))
            else:
                break
        value = primary(depth + len(ops))
        for op, tok in reversed(ops):
            if op == "-":
                value = _checked(-value, tok)
            elif op == "!":
                value = int(not value)
            elif op == "~":
                if not isinstance(value, int):
                    raise EvalError(tok, "'~' needs an integer")
                value = ~value
            elif op == "int":
                value = _truncate(value, tok)
            elif op == "float":
                value = float(value)
        return value

    def primary(depth: int) -> int | float:
        nonlocal pos
        tok = peek()
        if tok is None:
            raise error("an expression that ends too early")
        pos += 1
        if tok.text == "(" and tok.kind == "op":
            value = binary(1, depth + 1)
            close = peek()
            if close is None or close.text != ")":
                raise EvalError(close or tok, "a '(' without its ')'", syntax=True)
            pos += 1
            return value
        if tok.kind == "num":
            return _literal(tok)
        if tok.kind == "id":
            value = lookup(tok.text)
            if value is None:
                raise Unknown(tok.text, tok)
            return value
        raise EvalError(tok, f"unexpected {clip(tok.text, 20)!r}", syntax=True)

    def binary(min_prec: int, depth: int) -> int | float:
        nonlocal pos
        left = unary(depth)
        while True:
            tok = peek()
            prec = _BINARY.get(tok.text) if tok is not None and tok.kind == "op" else None
            if prec is None or prec < min_prec:
                return left
            pos += 1
            right = binary(prec + 1, depth)
            left = _apply(tok.text, left, right, tok)  # type: ignore[union-attr]

    if not tokens:
        raise EvalError(None, "an empty expression", syntax=True)
    value = binary(1, 0)
    if pos != n:
        raise EvalError(tokens[pos], f"unexpected {clip(tokens[pos].text, 20)!r}",
                         syntax=True)
    return value


def where(token: Token | None, message: str) -> str:
    if token is None:
        return message
    return f"line {token.line}, column {token.column}: {message}"
