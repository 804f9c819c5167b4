"""Chapter 5 claims: tau-MDP vs tau-d-MDP, TD3 vs SAC, pre-processing, random delays.

Success is the share of the 100 fixed evaluation initial states whose whole trajectory satisfies
Phi (robustness (5.7) >= 0); a run's final value is the mean of its last ``LAST`` evaluations.
"""

from __future__ import annotations

import numpy as np

from ..results import MissingRuns, feeding, first_means, last_means
from . import Measurement, claim

LAST = 5


def _final(runs, metric: str = "success_rate") -> float:
    """Mean over seeds of a metric averaged over its last LAST evaluations."""
    return float(np.mean(last_means(runs, metric, LAST)))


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
    values, seeds, ok = {}, {}, True
    for label, (tau, taud) in found.items():
        a, b = _final(tau), _final(taud)
        ok &= b >= a + 0.2
        values[f"{label} tau-d"], values[f"{label} tau"] = b, a
        seeds[f"{label} tau-d"], seeds[f"{label} tau"] = len(taud), len(tau)
    return Measurement(ok, values, "tau-d >= tau + 0.2 for each algorithm", seeds, threshold=0.2, missing=missing)


@claim(
    "5.13-tau-flat",
    "5.13",
    "Without past actions the success rate stays flat (never above 0.4)",
    "Sec. 5.5.1, Fig. 5.13",
    control="5.13-taud-above-tau",
)
def _c513b(results, profile):
    found, missing = _per_algorithm(results, profile, "5.13", "tau-mdp")
    values = {
        f"{label} highest tau success": max(float(r.values("success_rate").max()) for r in tau)
        for label, (tau,) in found.items()
    }
    return Measurement(
        max(values.values()) <= 0.4,
        values,
        "every value <= 0.4 (any seed, any evaluation)",
        {label: len(tau) for label, (tau,) in found.items()},
        threshold=0.4,
        missing=missing,
    )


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
    a, b = _final(found[td3][0]), _final(found[sac][0])
    return Measurement(
        a >= b,
        {f"{td3} success": a, f"{sac} success": b},
        f"{td3} >= {sac}",
        {td3: len(found[td3][0]), sac: len(found[sac][0])},
    )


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
    values, seeds, ok = {}, {}, True
    for label, (w, wo) in found.items():
        a, b = _final(w), _final(wo)
        ok &= b <= a - 0.3
        values[f"{label} with"], values[f"{label} without"] = a, b
        seeds[f"{label} with"], seeds[f"{label} without"] = len(w), len(wo)
    return Measurement(ok, values, "without <= with - 0.3 for each algorithm", seeds, threshold=0.3, missing=missing)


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
    first = float(np.mean(first_means(runs, "success_rate", 3)))
    last = _final(runs)
    return Measurement(
        last >= first + 0.3,
        {"first 3 evaluations": first, f"last {LAST}": last},
        "last >= first + 0.3",
        {parts[0][0].label or parts[0][0].name: len(runs)},
        threshold=0.3,
    )
