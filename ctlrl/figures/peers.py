"""Peer figures: the project's learner and Stable-Baselines3's (jobs/peer.py) on the same task, side by side.

A learning-curve figure overlays the two learners' means over seeds with their 95% t-intervals on the scale
the claims read (Chapter 4: the latest-state reward (4.11) per episode; Chapter 5: the success rate); a
response figure draws each learner's stored responses in a column of its own, one line per seed.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from .chapter4 import draw_responses, response_runs, response_signals
from .curves import shaded, smoothing_window
from .registry import drawn, figure


def _learners(results, profile, number: str, metric: str, ylabel: str, per_episode: bool):
    fig, ax = plt.subplots(figsize=(8, 4))
    windows = set()
    for exp, by_v in drawn(results, number, profile):
        for runs in by_v.values():
            steps = int(runs[0].system.get("params", {}).get("episode_steps", 1)) if per_episode else 1
            w = smoothing_window(len(runs[0].curve(metric)[0])) if per_episode else 1
            windows.add(w)
            shaded(ax, runs, metric, f"{exp.label or exp.name} [{exp.algo}]", 1.0 / steps, window=w)
    ax.set_xlabel("episode" if per_episode else "environment steps")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    smooth = f"; each seed's trailing mean over {max(windows)} evaluations" if max(windows, default=1) > 1 else ""
    ax.set_title(f"Fig. {number} ({profile}): the project's learner and SB3's on the same task{smooth}", fontsize=9)
    fig.tight_layout()
    return fig


def _responses(results, profile, number: str):
    runs = response_runs(results, profile, number)
    learners = [(e, results.catalog[e].algo) for e in dict.fromkeys(r.experiment for r in runs)]
    names = response_signals(runs[0])
    fig, axes = plt.subplots(
        len(names), len(learners), figsize=(6 * len(learners), 1.9 * len(names)), sharex=True, squeeze=False
    )
    for column, (experiment, algo) in zip(axes.T, learners):
        draw_responses(column, [r for r in runs if r.experiment == experiment], names)
        exp = results.catalog[experiment]
        column[0].set_title(f"{algo}: {exp.label or exp.name}", fontsize=9, pad=36)  # above the legend
    fig.suptitle(f"Fig. {number} ({profile}): final policies from the evaluation initial state", fontsize=9)
    fig.tight_layout()
    return fig


for _number, _title in (
    ("4.7-peer", "Pendulum, extended state (tau = 10): the project's DDPG and SB3's"),
    ("4.13-peer", "Pendulum, output-based state s = 2: the project's DDPG and SB3's"),
):
    figure(_number, f"Learning curves: {_title}")(
        lambda results, profile, n=_number: _learners(
            results, profile, n, "average_latest_reward", "average latest-state reward (4.11)", True
        )
    )
for _number, _title in (
    ("4.8-peer", "pendulum, extended state: the project's DDPG and SB3's"),
    ("4.14-peer", "pendulum, output-based s = 2: the project's DDPG and SB3's"),
):
    figure(_number, f"Time response of the learned policy: {_title}")(
        lambda results, profile, n=_number: _responses(results, profile, n)
    )


@figure("5.13-peer", "Success rates on the tau-d-MDP: the project's SAC and SB3's")
def _fig_5_13_peer(results, profile):
    return _learners(results, profile, "5.13-peer", "success_rate", "success rate", False)
