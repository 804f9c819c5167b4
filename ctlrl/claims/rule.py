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
two seeds on a side (``exact`` aside) is ``undecided``: one run cannot tell a learner from luck. A claim
of several tests holds when all hold, does not hold when any does not, and is undecided otherwise.

Zero spread (changed 2026-12-23, issue 43, before the runs that judge it). Seeds that all give the same
number (a share of systems at 1.0 on every seed) give a t interval of zero width, so 2 perfect seeds
held while 10 perfect seeds of a share did not, and such a test got harder to hold as seeds were added.
Now a mean or a difference whose every seed (on each side) gives the same number is read as the share
of seeds on the claimed side, with the Wilson interval, against one half (the sign test: the typical
seed is on that side): it holds from 4 agreeing seeds on (4 of 4: Wilson [0.51, 1]), and 3 agreeing
seeds are undecided. One rule for every kind: a share already reads seeds by Wilson.

"Would decide" (changed 2026-12-23, issue 43). An undecided test reports the seeds per side that would
decide it with a chance of at least ``POWER`` (80%) if the seeds were drawn at the measured mean and
spread (``decide_chance``: the normal approximation of the t or Welch statistic; the binomial for a
share; the sign reading for zero spread), and which way it leans (the side its estimate is on). The old
figure, the n at which the interval would just clear the threshold at the measured mean, decided with a
chance of only about one half.

Each test also has a two-sided p-value of "the quantity equals its threshold" by its own statistic (t,
Welch, Wilson's score; 0 for an exact test), so that a decided test has p < 0.05 exactly: the claims
table's family column (claims.family) reads these with Benjamini-Hochberg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..stats import CONFIDENCE, normal_cdf, t_cdf, t_quantile

Z = 1.959963984540054  # the normal quantile of (1 + CONFIDENCE) / 2
MAX_SEEDS = 1000  # "seeds to decide" is searched up to this
POWER = 0.8  # "would decide": the chance of deciding at the measured mean and spread
SIGN_SHARE = 0.5  # zero spread: the share of seeds on the claimed side is read against this
HOLDS, FAILS, UNDECIDED = "holds", "does not hold", "undecided"
KINDS = ("mean", "difference", "share", "exact")
SHARE_RANGE, SIGNED_RANGE = (0.0, 1.0), (-1.0, 1.0)  # a share (success rate); a correlation or a difference of shares
SENSES = (">=", ">", "<=", "<")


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


def _two_sided(z: float) -> float:
    return 2.0 * (1.0 - normal_cdf(abs(z)))


def _binomial_pmf(k: int, n: int, p: float) -> float:
    if p <= 0.0 or p >= 1.0:
        return float(k == (n if p >= 1.0 else 0))
    return math.exp(
        math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1) + k * math.log(p) + (n - k) * math.log1p(-p)
    )


def _sign_status(agree_on_side: bool, against: bool, n: int) -> str:
    """n seeds that all give one number, on the claimed side (``agree_on_side``) or the other (``against``)."""
    lo, hi = wilson(n if agree_on_side else 0, n)
    if agree_on_side and lo > SIGN_SHARE:
        return HOLDS
    if against and hi < SIGN_SHARE:
        return FAILS
    return UNDECIDED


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
    edge: str = ""  # "pass" / "fail": the threshold is an end of the quantity's range on that side (edge())

    def __post_init__(self):
        if not self.values:
            raise ValueError(f"test {self.name!r}: no per-seed values (the check found no run to read)")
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

    def reachable(self, n: int) -> tuple[str, str]:
        """The best and the worst verdict the design can give with ``n`` seeds per side: every seed on the
        claimed side by a margin (exactly at the threshold where passing sits at an end of the range: no
        spread), and every seed on the other side by a margin (or at the end, where failing sits there)."""
        if self.kind == "exact":
            return HOLDS, FAILS
        if self.kind == "share":
            return self._read(wilson(n, n)), self._read(wilson(0, n))
        if n < 2:
            return UNDECIDED, UNDECIDED
        best = _sign_status(True, False, n) if self.edge == "pass" else HOLDS
        worst = _sign_status(False, True, n) if self.edge == "fail" else FAILS
        return best, worst

    @property
    def design_min(self) -> int | None:
        """The fewest seeds per side with which both verdicts are within reach (None: beyond MAX_SEEDS)."""
        return next((n for n in range(1, MAX_SEEDS + 1) if self.reachable(n) == (HOLDS, FAILS)), None)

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
    def zero_spread(self) -> bool:
        """A mean or difference whose every seed (on each side) gives the same number: read by the sign."""
        if self.kind not in ("mean", "difference") or self.too_few:
            return False
        return max(self.values) == min(self.values) and (
            self.kind == "mean" or max(self.baseline) == min(self.baseline)
        )

    @property
    def sign_seeds(self) -> int:
        """The seeds a zero-spread test counts: the smaller side of a difference."""
        return min(len(self.values), len(self.baseline)) if self.kind == "difference" else len(self.values)

    @property
    def leaning(self) -> str:
        """The verdict the estimate points to: the side of the threshold it is on."""
        return HOLDS if self._read((self.estimate, self.estimate)) == HOLDS else FAILS

    @property
    def status(self) -> str:
        if self.undecidable or self.too_few:
            return UNDECIDED
        if self.zero_spread:
            side = self._read((self.estimate, self.estimate))
            return _sign_status(side == HOLDS, side == FAILS, self.sign_seeds)
        return self._read(self.interval)

    def decide_chance(self, n: int) -> float:
        """The chance that ``n`` seeds per side decide this test, were they drawn at the measured mean and
        spread: the normal approximation of the t (Welch) statistic, P(|Z + d| > q) with d the distance to
        the threshold in standard errors and q the t quantile at n; the binomial at the measured share; the
        sign reading (decided from 4 seeds) at zero spread."""
        e, t = self.estimate, self.threshold
        if self.kind == "exact":
            return 1.0
        if self.kind == "share":
            return math.fsum(_binomial_pmf(k, n, e) for k in range(n + 1) if self._read(wilson(k, n)) != UNDECIDED)
        if self.zero_spread:
            side = self._read((e, e))
            return float(_sign_status(side == HOLDS, side == FAILS, n) != UNDECIDED)
        sa = _mean_sd(self.values)[1]
        if self.kind == "mean":
            se, df = sa / math.sqrt(n), n - 1
        else:
            sb = _mean_sd(self.baseline)[1]
            va, vb = sa * sa / n, sb * sb / n
            se = math.sqrt(va + vb)
            df = (va + vb) ** 2 / ((va * va + vb * vb) / (n - 1)) if va + vb else n - 1
        if se == 0:
            return 1.0
        q, d = t_quantile((1 + CONFIDENCE) / 2, df), (e - t) / se
        return normal_cdf(d - q) + normal_cdf(-d - q)

    @property
    def seeds_to_decide(self) -> int | None:
        """For an undecided test: the seeds per side that decide it with a chance of at least POWER at the
        measured mean and spread (None: no spread measured, or more than MAX_SEEDS)."""
        if self.status != UNDECIDED or self.undecidable or self.kind == "exact":
            return None
        if self.kind != "share" and self.too_few:
            return None
        decides = lambda n: self.decide_chance(n) >= POWER  # noqa: E731
        lo, hi = max(2, len(self.values)), MAX_SEEDS
        if not decides(hi):
            return None
        while lo < hi:  # the chance grows with n (the share's binomial up to its saw-tooth)
            mid = (lo + hi) // 2
            lo, hi = (lo, mid) if decides(mid) else (mid + 1, hi)
        return lo

    @property
    def p_value(self) -> float | None:
        """Two-sided p of 'the quantity equals the threshold' by the test's own statistic: t (mean), Welch
        (difference), Wilson's score (share, and the sign reading of zero spread against 1/2); 0 for an
        exact test. p < 0.05 exactly when the test is decided. None where undecidable or too few seeds."""
        if self.undecidable or self.too_few:
            return None
        e, t = self.estimate, self.threshold
        if self.kind == "exact":
            return 0.0
        if self.kind == "share" or self.zero_spread:
            n = len(self.values) if self.kind == "share" else self.sign_seeds
            p0 = t if self.kind == "share" else SIGN_SHARE
            share_ = e if self.kind == "share" else float(self._read((e, e)) == HOLDS)
            if p0 <= 0.0 or p0 >= 1.0:
                return 0.0 if self.status != UNDECIDED else 1.0
            return _two_sided((share_ - p0) / math.sqrt(p0 * (1 - p0) / n))
        sa, na = _mean_sd(self.values)[1], len(self.values)
        if self.kind == "mean":
            se, df = sa / math.sqrt(na), na - 1
        else:
            sb, nb = _mean_sd(self.baseline)[1], len(self.baseline)
            va, vb = sa * sa / na, sb * sb / nb
            se = math.sqrt(va + vb)
            df = (va + vb) ** 2 / (va * va / (na - 1) + vb * vb / (nb - 1)) if va + vb else na - 1
        if se == 0:
            return 0.0 if e != t else 1.0
        stat = abs(e - t) / se
        return 2.0 * (1.0 - t_cdf(stat, df))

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
            "leaning": self.leaning if self.status == UNDECIDED and not self.too_few else None,
            "p_value": self.p_value,
        }
        if self.zero_spread:
            out["zero_spread"] = True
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

    def describe(self, registered: int | None = None) -> str:
        """'name: 0.85 [0.70, 1.00], needs >= 0.5 (per seed 0.84, 0.91, 0.80): undecided, leans holds; 6
        seeds decide with 80% chance'. ``registered``: the seed count fixed for it (claims/registered.yaml)."""
        iv = self.interval
        span = f" [{fmt(iv[0])}, {fmt(iv[1])}]" if iv and self.kind != "exact" else ""
        per = ", ".join(fmt(v) for v in self.values)
        if self.kind == "difference":
            per = f"{per} vs {', '.join(fmt(v) for v in self.baseline)}"
        out = f"{self.name}: {fmt(self.estimate)}{span}, needs {self.sense} {fmt(self.threshold)} (per seed {per})"
        if self.zero_spread:
            k = self.sign_seeds if self.leaning == HOLDS else 0
            lo, hi = wilson(k, self.sign_seeds)
            out += f" (no spread: {k} of {self.sign_seeds} seeds on the claimed side, "
            out += f"Wilson [{fmt(lo)}, {fmt(hi)}] against 1/2)"
        out += f": {self.status}"
        side = " per side" if self.kind == "difference" else ""
        if self.undecidable:
            out += f" ({self.undecidable})"
            if not self.too_few and self.kind != "exact":
                out += f", leans {self.leaning}"
        elif self.status == UNDECIDED:
            if self.too_few and self.kind != "share":
                out += " (one seed: no spread to judge by)"
            else:
                n = self.seeds_to_decide
                out += f", leans {self.leaning}; " + (
                    f"{n} seeds{side} decide with {POWER:.0%} chance" if n else f"not decidable by {MAX_SEEDS} seeds"
                )
        if registered and self.status == UNDECIDED:
            out += f"; registered: {registered} seeds{side}"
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


def edge(threshold: float, sense: str, lo: float, hi: float) -> str:
    """Where a quantity in [lo, hi] meets its threshold at an end: "pass" when passing means sitting at the
    end (>= hi, <= lo: a seed can meet it, never pass by a margin), "fail" when failing does (< hi, > lo)."""
    if (threshold, sense) in ((hi, ">="), (lo, "<=")):
        return "pass"
    if (threshold, sense) in ((hi, "<"), (lo, ">")):
        return "fail"
    return ""


def mean(
    name: str,
    per_seed: dict,
    threshold: float,
    sense: str = ">=",
    undecidable: str = "",
    bounds: tuple[float, float] | None = None,
    within: tuple[float, float] | None = None,
) -> Test:
    """The mean over seeds (t interval, cut to ``bounds``: the quantity's range) against ``threshold``;
    ``per_seed`` maps seed -> value. ``within``: the quantity's range, given whole: it becomes ``bounds``
    where the threshold is inside, ``edge`` where it is an end."""
    seeds = tuple(per_seed)
    values = tuple(float(per_seed[s]) for s in seeds)
    at = ""
    if within is not None:
        at = edge(threshold, sense, *within)
        bounds = within if within[0] < threshold < within[1] else None
    return Test(name, "mean", values, threshold, sense, seeds, undecidable=undecidable, bounds=bounds, edge=at)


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


def median_share(name: str, per_seed: dict, threshold: float, sense: str = ">=") -> Test:
    """For a quantity whose seeds split into learned and not learned (a learning outcome that either comes
    or does not: 6.10's Case 2, 6.14's DDPG), the share of seeds on the claimed side of ``threshold``
    against one half: the typical seed is there (Wilson), where a t interval would average a bimodal
    sample. Chosen per claim before its registered seeds run (issue 43)."""
    passes = Test("", "exact", (0.0,), threshold, sense)._read
    ok = {s: passes((float(v), float(v))) == HOLDS for s, v in per_seed.items()}
    return share(f"{name}: share of seeds {sense} {fmt(threshold)}", ok, SIGN_SHARE, ">")


def exact(name: str, value: float, threshold: float, sense: str = ">=") -> Test:
    """A number no seed moves (a model-based controller), read as it is."""
    return Test(name, "exact", (float(value),), threshold, sense)
