"""Chapter 6 claims: two-phase Lagrangian learning of STL-constrained tasks (Figs 6.5-6.15), from stored curves.

Curves are evaluations every 1e4 steps on the same 100 initial states: the discounted reward sum
(``return``), the discounted STL-reward sum (``stl_return``), the success rate, kappa, the share of
trajectories violating the formula and the mean discounted reward of those satisfying it. A run's
final value is its mean over its last ``LAST`` evaluations; a group's the mean over its seeds. Every
measurement also reports the final violation share and reward of the satisfying trajectories of each
group it compares, so the trade-off is read beside the means. The thresholds below were set before
any `quick` or `paper` run (the commit history shows them with the experiments).
"""

from __future__ import annotations

import numpy as np

from ..results import MissingRuns, first_means, last_means, mean_std
from . import Measurement, claim

LAST = 5
FIRST = 3  # "from its first evaluations": the mean of the first FIRST
KAPPA_RATIO = 2.0  # "kappa grows well above its Case 2 value": Case 1's peak at least twice Case 2's
PHI2_FAR_BELOW = 17.5  # Phi2 (l_STL = 35): "far below" = at most half the threshold, at every evaluation
PHI2_NEAR = 5.0  # "near or above 35": final at least 35 - 5
IMPROVES = 20.0  # Phi1 STL return (range -100 .. 0): "improves" = final at least 20 above the first
FLAT = 10.0  # "does not improve" = final at most 10 above the first
FOLLOWS = 0.7  # "success follows the STL reward": Pearson r over every evaluation of every run


def _runs(results, profile, experiment: str, *variants):
    runs = results.runs(experiment, profile)
    out = [[r for r in runs if r.variant == v] for v in variants]
    if not all(out):
        raise MissingRuns([experiment], profile, results.source)
    return out


def final(runs, metric: str) -> float:
    return float(np.mean(last_means(runs, metric, LAST)))


def first(runs, metric: str) -> float:
    return float(np.mean(first_means(runs, metric, FIRST)))


def spread(runs, metric: str) -> float:
    return float(np.std(last_means(runs, metric, LAST)))


def trade_off(name: str, runs) -> dict[str, float]:
    """The final share violating the formula and the final reward of the satisfying trajectories (NaN: none)."""
    sat = [
        np.nanmean(v[-LAST:]) if np.isfinite(v[-LAST:]).any() else np.nan
        for v in (r.values("return_satisfying") for r in runs)
    ]
    return {
        f"{name} violating": final(runs, "violation_share"),
        f"{name} reward if satisfied": float(np.nanmean(sat)) if np.isfinite(sat).any() else float("nan"),
    }


def first_reach(run, level: float) -> float:
    """The first evaluation step whose STL return is at least ``level`` (inf: never)."""
    v, steps = run.values("stl_return"), run.curve("stl_return")[0]  # no curve: an error, not "never"
    hit = np.flatnonzero(v >= level)
    return float(steps[hit[0]]) if len(hit) else float("inf")


def _l_stl(results, profile, experiment, variant) -> float:
    return float(results.catalog[experiment].resolve(variant, profile)["agent"]["params"]["l_stl"])


def _k_pre(results, profile, experiment, variant) -> int:
    p = results.catalog[experiment].resolve(variant, profile)["agent"]["params"]
    return p["pretrain_updates"] + max(p["learning_starts"], p["batch_size"])


# -- Case 2 reaches l_STL sooner (Phi1, Phi2) ------------------------------------------------------------


def _sooner(experiment):
    def check(results, profile):
        c1, c2 = _runs(results, profile, experiment, "case1", "case2")
        level = _l_stl(results, profile, experiment, "case2")
        by_seed = {r.seed: r for r in c1}
        pairs = [(r.seed, first_reach(by_seed[r.seed], level), first_reach(r, level)) for r in c2 if r.seed in by_seed]
        if not pairs:
            raise MissingRuns([experiment], profile, f"{results.source} (no seed with both cases)")
        ok = all(b < a for _, a, b in pairs)
        values = {}
        for seed, a, b in pairs:
            values[f"seed {seed} Case 1 first step"] = a
            values[f"seed {seed} Case 2 first step"] = b
        values |= trade_off("Case 1", c1) | trade_off("Case 2", c2)
        return Measurement(
            ok,
            values,
            f"per seed: Case 2 reaches STL return >= {level:g} at an earlier evaluation than Case 1 (never = inf)",
            {"Case 1": len(c1), "Case 2": len(c2)},
            threshold=level,
        )

    return check


for _fig, _exp, _phi in (("6.6", "chapter6-phi1", "Phi1"), ("6.10", "chapter6-phi2", "Phi2")):
    claim(
        f"{_fig}-case2-sooner",
        _fig,
        f"{_phi}: with pre-training (Case 2) the STL reward first reaches l_STL "
        f"earlier than without (Case 1), for every seed",
        f"Sec. 6.5.1, Fig. {_fig}",
        experiments=(_exp,),
    )(_sooner(_exp))


@claim(
    "6.7-case1-kappa-larger",
    "6.7",
    f"Phi1: without pre-training (Case 1) kappa grows well above its Case 2 "
    f"value (its peak at least {KAPPA_RATIO:g}x Case 2's)",
    "Sec. 6.5.1, Fig. 6.7",
    experiments=("chapter6-phi1",),
)
def _c67(results, profile):
    c1, c2 = _runs(results, profile, "chapter6-phi1", "case1", "case2")
    peak1 = float(np.mean([r.values("kappa").max() for r in c1]))
    peak2 = float(np.mean([r.values("kappa").max() for r in c2]))
    return Measurement(
        peak1 >= KAPPA_RATIO * peak2,
        {"Case 1 peak kappa": peak1, "Case 2 peak kappa": peak2} | trade_off("Case 1", c1) | trade_off("Case 2", c2),
        f"Case 1 >= {KAPPA_RATIO:g} x Case 2",
        {"Case 1": len(c1), "Case 2": len(c2)},
        threshold=KAPPA_RATIO,
    )


@claim(
    "6.5-case1-trades-reward",
    "6.5",
    f"Phi1 Case 1: the reward falls while the STL reward rises (last {LAST} evaluations against the first {FIRST})",
    "Sec. 6.5.1, Figs 6.5/6.6",
    experiments=("chapter6-phi1",),
)
def _c65(results, profile):
    (c1,) = _runs(results, profile, "chapter6-phi1", "case1")
    r0, r1, s0, s1 = first(c1, "return"), final(c1, "return"), first(c1, "stl_return"), final(c1, "stl_return")
    return Measurement(
        r1 < r0 and s1 > s0,
        {"reward first": r0, "reward final": r1, "STL first": s0, "STL final": s1} | trade_off("Case 1", c1),
        "reward final < first and STL final > first",
        {"Case 1": len(c1)},
    )


def _follows(experiment):
    def check(results, profile):
        runs = [r for group in _runs(results, profile, experiment, "case1", "case2") for r in group]
        s = np.concatenate([r.values("stl_return") for r in runs])
        p = np.concatenate([r.values("success_rate") for r in runs])
        r = float(np.corrcoef(s, p)[0, 1]) if s.std() > 0 and p.std() > 0 else float("nan")
        return Measurement(
            bool(r >= FOLLOWS),
            {"Pearson r (success, STL return)": r, "evaluations": float(len(s))},
            f"r >= {FOLLOWS}",
            {experiment: len(runs)},
            threshold=FOLLOWS,
        )

    return check


for _fig, _exp, _phi in (("6.8", "chapter6-phi1", "Phi1"), ("6.11", "chapter6-phi2", "Phi2")):
    claim(
        f"{_fig}-success-follows",
        _fig,
        f"{_phi}: the success rate follows the STL reward (correlation at least "
        f"{FOLLOWS} over every evaluation of both cases)",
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
    (c2,) = _runs(results, profile, "chapter6-phi2", "case2")
    level = _l_stl(results, profile, "chapter6-phi2", "case2") - PHI2_NEAR
    v = final(c2, "stl_return")
    return Measurement(
        v >= level,
        {"Case 2 final STL return": v} | trade_off("Case 2", c2),
        f"final >= {level:g}",
        {"Case 2": len(c2)},
        threshold=level,
    )


@claim(
    "6.10-case1-far-below",
    "6.10",
    f"Phi2 Case 1 stays far below l_STL = 35 (at most {PHI2_FAR_BELOW:g} at every evaluation, mean over seeds)",
    "Sec. 6.5.1, Fig. 6.10",
    experiments=("chapter6-phi2",),
    control="6.10-case2-near",
)
def _c610_below(results, profile):
    (c1,) = _runs(results, profile, "chapter6-phi2", "case1")
    peak = float(mean_std(c1, "stl_return")[1].max())
    return Measurement(
        peak <= PHI2_FAR_BELOW,
        {"Case 1 highest mean STL return": peak} | trade_off("Case 1", c1),
        f"highest <= {PHI2_FAR_BELOW:g}",
        {"Case 1": len(c1)},
        threshold=PHI2_FAR_BELOW,
    )


# -- Fig. 6.12: pre-processing ------------------------------------------------------------------------------


def _improvement(runs) -> float:
    return final(runs, "stl_return") - first(runs, "stl_return")


@claim(
    "6.12-with-improves",
    "6.12",
    f"Phi1 Case 2 with pre-processing: the STL reward improves (final at least "
    f"{IMPROVES:g} above its first evaluations)",
    "Sec. 6.5.2, Fig. 6.12",
    experiments=("chapter6-preprocess",),
)
def _c612_with(results, profile):
    (w,) = _runs(results, profile, "chapter6-preprocess", "with")
    d = _improvement(w)
    return Measurement(
        d >= IMPROVES,
        {"with: final - first": d} | trade_off("with", w),
        f"final - first >= {IMPROVES:g}",
        {"with": len(w)},
        threshold=IMPROVES,
    )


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
    (wo,) = _runs(results, profile, "chapter6-preprocess", "without")
    d = _improvement(wo)
    return Measurement(
        d <= FLAT,
        {"without: final - first": d} | trade_off("without", wo),
        f"final - first <= {FLAT:g}",
        {"without": len(wo)},
        threshold=FLAT,
    )


# -- Figs 6.13/6.14: DDPG-, TD3-, SAC-Lagrangian ----------------------------------------------------------

ALGORITHMS = (
    ("DDPG-Lagrangian", "chapter6-ddpg"),
    ("TD3-Lagrangian", "chapter6-td3"),
    ("SAC-Lagrangian", "chapter6-phi1"),
)


def _algorithm_runs(results, profile):
    found, missing = {}, []
    for name, exp in ALGORITHMS:
        runs = [r for r in results.runs(exp, profile) if r.variant == "case2"]
        (found.__setitem__(name, (exp, runs)) if runs else missing.append(name))
    if not found:
        raise MissingRuns([e for _, e in ALGORITHMS], profile, results.source)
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
    values, ok = {}, True
    for name, (exp, runs) in found.items():
        v = final(runs, "stl_return")
        ok &= v >= _l_stl(results, profile, exp, "case2")
        values |= {f"{name} final STL return": v} | trade_off(name, runs)
    return Measurement(
        ok,
        values,
        "final >= l_STL for each",
        {n: len(r) for n, (_, r) in found.items()},
        threshold=-40.0,
        missing=missing,
    )


@claim(
    "6.14-ddpg-below",
    "6.14",
    "Phi1 Case 2: DDPG-Lagrangian ends with the STL reward below l_STL = -40",
    "Sec. 6.5.3, Fig. 6.14",
    experiments=("chapter6-ddpg",),
    control="6.14-td3-sac-above",
)
def _c614_below(results, profile):
    (runs,) = _runs(results, profile, "chapter6-ddpg", "case2")
    v = final(runs, "stl_return")
    level = _l_stl(results, profile, "chapter6-ddpg", "case2")
    return Measurement(
        v < level,
        {"DDPG-Lagrangian final STL return": v} | trade_off("DDPG-Lagrangian", runs),
        f"final < {level:g}",
        {"DDPG-Lagrangian": len(runs)},
        threshold=level,
    )


@claim(
    "6.13-fine-tuning-improves-reward",
    "6.13",
    "Phi1 Case 2: each of DDPG-, TD3- and SAC-Lagrangian ends "
    "fine-tuning with a higher reward than at the end of pre-training",
    "Sec. 6.5.3, Fig. 6.13",
    experiments=tuple(e for _, e in ALGORITHMS),
)
def _c613(results, profile):
    found, missing = _algorithm_runs(results, profile)
    values, ok = {}, True
    for name, (exp, runs) in found.items():
        k_pre = _k_pre(results, profile, exp, "case2")
        at = float(np.mean([np.interp(k_pre, r.curve("return")[0], r.values("return")) for r in runs]))
        end = final(runs, "return")
        ok &= end > at
        values |= {f"{name} reward at K_pre": at, f"{name} final reward": end} | trade_off(name, runs)
    return Measurement(
        ok, values, "final > at K_pre for each", {n: len(r) for n, (_, r) in found.items()}, missing=missing
    )


# -- Fig. 6.15: double Q --------------------------------------------------------------------------------------


@claim(
    "6.15-double-q-needed",
    "6.15",
    "Phi1 Case 2: without double Q, fine-tuning ends with a lower STL reward than "
    "with it (by more than the two spreads together)",
    "Sec. 6.5.3, Fig. 6.15",
    experiments=("chapter6-double-q",),
)
def _c615(results, profile):
    dq, sq = _runs(results, profile, "chapter6-double-q", "double-q", "single-q")
    a, b = final(dq, "stl_return"), final(sq, "stl_return")
    gap = spread(dq, "stl_return") + spread(sq, "stl_return")
    return Measurement(
        a - b > gap,
        {"double Q final STL return": a, "single Q final STL return": b, "spreads": gap}
        | trade_off("double Q", dq)
        | trade_off("single Q", sq),
        "double - single > std + std",
        {"double Q": len(dq), "single Q": len(sq)},
    )


# -- beyond the dissertation: the PID Lagrangian ---------------------------------------------------------


@claim(
    "6.5-pid-responsive",
    "6.5-pid",
    "With kappa from the PID Lagrangian, Phi1 reaches l_STL no later (mean first "
    "evaluation over seeds) and with a lower peak kappa than with the gradient update (6.17), in Case 1 and in "
    "Case 2",
    "beyond the dissertation (Stooke, Achiam and Abbeel 2020)",
    experiments=("chapter6-phi1", "chapter6-pid"),
)
def _c65_pid(results, profile):
    values, ok, seeds = {}, True, {}
    for case in ("case1", "case2"):
        (grad,) = _runs(results, profile, "chapter6-phi1", case)
        (pid,) = _runs(results, profile, "chapter6-pid", case)
        level = _l_stl(results, profile, "chapter6-pid", case)
        reach = {k: float(np.mean([first_reach(r, level) for r in g])) for k, g in (("gradient", grad), ("PID", pid))}
        peak = {k: float(np.mean([r.values("kappa").max() for r in g])) for k, g in (("gradient", grad), ("PID", pid))}
        ok &= reach["PID"] <= reach["gradient"] and peak["PID"] < peak["gradient"]
        for k in reach:
            values[f"{case} {k} first step"] = reach[k]
            values[f"{case} {k} peak kappa"] = peak[k]
        values |= trade_off(f"{case} PID", pid)
        seeds |= {f"{case} gradient": len(grad), f"{case} PID": len(pid)}
    return Measurement(ok, values, "per case: PID first step <= gradient's and PID peak kappa < gradient's", seeds)
