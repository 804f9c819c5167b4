"""Text -> STL formula tree, by a small recursive-descent parser (no eval).

Grammar (loosest first)::

    formula   := conj ('|' conj)*
    conj      := unary ('&' unary)*
    unary     := '!' unary | ('G' | 'F') '[' INT ',' INT ']' unary | '(' formula ')' | compare
    compare   := affine OP affine (OP affine)?       OP in <= < >= >   (a chain is a conjunction)
    affine    := ['-'] term (('+' | '-') ['-'] term)*
    term      := NUMBER ['*' NAME] | NAME | NUMBER NAME
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .formula import OPS, And, Formula, Not, Or, Predicate, Temporal

_TOKEN = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<num>(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?)
  | (?P<op><=|>=|<|>)
  | (?P<name>[A-Za-z_][A-Za-z_0-9]*)
  | (?P<punct>[!&|()\[\],+\-*])
""",
    re.VERBOSE,
)


class STLSyntaxError(ValueError):
    """A malformed formula: says what was expected and points at the column (1-based)."""

    def __init__(self, message: str, text: str, column: int):
        self.message, self.text, self.column = message, text, column
        super().__init__(f"{message} at column {column}\n  {text}\n  {' ' * (column - 1)}^")


@dataclass
class _Tok:
    kind: str
    value: str
    col: int  # 1-based


def _tokens(text: str) -> list[_Tok]:
    out, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise STLSyntaxError(f"unexpected character {text[pos]!r}", text, pos + 1)
        kind = m.lastgroup
        if kind != "ws":
            out.append(_Tok(kind, m.group(), pos + 1))
        pos = m.end()
    out.append(_Tok("end", "", len(text) + 1))
    return out


class _Parser:
    def __init__(self, text: str, signals: tuple[str, ...]):
        self.text, self.signals = text, signals
        self.toks, self.i = _tokens(text), 0

    # -- helpers ----------------------------------------------------------------------------
    @property
    def tok(self) -> _Tok:
        return self.toks[self.i]

    def fail(self, message: str, tok: _Tok | None = None):
        tok = tok or self.tok
        found = "the end of the formula" if tok.kind == "end" else repr(tok.value)
        raise STLSyntaxError(f"{message}, found {found}", self.text, tok.col)

    def accept(self, value: str) -> bool:
        if self.tok.value == value and self.tok.kind in ("punct", "op"):
            self.i += 1
            return True
        return False

    def expect(self, value: str, what: str):
        if not self.accept(value):
            self.fail(f"expected {what}")

    # -- grammar ----------------------------------------------------------------------------
    def parse(self) -> Formula:
        node = self.formula()
        if self.tok.kind != "end":
            self.fail("expected '&', '|' or the end of the formula")
        return node

    def formula(self) -> Formula:
        node = self.conj()
        while self.accept("|"):
            node = Or(node, self.conj())
        return node

    def conj(self) -> Formula:
        node = self.unary()
        while self.accept("&"):
            node = And(node, self.unary())
        return node

    def unary(self) -> Formula:
        tok = self.tok
        if self.accept("!"):
            return Not(self.unary())
        if tok.kind == "name" and tok.value in ("G", "F") and self.toks[self.i + 1].value == "[":
            self.i += 2
            a = self.bound("the interval's start")
            self.expect(",", "',' between the interval's bounds")
            b = self.bound("the interval's end")
            close = self.tok
            self.expect("]", "']' closing the interval")
            if a > b:
                raise STLSyntaxError(
                    f"reversed interval [{a},{b}]: the start must not exceed the end", self.text, close.col
                )
            return Temporal(tok.value, a, b, self.unary())
        if tok.value == "(" and self._paren_is_formula():
            self.i += 1
            node = self.formula()
            self.expect(")", "')'")
            return node
        return self.compare()

    def _paren_is_formula(self) -> bool:
        """'(' opens a sub-formula unless it is part of an arithmetic term like '(x) <= 1'."""
        depth, j = 0, self.i
        while j < len(self.toks):
            t = self.toks[j]
            if t.value == "(":
                depth += 1
            elif t.value == ")":
                depth -= 1
                if depth == 0:
                    return not (self.toks[j + 1].kind == "op")
            elif depth == 1 and (
                t.kind == "op"
                or t.value in ("&", "|", "!")
                or (t.value in ("G", "F") and self.toks[j + 1].value == "[")
            ):
                return True
            j += 1
        return True

    def bound(self, what: str) -> int:
        tok = self.tok
        negative = self.accept("-")
        tok = self.tok
        if tok.kind != "num" or not re.fullmatch(r"\d+", tok.value):
            self.fail(f"expected a non-negative integer for {what}")
        if negative:
            raise STLSyntaxError(f"negative bound -{tok.value}: time bounds must be >= 0", self.text, tok.col)
        self.i += 1
        return int(tok.value)

    def compare(self) -> Formula:
        start = self.tok
        left = self.affine()
        op_tok = self.tok
        if op_tok.kind != "op":
            self.fail("expected a comparison (<=, <, >=, >)")
        self.i += 1
        mid = self.affine()
        preds = [self.predicate(left, op_tok.value, mid, start)]
        if self.tok.kind == "op":
            op2 = self.tok
            if (op2.value in ("<=", "<")) != (op_tok.value in ("<=", "<")):
                self.fail("a chained comparison must go one way, like 'a <= x <= b'", op2)
            self.i += 1
            right = self.affine()
            preds.append(self.predicate(mid, op2.value, right, op2))
        return preds[0] if len(preds) == 1 else And(preds[0], preds[1])

    def affine(self) -> tuple[list[float], float]:
        coef, const = [0.0] * len(self.signals), 0.0
        sign = 1.0
        while True:
            if self.accept("-"):  # a term may carry its own sign: 'x + -2*y'
                sign = -sign
            c, idx = self.term()
            if idx is None:
                const += sign * c
            else:
                coef[idx] += sign * c
            if self.accept("+"):
                sign = 1.0
            elif self.accept("-"):
                sign = -1.0
            else:
                return coef, const

    def term(self) -> tuple[float, int | None]:
        tok = self.tok
        if tok.kind == "num":
            self.i += 1
            value = float(tok.value)
            if self.accept("*") or self.tok.kind == "name":
                return value, self.signal()
            return value, None
        if tok.kind == "name":
            return 1.0, self.signal()
        if tok.value == "(":
            self.i += 1
            coef, const = self.affine()
            self.expect(")", "')'")
            if any(coef) and const:
                self.fail("a parenthesised term must be a single number or signal", tok)
            if any(coef):
                idx = [i for i, c in enumerate(coef) if c]
                if len(idx) != 1:
                    self.fail("a parenthesised term must be a single number or signal", tok)
                return coef[idx[0]], idx[0]
            return const, None
        self.fail("expected a number or a signal name")

    def signal(self) -> int:
        tok = self.tok
        if tok.kind != "name":
            self.fail("expected a signal name after '*'")
        if tok.value not in self.signals:
            raise STLSyntaxError(
                f"unknown signal {tok.value!r}; the signals are {', '.join(self.signals)}", self.text, tok.col
            )
        self.i += 1
        return self.signals.index(tok.value)

    def predicate(self, left, op: str, right, at: _Tok) -> Predicate:
        coef = [a - b for a, b in zip(left[0], right[0])]
        const = left[1] - right[1]
        if not any(coef):
            raise STLSyntaxError("this comparison has no signal in it", self.text, at.col)
        return make_predicate(coef, const, op, self.signals)


_FLIP = {"<=": ">=", "<": ">", ">=": "<=", ">": "<"}


def make_predicate(coef, const: float, op: str, signals: tuple[str, ...]) -> Predicate:
    """coef . x + const OP 0, normalised so the first non-zero coefficient is positive."""
    assert op in OPS
    first = next(c for c in coef if c != 0)
    if first < 0:
        coef, const, op = [-c for c in coef], -const, _FLIP[op]
    return Predicate(tuple(float(c) + 0.0 for c in coef), float(const) + 0.0, op, tuple(signals))


def parse(text: str, signals=("x", "y", "theta")) -> Formula:
    """Parse an STL formula over the named signals; raises STLSyntaxError with the column."""
    signals = tuple(signals)
    if not text.strip():
        raise STLSyntaxError("empty formula", text, 1)
    return _Parser(text, signals).parse()
