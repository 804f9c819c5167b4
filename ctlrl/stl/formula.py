"""STL formula trees (syntax (5.1)), their horizon (5.4), text form, and semantics (5.2)/(5.3).

A formula is an immutable tree over named signals. ``robustness`` and ``satisfied`` accept a
trajectory of shape (T, n) or a batch (B, T, n) and are vectorised over time and batch.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from . import evaluate


class STLError(ValueError):
    """A formula that cannot be evaluated as asked (e.g. a trajectory shorter than its horizon)."""


class Formula(ABC):
    signals: tuple[str, ...]

    # -- structure ------------------------------------------------------------------------
    @property
    @abstractmethod
    def horizon(self) -> int:
        """hrz(phi) of (5.4): the number of steps after t the formula looks at."""

    def children(self) -> tuple[Formula, ...]:
        return ()

    def predicates(self) -> list[Predicate]:
        """The distinct predicates of the tree, in first-seen order."""
        seen: list[Predicate] = []
        stack = [self]
        while stack:
            node = stack.pop()
            if isinstance(node, Predicate):
                if node not in seen:
                    seen.append(node)
            stack.extend(reversed(node.children()))
        return seen

    @property
    def is_temporal(self) -> bool:
        return any(isinstance(n, Temporal) for n in self.walk())

    @abstractmethod
    def evaluate_range(self, margins: np.ndarray, index: dict, start: int, length: int, boolean: bool) -> np.ndarray:
        """Robustness (5.3) or satisfaction (5.2) at times start .. start+length-1: [..., length].

        ``margins`` [..., T, P] holds coef . x + const of each predicate; ``index`` maps each
        predicate of the tree to its column.
        """

    def walk(self):
        yield self
        for c in self.children():
            yield from c.walk()

    # -- semantics ------------------------------------------------------------------------
    def _prepare(self, traj, t: int) -> tuple[np.ndarray, dict]:
        traj = np.asarray(traj, dtype=float)
        if traj.ndim not in (2, 3) or traj.shape[-1] != len(self.signals):
            raise STLError(
                f"expected a trajectory of shape (T, {len(self.signals)}) or (B, T, {len(self.signals)}) "
                f"for signals {self.signals}, got {traj.shape}"
            )
        if t < 0:
            raise STLError(f"t must be >= 0, got {t}")
        need = t + self.horizon + 1
        if traj.shape[-2] < need:
            raise STLError(
                f"the trajectory has {traj.shape[-2]} steps but evaluating at t = {t} needs "
                f"t + horizon + 1 = {need} (horizon {self.horizon})"
            )
        preds = self.predicates()
        return evaluate.predicate_margins(traj, preds), {p: i for i, p in enumerate(preds)}

    def robustness(self, traj, t: int = 0):
        """rho(x_{t:T}, phi) of (5.3): a float, or an array [B] for a batch."""
        margins, index = self._prepare(traj, t)
        out = self.evaluate_range(margins, index, t, 1, False)[..., 0]
        return float(out) if out.ndim == 0 else out

    def satisfied(self, traj, t: int = 0):
        """x_{t:T} |= phi by the Boolean semantics (5.2): a bool, or an array [B]."""
        margins, index = self._prepare(traj, t)
        out = self.evaluate_range(margins, index, t, 1, True)[..., 0]
        return bool(out) if out.ndim == 0 else out

    def robustness_signal(self, traj) -> np.ndarray:
        """rho(x_{t:T}, phi) for every t at which it is defined: [..., T - horizon]."""
        margins, index = self._prepare(traj, 0)
        return self.evaluate_range(margins, index, 0, margins.shape[-2] - self.horizon, False)

    # -- operators for building formulas in Python ----------------------------------------
    def __and__(self, other: Formula) -> Formula:
        return And(self, other)

    def __or__(self, other: Formula) -> Formula:
        return Or(self, other)

    def __invert__(self) -> Formula:
        return Not(self)


OPS = ("<=", "<", ">=", ">")
_COMPARE = {"<=": np.less_equal, "<": np.less, ">=": np.greater_equal, ">": np.greater}


@dataclass(frozen=True, eq=True)
class Predicate(Formula):
    """coef . x + const  OP  0, kept with its first non-zero coefficient positive.

    Robustness (5.3): for h(x) <= y it is y - h(x); so -(coef.x + const) for '<=' and '<',
    +(coef.x + const) for '>=' and '>'. The strict forms differ only in the Boolean semantics.
    """

    coef: tuple[float, ...]
    const: float
    op: str
    signals: tuple[str, ...]

    @property
    def horizon(self) -> int:
        return 0

    @property
    def upper(self) -> bool:
        return self.op in ("<=", "<")

    def evaluate_range(self, margins, index, start, length, boolean):
        m = margins[..., start : start + length, index[self]]
        if boolean:
            return _COMPARE[self.op](m, 0.0)
        return -m if self.upper else m

    def __str__(self) -> str:
        terms = []
        for c, name in zip(self.coef, self.signals):
            if c == 0:
                continue
            mag = abs(c)
            body = name if mag == 1 else f"{_num(mag)}*{name}"
            terms.append(("-" if c < 0 else "+", body))
        text = ("-" if terms[0][0] == "-" else "") + terms[0][1]
        text += "".join(f" {s} {b}" for s, b in terms[1:])
        return f"{text} {self.op} {_num(-self.const + 0.0)}"


class _OneChild:
    """Signals and children of an operator over one sub-formula (Not, G, F)."""

    child: Formula

    @property
    def signals(self):
        return self.child.signals

    def children(self):
        return (self.child,)


@dataclass(frozen=True, eq=True)
class Not(_OneChild, Formula):
    child: Formula

    @property
    def horizon(self) -> int:
        return self.child.horizon

    def evaluate_range(self, margins, index, start, length, boolean):
        inner = self.child.evaluate_range(margins, index, start, length, boolean)
        return ~inner if boolean else -inner

    def __str__(self) -> str:
        return f"!{_wrap(self.child)}"


@dataclass(frozen=True, eq=True)
class _Binary(Formula):
    """A conjunction (min of the robustness, 'and' of the truth) or disjunction (max, 'or') of two formulas."""

    left: Formula
    right: Formula
    _combine = staticmethod(np.minimum)
    _symbol = "&"

    @property
    def signals(self):
        return self.left.signals

    @property
    def horizon(self) -> int:
        return max(self.left.horizon, self.right.horizon)

    def children(self):
        return (self.left, self.right)

    def evaluate_range(self, margins, index, start, length, boolean):
        return self._combine(
            self.left.evaluate_range(margins, index, start, length, boolean),
            self.right.evaluate_range(margins, index, start, length, boolean),
        )

    def __str__(self) -> str:
        return f"{_wrap(self.left, type(self))} {self._symbol} {_wrap(self.right)}"


@dataclass(frozen=True, eq=True)
class And(_Binary):
    pass


@dataclass(frozen=True, eq=True)
class Or(_Binary):
    _combine = staticmethod(np.maximum)
    _symbol = "|"


@dataclass(frozen=True, eq=True)
class Temporal(_OneChild, Formula):
    """G[a,b] child (op 'G', min over the window) or F[a,b] child (op 'F', max)."""

    op: str
    a: int
    b: int
    child: Formula

    @property
    def horizon(self) -> int:
        return self.b + self.child.horizon

    def evaluate_range(self, margins, index, start, length, boolean):
        width = self.b - self.a + 1
        inner = self.child.evaluate_range(margins, index, start + self.a, length + width - 1, boolean)
        return evaluate.sliding(inner, width, take_min=self.op == "G")

    def __str__(self) -> str:
        return f"{self.op}[{self.a},{self.b}] {_wrap(self.child)}"


def G(a: int, b: int, child: Formula) -> Temporal:
    return Temporal("G", a, b, child)


def F(a: int, b: int, child: Formula) -> Temporal:
    return Temporal("F", a, b, child)


def _num(v: float) -> str:
    return repr(float(v))


def _wrap(node: Formula, same: type | None = None) -> str:
    """Parenthesise a child unless it binds tighter (or is the same associative operator on the left)."""
    if isinstance(node, (Not, Temporal)) or (same is not None and isinstance(node, same)):
        return str(node)
    return f"({node})"


def axis_box(body: Formula) -> dict[str, tuple[float, float]] | None:
    """The region of a conjunction of one-signal predicates (e.g. 3.75 <= x <= 5 & 1.25 <= y <= 2.5)
    as {signal: (low, high)}, unbounded sides infinite; None when the body is not such a box."""
    if not all(isinstance(n, (And, Predicate)) for n in body.walk()):
        return None
    box: dict[str, list[float]] = {}
    for p in body.predicates():
        used = [i for i, c in enumerate(p.coef) if c != 0]
        if len(used) != 1:
            return None
        i = used[0]
        bound = -p.const / p.coef[i]  # coef > 0 (Predicate keeps its first coefficient positive)
        lo, hi = box.setdefault(p.signals[i], [-np.inf, np.inf])
        box[p.signals[i]] = [lo, min(hi, bound)] if p.upper else [max(lo, bound), hi]
    return {k: (lo, hi) for k, (lo, hi) in box.items()}
