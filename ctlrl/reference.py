"""Stored metrics committed to the repository, and the regression check against them.

``results/reference/<profile>.json`` holds, for every finished run of that profile, its
summary, curves and per-grid-point evaluations, as sorted, indented JSON (floats written with
their shortest round-tripping repr, so a diff shows exactly which number moved).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from .provenance import machine_type
from .results import StoreResults

REFERENCE_DIR = Path("results") / "reference"
RTOL, ATOL = 1e-6, 1e-9  # across machine types; on the same machine type the check is exact


def reference_path(profile: str) -> Path:
    return REFERENCE_DIR / f"{profile}.json"


def build(store, catalog, profile: str) -> dict:
    results = StoreResults(store, catalog)
    runs = []
    for exp in catalog:
        for r in results.runs(exp.name, profile):
            runs.append({
                "experiment": r.experiment, "variant": r.variant, "seed": r.seed, "run_id": r.run_id,
                "summary": r.summary,
                "curves": {m: {"step": [s for s, _ in rows], "value": [v for _, v in rows]}
                           for m, rows in sorted(r.curves.items())},
                "evaluations": {"points": r.points, "metrics": r.metrics},
                "system": r.system,
            })
    runs.sort(key=lambda r: (r["experiment"], r["variant"], r["seed"]))
    failed = [{"experiment": row["experiment"], "variant": row["variant"], "seed": row["seed"],
               "error": (row["error"] or "").splitlines()[0]}
              for exp in catalog for row in results.failures(exp.name, profile)]
    failed.sort(key=lambda r: (r["experiment"], r["variant"], r["seed"]))
    return {"profile": profile, "machine": machine_type(), "runs": runs, "failed": failed}


def _current_id(catalog, profile: str, run: dict) -> str | None:
    """The run id experiments.yaml gives this run's experiment, variant and seed now (None: gone)."""
    exp = catalog.experiments.get(run["experiment"])
    if exp is None or run["variant"] not in exp.variant_names:
        return None
    return exp.runs(profile, [run["seed"]], [run["variant"]])[0].id


def merge(fresh: dict, existing: dict, catalog, profile: str) -> tuple[dict, dict[str, int]]:
    """``fresh`` (built from the database) with the runs of ``existing`` (the reference file) that the
    database lacks, kept where their run id is still the one experiments.yaml gives (the same config and
    code version; a database that holds only the runs made since, a fresh clone's, then adds them to the
    file instead of dropping the rest). A file from another machine type keeps nothing: one reference
    holds one machine type's numbers. Failures are kept like runs, by experiment, variant and seed."""
    counts = {"database": len(fresh["runs"]), "kept": 0, "dropped": 0}
    if existing.get("machine") != fresh["machine"] or existing.get("profile") != profile:
        counts["dropped"] = len(existing.get("runs", []))
        return fresh, counts
    key = lambda r: (r["experiment"], r["variant"], r["seed"])  # noqa: E731
    have = {key(r) for r in fresh["runs"]} | {key(r) for r in fresh["failed"]}
    runs, failed = list(fresh["runs"]), list(fresh["failed"])
    for r in existing.get("runs", []):
        if key(r) in have:
            continue
        if _current_id(catalog, profile, r) == r["run_id"]:
            runs.append(r)
            counts["kept"] += 1
        else:
            counts["dropped"] += 1
    for r in existing.get("failed", []):
        if key(r) not in have and _current_id(catalog, profile, r) is not None:
            failed.append(r)
    runs.sort(key=key)
    failed.sort(key=key)
    return {**fresh, "runs": runs, "failed": failed}, counts


def _dumps(obj, depth: int = 0) -> str:
    """Sorted, indented JSON with each list of numbers on one line (one line per metric in a diff)."""
    pad, inner = " " * depth, " " * (depth + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        items = [f"{inner}{json.dumps(k)}: {_dumps(v, depth + 1)}" for k, v in sorted(obj.items())]
        return "{\n" + ",\n".join(items) + f"\n{pad}}}"
    if isinstance(obj, list) and obj and not all(isinstance(v, (int, float)) for v in obj):
        return "[\n" + ",\n".join(f"{inner}{_dumps(v, depth + 1)}" for v in obj) + f"\n{pad}]"
    return json.dumps(obj)


def write(data: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(_dumps(data) + "\n")
    tmp.replace(path)


def _num(x) -> float:
    """A stored value; None is a NaN that went through SQLite or JSON (e.g. the reward of the satisfying
    trajectories when none satisfies the formula)."""
    return math.nan if x is None else float(x)


def _close(a: float, b: float, exact: bool) -> bool:
    if exact:
        return a == b or (math.isnan(a) and math.isnan(b))
    return math.isclose(a, b, rel_tol=RTOL, abs_tol=ATOL) or (math.isnan(a) and math.isnan(b))


def _walk(prefix: str, ref, new, exact: bool, out: list[str]) -> None:
    if isinstance(ref, dict) and isinstance(new, dict):
        for k in sorted(set(ref) | set(new)):
            at = f"{prefix}.{k}" if prefix else k
            if k not in new:
                out.append(f"{at}: in the reference, not produced now")
            elif k not in ref:
                out.append(f"{at}: produced now, not in the reference")
            else:
                _walk(at, ref[k], new[k], exact, out)
    elif isinstance(ref, list) and isinstance(new, list):
        if len(ref) != len(new):
            out.append(f"{prefix}: {len(ref)} values in the reference, {len(new)} now")
            return
        bad = [i for i, (a, b) in enumerate(zip(ref, new)) if not _close(_num(a), _num(b), exact)]
        if bad:
            i = bad[0]
            out.append(f"{prefix}: {len(bad)} of {len(ref)} values differ, first [{i}]: {ref[i]!r} -> {new[i]!r}")
    elif isinstance(ref, (int, float, type(None))) and isinstance(new, (int, float, type(None))):
        if not _close(_num(ref), _num(new), exact):
            out.append(f"{prefix}: {ref!r} -> {new!r}")
    elif ref != new:
        out.append(f"{prefix}: {ref!r} -> {new!r}")


def compare(ref: dict, new: dict) -> tuple[bool, list[str]]:
    """Differences between two reference documents; exact when both come from the same machine type."""
    exact = ref.get("machine") == new.get("machine")
    diffs: list[str] = []
    key = lambda r: f"{r['experiment']}/{r['variant']}/seed{r['seed']}"  # noqa: E731
    numbers = lambda doc: {key(r): {p: r[p] for p in ("summary", "curves", "evaluations")}  # noqa: E731
                           for r in doc["runs"]}
    _walk("", numbers(ref), numbers(new), exact, diffs)
    ref_failed = {key(r): r["error"] for r in ref.get("failed", [])}
    new_failed = {key(r): r["error"] for r in new.get("failed", [])}
    for k in sorted(set(ref_failed) | set(new_failed)):  # a divergence is a result too, when it is the same one
        if ref_failed.get(k) != new_failed.get(k):
            diffs.append(f"{k}: failed {ref_failed.get(k, '(not failed)')!r} in the reference, "
                         f"{new_failed.get(k, '(not failed)')!r} now")
    return exact, diffs


LONG_COLUMNS = ["experiment", "variant", "seed", "run_id", "kind", "step", "point", "coords", "metric", "value"]


def long_rows(data: dict):
    """The runs of a built reference as long-format rows (LONG_COLUMNS): every summary value, curve point
    and per-grid-point evaluation one row (``ctlrl export --format csv``)."""
    for r in data["runs"]:
        base = {"experiment": r["experiment"], "variant": r["variant"], "seed": r["seed"], "run_id": r["run_id"]}
        for m, v in sorted(r["summary"].items()):
            yield {**base, "kind": "summary", "step": "", "point": "", "coords": "", "metric": m, "value": v}
        for m, c in r["curves"].items():
            for s, v in zip(c["step"], c["value"]):
                yield {**base, "kind": "curve", "step": s, "point": "", "coords": "", "metric": m, "value": v}
        pts = r["evaluations"]["points"]
        for m, vals in sorted(r["evaluations"]["metrics"].items()):
            for i, v in enumerate(vals):
                coords = ";".join(f"{a}={pts[a][i]:g}" for a in sorted(pts))
                yield {**base, "kind": "evaluation", "step": "", "point": i, "coords": coords, "metric": m, "value": v}
