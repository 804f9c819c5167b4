"""Learning curves across seeds: mean and standard deviation on the steps every seed has, drawn shaded."""

from __future__ import annotations

import numpy as np

from ..results import RunResult, mean_std


def shaded(
    ax,
    runs: list[RunResult],
    metric: str,
    label: str,
    x_per_step: float = 1.0,
    bounds: tuple[float, float] | None = None,
    skip_nan: bool = False,
):
    """One curve: the mean over ``runs`` with +- one standard deviation shaded; x = step * ``x_per_step``.
    ``bounds``: the metric's range (a share: (0, 1)), which the band is clipped to. ``skip_nan``: a step's
    mean over the seeds that have a value there (e.g. the reward of the satisfying trajectories, which a
    seed lacks where none satisfies), marked with dots so that a step between gaps stays visible."""
    steps, m, s = mean_std(runs, metric, skip_nan=skip_nan)
    seeds = f"{len(runs)} seed{'' if len(runs) == 1 else 's'}"
    (line,) = ax.plot(steps * x_per_step, m, marker="." if skip_nan else None, ms=3, label=f"{label} ({seeds})")
    low, high = m - s, m + s
    if bounds is not None:
        low, high = np.clip(low, *bounds), np.clip(high, *bounds)
    ax.fill_between(steps * x_per_step, low, high, color=line.get_color(), alpha=0.2)
    return line
