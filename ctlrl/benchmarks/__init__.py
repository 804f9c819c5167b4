"""``ctlrl bench``: the project measured against its own baseline and its peers, in one run.

Each benchmark returns records ``{name, value, unit, baseline, ratio, peak_rss_mb}``: ``value``
is ctlrl's number, ``baseline`` the comparison measured in the same process (a plain
per-element loop over the same equations, or a peer library), ``ratio`` value / baseline
(higher is better for rates).
"""

from __future__ import annotations

from ..errors import UsageError
from . import agents, stl, systems, threads  # noqa: F401  (registers the benchmarks; torch and numba with them)
from .base import BENCHES, Record, load, markdown

__all__ = ["BENCHES", "Record", "load", "markdown", "run"]


def run(only: str | None = None) -> list[Record]:
    if only is not None and only not in BENCHES:
        raise UsageError(f"no benchmark group {only!r}; groups: {', '.join(sorted(BENCHES))}")
    out = []
    for group, fns in sorted(BENCHES.items()):
        if only is None or group == only:
            for fn in fns:
                out.extend(fn())
    return out
