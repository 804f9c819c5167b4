"""Learning curves across seeds: mean and standard deviation on the steps every seed has, drawn shaded."""
from __future__ import annotations

from ..results import RunResult, mean_std


def shaded(ax, runs: list[RunResult], metric: str, label: str, x_per_step: float = 1.0):
    """One curve: the mean over ``runs`` with +- one standard deviation shaded; x = step * ``x_per_step``."""
    steps, m, s = mean_std(runs, metric)
    seeds = f"{len(runs)} seed{'' if len(runs) == 1 else 's'}"
    line, = ax.plot(steps * x_per_step, m, label=f"{label} ({seeds})")
    ax.fill_between(steps * x_per_step, m - s, m + s, color=line.get_color(), alpha=0.2)
    return line
