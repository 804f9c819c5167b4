"""Read-only views of stored results, for figures and claims.

Two sources answer the same questions: the results database (``StoreResults``, here) and a
committed reference file (``reference.ReferenceResults``), so that the claims table can be
evaluated from a fresh clone with no database at all.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

from .errors import CtlrlError
from .provenance import machine_key, run_machine
from .spec import load
from .stats import CONFIDENCE, t_quantile
from .store import Store

if TYPE_CHECKING:
    from .spec import Catalog, Experiment


class MissingRuns(CtlrlError):
    """A figure or claim needs runs the results do not have; the message says how to make them."""

    def __init__(self, experiments: list[str], profile: str, source: str, hint: str = ""):
        self.experiments, self.profile = experiments, profile
        cmds = "; ".join(f"ctlrl run {e} --profile {profile}" for e in experiments)
        super().__init__(
            f"no finished runs of {', '.join(experiments)} at profile {profile!r} in {source}{hint or ''}; "
            f"to make them: {cmds}"
        )


@dataclass
class RunResult:
    """One finished run as figures and claims read it: its config, summary, curves and evaluations."""

    experiment: str
    variant: str
    profile: str
    seed: int
    run_id: str
    summary: dict[str, float]
    curves: dict[str, list[tuple[int, float]]] = field(repr=False)
    points: dict[str, list[float]] = field(repr=False)
    metrics: dict[str, list[float]] = field(repr=False)
    system: dict = field(default_factory=dict, repr=False)  # the run's system config (name, params)
    machine: str = ""  # provenance.machine_key of the machine type that computed it

    def curve(self, metric: str) -> tuple[np.ndarray, np.ndarray]:
        """(steps, values) of ``metric``'s curve; empty arrays where the run has none."""
        rows = self.curves.get(metric, [])
        return np.array([s for s, _ in rows], dtype=int), np.array([v for _, v in rows], dtype=float)

    def values(self, metric: str) -> np.ndarray:
        """The curve's values in step order; a ValueError naming the run and the metric when it has none (a
        claim's check then reads 'error', not a result)."""
        v = self.curve(metric)[1]
        if not len(v):
            raise ValueError(f"{self.experiment}/{self.variant} seed {self.seed} has no {metric!r} curve")
        return v

    def evaluation(self, metric: str) -> np.ndarray:
        """The per-grid-point values of ``metric`` (empty where the run has none)."""
        return np.asarray(self.metrics.get(metric, []), dtype=float)

    def axis(self, name: str) -> np.ndarray:
        """The grid points' values on axis ``name`` (empty where the run has none)."""
        return np.asarray(self.points.get(name, []), dtype=float)


class Results(Protocol):
    """What figures and claims read: a database's runs (StoreResults) or a reference's (ReferenceResults)."""

    source: str
    catalog: Catalog  # the experiments these results are read against: which figure draws which, labels

    def runs(self, experiment: str, profile: str) -> list[RunResult]:
        """Finished runs of one experiment at one profile, ordered by variant and seed."""

    def experiments(self, profile: str) -> set[str]:
        """The experiments with at least one finished run at ``profile``."""

    def failures(self, experiment: str, profile: str) -> list[dict]:
        """The runs of one experiment that failed (diverged, or raised): experiment, variant, seed, error."""


def default_catalog():
    """The experiments file's catalog (spec.load), for results read without one."""
    return load()


LIVE = ("finished", "running", "interrupted")  # what a live view reads: the curves a run has stored so far


class StoreResults:
    """Finished runs in the database whose config is the catalog's current one (a run made before its
    experiment, or the code version, changed is kept in the store but not shown), computed with
    ``execution`` (spec.Experiment.runs; default: native on the CPU, what figures and claims read).
    ``statuses=LIVE`` also reads running and interrupted runs up to their last stored point (a live
    figure; claims read finished runs only)."""

    def __init__(
        self,
        store: Store,
        catalog: Catalog | None = None,
        execution: dict | None = None,
        statuses: tuple[str, ...] = ("finished",),
    ):
        self.store, self.source = store, str(store.path)
        self.catalog = catalog if catalog is not None else default_catalog()
        self.execution = execution or {}
        self.statuses = statuses
        self.machines: dict[str, dict] = {}  # machine key -> machine type, of the runs read so far

    def _current(self, row: dict) -> bool:
        if row["experiment"] not in self.catalog.experiments:
            return False
        exp = self.catalog[row["experiment"]]
        if row["variant"] not in exp.variant_names:
            return False
        return exp.runs(row["profile"], [row["seed"]], [row["variant"]], self.execution)[0].id == row["id"]

    def machine(self, row: dict) -> dict:
        """The machine type a row was computed on (rows before schema 4: this machine's, as exports assumed)."""
        return json.loads(row["machine"]) if row.get("machine") else run_machine(self.execution)

    def _rows(self, experiment: str | None, profile: str) -> list[dict]:
        rows = [r for st in self.statuses for r in self.store.runs(experiment=experiment, profile=profile, status=st)]
        return sorted((r for r in rows if self._current(r)), key=lambda r: (r["experiment"], r["variant"], r["seed"]))

    def experiments(self, profile: str) -> set[str]:
        """The experiments with finished runs at ``profile``."""
        return {row["experiment"] for row in self._rows(None, profile)}

    def failures(self, experiment: str, profile: str) -> list[dict]:
        """The stored rows of the current runs of ``experiment`` that failed (a divergence is a result too)."""
        return [
            row
            for row in self.store.runs(experiment=experiment, profile=profile, status="failed")
            if self._current(row)
        ]

    def runs(self, experiment: str, profile: str) -> list[RunResult]:
        """The finished runs of ``experiment`` at ``profile``, with their curves and evaluations."""
        out = []
        for row in self._rows(experiment, profile):
            points, metrics = self.store.evaluations(row["id"])
            machine = self.machine(row)
            self.machines[machine_key(machine)] = machine
            out.append(
                RunResult(
                    row["experiment"],
                    row["variant"],
                    row["profile"],
                    row["seed"],
                    row["id"],
                    self.store.summary(row["id"]),
                    self.store.curves(row["id"]),
                    points,
                    metrics,
                    json.loads(row["config"])["system"],
                    machine_key(machine),
                )
            )
        return out

    def executions(self, profile: str) -> list[dict]:
        """The executions (native CPU first) of the profile's stored runs."""
        found = {
            json.dumps(json.loads(row["config"]).get("execution", {}), sort_keys=True)
            for row in self.store.runs(profile=profile)
        }
        return [json.loads(e) for e in sorted(found | {"{}"}, key=lambda e: (e != "{}", e))]


DATA_ACCESS = ("summary", "curves", "metrics", "points", "curve", "values", "evaluation", "axis")


class _Watched:
    """A run that notes (experiment, variant) in ``seen`` when its numbers are read."""

    def __init__(self, run: RunResult, seen: set):
        self._run, self._seen = run, seen

    def __getattr__(self, name):
        if name in DATA_ACCESS:
            self._seen.add((self._run.experiment, self._run.variant))
        return getattr(self._run, name)


class Recording:
    """A results view that records in ``seen`` the (experiment, variant) whose numbers a reader (a claim's
    check) reads: the variants a verdict rests on, for the declared-seeds check and ``ctlrl plan``."""

    def __init__(self, results: Results, seen: set):
        self._results, self._seen = results, seen

    def runs(self, experiment: str, profile: str):
        """The runs, each remembering which of its values a reader looked at."""
        return [_Watched(r, self._seen) for r in self._results.runs(experiment, profile)]

    def __getattr__(self, name):
        return getattr(self._results, name)


def require(results: Results, experiment: str, profile: str) -> list[RunResult]:
    """The runs of ``experiment`` at ``profile``; MissingRuns naming the command that makes them when none."""
    runs = results.runs(experiment, profile)
    if not runs:
        raise MissingRuns([experiment], profile, results.source)
    return runs


def variant_runs(results: Results, profile: str, experiment: str, *variants: str) -> list[list[RunResult]]:
    """The runs of each named variant of one experiment; MissingRuns naming it when any has none."""
    runs = results.runs(experiment, profile)
    out = [[r for r in runs if r.variant == v] for v in variants]
    if not all(out):
        raise MissingRuns([experiment], profile, results.source)
    return out


def feeding(results: Results, figure: str, profile: str) -> list[tuple[Experiment, dict[str, list[RunResult]]]]:
    """What figure ``figure`` draws, as experiments.yaml declares it (``figures:`` of an experiment or of
    a variant): each experiment with the finished runs of its variants that feed the figure, by variant."""
    out = []
    for exp in results.catalog.feeding(figure):
        runs = by_variant([r for r in results.runs(exp.name, profile) if r.variant in exp.feeds(figure)])
        out.append((exp, {v: runs[v] for v in exp.feeds(figure) if v in runs}))
    return out


def variant_systems(results: Results, figure: str, profile: str, algo: str) -> dict[str, dict]:
    """The resolved ``system.params`` of each variant of the experiments running ``algo`` that figure
    ``figure`` declares (e.g. the xi of each pre-trained basis network: figure 3.4, algo naf)."""
    return {
        v: exp.system_params(v, profile)
        for exp in results.catalog.feeding(figure)
        if exp.algo == algo
        for v in exp.feeds(figure)
    }


def mean_interval(
    runs: list[RunResult], metric: str, skip_nan: bool = False, window: int = 1
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Curves of one metric across seeds, on the steps every seed has: (steps, mean, half-width of the 95%
    Student-t interval of the mean (ddof 1; NaN below two seeds), seeds counted): the interval the verdicts
    use (claims/rule.py). With ``skip_nan`` a step's mean is over the seeds that have a value there (NaN only
    where none has). ``window`` > 1 (figures only): each seed's curve first replaced by its trailing mean
    over that many points (fewer at the start), so the band is the interval of the smoothed curves."""
    curves = [r.curve(metric) for r in runs]
    common = sorted(set.intersection(*(set(s.tolist()) for s, _ in curves)))
    values = np.array([[dict(zip(s.tolist(), v))[k] for k in common] for s, v in curves], dtype=float)
    if window > 1:
        values = np.where(np.isnan(values), np.nan, trailing_mean(values, window))  # a gap stays a gap
    if not skip_nan:
        values = np.where(np.isnan(values).any(0), np.nan, values)  # a NaN anywhere: NaN there, as a plain mean
    n = np.isfinite(values).sum(0)
    m, half = np.full(len(common), np.nan), np.full(len(common), np.nan)
    seen, spread = n > 0, n > 1
    m[seen] = np.nanmean(values[:, seen], 0)
    if spread.any():
        q = np.array([t_quantile((1 + CONFIDENCE) / 2, k - 1) for k in n[spread]])
        half[spread] = q * np.nanstd(values[:, spread], 0, ddof=1) / np.sqrt(n[spread])
    return np.array(common), m, half, n


def trailing_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Each row's mean over its last ``window`` columns up to each column (fewer at the start) [seeds, steps]."""
    c = np.cumsum(np.nan_to_num(values), 1)
    k = np.cumsum(np.isfinite(values), 1)
    c = np.concatenate([np.zeros((len(values), 1)), c], 1)
    k = np.concatenate([np.zeros((len(values), 1)), k], 1)
    hi = np.arange(1, values.shape[1] + 1)
    lo = np.maximum(hi - window, 0)
    count = k[:, hi] - k[:, lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, (c[:, hi] - c[:, lo]) / count, np.nan)


def last_means(runs: list[RunResult], metric: str, n: int) -> np.ndarray:
    """Each run's mean of ``metric`` over its last ``n`` evaluations: the per-seed 'final value' of a claim."""
    return np.array([float(np.mean(r.values(metric)[-n:])) for r in runs])


def first_means(runs: list[RunResult], metric: str, n: int) -> np.ndarray:
    """Each run's mean of ``metric`` over its first ``n`` evaluations."""
    return np.array([float(np.mean(r.values(metric)[:n])) for r in runs])


def by_variant(runs: list[RunResult]) -> dict[str, list[RunResult]]:
    """The runs grouped by variant, in their order."""
    out: dict[str, list[RunResult]] = {}
    for r in runs:
        out.setdefault(r.variant, []).append(r)
    return out
