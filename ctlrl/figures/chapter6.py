"""Chapter 6 figures: tau-CMDP learning curves (mean over seeds, 95% t-interval), each with the trade-off.

Each figure draws its metric(s) for every experiment and variant it declares (experiments.yaml), a
vertical line where pre-training ends (K_pre, in steps: the pre-training updates after the warm-up) and
on STL-reward panels the threshold l_STL; then two panels every Chapter 6 figure carries: the share
of the 100 evaluation trajectories that violate the formula, and the mean discounted reward of those
that satisfy it (per step the mean over the seeds that have any; gaps where no seed has). Bands of
shares are clipped to [0, 1].
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from .curves import legend_below, shaded
from .registry import drawn, figure

TITLES = {
    "return": "discounted reward sum",
    "stl_return": "discounted STL-reward sum",
    "kappa": "kappa",
    "success_rate": "success rate",
    "violation_share": "share of trajectories violating the formula",
    "return_satisfying": "discounted reward sum of the satisfying trajectories",
}
TRADE_OFF = ("violation_share", "return_satisfying")
AXES = {  # the y-axis label of each panel: what is summed or counted (the STL reward is (5.5)'s, kappa (6.17)'s)
    "return": "discounted reward",
    "stl_return": "discounted STL reward",
    "kappa": "kappa (Lagrange multiplier)",
    "success_rate": "share satisfying the formula",
    "violation_share": "share violating the formula",
    "return_satisfying": "discounted reward",
}
RANGES = {"violation_share": (0.0, 1.0), "success_rate": (0.0, 1.0), "kappa": (0.0, float("inf"))}  # band ranges


def pretrain_end(exp, variant: str, profile: str) -> int | None:
    """K_pre in environment steps (pre-training updates + the steps before updates begin), None without."""
    p = exp.resolve(variant, profile)["agent"]["params"]
    return p["pretrain_updates"] + max(p["learning_starts"], p["batch_size"]) if p.get("pretrain_updates") else None


def _curves(results, profile, number: str, metrics: tuple[str, ...]):
    parts = [(exp, by_v) for exp, by_v in drawn(results, number, profile) if by_v]
    several = len(parts) > 1
    panels = (*metrics, *TRADE_OFF)
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 3.8), squeeze=False)
    k_pres = set()
    for ax, metric in zip(axes[0], panels):
        for exp, by_v in parts:
            for variant, runs in by_v.items():
                label = exp.variant_label(variant)
                line = shaded(
                    ax,
                    runs,
                    metric,
                    f"{exp.label or exp.name}: {label}" if several else label,
                    bounds=RANGES.get(metric),
                    skip_nan=metric == "return_satisfying",
                )
                k_pre = pretrain_end(exp, variant, profile)
                if k_pre:
                    ax.axvline(k_pre, color=line.get_color(), ls=":", lw=1)
                    k_pres.add(k_pre)
            if metric == "stl_return":
                l_stl = exp.resolve(next(iter(by_v)), profile)["agent"]["params"]["l_stl"]
                ax.axhline(l_stl, color="k", ls="--", lw=1, label=f"l_STL = {l_stl:g}" if exp is parts[0][0] else None)
        ax.set_title(TITLES[metric], fontsize=9)
        ax.set_xlabel("environment steps")
        ax.set_ylabel(AXES[metric])
    ends = ", ".join(f"{k:,}" for k in sorted(k_pres))
    dotted = f"; dotted: end of pre-training, K_pre at step {ends}" if ends else ""
    fig.suptitle(f"Fig. {number} ({profile}){dotted}")
    fig.tight_layout()
    legend_below(fig, axes[0])
    return fig


for _number, _metrics, _title in (
    ("6.5", ("return",), "Phi1, SAC-Lagrangian, Case 1 vs Case 2: reward"),
    ("6.6", ("stl_return",), "Phi1: STL reward"),
    ("6.7", ("kappa",), "Phi1: the Lagrange multiplier kappa"),
    ("6.8", ("success_rate",), "Phi1: success rate"),
    ("6.9", ("return",), "Phi2, Case 1 vs Case 2: reward"),
    ("6.10", ("stl_return",), "Phi2: normalised STL reward"),
    ("6.11", ("success_rate",), "Phi2: success rate"),
    ("6.12", ("return", "stl_return"), "Phi1 Case 2, with vs without pre-processing"),
    ("6.13", ("return",), "Phi1 Case 2, DDPG-, TD3-, SAC-Lagrangian: reward"),
    ("6.14", ("stl_return",), "Phi1 Case 2, DDPG-, TD3-, SAC-Lagrangian: STL reward"),
    ("6.15", ("return", "stl_return"), "Phi1 Case 2, SAC-Lagrangian with vs without double Q"),
    ("6.5-pid", ("stl_return", "kappa"), "Phi1, kappa by gradient (6.17) vs PID Lagrangian (beyond the dissertation)"),
):
    figure(_number, _title)(lambda results, profile, n=_number, m=_metrics: _curves(results, profile, n, m))
