"""Each claim as a check over stored numbers: holds, does not hold, or no data.

A claim names its figure and the experiments it reads; its check returns whether it holds
and the measured numbers, computed from a ``Results`` view (database or reference file).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .figures import MissingRuns, require
from .figures.chapter5 import MDP, PRE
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


# -- Chapter 3 -------------------------------------------------------------------------------------
VIRTUAL_XI = {"v1": (0.0, 5.0), "v2": (1.0, 5.0), "v3": (0.0, 50.0), "v4": (1.0, 50.0),
              "v5": (0.4, 16.0), "v6": (0.6, 16.0), "v7": (0.4, 32.0), "v8": (0.6, 32.0)}


def _one(results, experiment, profile, variant=None):
    runs = require(results, experiment, profile)
    if variant is not None:
        runs = by_variant(runs).get(variant)
        if not runs:
            raise MissingRuns([experiment], profile, results.source)
    return runs[0]


def _good(run, metric="score", where=None) -> tuple[float, int]:
    s = run.evaluation(metric)
    mask = np.ones(len(s), bool) if where is None else where(run.axis("xi1"), run.axis("xi2"))
    return float(np.mean(s[mask] > GOOD_SCORE)) if mask.any() else float("nan"), int(mask.sum())


@claim("3.3-actions-near-zero", "3.3", "All 8 pre-trained policies give actions near 0 at the target x* = 0 "
       "(|mu_j*(0)| < 0.1)", "Sec. 3.3")
def _c33(results, profile):
    run = _one(results, "chapter3-policy-maps", profile)
    mu0 = {k.split("/")[0]: v for k, v in run.summary.items() if k.endswith("mu_at_origin")}
    worst = max(mu0, key=lambda k: abs(mu0[k]))
    return all(abs(v) < 0.1 for v in mu0.values()), f"max |mu_j*(0)| = {abs(mu0[worst]):.3f} ({worst})"


@claim("3.4-near-own-system", "3.4", "Each pre-trained policy mu_j* does well (G > -2000) on the grid system "
       "nearest its own xi(j), and not everywhere", "Sec. 3.3, Fig. 3.4")
def _c34a(results, profile):
    run = _one(results, "chapter3-grid", profile)
    xi1, xi2, parts, ok = run.axis("xi1"), run.axis("xi2"), [], True
    for name, (a, b) in VIRTUAL_XI.items():
        s = run.evaluation(f"score_{name}")
        near = np.argmin((xi1 - a) ** 2 + ((xi2 - b) / 45) ** 2)
        frac = float(np.mean(s > GOOD_SCORE))
        ok &= bool(s[near] > GOOD_SCORE and frac < 1.0)
        parts.append(f"{name}: G near = {s[near]:.0f}, good on {frac:.2f}")
    return ok, "; ".join(parts)


@claim("3.4-large-xi2", "3.4", "mu_3* .. mu_8* do well where xi2 > 35 (at least 90% of those systems)",
       "Sec. 3.3.1, Fig. 3.4")
def _c34b(results, profile):
    run = _one(results, "chapter3-grid", profile)
    fr = {n: _good(run, f"score_{n}", lambda a, b: b > 35)[0] for n in ("v3", "v4", "v5", "v6", "v7", "v8")}
    return all(v >= 0.9 for v in fr.values()), ", ".join(f"{n} {v:.2f}" for n, v in fr.items())


@claim("3.6-cases-1-5-everywhere", "3.6", "Cases 1 and 5 do well on every system of Xi_plot", "Sec. 3.3.1, Fig. 3.6")
def _c36a(results, profile):
    f1, n = _good(_one(results, "chapter3-case1", profile))
    f5, _ = _good(_one(results, "chapter3-case5", profile))
    return f1 == 1.0 and f5 == 1.0, f"good fraction: case 1 {f1:.3f}, case 5 {f5:.3f} (of {n})"


@claim("3.6-case2-small-xi2", "3.6", "Case 2 ({Q5..Q8}) fails where xi2 < 10 (at most 20% good there) and does "
       "well elsewhere (at least 90%)", "Sec. 3.3.1, Fig. 3.6")
def _c36b(results, profile):
    run = _one(results, "chapter3-case2", profile)
    lo, n_lo = _good(run, where=lambda a, b: b < 10)
    hi, n_hi = _good(run, where=lambda a, b: b >= 10)
    return lo <= 0.2 and hi >= 0.9, f"good where xi2 < 10: {lo:.2f} (of {n_lo}); elsewhere {hi:.2f} (of {n_hi})"


@claim("3.6-cases-3-4-fail-somewhere", "3.6", "Cases 3 and 4 fail on some systems (good fraction < 1)",
       "Sec. 3.3.1, Fig. 3.6")
def _c36c(results, profile):
    f3, _ = _good(_one(results, "chapter3-case3", profile))
    f4, _ = _good(_one(results, "chapter3-case4", profile))
    return f3 < 1.0 and f4 < 1.0, f"good fraction: case 3 {f3:.3f}, case 4 {f4:.3f}"


@claim("3.7-case1-stabilises", "3.7", "Case 1 stabilises xi = (0.95, 5.5) at x* (||x_1000|| < 0.05)", "Fig. 3.7")
def _c37(results, profile):
    run = _one(results, "chapter3-response", profile, "case1")
    k, norm = run.curve("norm")
    return bool(norm[-1] < 0.05), f"||x|| at k = {k[-1]}: {norm[-1]:.4f}"


@claim("3.8-case2-does-not", "3.8", "Case 2 does not stabilise xi = (0.95, 5.5) (||x_1000|| >= 0.05)", "Fig. 3.8")
def _c38(results, profile):
    run = _one(results, "chapter3-response", profile, "case2")
    k, norm = run.curve("norm")
    return bool(norm[-1] >= 0.05), f"||x|| at k = {k[-1]}: {norm[-1]:.4f}"


@claim("3.9-q12-fails-large-xi2", "3.9", "{Q1, Q2} fails where xi2 > 35 (at most 20% good there)", "Fig. 3.9a")
def _c39a(results, profile):
    f, n = _good(_one(results, "chapter3-set-q12", profile), where=lambda a, b: b > 35)
    return f <= 0.2, f"good where xi2 > 35: {f:.2f} (of {n})"


@claim("3.9-q124-everywhere", "3.9", "{Q1, Q2, Q4} does well on every system of Xi_plot", "Fig. 3.9b")
def _c39b(results, profile):
    f, n = _good(_one(results, "chapter3-set-q124", profile))
    return f == 1.0, f"good fraction {f:.3f} (of {n})"


@claim("3.9-all8-except-one", "3.9", "All 8 basis functions do well everywhere except at (0.95, 5.5)", "Fig. 3.9c")
def _c39c(results, profile):
    run = _one(results, "chapter3-set-all8", profile)
    s, xi1, xi2 = run.evaluation("score"), run.axis("xi1"), run.axis("xi2")
    bad = s <= GOOD_SCORE
    at = np.isclose(xi1, 0.95) & np.isclose(xi2, 5.5)
    where = ", ".join(f"({a:g}, {b:g})" for a, b in zip(xi1[bad], xi2[bad])) or "none"
    return bool(bad[at].all() and not bad[~at].any()) if at.any() else False, f"fails at: {where[:200]}"


@claim("3.10-adapts-rising", "3.10", "With xi2 rising 5 -> 50, stage 2 ends stabilised (||x_1000|| < 0.05)",
       "Sec. 3.3.2, Fig. 3.10")
def _c310(results, profile):
    k, norm = _one(results, "chapter3-varying", profile, "rising").curve("norm")
    return bool(norm[-1] < 0.05), f"||x_1000|| = {norm[-1]:.4f}; max after k = 200: {norm[k >= 200].max():.3f}"


@claim("3.11-leaves-and-returns", "3.11", "With xi2 falling 50 -> 5, ||x|| exceeds 0.05 between k = 200 and 700, "
       "then returns below it", "Sec. 3.3.2, Fig. 3.11")
def _c311(results, profile):
    k, norm = _one(results, "chapter3-varying", profile, "falling").curve("norm")
    mid = norm[(k >= 200) & (k <= 700)]
    return bool(mid.max() >= 0.05 and norm[-1] < 0.05), f"max ||x|| in [200, 700]: {mid.max():.3f}; ||x_1000|| = {norm[-1]:.4f}"


@claim("3.12-plain-naf-fails", "3.12", "Plain NAF without pre-training does not stabilise (0.95, 5.5) within 1000 "
       "steps (||x_1000|| >= 0.05)", "Sec. 3.3.3, Fig. 3.12")
def _c312(results, profile):
    k, norm = _one(results, "chapter3-plain-naf", profile, "scratch").curve("norm")
    return bool(norm[-1] >= 0.05), f"||x_1000|| = {norm[-1]:.3f}"


@claim("3.13-3.14-plain-naf-does-not-adapt", "3.13", "Plain NAF started from theta_Q2 (xi2 rising) and from theta_Q4 "
       "(xi2 falling) does not adapt: not stabilised at k = 1000", "Sec. 3.3.3, Figs 3.13/3.14")
def _c313(results, profile):
    ends = {v: _one(results, "chapter3-plain-naf", profile, v).curve("norm")[1][-1] for v in ("rising", "falling")}
    return all(e >= 0.05 for e in ends.values()), ", ".join(f"{v}: ||x_1000|| = {e:.3f}" for v, e in ends.items())


# -- Chapter 5 -------------------------------------------------------------------------------------
def _final(runs, metric: str, last: int = 5) -> tuple[float, float]:
    """Mean and std over seeds of a metric averaged over its last ``last`` evaluations."""
    vals = [float(np.mean(r.curve(metric)[1][-last:])) for r in runs]
    return float(np.mean(vals)), float(np.std(vals))


def _seeds(*groups) -> str:
    """'1 seed each', '3 seeds each', or '3 and 2 seeds' for the runs of the variants compared."""
    n = [len(g) for g in groups]
    if len(set(n)) == 1:
        return f"{n[0]} seed{'s' if n[0] != 1 else ''} each"
    return " and ".join(map(str, n)) + " seeds"


def _variants(results, experiment, profile, *names):
    runs = by_variant(require(results, experiment, profile))
    if any(n not in runs for n in names):
        raise MissingRuns([experiment], profile, results.source)
    return [runs[n] for n in names]


def _per_algorithm(results, profile, experiments: dict[str, str], *variants):
    """(label, runs of each variant) for each of ``experiments`` (name -> label) that has runs."""
    out = [(label, _variants(results, e, profile, *variants)) for e, label in experiments.items()
           if results.runs(e, profile)]
    if not out:
        raise MissingRuns(list(experiments), profile, results.source)
    return out


def _absent(results, profile, experiments: dict[str, str]) -> str:
    """'; SAC: no runs at paper' for each of ``experiments`` without runs, so a claim about both
    algorithms that was measured on one says so."""
    return "".join(f"; {label}: no runs at {profile}" for e, label in experiments.items()
                   if not results.runs(e, profile))


@claim("5.13-taud-above-tau", "5.13", "With past actions in the state (tau-d-MDP) the success rate is much higher "
       "than without (tau-MDP), at least 0.2, for TD3 and for SAC (authors' stored runs: 0.80 +- 0.27 vs "
       "0.055 +- 0.07)", "Sec. 5.5.1, Figs 5.12/5.13")
def _c513(results, profile):
    parts, ok = [], True
    for label, (tau, taud) in _per_algorithm(results, profile, MDP, "tau-mdp", "taud-mdp"):
        (a, sa), (b, sb) = _final(tau, "success_rate"), _final(taud, "success_rate")
        ok &= b >= a + 0.2
        parts.append(f"{label}: tau-d {b:.2f} +- {sb:.2f} vs tau {a:.2f} +- {sa:.2f} "
                     f"({_seeds(taud, tau)})")
    return ok, "; ".join(parts) + " (success: mean +- std over seeds of the mean of the last 5 evaluations)" + \
        _absent(results, profile, MDP)


@claim("5.13-tau-flat", "5.13", "Without past actions the success rate stays flat (never above 0.4)",
       "Sec. 5.5.1, Fig. 5.13")
def _c513b(results, profile):
    peaks = {label: max(float(r.curve("success_rate")[1].max()) for r in tau)
             for label, (tau,) in _per_algorithm(results, profile, MDP, "tau-mdp")}
    return max(peaks.values()) <= 0.4, "highest tau-MDP success of any seed and evaluation: " + \
        ", ".join(f"{label} {p:.2f}" for label, p in peaks.items()) + _absent(results, profile, MDP)


@claim("5.13-td3-at-or-above-sac", "5.13", "TD3 does at least as well as SAC on the tau-d-MDP", "Sec. 5.5.1")
def _c513c(results, profile):
    (td3,) = _variants(results, "chapter5-td3", profile, "taud-mdp")
    (sac,) = _variants(results, "chapter5-sac", profile, "taud-mdp")
    a, b = _final(td3, "success_rate")[0], _final(sac, "success_rate")[0]
    return a >= b, f"success: TD3 {a:.2f}, SAC {b:.2f}"


@claim("5.15-preprocessing-needed", "5.15", "Without pre-processing (320 inputs) the success rate stays far below "
       "the pre-processed one (25 inputs): at least 0.3 lower (authors: 0.12 +- 0.23 vs 0.80)", "Sec. 5.5.2")
def _c515(results, profile):
    parts, ok = [], True
    for label, (w, wo) in _per_algorithm(results, profile, PRE, "with", "without"):
        a, b = _final(w, "success_rate")[0], _final(wo, "success_rate")[0]
        ok &= b <= a - 0.3
        parts.append(f"{label}: with {a:.2f}, without {b:.2f}")
    return ok, "; ".join(parts) + _absent(results, profile, PRE)


@claim("5.16-random-delay-learns", "5.16", "Under random delays SAC learns: the success rate rises by at least 0.3 "
       "from its first evaluations", "Sec. 5.6, Fig. 5.16")
def _c516(results, profile):
    runs = require(results, "chapter5-random-delay", profile)
    first = float(np.mean([np.mean(r.curve("success_rate")[1][:3]) for r in runs]))
    last = _final(runs, "success_rate")[0]
    return last >= first + 0.3, f"success: first evaluations {first:.2f}, last {last:.2f}"
