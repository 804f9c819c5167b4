"""``ctlrl watch`` and ``ctlrl status``: the learning curves of an experiment's runs as they grow, and each
stored run's state, from what the store holds.

The store commits each evaluation as a run goes (runner.Driver), so a live view needs no logger of its
own: every refresh reads each run's stored curve and draws it as a text sparkline with its last and best
value, beside the run's progress and time left. Chosen over a TensorBoard export: no dependency, it works
over ssh, and the same rows are what ``ctlrl plot --running`` draws as a figure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .results import LIVE, StoreResults
from .store import Store, alive, progress

BARS = "▁▂▃▄▅▆▇█"
PREFERRED = ("average_latest_reward", "success_rate", "average_reward", "return", "score")


@dataclass
class Row:
    run: str  # experiment/variant seed s
    status: str
    steps: str  # done / total
    metric: str
    last: float | None
    best: float | None
    curve: str  # sparkline over the stored evaluations
    left_s: float | None


def sparkline(values: np.ndarray, width: int = 32) -> str:
    """``values`` (oldest first) as at most ``width`` bars, each the mean of its share of the points."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if not len(v):
        return ""
    chunks = np.array_split(v, min(width, len(v)))
    m = np.array([c.mean() for c in chunks])
    lo, hi = m.min(), m.max()
    scaled = np.zeros(len(m), int) if hi == lo else np.round((m - lo) / (hi - lo) * (len(BARS) - 1)).astype(int)
    return "".join(BARS[i] for i in scaled)


def choose_metric(curves: dict, metric: str | None) -> str | None:
    if metric is not None:
        return metric if metric in curves else None
    return next((m for m in PREFERRED if m in curves), next((m for m in sorted(curves) if "/" not in m), None))


def rows(store: Store, catalog, experiment: str, profile: str, metric: str | None = None) -> list[Row]:
    """One row per stored run of ``experiment`` at ``profile`` (finished, running or interrupted)."""
    catalog[experiment]  # an unknown experiment: exit 2, naming it
    results = StoreResults(store, catalog, statuses=LIVE)
    by_id = {r["id"]: r for r in store.runs(experiment=experiment, profile=profile)}
    out = []
    for run in results.runs(experiment, profile):
        row = by_id[run.run_id]
        name = choose_metric(run.curves, metric)
        values = run.values(name) if name and run.curves.get(name) else np.array([])
        total = (catalog[experiment].resolve(run.variant, profile).get("protocol") or {}).get("steps", "?")
        status = row["status"] if row["status"] != "running" or alive(row) else "stale"
        _, left = progress(row)
        out.append(
            Row(
                f"{run.experiment}/{run.variant} seed {run.seed}",
                status,
                f"{row['steps_done'] or 0}/{total}",
                name or "-",
                float(values[-1]) if len(values) else None,
                float(np.nanmax(values)) if len(values) else None,
                sparkline(values),
                left,
            )
        )
    return out


STATUS_COLUMNS = (
    "experiment",
    "variant",
    "profile",
    "seed",
    "status",
    "steps",
    "wall s",
    "left",
    "threads",
    "commit",
    "id",
    "error",
)


def status_rows(store: Store, experiment: str | None = None, profile: str | None = None) -> list[tuple[str, ...]]:
    """``ctlrl status``'s rows (STATUS_COLUMNS): a running run's wall time so far and the time left at its rate,
    ``stale`` where its driver is gone, a copy's source, and stage 2's fallback solves (agents/stage2.py)."""
    rows = []
    for r in store.runs(experiment=experiment, profile=profile):
        note = (r["error"] or "").splitlines()[0][:60] if r["error"] else ""
        if r["copied_from"]:
            note = f"copy of {r['copied_from']} (the same computation)"
        summary = store.summary(r["id"]) if r["status"] == "finished" else {}
        if summary.get("fallback_solves"):  # stage 2's departure from (3.7), counted
            note = (note + "; " if note else "") + (
                f"stage-2 fallback to sum w_j mu_j: {summary['fallback_solves']:.0f} "
                f"solves on {summary['fallback_systems']:.0f} systems"
            )
        status, (wall, left) = r["status"], progress(r)
        if status == "running" and not alive(r):
            status, left = "stale", None  # its driver is gone; 'ctlrl run' resumes it
        rows.append(
            (
                r["experiment"],
                r["variant"],
                r["profile"],
                str(r["seed"]),
                status,
                str(r["steps_done"]),
                f"{wall:.1f}",
                "" if left is None else f"~{left / 60:.0f} min",
                r["threads"] or "",
                (r["git_commit"] or "")[:10],
                r["id"],
                note,
            )
        )
    return rows
