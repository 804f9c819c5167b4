"""Each claim as a check over stored numbers: holds, does not hold, or no data.

A claim names its figure and the experiments it reads; its check returns whether it holds
and the measured numbers, computed from a ``Results`` view (database or reference file).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .figures import MissingRuns, require
from .results import Results, by_variant
from .systems.xi_pendulum import GOOD_SCORE

HOLDS, FAILS, NO_DATA = "holds", "does not hold", "no data"


@dataclass(frozen=True)
class Claim:
    id: str
    figure: str
    text: str
    source: str  # where the claim comes from: a dissertation section, or 'beyond the dissertation'
    check: Callable[[Results, str], tuple[bool, str]]


@dataclass(frozen=True)
class Verdict:
    claim: Claim
    status: str
    measured: str


CLAIMS: list[Claim] = []


def claim(id: str, figure: str, text: str, source: str):
    def register(fn):
        CLAIMS.append(Claim(id, figure, text, source, fn))
        return fn
    return register


def evaluate(results: Results, profile: str) -> list[Verdict]:
    out = []
    for c in CLAIMS:
        try:
            ok, measured = c.check(results, profile)
        except MissingRuns as err:
            out.append(Verdict(c, NO_DATA, f"run: {'; '.join('ctlrl run ' + e for e in err.experiments)}"))
            continue
        out.append(Verdict(c, HOLDS if ok else FAILS, measured))
    return out


# -- the classical baseline (beyond the dissertation) ------------------------------------------------
def _lqr(results, profile):
    runs = by_variant(require(results, "chapter3-lqr", profile))
    missing = {"nominal", "matched"} - set(runs)
    if missing:
        raise MissingRuns(["chapter3-lqr"], profile, results.source)
    return runs["nominal"][0], runs["matched"][0]


@claim("lqr-identification-error", "lqr",
       "Identification error degrades a model-based design: an LQR designed on one nominal model does "
       "well (G > -2000) on fewer Xi_plot systems than an LQR matched to each system",
       "Sec. 3.1 premise, tested on the classical baseline")
def _lqr_identification_error(results, profile):
    nominal, matched = _lqr(results, profile)
    a, b = nominal.summary["good_fraction"], matched.summary["good_fraction"]
    return a < b, f"good fraction: nominal {a:.3f}, matched {b:.3f} (of {int(matched.summary['points'])} systems)"


@claim("lqr-not-everywhere", "lqr",
       "No saturated linear controller does well on all of Xi_plot from (pi, 0): even the matched LQR "
       "fails, and only where xi2 < 10, which is what the learned controllers of Chapter 3 must do better",
       "beyond the dissertation")
def _lqr_not_everywhere(results, profile):
    _, matched = _lqr(results, profile)
    s, xi1, xi2 = matched.evaluation("score"), matched.axis("xi1"), matched.axis("xi2")
    bad = s <= GOOD_SCORE
    if not bad.any():
        return False, f"matched LQR does well on all {len(s)} systems (worst G {s.min():.0f})"
    return bool(xi2[bad].max() < 10.0), (f"matched LQR fails on {bad.sum()} of {len(s)} systems, all with xi2 <= {xi2[bad].max():g}; "
                  f"worst G {s.min():.0f} at xi = ({xi1[np.argmin(s)]:g}, {xi2[np.argmin(s)]:g})")
