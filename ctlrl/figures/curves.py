"""Learning curves across seeds: the mean on the steps every seed has, with the 95% Student-t interval of
the mean shaded, the interval every verdict reads (claims/rule.py)."""

from __future__ import annotations

import numpy as np

from ..results import RunResult, mean_interval

BAND = "95% t-interval of the mean"


def shaded(
    ax,
    runs: list[RunResult],
    metric: str,
    label: str,
    x_per_step: float = 1.0,
    bounds: tuple[float, float] | None = None,
    skip_nan: bool = False,
):
    """One curve: the mean over ``runs`` with its 95% t-interval shaded (none with one seed; the legend
    says which); x = step * ``x_per_step``. With two seeds the interval is 6.4 times their gap wide (t = 12.7
    at one degree of freedom), so each seed is drawn thin as well and the axes follow the curves, not the
    band, which the axes cut. ``bounds``: the metric's range (a share: (0, 1)), which the
    band is clipped to. ``skip_nan``: a step's mean over the seeds that have a value there (e.g. the reward
    of the satisfying trajectories, which a seed lacks where none satisfies), marked with dots so that a
    step between gaps stays visible."""
    steps, m, half, _ = mean_interval(runs, metric, skip_nan=skip_nan)
    n = len(runs)
    what = f"{n} seeds, {BAND}" if n > 1 else "1 seed, no interval"
    if n == 2:
        what += ", seeds thin, band cut by the axes"
    x = steps * x_per_step
    (line,) = ax.plot(x, m, marker="." if skip_nan else None, ms=3, label=f"{label} ({what})")
    low, high = m - half, m + half
    if bounds is not None:
        low, high = np.clip(low, *bounds), np.clip(high, *bounds)
    if n == 2:
        for run in runs:
            s, v = run.curve(metric)
            ax.plot(s * x_per_step, v, color=line.get_color(), lw=0.6, alpha=0.7)
        curves_only = ax.dataLim.frozen()
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2)
        ax.dataLim.set(curves_only)  # the axes scale to the curves
    elif n > 1:
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2)
    return line
