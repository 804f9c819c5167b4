"""The one rule every verdict is read by: a 95% interval over seeds against the claim's threshold.

Fixed on 2026-12-17, before the runs that judge it (the Chapter 5 seeds 1-2, the long Chapter 4 and 6
runs). A claim's check reduces the stored runs to one or more ``Test``s: per-seed values of the quantity
the claim compares with its threshold. Each test is read the same way:

- ``mean``: the mean over seeds, with a two-sided 95% Student-t interval (ddof 1).
- ``difference``: the difference of two groups' means (``values`` minus ``baseline``), with Welch's
  interval (Welch-Satterthwaite degrees of freedom), as Colas et al. (2018) compare two learners.
- ``share``: the share of seeds meeting a per-seed condition (values 0/1), with the 95% Wilson score
  interval.
- ``exact``: a number no seed moves (an LQR gain, a fixed controller); no interval, read as it is.

A mean (or a difference) of a quantity with a range (a correlation in [-1, 1], a success rate in
[0, 1], a difference of two in [-1, 1]) carries it as ``bounds``: its interval is reported cut to the
range (added 2026-12-22: 6.11 read 0.97 [0.88, 1.06] for a correlation). The threshold must lie
strictly inside the range, so the cut never moves a verdict or the seeds to decide (an end beyond the
range is beyond the threshold either way; tests/test_rule.py).

A test ``holds`` when its whole interval is on the claimed side of the threshold, ``does not hold``
when the whole interval is on the other side, and is ``undecided`` otherwise. A test with fewer than
two seeds on a side (``exact`` aside) is ``undecided``: one run cannot tell a learner from luck. An
undecided test reports the seeds per side that would likely decide it: the smallest n for which the
interval, at the measured spread and mean, would clear the threshold. Seeds that all give the same
number (a share of systems at 1.0 on every seed) have no spread and an interval of zero width: read as
it is. A claim of several tests holds when all hold, does not hold when any does not, and is undecided
otherwise.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

CONFIDENCE = 0.95
Z = 1.959963984540054  # the normal quantile of (1 + CONFIDENCE) / 2
MAX_SEEDS = 1000  # "seeds to decide" is searched up to this
HOLDS, FAILS, UNDECIDED = "holds", "does not hold", "undecided"
KINDS = ("mean", "difference", "share", "exact")
SHARE_RANGE, SIGNED_RANGE = (0.0, 1.0), (-1.0, 1.0)  # a share (success rate); a correlation or a difference of shares
SENSES = (">=", ">", "<=", "<")


def _betacf(a: float, b: float, x: float) -> float:
    """The continued fraction of the regularised incomplete beta function (modified Lentz)."""
    tiny, qab, qap, qam = 1e-300, a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        for num in (m * (b - m) * x / ((qam + m2) * (a + m2)), -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def _betainc(a: float, b: float, x: float) -> float:
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_cdf(t: float, df: float) -> float:
    """Student-t distribution function with ``df`` (real, > 0) degrees of freedom."""
    tail = 0.5 * _betainc(df / 2.0, 0.5, df / (df + t * t))
    return 1.0 - tail if t > 0 else tail


@functools.lru_cache(maxsize=4096)
def t_quantile(p: float, df: float) -> float:
    """The Student-t quantile, by bisection on ``t_cdf`` (no SciPy: one function does not earn it), up to
    200 halvings; it stops once the midpoint is one of the ends, after which no halving changes them."""
    if not 0.0 < p < 1.0 or df <= 0:
        raise ValueError(f"t_quantile needs 0 < p < 1 and df > 0, got p={p}, df={df}")
    lo, hi = -1e3, 1e3
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        lo, hi = (mid, hi) if t_cdf(mid, df) < p else (lo, mid)
    return 0.5 * (lo + hi)


def _mean_sd(x: tuple[float, ...]) -> tuple[float, float]:
    n = len(x)
    m = math.fsum(x) / n
    return m, math.sqrt(math.fsum((v - m) ** 2 for v in x) / (n - 1)) if n > 1 else float("nan")


def _t_half(sd: float, n: int) -> float:
    return t_quantile((1 + CONFIDENCE) / 2, n - 1) * sd / math.sqrt(n)


def _welch_half(sa: float, na: int, sb: float, nb: int) -> float:
    va, vb = sa * sa / na, sb * sb / nb
    if va + vb == 0:
        return 0.0
    df = (va + vb) ** 2 / (va * va / (na - 1) + vb * vb / (nb - 1))
    return t_quantile((1 + CONFIDENCE) / 2, df) * math.sqrt(va + vb)


def wilson(k: float, n: int) -> tuple[float, float]:
    """The 95% Wilson score interval of a share k / n."""
    p, z2 = k / n, Z * Z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    lo, hi = max(0.0, centre - half), min(1.0, centre + half)
    return (0.0 if k == 0 else lo), (1.0 if k == n else hi)  # exact ends where rounding would miss them


@dataclass(frozen=True)
class Test:
    """One comparison of a claim: per-seed ``values`` (and ``baseline`` for a difference) against
    ``threshold`` in the claimed ``sense``. ``seeds``/``baseline_seeds`` name the runs; ``undecidable``
    is a reason the data carry no information (then the test is undecided whatever the numbers)."""

    name: str
    kind: str
    values: tuple[float, ...]
    threshold: float
    sense: str = ">="
    seeds: tuple[int | str, ...] = ()
    baseline: tuple[float, ...] = ()
    baseline_seeds: tuple[int | str, ...] = ()
    undecidable: str = ""
    bounds: tuple[float, float] | None = None  # the range the mean (or difference) can take

    def __post_init__(self):
        if self.kind not in KINDS or self.sense not in SENSES:
            raise ValueError(f"test {self.name!r}: kind {self.kind!r} / sense {self.sense!r} unknown")
        if (self.kind == "difference") != bool(self.baseline):
            raise ValueError(f"test {self.name!r}: a baseline belongs to a difference, and only to one")
        ranged = self.kind in ("mean", "difference")
        if self.bounds is not None and not (ranged and self.bounds[0] < self.threshold < self.bounds[1]):
            raise ValueError(
                f"test {self.name!r}: bounds {self.bounds} belong to a mean or difference with its threshold inside"
            )

    @property
    def estimate(self) -> float:
        m = math.fsum(self.values) / len(self.values)
        return m - math.fsum(self.baseline) / len(self.baseline) if self.kind == "difference" else m

    def _interval(self, n: int | None = None) -> tuple[float, float] | None:
        """The interval at the measured spread, with ``n`` seeds per side instead of the measured ones."""
        if self.kind == "exact":
            return self.estimate, self.estimate
        na = n or len(self.values)
        if self.kind == "share":
            return wilson(self.estimate * na, na)
        if na < 2 or (self.kind == "difference" and (n or len(self.baseline)) < 2):
            return None
        sa = _mean_sd(self.values)[1]
        if self.kind == "mean":
            half = _t_half(sa, na)
        else:
            sb = _mean_sd(self.baseline)[1]
            half = _welch_half(sa, na, sb, n or len(self.baseline))
        e = self.estimate
        if self.bounds:  # cut to the quantity's range: the threshold is inside it, so no verdict moves
            return max(e - half, self.bounds[0]), min(e + half, self.bounds[1])
        return e - half, e + half

    @property
    def interval(self) -> tuple[float, float] | None:
        return self._interval()

    def _read(self, iv: tuple[float, float] | None) -> str:
        if iv is None:
            return UNDECIDED
        lo, hi, t = iv[0], iv[1], self.threshold
        holds, fails = {
            ">=": (lo >= t, hi < t),
            ">": (lo > t, hi <= t),
            "<=": (hi <= t, lo > t),
            "<": (hi < t, lo >= t),
        }[self.sense]
        return HOLDS if holds else FAILS if fails else UNDECIDED

    @property
    def too_few(self) -> bool:
        """Fewer than two seeds on a side of a test that needs a spread."""
        return self.kind != "exact" and (len(self.values) < 2 or (self.kind == "difference" and len(self.baseline) < 2))

    @property
    def status(self) -> str:
        if self.undecidable or self.too_few:
            return UNDECIDED
        return self._read(self.interval)

    @property
    def seeds_to_decide(self) -> int | None:
        """For an undecided test: the seeds per side that would likely decide it at the measured mean and
        spread (None: no spread measured, the mean sits on the threshold, or more than MAX_SEEDS)."""
        if self.status != UNDECIDED or self.undecidable or self.kind == "exact":
            return None
        if self.kind != "share" and self.too_few:
            return None
        decides = lambda n: self._read(self._interval(n)) != UNDECIDED  # noqa: E731
        lo, hi = max(2, len(self.values)), MAX_SEEDS
        if not decides(hi):
            return None
        while lo < hi:  # more seeds only narrow the interval around the same mean: decided from some n on
            mid = (lo + hi) // 2
            lo, hi = (lo, mid) if decides(mid) else (mid + 1, hi)
        return lo

    def as_dict(self) -> dict:
        iv = self.interval
        out = {
            "name": self.name,
            "kind": self.kind,
            "sense": self.sense,
            "threshold": self.threshold,
            "estimate": self.estimate,
            "interval": list(iv) if iv and self.kind != "exact" else None,
            "per_seed": dict(zip(map(str, self.seeds), self.values, strict=True)) if self.seeds else list(self.values),
            "status": self.status,
            "seeds_to_decide": self.seeds_to_decide,
        }
        if self.bounds:
            out["bounds"] = list(self.bounds)
        if self.kind == "difference":
            out["baseline_per_seed"] = (
                dict(zip(map(str, self.baseline_seeds), self.baseline, strict=True))
                if self.baseline_seeds
                else list(self.baseline)
            )
        if self.undecidable:
            out["undecidable"] = self.undecidable
        return out

    def describe(self) -> str:
        """'name: 0.85 [0.70, 1.00] >= 0.5 (seeds 0.84, 0.91, 0.80): undecided, ~6 seeds would decide'."""
        iv = self.interval
        span = f" [{fmt(iv[0])}, {fmt(iv[1])}]" if iv and self.kind != "exact" else ""
        per = ", ".join(fmt(v) for v in self.values)
        if self.kind == "difference":
            per = f"{per} vs {', '.join(fmt(v) for v in self.baseline)}"
        out = f"{self.name}: {fmt(self.estimate)}{span} {self.sense} {fmt(self.threshold)} (per seed {per})"
        out += f": {self.status}"
        if self.undecidable:
            out += f" ({self.undecidable})"
        elif self.status == UNDECIDED:
            n = self.seeds_to_decide
            out += (
                " (one seed: no spread to judge by)"
                if n is None and self.too_few and self.kind != "share"
                else f" (~{n} seeds{' per side' if self.kind == 'difference' else ''} would decide)"
                if n
                else " (not decidable at this spread)"
            )
        return out


def combine(statuses: list[str]) -> str:
    """A claim of several tests: holds if all hold, does not hold if any does not, else undecided."""
    if any(s == FAILS for s in statuses):
        return FAILS
    return HOLDS if statuses and all(s == HOLDS for s in statuses) else UNDECIDED


def fmt(v: float) -> str:
    if isinstance(v, int) or (isinstance(v, float) and v.is_integer() and abs(v) >= 100):
        return str(int(v))
    if not math.isfinite(v):
        return str(v)
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.3g}" if abs(v) < 0.01 and v != 0 else f"{v:.2f}"


def mean(
    name: str,
    per_seed: dict,
    threshold: float,
    sense: str = ">=",
    undecidable: str = "",
    bounds: tuple[float, float] | None = None,
) -> Test:
    """The mean over seeds (t interval, cut to ``bounds``: the quantity's range) against ``threshold``;
    ``per_seed`` maps seed -> value."""
    seeds = tuple(per_seed)
    values = tuple(float(per_seed[s]) for s in seeds)
    return Test(name, "mean", values, threshold, sense, seeds, undecidable=undecidable, bounds=bounds)


def difference(
    name: str,
    per_seed: dict,
    baseline: dict,
    threshold: float = 0.0,
    sense: str = ">",
    bounds: tuple[float, float] | None = None,
) -> Test:
    """mean(per_seed) - mean(baseline) (Welch interval, cut to ``bounds``) against ``threshold``."""
    a, b = tuple(per_seed), tuple(baseline)
    return Test(
        name,
        "difference",
        tuple(float(per_seed[s]) for s in a),
        threshold,
        sense,
        a,
        tuple(float(baseline[s]) for s in b),
        b,
        bounds=bounds,
    )


def share(name: str, per_seed: dict[int, bool], threshold: float, sense: str = ">=") -> Test:
    """The share of seeds meeting a condition (Wilson interval) against ``threshold``."""
    seeds = tuple(per_seed)
    return Test(name, "share", tuple(float(bool(per_seed[s])) for s in seeds), threshold, sense, seeds)


def exact(name: str, value: float, threshold: float, sense: str = ">=") -> Test:
    """A number no seed moves (a model-based controller), read as it is."""
    return Test(name, "exact", (float(value),), threshold, sense)
