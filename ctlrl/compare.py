"""``ctlrl compare A B``: two sets of results side by side, claim by claim and in aggregate.

A and B are each a results database or a reference file/folder (two stores, two profiles of one store,
or a store against a reference). Per claim: both verdicts and the change of each test's estimate. In
aggregate, as rliable (Agarwal et al., 2021) made standard, over the tasks (experiment/variant) both hold:

- a run's score is its final value (the mean of the last ``FINAL_SHARE`` of its evaluations, at least
  one) of the curve its claims read (watch.PREFERRED: the latest-state reward, the success rate, ...),
  min-max normalised per task over the runs of A and B together, so that tasks of other scales weigh alike;
- the interquartile mean (IQM) of the normalised scores, and the performance profile (the share of runs
  above tau, for tau in PROFILE_TAUS), each with a 95% stratified bootstrap interval (runs resampled
  within each task, ``BOOTSTRAP`` times, seeded: the same numbers every time);
- the probability of improvement P(A > B): per task the Mann-Whitney probability that a run of A
  scores above a run of B (ties a half), averaged over tasks, with the same bootstrap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .watch import choose_metric

FINAL_SHARE = 0.1
BOOTSTRAP = 2000
PROFILE_TAUS = (0.25, 0.5, 0.75)
SEED = 2023


def iqm(x: np.ndarray) -> float:
    """The mean of the middle 50% of ``x`` (rliable's interquartile mean: a quarter trimmed at each end)."""
    x = np.sort(np.asarray(x, float).ravel())
    n = len(x)
    lo, hi = int(np.floor(0.25 * n)), int(np.ceil(0.75 * n))
    return float(x[lo:hi].mean()) if hi > lo else float(x.mean())


def improvement(a: np.ndarray, b: np.ndarray) -> float:
    """P(X > Y) + P(X = Y) / 2 for X from ``a`` and Y from ``b`` (the Mann-Whitney U over len(a) len(b))."""
    a, b = np.asarray(a, float)[:, None], np.asarray(b, float)[None, :]
    return float(((a > b) + 0.5 * (a == b)).mean())


def stratified_bootstrap(tasks: list[tuple[np.ndarray, np.ndarray]], statistic, reps: int = BOOTSTRAP):
    """The statistic of (A's runs per task, B's runs per task) and its 95% percentile interval, resampling
    runs with replacement within each task and each side."""
    rng = np.random.default_rng(SEED)
    point = statistic(tasks)
    draws = []
    for _ in range(reps):
        draws.append(statistic([(rng.choice(a, len(a)), rng.choice(b, len(b))) for a, b in tasks]))
    lo, hi = np.percentile(draws, [2.5, 97.5], axis=0)
    return point, lo, hi


@dataclass
class Aggregates:
    metric_by_task: dict[str, str]
    tasks: list[tuple[np.ndarray, np.ndarray]]  # normalised scores (A, B) per task
    iqm: tuple  # ((IQM A, lo, hi), (IQM B, lo, hi))
    profile: dict[float, tuple]  # tau -> ((share A, lo, hi), (share B, lo, hi))
    improvement: tuple  # (P(A > B), lo, hi)


def final_value(run, metric: str) -> float:
    v = run.values(metric)
    return float(np.nanmean(v[-max(1, round(FINAL_SHARE * len(v))) :]))


def scores(a_results, a_profile: str, b_results, b_profile: str):
    """{task: (metric, A's final values, B's)} for every experiment/variant with finished runs in both."""
    out = {}
    for name in sorted(a_results.experiments(a_profile) & b_results.experiments(b_profile)):
        by_a, by_b = {}, {}
        for r in a_results.runs(name, a_profile):
            by_a.setdefault(r.variant, []).append(r)
        for r in b_results.runs(name, b_profile):
            by_b.setdefault(r.variant, []).append(r)
        for variant in sorted(by_a.keys() & by_b.keys()):
            metric = choose_metric(by_a[variant][0].curves, None)
            if metric is None or any(metric not in r.curves for r in by_a[variant] + by_b[variant]):
                continue
            out[f"{name}/{variant}"] = (
                metric,
                np.array([final_value(r, metric) for r in by_a[variant]]),
                np.array([final_value(r, metric) for r in by_b[variant]]),
            )
    return out


def aggregate(raw: dict) -> Aggregates | None:
    """The normalised scores and the rliable aggregates of ``scores``' output (None when no task is shared)."""
    tasks, metrics = [], {}
    for task, (metric, a, b) in raw.items():
        both = np.concatenate([a, b])
        lo, hi = np.nanmin(both), np.nanmax(both)
        scale = hi - lo if hi > lo else 1.0
        tasks.append(((a - lo) / scale, (b - lo) / scale))
        metrics[task] = metric
    if not tasks:
        return None

    def iqms(ts):
        return np.array([iqm(np.concatenate([a for a, _ in ts])), iqm(np.concatenate([b for _, b in ts]))])

    def shares(ts):
        a, b = np.concatenate([a for a, _ in ts]), np.concatenate([b for _, b in ts])
        return np.array([[np.mean(a > t), np.mean(b > t)] for t in PROFILE_TAUS])

    def poi(ts):
        return np.mean([improvement(a, b) for a, b in ts])

    (i, ilo, ihi), (s, slo, shi), (p, plo, phi) = (stratified_bootstrap(tasks, f) for f in (iqms, shares, poi))
    return Aggregates(
        metrics,
        tasks,
        ((i[0], ilo[0], ihi[0]), (i[1], ilo[1], ihi[1])),
        {t: ((s[k, 0], slo[k, 0], shi[k, 0]), (s[k, 1], slo[k, 1], shi[k, 1])) for k, t in enumerate(PROFILE_TAUS)},
        (p, plo, phi),
    )


def claim_deltas(a_verdicts, b_verdicts) -> list[dict]:
    """Per claim measured on both sides: the two statuses and, per test, both estimates and B - A."""
    b_by_id = {v.claim.id: v for v in b_verdicts}
    out = []
    for va in a_verdicts:
        vb = b_by_id.get(va.claim.id)
        if vb is None:
            continue
        tests_b = {t.name: t for t in (vb.measurement.tests if vb.measurement else ())}
        tests = [
            (t.name, t.estimate, tests_b[t.name].estimate)
            for t in (va.measurement.tests if va.measurement else ())
            if t.name in tests_b
        ]
        out.append({"claim": va.claim.id, "a": va.status, "b": vb.status, "tests": tests})
    return out
