"""Chapter 5 claims: tau-MDP vs tau-d-MDP, TD3 vs SAC, pre-processing, random delays.

Success is the share of the 100 fixed evaluation initial states whose whole trajectory satisfies
Phi (robustness (5.7) >= 0); a run's final value is the mean of its last ``LAST`` evaluations, and each
test reads these per-seed values by the interval rule of claims/rule.py.
"""

from __future__ import annotations

import numpy as np

from ..results import MissingRuns, feeding, first_means, last_means
from .rule import SHARE_RANGE, SIGNED_RANGE, difference, mean
from .verdicts import Measurement, claim, per_seed

LAST = 5


def _final(runs, metric: str = "success_rate") -> dict[int, float]:
    """Per seed: a metric averaged over its last LAST evaluations."""
    return per_seed(runs, last_means(runs, metric, LAST))


def _per_algorithm(results, profile, figure: str, *variants):
    """For each experiment figure ``figure`` draws (one per algorithm, experiments.yaml): {label: [runs of
    each variant]} for those that have every variant, and the labels of those that do not; MissingRuns
    when none has."""
    found, missing, parts = {}, [], feeding(results, figure, profile)
    for exp, runs in parts:
        label = exp.label or exp.name
        if all(v in runs for v in variants):
            found[label] = [runs[v] for v in variants]
        else:
            missing.append(label)
    if not found:
        raise MissingRuns([exp.name for exp, _ in parts], profile, results.source)
    return found, tuple(missing)


def _label(results, figure: str, algo: str) -> str:
    """The label of the experiment running ``algo`` that ``figure`` draws."""
    return next(exp.label or exp.name for exp in results.catalog.feeding(figure) if exp.algo == algo)


@claim(
    "5.13-taud-above-tau",
    "5.13",
    "With past actions in the state (tau-d-MDP) the success rate is much higher "
    "than without (tau-MDP), at least 0.2, for TD3 and for SAC (authors' stored runs: 0.80 +- 0.27 vs "
    "0.055 +- 0.07)",
    "Sec. 5.5.1, Figs 5.12/5.13",
)
def _c513(results, profile):
    found, missing = _per_algorithm(results, profile, "5.13", "tau-mdp", "taud-mdp")
    tests = tuple(
        difference(f"{label} tau-d - tau", _final(taud), _final(tau), 0.2, ">=", SIGNED_RANGE)
        for label, (tau, taud) in found.items()
    )
    return Measurement(tests, "tau-d - tau >= 0.2 for each algorithm", missing=missing)


@claim(
    "5.13-tau-flat",
    "5.13",
    "Without past actions the success rate stays flat (a seed's highest evaluation at most 0.4, on the mean "
    "over seeds)",
    "Sec. 5.5.1, Fig. 5.13",
    control="5.13-taud-above-tau",
)
def _c513b(results, profile):
    # The per-seed peak's mean, not the peak over every seed: a maximum over seeds rises with their number.
    found, missing = _per_algorithm(results, profile, "5.13", "tau-mdp")
    peaks = {label: per_seed(tau, [r.values("success_rate").max() for r in tau]) for label, (tau,) in found.items()}
    tests = tuple(
        mean(f"{label} tau-MDP highest success", p, 0.4, "<=", bounds=SHARE_RANGE) for label, p in peaks.items()
    )
    return Measurement(tests, "per seed the highest evaluation; their mean <= 0.4", missing=missing)


@claim("5.13-td3-at-or-above-sac", "5.13", "TD3 does at least as well as SAC on the tau-d-MDP", "Sec. 5.5.1")
def _c513c(results, profile):
    found, missing = _per_algorithm(results, profile, "5.13", "taud-mdp")
    if missing:  # a comparison of the two needs both
        raise MissingRuns(
            [exp.name for exp in results.catalog.feeding("5.13") if (exp.label or exp.name) in missing],
            profile,
            results.source,
        )
    td3, sac = _label(results, "5.13", "td3"), _label(results, "5.13", "sac")
    test = difference(f"{td3} - {sac} success", _final(found[td3][0]), _final(found[sac][0]), 0.0, ">=", SIGNED_RANGE)
    return Measurement((test,), f"{td3} - {sac} >= 0 on the tau-d-MDP")


@claim(
    "5.15-preprocessing-needed",
    "5.15",
    "Without pre-processing (320 inputs) the success rate stays far below "
    "the pre-processed one (25 inputs): at least 0.3 lower (authors: 0.12 +- 0.23 vs 0.80)",
    "Sec. 5.5.2",
    control="5.13-taud-above-tau",
)
def _c515(results, profile):
    found, missing = _per_algorithm(results, profile, "5.15", "with", "without")
    tests = tuple(
        difference(f"{label} with - without", _final(w), _final(wo), 0.3, ">=", SIGNED_RANGE)
        for label, (w, wo) in found.items()
    )
    return Measurement(tests, "with - without >= 0.3 for each algorithm", missing=missing)


@claim(
    "5.16-random-delay-learns",
    "5.16",
    "Under random delays SAC learns: the success rate rises by at least 0.3 from its first evaluations",
    "Sec. 5.6, Fig. 5.16",
)
def _c516(results, profile):
    parts = feeding(results, "5.16", profile)
    runs = [r for _, by_v in parts for rs in by_v.values() for r in rs]
    if not runs:
        raise MissingRuns([exp.name for exp, _ in parts], profile, results.source)
    first, last = per_seed(runs, first_means(runs, "success_rate", 3)), _final(runs)
    rise = mean(
        "success rise (last 5 - first 3)", {s: last[s] - first[s] for s in last}, 0.3, ">=", bounds=SIGNED_RANGE
    )
    return Measurement(
        (rise,),
        f"per seed: mean of the last {LAST} evaluations - mean of the first 3; their mean >= 0.3",
        {"first 3 evaluations": float(np.mean([*first.values()])), f"last {LAST}": float(np.mean([*last.values()]))},
    )


PEER_MARGIN = 0.2  # the success-rate gap 5.13 calls "much higher"; fixed before any peer run (2026-12-23)


@claim(
    "5.13-sac-peer-parity",
    "5.13-peer",
    f"On the tau-d-MDP the project's SAC ends no more than {PEER_MARGIN} below Stable-Baselines3's SAC on the "
    "same task and settings (final success rate): a gap to the text is then not the project's learner",
    "beyond the dissertation: a peer learner (SB3 SAC, jobs/peer.py), Fig. 5.13-peer",
    experiments=("chapter5-sac", "chapter5-sac-sb3"),
)
def _c513_peer(results, profile):
    ours, theirs = (
        [r for r in results.runs(e, profile) if r.variant == "taud-mdp"] for e in ("chapter5-sac", "chapter5-sac-sb3")
    )
    if not ours or not theirs:
        raise MissingRuns(
            [e for e, rs in (("chapter5-sac", ours), ("chapter5-sac-sb3", theirs)) if not rs], profile, results.source
        )
    test = difference("project SAC - SB3 SAC success", _final(ours), _final(theirs), -PEER_MARGIN, ">=", SIGNED_RANGE)
    return Measurement((test,), f"project - SB3 >= -{PEER_MARGIN} on the final success rate")
