"""Learning curves across seeds: the mean on the steps every seed has, with the 95% Student-t interval of
the mean shaded, the interval every verdict reads (claims/rule.py)."""

from __future__ import annotations

import numpy as np

from ..results import RunResult, mean_interval, trailing_mean

BAND = "95% t-interval of the mean"


def shaded(
    ax,
    runs: list[RunResult],
    metric: str,
    label: str,
    x_per_step: float = 1.0,
    bounds: tuple[float, float] | None = None,
    skip_nan: bool = False,
    window: int = 1,
):
    """One curve: the mean over ``runs`` with its 95% t-interval shaded (none with one seed; the legend
    says which); x = step * ``x_per_step``. With two seeds the interval is 6.4 times their gap wide (t = 12.7
    at one degree of freedom), so each seed is drawn thin as well and the axes follow the curves, not the
    band, which the axes cut. ``bounds``: the metric's range (a share: (0, 1)), which the
    band is clipped to. ``skip_nan``: a step's mean over the seeds that have a value there (e.g. the reward
    of the satisfying trajectories, which a seed lacks where none satisfies), marked with dots so that a
    step between gaps stays visible. ``window``: each seed's trailing mean over that many points first
    (results.trailing_mean; the caller says so on the axis). A curve with no value at any step is
    named in the panel, so that a legend entry without a line is not left unexplained."""
    steps, m, half, _ = mean_interval(runs, metric, skip_nan=skip_nan, window=window)
    n = len(runs)
    what = f"{n} seeds, {BAND}" if n > 1 else "1 seed, no interval"
    if n == 2:
        what += ", seeds thin, band cut by the axes"
    x = steps * x_per_step
    (line,) = ax.plot(x, m, marker="." if skip_nan else None, ms=3, label=f"{label} ({what})")
    if not np.isfinite(m).any():
        empty = sum(t.get_gid() == "no-value" for t in ax.texts)
        ax.text(
            0.02,
            0.95 - 0.08 * empty,
            f"{label}: no value at any step",
            transform=ax.transAxes,
            fontsize=7,
            va="top",
            color=line.get_color(),
            gid="no-value",
        )
    low, high = m - half, m + half
    if bounds is not None:
        low, high = np.clip(low, *bounds), np.clip(high, *bounds)
    if n == 2:
        for run in runs:
            s, v = run.curve(metric)
            v = trailing_mean(np.asarray(v, float)[None], window)[0] if window > 1 else v
            ax.plot(s * x_per_step, v, color=line.get_color(), lw=0.6, alpha=0.7)
        curves_only = ax.dataLim.frozen()
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2)
        ax.dataLim.set(curves_only)  # the axes scale to the curves
    elif n > 1:
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2)
    return line


def smoothing_window(points: int, target: int = 50) -> int:
    """The trailing-mean window that leaves a curve of ``points`` about ``target`` windows long (1: none)."""
    return max(1, points // target)


def legend_below(fig, axes, ncol: int = 2) -> None:
    """One legend for the whole figure, under its panels (the entries of every panel, each label once),
    instead of one per panel over the data."""
    handles: dict[str, object] = {}
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
        if ax.get_legend():
            ax.get_legend().remove()
    if handles:
        fig.legend(
            list(handles.values()),
            list(handles),
            loc="upper center",
            bbox_to_anchor=(0.5, 0.0),
            ncol=min(ncol, len(handles)),
            fontsize=8,
            frameon=False,
        )
