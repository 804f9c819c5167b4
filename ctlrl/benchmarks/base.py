"""The benchmark records and their registry: ``bench`` registers a function per group; ``rate`` measures."""

from __future__ import annotations

import json
import os
import resource
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass


@dataclass
class Record:
    name: str
    value: float
    unit: str
    baseline: float | None
    baseline_name: str
    ratio: float | None
    peak_rss_mb: float

    def as_dict(self) -> dict:
        return asdict(self)


BENCHES: dict[str, list[Callable[[], list[Record]]]] = {}


def bench(group: str):
    def register(fn):
        BENCHES.setdefault(group, []).append(fn)
        return fn

    return register


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def rate(fn: Callable[[], int], min_time: float | None = None) -> float:
    """Items per second of ``fn`` (which returns how many items it did), best of three timings
    of at least ``min_time`` seconds each (CTLRL_BENCH_MIN_TIME, default 0.3)."""
    if min_time is None:
        min_time = float(os.environ.get("CTLRL_BENCH_MIN_TIME", "0.3"))
    fn()  # warm-up
    best = 0.0
    for _ in range(3):
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < min_time:
            n += fn()
        best = max(best, n / (time.perf_counter() - t0))
    return best


def record(name: str, value: float, unit: str, baseline: float | None, baseline_name: str) -> Record:
    ratio = value / baseline if baseline else None
    return Record(name, value, unit, baseline, baseline_name, ratio, peak_rss_mb())


def load(path) -> list[Record]:
    """The records of a stored ``ctlrl bench --json`` run (one JSON object per line)."""
    from pathlib import Path

    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip()]
    return [Record(**json.loads(ln)) for ln in lines]


def _num(v: float) -> str:
    return f"{v:,.0f}" if abs(v) >= 100 else f"{v:.3g}"


def markdown(records: list[Record]) -> str:
    """The records as docs/speed.md's table: value, the baseline measured beside it, their ratio, peak RSS."""
    rows = ["| record | ctlrl | unit | baseline (same run) | ratio | peak RSS MB |", "|---|---|---|---|---|---|"]
    for r in records:
        base = f"{_num(r.baseline)} ({r.baseline_name})" if r.baseline else "-"
        ratio = f"{r.ratio:.3g}x" if r.ratio else "-"
        rows.append(f"| `{r.name}` | {_num(r.value)} | {r.unit} | {base} | {ratio} | {r.peak_rss_mb:.0f} |")
    return "\n".join(rows) + "\n"
