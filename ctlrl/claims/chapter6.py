"""Chapter 6 claims: two-phase Lagrangian learning of STL-constrained tasks (Figs 6.5-6.15), from stored curves.

Curves are evaluations every 1e4 steps on the same 100 initial states: the discounted reward sum
(``return``), the discounted STL-reward sum (``stl_return``), the success rate, kappa, the share of
trajectories violating the formula and the mean discounted reward of those satisfying it. A run's
final value is its mean over its last ``LAST`` evaluations; the per-seed values are read by the interval
rule of claims/rule.py. Every measurement also reports the final violation share and reward of the
satisfying trajectories of each group it compares, so the trade-off is read beside the means. The
thresholds below were set before any `quick` or `paper` run (the commit history shows them with the
experiments); the changes the interval rule brought (2026-12-17, before the runs that judge them) are
said at each check.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..results import MissingRuns, first_means, last_means, variant_runs
from .rule import SIGNED_RANGE, difference, mean, median_share
from .verdicts import Measurement, claim, per_seed

LAST = 5
FIRST = 3  # "from its first evaluations": the mean of the first FIRST
KAPPA_RATIO = 2.0  # "kappa grows well above its Case 2 value": Case 1's at least twice Case 2's
PHI2_FAR_BELOW = 17.5  # Phi2 (l_STL = 35): "far below" = at most half the threshold, at every evaluation
PHI2_NEAR = 5.0  # "near or above 35": final at least 35 - 5
IMPROVES = 20.0  # Phi1 STL return (range -100 .. 0): "improves" = final at least 20 above the first
FLAT = 10.0  # "does not improve" = final at most 10 above the first
FOLLOWS = 0.7  # "success follows the STL reward": Pearson r over a run's evaluations, mean over runs
MOVED = 3  # a run enters that mean when its success rate is above 0 at this many evaluations or more


def final(runs, metric: str) -> dict[int, float]:
    """Per seed: the mean of the last LAST evaluations."""
    return per_seed(runs, last_means(runs, metric, LAST))


def first(runs, metric: str) -> dict[int, float]:
    """Per seed: the mean of the first FIRST evaluations."""
    return per_seed(runs, first_means(runs, metric, FIRST))


def change(runs, metric: str) -> dict[int, float]:
    """Per seed: final - first."""
    a, b = final(runs, metric), first(runs, metric)
    return {s: a[s] - b[s] for s in a}


def trade_off(name: str, runs) -> dict[str, float]:
    """The final share violating the formula and the final reward of the satisfying trajectories (NaN: none)."""
    sat = [
        np.nanmean(v[-LAST:]) if np.isfinite(v[-LAST:]).any() else np.nan
        for v in (r.values("return_satisfying") for r in runs)
    ]
    return {
        f"{name} violating": float(np.mean(last_means(runs, "violation_share", LAST))),
        f"{name} reward if satisfied": float(np.nanmean(sat)) if np.isfinite(sat).any() else float("nan"),
    }


def first_reach(run, level: float, after: int = 0) -> float | None:
    """The first evaluation step at or after ``after`` whose STL return is at least ``level`` (None: never)."""
    steps, v = run.curve("stl_return")
    if not len(v):
        raise ValueError(f"{run.experiment}/{run.variant} seed {run.seed} has no 'stl_return' curve")
    hit = np.flatnonzero((v >= level) & (steps >= after))
    return float(steps[hit[0]]) if len(hit) else None


def censored_reach(runs, level: float, after: int = 0) -> tuple[dict[int, float], int]:
    """Per seed: the first reach, a seed that never reaches taking its last step + one evaluation interval
    (a lower bound on when it would: censored); and how many seeds are censored."""
    out, censored = {}, 0
    for r in runs:
        steps = r.curve("stl_return")[0]
        hit = first_reach(r, level, after)
        if hit is None:
            censored += 1
            hit = float(steps[-1] + (steps[-1] - steps[-2] if len(steps) > 1 else 0))
        out[r.seed] = hit
    return out, censored


def _params(results, profile, experiment, variant) -> dict:
    return results.catalog[experiment].resolve(variant, profile)


def _l_stl(results, profile, experiment, variant) -> float:
    return float(_params(results, profile, experiment, variant)["agent"]["params"]["l_stl"])


def _k_pre(results, profile, experiment, variant) -> int:
    """The step fine-tuning starts at: kappa's first update (6.17), the actor's switch to (6.16)."""
    p = _params(results, profile, experiment, variant)["agent"]["params"]
    return p["pretrain_updates"] + max(p["learning_starts"], p["batch_size"])


def kappa_at(run, step: float) -> float:
    """kappa at ``step``, linear between evaluations."""
    steps, v = run.curve("kappa")
    return float(np.interp(step, steps, v))


# -- Case 2 reaches l_STL sooner (Phi1, Phi2) ------------------------------------------------------------


def _sooner(experiment):
    def check(results, profile):
        c1, c2 = variant_runs(results, profile, experiment, "case1", "case2")
        level = _l_stl(results, profile, experiment, "case2")
        (a, ca), (b, cb) = censored_reach(c1, level), censored_reach(c2, level)
        seeds = [s for s in b if s in a]
        if not seeds:
            raise MissingRuns([experiment], profile, f"{results.source} (no seed with both cases)")
        unpaired = sorted(set(a) ^ set(b))  # said, never dropped silently (issue 43); the verdict is partial
        never = "no seed reaches l_STL in either case" if ca == len(a) and cb == len(b) else ""
        test = mean("Case 1 - Case 2 first step", {s: a[s] - b[s] for s in seeds}, 0.0, ">", never)
        return Measurement(
            (test,),
            f"per seed (paired): Case 1's first evaluation with STL return >= {level:g} minus Case 2's > 0 "
            f"(never: last step + one interval, a lower bound)",
            {"Case 1 never reaches (seeds)": ca, "Case 2 never reaches (seeds)": cb}
            | trade_off("Case 1", c1)
            | trade_off("Case 2", c2),
            missing=tuple(f"the other case of seed {s}" for s in unpaired),
        )

    return check


for _fig, _exp, _phi in (("6.6", "chapter6-phi1", "Phi1"), ("6.10", "chapter6-phi2", "Phi2")):
    claim(
        f"{_fig}-case2-sooner",
        _fig,
        f"{_phi}: with pre-training (Case 2) the STL reward first reaches l_STL "
        f"earlier than without (Case 1), paired by seed",
        f"Sec. 6.5.1, Fig. {_fig}",
        experiments=(_exp,),
    )(_sooner(_exp))


@claim(
    "6.7-case1-kappa-larger",
    "6.7",
    f"Phi1: without pre-training (Case 1) kappa grows well above its Case 2 "
    f"value (at least {KAPPA_RATIO:g}x Case 2's after as many kappa updates)",
    "Sec. 6.5.1, Fig. 6.7",
    experiments=("chapter6-phi1",),
)
def _c67(results, profile):
    # Compared after equal numbers of kappa updates (changed with the interval rule): by the end of a run
    # Case 1 has had K_pre more updates, and with Adam's fixed step log kappa grows with their number.
    c1, c2 = variant_runs(results, profile, "chapter6-phi1", "case1", "case2")
    s1, s2 = (_k_pre(results, profile, "chapter6-phi1", v) for v in ("case1", "case2"))
    steps = min(float(r.curve("kappa")[0][-1]) for r in c1 + c2)
    n = steps - max(s1, s2)
    k1, k2 = (per_seed(g, [kappa_at(r, s + n) for r in g]) for g, s in ((c1, s1), (c2, s2)))
    test = difference(
        "log kappa Case 1 - Case 2",
        {s: math.log(v) for s, v in k1.items()},
        {s: math.log(v) for s, v in k2.items()},
        math.log(KAPPA_RATIO),
        ">=",
    )
    return Measurement(
        (test,),
        f"after {n:.0f} kappa updates each: log kappa Case 1 - log kappa Case 2 >= log {KAPPA_RATIO:g}",
        {"Case 1 kappa": float(np.mean([*k1.values()])), "Case 2 kappa": float(np.mean([*k2.values()]))}
        | trade_off("Case 1", c1)
        | trade_off("Case 2", c2),
    )


def kappa_bound(results, profile) -> tuple[float, int]:
    """How large Case 1's kappa can grow at ``profile``: Adam moves log kappa by at most about its step lr
    per update, so after n fine-tuning updates kappa <= kappa0 e^(lr n) (from the config only). Shown beside
    6.5, never judged: it was a budget that overrode the measurement (issue 43), and the paper runs showed
    the trade at kappa 17.4, inside quick's bound of 18."""
    a = _params(results, profile, "chapter6-phi1", "case1")
    lag, n = a["agent"]["params"], a["protocol"]["steps"] - _k_pre(results, profile, "chapter6-phi1", "case1")
    return lag["kappa0"] * math.exp(lag["kappa_lr"] * n), n


@claim(
    "6.5-case1-trades-reward",
    "6.5",
    f"Phi1 Case 1: the reward falls while the STL reward rises (last {LAST} evaluations against the first {FIRST})",
    "Sec. 6.5.1, Figs 6.5/6.6",
    experiments=("chapter6-phi1",),
)
def _c65(results, profile):
    (c1,) = variant_runs(results, profile, "chapter6-phi1", "case1")
    tests = (
        mean("reward final - first", change(c1, "return"), 0.0, "<"),
        mean("STL final - first", change(c1, "stl_return"), 0.0, ">"),
    )
    bound, n = kappa_bound(results, profile)
    return Measurement(
        tests,
        "per seed final - first: reward < 0 and STL return > 0",
        {f"largest kappa {n} updates allow": bound} | trade_off("Case 1", c1),
    )


def _follows(experiment):
    def check(results, profile):
        # One r per run (changed with the interval rule): pooling every evaluation of both cases let
        # Case 1's cluster at (-100, 0) carry the correlation almost by construction.
        # Only runs whose success moved count (changed 2026-12-23, issue 43, before the runs that judge it):
        # a run that never learns, its one nonzero success at its first evaluation (Case 1 seeds 5 and 6 of
        # Phi2 at quick: 0.18 and 0.01 at 1e4, flat after), gave r = 1.000 from one point by construction.
        runs = [r for group in variant_runs(results, profile, experiment, "case1", "case2") for r in group]
        r_of, still = {}, 0
        for run in runs:
            s, p = run.values("stl_return"), run.values("success_rate")
            if np.count_nonzero(p > 0) >= MOVED and s.std() > 0 and p.std() > 0:
                r_of[f"{run.variant} {run.seed}"] = float(np.corrcoef(s, p)[0, 1])
            else:
                still += 1
        counted = f"runs with success above 0 at fewer than {MOVED} evaluations (not counted)"
        if not r_of:  # nothing learned: no correlation to read (a smoke run), measured on none of its runs
            return Measurement((), "no run's success moved", {counted: still}, missing=("a run whose success moved",))
        return Measurement(
            (mean("Pearson r per run", r_of, FOLLOWS, ">=", bounds=SIGNED_RANGE),),
            f"per run (both cases) whose success rate is above 0 at {MOVED} or more evaluations: r(success, "
            f"STL return) over its evaluations; their mean >= {FOLLOWS}",
            {counted: still},
        )

    return check


for _fig, _exp, _phi in (("6.8", "chapter6-phi1", "Phi1"), ("6.11", "chapter6-phi2", "Phi2")):
    claim(
        f"{_fig}-success-follows",
        _fig,
        f"{_phi}: the success rate follows the STL reward (correlation at least "
        f"{FOLLOWS} over a run's evaluations, mean over the runs of both cases)",
        f"Sec. 6.5.1, Fig. {_fig}",
        experiments=(_exp,),
    )(_follows(_exp))


# -- Phi2: Case 1 stays far below 35, Case 2 ends near it -------------------------------------------------


@claim(
    "6.10-case2-near",
    "6.10",
    f"Phi2 Case 2 ends near or above l_STL = 35 (final at least 35 - {PHI2_NEAR:g})",
    "Sec. 6.5.1, Fig. 6.10",
    experiments=("chapter6-phi2",),
)
def _c610_near(results, profile):
    (c2,) = variant_runs(results, profile, "chapter6-phi2", "case2")
    level = _l_stl(results, profile, "chapter6-phi2", "case2") - PHI2_NEAR
    # Read by the typical seed (changed 2026-12-23, issue 43, before its registered seeds run): the quick
    # seeds split into learned and not (final 29.2, 34.3, 0.0), which a t interval averages.
    test = median_share("Case 2 final STL return", final(c2, "stl_return"), level, ">=")
    return Measurement((test,), f"more than half the seeds end >= {level:g}", trade_off("Case 2", c2))


@claim(
    "6.10-case1-far-below",
    "6.10",
    f"Phi2 Case 1 stays far below l_STL = 35 (a seed's highest evaluation at most {PHI2_FAR_BELOW:g}, mean over seeds)",
    "Sec. 6.5.1, Fig. 6.10",
    experiments=("chapter6-phi2",),
    control="6.10-case2-near",
)
def _c610_below(results, profile):
    # Per seed its highest evaluation (was: the highest point of the seeds' mean curve).
    (c1,) = variant_runs(results, profile, "chapter6-phi2", "case1")
    test = mean(
        "Case 1 highest STL return", per_seed(c1, [r.values("stl_return").max() for r in c1]), PHI2_FAR_BELOW, "<="
    )
    return Measurement(
        (test,), f"per seed the highest evaluation; their mean <= {PHI2_FAR_BELOW:g}", trade_off("Case 1", c1)
    )


# -- Fig. 6.12: pre-processing ------------------------------------------------------------------------------


@claim(
    "6.12-with-improves",
    "6.12",
    f"Phi1 Case 2 with pre-processing: the STL reward improves (final at least "
    f"{IMPROVES:g} above its first evaluations)",
    "Sec. 6.5.2, Fig. 6.12",
    experiments=("chapter6-preprocess",),
)
def _c612_with(results, profile):
    (w,) = variant_runs(results, profile, "chapter6-preprocess", "with")
    test = mean("with: STL final - first", change(w, "stl_return"), IMPROVES, ">=")
    return Measurement((test,), f"final - first >= {IMPROVES:g}", trade_off("with", w))


@claim(
    "6.12-without-flat",
    "6.12",
    f"Without pre-processing (300 inputs) the STL reward does not improve (final at "
    f"most {FLAT:g} above its first evaluations)",
    "Sec. 6.5.2, Fig. 6.12",
    experiments=("chapter6-preprocess",),
    control="6.12-with-improves",
)
def _c612_without(results, profile):
    (wo,) = variant_runs(results, profile, "chapter6-preprocess", "without")
    test = mean("without: STL final - first", change(wo, "stl_return"), FLAT, "<=")
    return Measurement((test,), f"final - first <= {FLAT:g}", trade_off("without", wo))


# -- Figs 6.13/6.14: DDPG-, TD3-, SAC-Lagrangian ----------------------------------------------------------

LAGRANGIAN_LEARNERS = (
    ("DDPG-Lagrangian", "chapter6-ddpg"),
    ("TD3-Lagrangian", "chapter6-td3"),
    ("SAC-Lagrangian", "chapter6-phi1"),
)


def _algorithm_runs(results, profile):
    found, missing = {}, []
    for name, exp in LAGRANGIAN_LEARNERS:
        runs = [r for r in results.runs(exp, profile) if r.variant == "case2"]
        (found.__setitem__(name, (exp, runs)) if runs else missing.append(name))
    if not found:
        raise MissingRuns([e for _, e in LAGRANGIAN_LEARNERS], profile, results.source)
    return found, tuple(missing)


@claim(
    "6.14-td3-sac-above",
    "6.14",
    "Phi1 Case 2: TD3- and SAC-Lagrangian end with the STL reward at or above l_STL = -40",
    "Sec. 6.5.3, Fig. 6.14",
    experiments=("chapter6-td3", "chapter6-phi1"),
)
def _c614_above(results, profile):
    found, missing = _algorithm_runs(results, profile)
    found = {k: v for k, v in found.items() if k != "DDPG-Lagrangian"}
    missing = tuple(m for m in missing if m != "DDPG-Lagrangian")
    if not found:
        raise MissingRuns(["chapter6-td3", "chapter6-phi1"], profile, results.source)
    tests, values = [], {}
    for name, (exp, runs) in found.items():
        tests.append(
            mean(f"{name} final STL return", final(runs, "stl_return"), _l_stl(results, profile, exp, "case2"))
        )
        values |= trade_off(name, runs)
    return Measurement(tuple(tests), "final >= l_STL for each", values, missing=missing)


@claim(
    "6.14-ddpg-below",
    "6.14",
    "Phi1 Case 2: DDPG-Lagrangian ends with the STL reward below l_STL = -40",
    "Sec. 6.5.3, Fig. 6.14",
    experiments=("chapter6-ddpg",),
    control="6.14-td3-sac-above",
)
def _c614_below(results, profile):
    (runs,) = variant_runs(results, profile, "chapter6-ddpg", "case2")
    level = _l_stl(results, profile, "chapter6-ddpg", "case2")
    # Read by the typical seed (changed 2026-12-23, issue 43): the quick seeds split (-49, -53, -98).
    test = median_share("DDPG-Lagrangian final STL return", final(runs, "stl_return"), level, "<")
    return Measurement((test,), f"more than half the seeds end < {level:g}", trade_off("DDPG-Lagrangian", runs))


@claim(
    "6.13-fine-tuning-improves-reward",
    "6.13",
    "Phi1 Case 2: each of DDPG-, TD3- and SAC-Lagrangian ends "
    "fine-tuning with a higher reward than at the end of pre-training",
    "Sec. 6.5.3, Fig. 6.13",
    experiments=tuple(e for _, e in LAGRANGIAN_LEARNERS),
)
def _c613(results, profile):
    found, missing = _algorithm_runs(results, profile)
    tests, values = [], {}
    for name, (exp, runs) in found.items():
        k_pre = _k_pre(results, profile, exp, "case2")
        end = final(runs, "return")
        at = {r.seed: float(np.interp(k_pre, r.curve("return")[0], r.values("return"))) for r in runs}
        tests.append(mean(f"{name} final reward - at K_pre", {s: end[s] - at[s] for s in end}, 0.0, ">"))
        values |= trade_off(name, runs)
    return Measurement(tuple(tests), "per seed final - at K_pre > 0 for each", values, missing=missing)


# -- Fig. 6.15: double Q --------------------------------------------------------------------------------------


@claim(
    "6.15-double-q-needed",
    "6.15",
    "Phi1 Case 2: without double Q, fine-tuning ends with a lower STL reward than "
    "with it (the difference's interval above 0)",
    "Sec. 6.5.3, Fig. 6.15",
    experiments=("chapter6-double-q",),
)
def _c615(results, profile):
    dq, sq = variant_runs(results, profile, "chapter6-double-q", "double-q", "single-q")
    test = difference("double - single Q final STL return", final(dq, "stl_return"), final(sq, "stl_return"), 0.0, ">")
    return Measurement((test,), "double - single > 0", trade_off("double Q", dq) | trade_off("single Q", sq))


# -- beyond the dissertation: the PID Lagrangian ---------------------------------------------------------


@claim(
    "6.5-pid-responsive",
    "6.5-pid",
    "With kappa from the PID Lagrangian, Phi1 reaches l_STL no later after fine-tuning starts (mean first "
    "evaluation over seeds) and with a lower peak kappa than with the gradient update (6.17), in Case 1 and in "
    "Case 2",
    "beyond the dissertation (Stooke, Achiam and Abbeel 2020)",
    experiments=("chapter6-phi1", "chapter6-pid"),
)
def _c65_pid(results, profile):
    # Changed with the interval rule: the first reach counts from fine-tuning's start (before it the PID
    # and gradient runs are the same run), a never-reaching seed is censored, not inf (inf <= inf held
    # whatever the PID run did), and a case where no seed of either reaches it has nothing to compare.
    tests, values = [], {}
    for case in ("case1", "case2"):
        (grad,) = variant_runs(results, profile, "chapter6-phi1", case)
        (pid,) = variant_runs(results, profile, "chapter6-pid", case)
        level, start = _l_stl(results, profile, "chapter6-pid", case), _k_pre(results, profile, "chapter6-pid", case)
        (g, cg), (p, cp) = censored_reach(grad, level, start), censored_reach(pid, level, start)
        at_start = all(v <= start + 1e-9 for v in [*g.values(), *p.values()])
        reason = (
            "no seed of either reaches l_STL after fine-tuning starts"
            if cg == len(g) and cp == len(p)
            else "every seed is at l_STL when fine-tuning starts, where PID and gradient runs are the same"
            if at_start
            else ""
        )
        reach = difference(f"{case} PID - gradient first step", p, g, 0.0, "<=")
        reach = replace(reach, undecidable=reason) if reason else reach
        peak = difference(
            f"{case} log peak kappa PID - gradient",
            {r.seed: math.log(r.values("kappa").max()) for r in pid},
            {r.seed: math.log(r.values("kappa").max()) for r in grad},
            0.0,
            "<",
        )
        tests += [reach, peak]
        values |= {f"{case} PID never reaches (seeds)": cp, f"{case} gradient never reaches (seeds)": cg}
        values |= trade_off(f"{case} PID", pid)
    return Measurement(
        tuple(tests),
        "per case: PID first reach - gradient's <= 0 (from fine-tuning's start; never: censored), log peak kappa "
        "PID - gradient < 0",
        values,
    )
