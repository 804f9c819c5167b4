"""Chapter 5 figures: learning curves and success rates (the mean over seeds with its 95% t-interval), trajectories."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .. import stl
from ..envs.stl_robot import SIGNALS
from .curves import shaded
from .registry import MissingRuns, drawn, figure


def _panel(ax, exp, runs_by_variant: dict, metric: str, title: str, ylabel: str):
    for variant, runs in runs_by_variant.items():
        shaded(ax, runs, metric, exp.variant_label(variant), bounds=(0.0, 1.0) if metric == "success_rate" else None)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("environment steps")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)  # off the curves


def _curves(results, profile, number: str, metric: str, ylabel: str):
    """One panel per experiment the figure draws (titled by its label), one curve per variant."""
    have = [(exp, by_v) for exp, by_v in drawn(results, number, profile) if by_v]
    fig, axes = plt.subplots(1, len(have), figsize=(6 * len(have), 4), squeeze=False)
    for ax, (exp, by_v) in zip(axes[0], have):
        _panel(ax, exp, by_v, metric, exp.label or exp.name, ylabel)
    fig.suptitle(f"Fig. {number} ({profile})")
    fig.tight_layout()
    return fig


@figure("5.12", "Learning curves (discounted return over 100 fixed initial states), tau-MDP vs tau-d-MDP")
def returns_mdp(results, profile):
    return _curves(results, profile, "5.12", "return", "mean discounted return")


@figure("5.13", "Success rates, tau-MDP vs tau-d-MDP")
def success_mdp(results, profile):
    return _curves(results, profile, "5.13", "success_rate", "success rate")


@figure("5.14", "Learning curves with vs without pre-processing")
def returns_pre(results, profile):
    return _curves(results, profile, "5.14", "return", "mean discounted return")


@figure("5.15", "Success rates with vs without pre-processing")
def success_pre(results, profile):
    return _curves(results, profile, "5.15", "success_rate", "success rate")


@figure("5.16", "Random delays (Sec. 5.6), SAC: learning curve and success rate")
def random_delay(results, profile):
    exp, by_v = next((exp, by_v) for exp, by_v in drawn(results, "5.16", profile) if by_v)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    _panel(axes[0], exp, by_v, "return", "(a) learning curve", "mean discounted return")
    _panel(axes[1], exp, by_v, "success_rate", "(b) success rate", "success rate")
    fig.suptitle(f"Fig. 5.16 ({profile})")
    fig.tight_layout()
    return fig


@figure("5.11", "Trajectories of the learned tau-d-MDP policy over the regions of its task (beyond the dissertation)")
def trajectories(results, profile):
    """The stored final-policy trajectories of the first tau-d-MDP run, coloured per step by whether the
    window of the task's inner formula ending there is satisfied (robustness >= 0, as in (5.7));
    the first tau - 1 steps, before any window is complete, are drawn grey. The regions are the
    box-shaped sub-goals of the run's own formula (so a changed formula is drawn as it is)."""
    parts = drawn(results, "5.11", profile)
    runs = [r for _, by_v in parts for rs in by_v.values() for r in rs if "state0" in r.metrics]
    if not runs:
        raise MissingRuns([exp.name for exp, _ in parts], profile, f"{results.source} (no stored trajectories)")
    run = runs[0]
    if "formula" not in run.system.get("params", {}):
        raise MissingRuns([run.experiment], profile, f"{results.source} (made before runs kept their formula)")
    task = stl.task(stl.parse(run.system["params"]["formula"], signals=SIGNALS))
    ep = run.axis("episode")
    states = np.stack([run.evaluation(f"state{j}") for j in range(len(SIGNALS))], -1)
    fig, ax = plt.subplots(figsize=(6, 6))
    colours = iter(["tab:blue", "tab:orange", "tab:purple", "tab:brown"] * 4)
    boxes = []
    for sub in task.subformulae:
        box = stl.axis_box(sub.body)
        if box is None or set(box) - {"x", "y"}:
            continue
        boxes.append(box)
        (x0, x1), (y0, y1) = [np.clip(box.get(c, (-np.inf, np.inf)), -100, 100) for c in ("x", "y")]
        ax.add_patch(
            plt.Rectangle(
                (x0, y0),
                x1 - x0,
                y1 - y0,
                color=next(colours),
                alpha=0.25,
                label=f"{sub.op}[{sub.ts},{sub.te}] ({sub.body})",
            )
        )
    for e in np.unique(ep):
        traj = states[ep == e]
        rho = task.inner.robustness_signal(traj)  # windows ending at t = tau-1 .. T
        colour = np.array(["0.7"] * (task.tau - 1) + ["tab:green" if v >= 0 else "tab:red" for v in rho])
        ax.plot(traj[:, 0], traj[:, 1], color="0.6", lw=0.5, zorder=1)
        ax.scatter(traj[:, 0], traj[:, 1], c=colour[: len(traj)], s=2, zorder=2)
        ax.plot(*traj[0, :2], "k^", ms=4, zorder=3)  # the initial state
    for axis, col, set_lim in ((0, "x", ax.set_xlim), (1, "y", ax.set_ylim)):
        values = np.concatenate([states[:, axis]] + [[v for v in box.get(col, ()) if np.isfinite(v)] for box in boxes])
        set_lim(values.min() - 0.25, values.max() + 0.25)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(fontsize=6, loc="lower right")
    ax.set_title(
        f"{run.experiment} seed {run.seed}, {len(np.unique(ep))} trajectories: green where the window "
        f"ending there satisfies the task, red where not ({profile})",
        fontsize=7,
    )
    return fig
