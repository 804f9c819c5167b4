"""Chapter 4 figures: learning curves per episode (mean over seeds, 95% t-interval) and time responses.

A learning-curve figure has one row per experiment it draws and two panels: (a) the average reward the
experiment trains on ((4.11)-(4.19), as the dissertation plots it) and (b) the latest-state reward
(4.11)/(4.13) of the same rollouts, the one scale on which every state kind, tau and s compare (the
claims read (b)). A time response draws each seed's stored rollout of its final policy from the
evaluation initial state: the sensed state and the input held at the actuator against t.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..systems.continuous import PERIOD
from .curves import shaded, smoothing_window
from .registry import MissingRuns, drawn, figure

METRICS = (
    ("average_reward", "(a) average reward it learns on"),
    ("average_latest_reward", "(b) average latest-state reward (4.11)/(4.13)"),
)


def _episode_steps(runs) -> int:
    return int(runs[0].system.get("params", {}).get("episode_steps", 400))


def _learning(results, profile, number: str):
    rows = [(exp, by_v) for exp, by_v in drawn(results, number, profile) if by_v]
    fig, axes = plt.subplots(len(rows), 2, figsize=(13, 3.6 * len(rows)), squeeze=False)
    windows = set()
    for (exp, by_v), pair in zip(rows, axes):
        for ax, (metric, title) in zip(pair, METRICS):
            for variant, runs in by_v.items():
                w = smoothing_window(len(runs[0].curve(metric)[0]))
                windows.add(w)
                shaded(ax, runs, metric, exp.variant_label(variant), 1.0 / _episode_steps(runs), window=w)
            ax.set_title(f"{exp.label or exp.name}: {title}", fontsize=9)
            ax.set_xlabel("episode")
            ax.set_ylabel("average reward per step")
        pair[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    smooth = ", ".join(str(w) for w in sorted(windows))
    fig.suptitle(f"Fig. {number} ({profile}); each seed's trailing mean over {smooth} evaluations, then over seeds")
    fig.tight_layout()
    return fig


def response_runs(results, profile, number: str) -> list:
    """The runs figure ``number`` draws that hold a stored time response; MissingRuns naming them when none does."""
    runs = [
        r for _, by_v in drawn(results, number, profile) for rs in by_v.values() for r in rs if "state0" in r.metrics
    ]
    if not runs:
        raise MissingRuns(
            [exp.name for exp, _ in drawn(results, number, profile)],
            profile,
            f"{results.source} (no stored time response)",
        )
    return runs


def response_signals(run) -> list[str]:
    return [k for k in ("state0", "state1", "state2", "input0", "input1") if k in run.metrics]


def draw_responses(column, runs, names: list[str]) -> None:
    """Each run's stored response (episode 0) in one column of axes, one signal per row, a line per seed."""
    for run in runs:
        first = run.axis("episode") == 0
        t = run.axis("t")[first] * PERIOD
        for ax, name in zip(column, names):
            y = run.evaluation(name)[first]
            if name == "state0" and pendulum(run):  # the stored angle is wrapped to (-pi, pi]: unwrapped, no jumps
                y = np.unwrap(y)
            ax.plot(t, y, lw=1, label=f"seed {run.seed}")
    for ax, name in zip(column, names):
        ax.set_ylabel(signal_label(runs[0], name), fontsize=8)
        ax.axhline(0.0, color="0.6", lw=0.5)
        if name == "state0" and pendulum(runs[0]):
            upright_lines(ax)
    column[-1].set_xlabel("t [s]")
    column[0].legend(fontsize=7, ncol=4, loc="upper left", bbox_to_anchor=(0.0, 1.32), frameon=False)


def pendulum(run) -> bool:
    return run.system.get("name") == "ncs-pendulum"


def signal_label(run, name: str) -> str:
    """The y label of a response signal: the pendulum's with units (x1 the angle in rad, 0 upright,
    x2 rad/s), the Lorenz system's as its state names (the text gives no units)."""
    i = int(name[-1]) + 1
    if name.startswith("input"):
        return f"u{i} (held input)"
    if pendulum(run):
        return ("x1 [rad], unwrapped", "x2 [rad/s]")[i - 1]
    return f"x{i}"


def upright_lines(ax) -> None:
    """Dashed lines at the upright positions 2 pi k the unwrapped angle passes (0 is drawn already)."""
    low, high = ax.get_ylim()
    for k in range(int(np.ceil(low / (2 * np.pi))), int(np.floor(high / (2 * np.pi))) + 1):
        if k:
            ax.axhline(2 * np.pi * k, color="0.6", lw=0.5, ls="--")


def _response(results, profile, number: str):
    runs = response_runs(results, profile, number)
    names = response_signals(runs[0])
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 1.9 * len(names)), sharex=True, squeeze=False)
    draw_responses(axes[:, 0], runs, names)
    exp = results.catalog[runs[0].experiment]
    names = dict.fromkeys([exp.label or exp.name, exp.variant_label(runs[0].variant)])  # each once
    upright = "; dashed: upright (2 pi k)" if pendulum(runs[0]) else ""
    fig.suptitle(
        f"Fig. {number} ({profile}): {', '.join(names)}: each seed's final policy from the evaluation "
        f"initial state{upright}",
        fontsize=9,
    )
    fig.tight_layout()
    return fig


for _number, _title in (
    ("4.6", "Pendulum, latest state only: no delays vs random delays"),
    ("4.7", "Pendulum, extended state (tau = 10) under random delays"),
    ("4.9", "Lorenz, latest state only: no delays vs random delays"),
    ("4.10", "Lorenz, extended state (tau = 10) under random delays"),
    ("4.12", "Pendulum, extended state with tau = 4, 6, 8, 10, 16"),
    ("4.13", "Pendulum, output-based state y = x1: s = 0 vs s = 2"),
    ("4.15", "Lorenz, output-based state y = [x1, 0.1 x3]: s = 0 vs s = 3"),
    ("4.12-algorithms", "The tau study with DDPG, TD3 and SAC (beyond the dissertation)"),
):
    figure(_number, f"Learning curves: {_title}")(lambda results, profile, n=_number: _learning(results, profile, n))

for _number, _title in (
    ("4.8", "pendulum, extended state"),
    ("4.11", "Lorenz, extended state"),
    ("4.14", "pendulum, output-based, s = 2"),
    ("4.16", "Lorenz, output-based, s = 3"),
):
    figure(_number, f"Time response of the learned policy: {_title}")(
        lambda results, profile, n=_number: _response(results, profile, n)
    )
