"""Read-only views of stored results, for figures and claims.

Two sources answer the same questions: the results database (``StoreResults``) and a
committed reference file (``ReferenceResults``, see reference.py), so that the claims table
can be evaluated from a fresh clone with no database at all.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np

from .errors import CtlrlError
from .store import Store


class MissingRuns(CtlrlError):
    """A figure or claim needs runs the results do not have; the message says how to make them."""

    def __init__(self, experiments: list[str], profile: str, source: str):
        self.experiments, self.profile = experiments, profile
        cmds = "; ".join(f"ctlrl run {e} --profile {profile}" for e in experiments)
        super().__init__(f"no finished runs of {', '.join(experiments)} at profile {profile!r} in {source}; "
                         f"to make them: {cmds}")


@dataclass
class RunResult:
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

    def curve(self, metric: str) -> tuple[np.ndarray, np.ndarray]:
        rows = self.curves.get(metric, [])
        return np.array([s for s, _ in rows], dtype=int), np.array([v for _, v in rows], dtype=float)

    def evaluation(self, metric: str) -> np.ndarray:
        return np.asarray(self.metrics.get(metric, []), dtype=float)

    def axis(self, name: str) -> np.ndarray:
        return np.asarray(self.points.get(name, []), dtype=float)


class Results(Protocol):
    source: str

    def runs(self, experiment: str, profile: str) -> list[RunResult]:
        """Finished runs of one experiment at one profile, ordered by variant and seed."""

    def experiments(self, profile: str) -> set[str]:
        """The experiments with at least one finished run at ``profile``."""


class StoreResults:
    """Finished runs in the database; with a catalog, only those whose config is the catalog's current one
    (a run made before its experiment, or the code version, changed is kept in the store but not shown)."""

    def __init__(self, store: Store, catalog=None):
        self.store, self.source, self.catalog = store, str(store.path), catalog

    def _current(self, row: dict) -> bool:
        if self.catalog is None or row["experiment"] not in self.catalog.experiments:
            return self.catalog is None
        exp = self.catalog[row["experiment"]]
        if row["variant"] not in exp.variant_names:
            return False
        return exp.runs(row["profile"], [row["seed"]], [row["variant"]])[0].id == row["id"]

    def experiments(self, profile: str) -> set[str]:
        return {row["experiment"] for row in self.store.runs(profile=profile, status="finished") if self._current(row)}

    def runs(self, experiment: str, profile: str) -> list[RunResult]:
        out = []
        for row in self.store.runs(experiment=experiment, profile=profile, status="finished"):
            if not self._current(row):
                continue
            points, metrics = self.store.evaluations(row["id"])
            out.append(RunResult(row["experiment"], row["variant"], row["profile"], row["seed"], row["id"],
                                 self.store.summary(row["id"]), self.store.curves(row["id"]), points, metrics,
                                 json.loads(row["config"])["system"]))
        return out


class ReferenceResults:
    def __init__(self, path: str | Path):
        self.source = str(path)
        self.data = json.loads(Path(path).read_text())

    def experiments(self, profile: str) -> set[str]:
        return {r["experiment"] for r in self.data["runs"]} if self.data.get("profile") == profile else set()

    def runs(self, experiment: str, profile: str) -> list[RunResult]:
        if self.data.get("profile") != profile:
            return []
        out = []
        for r in self.data["runs"]:
            if r["experiment"] != experiment:
                continue
            curves = {m: list(zip(c["step"], c["value"])) for m, c in r["curves"].items()}
            out.append(RunResult(r["experiment"], r["variant"], profile, r["seed"], r["run_id"], r["summary"],
                                 curves, r["evaluations"]["points"], r["evaluations"]["metrics"], r.get("system", {})))
        return sorted(out, key=lambda x: (x.variant, x.seed))


def require(results: Results, experiment: str, profile: str) -> list[RunResult]:
    runs = results.runs(experiment, profile)
    if not runs:
        raise MissingRuns([experiment], profile, results.source)
    return runs


def by_variant(runs: list[RunResult]) -> dict[str, list[RunResult]]:
    out: dict[str, list[RunResult]] = {}
    for r in runs:
        out.setdefault(r.variant, []).append(r)
    return out
