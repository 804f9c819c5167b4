"""Chapter 3 figures: policy maps, score maps over Xi_plot, time responses with w_j(k)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..results import RunResult, by_variant
from ..systems.xi_pendulum import GOOD_SCORE
from . import MissingRuns, figure, require
from .grids import VMAX, VMIN, draw_score_grid

LQR_TITLES = {"nominal": "LQR designed on xi = (0.5, 27.5)", "matched": "LQR designed on each system's xi"}
CASES = {f"chapter3-case{i}": f"case {i}" for i in range(1, 6)}
SETS = {"chapter3-set-q12": "{Q1, Q2}", "chapter3-set-q124": "{Q1, Q2, Q4}", "chapter3-set-all8": "all 8"}
VIRTUAL = {"v1": (0.0, 5.0), "v2": (1.0, 5.0), "v3": (0.0, 50.0), "v4": (1.0, 50.0),
           "v5": (0.4, 16.0), "v6": (0.6, 16.0), "v7": (0.4, 32.0), "v8": (0.6, 32.0)}


def _lqr_runs(results, profile) -> list[tuple[str, RunResult]]:
    """The LQR baseline panels, when that experiment has been run (an extra panel, never required)."""
    try:
        runs = by_variant(require(results, "chapter3-lqr", profile))
    except MissingRuns:
        return []
    return [(LQR_TITLES.get(v, v), rs[0]) for v, rs in sorted(runs.items(), reverse=True)]


def _grid_figure(panels: list[tuple[str, RunResult | None, str]], title: str, cols: int = 4):
    rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.9 * rows), squeeze=False)
    fig.subplots_adjust(hspace=0.55, wspace=0.3)
    mesh = None
    for ax, (name, run, metric) in zip(axes.flat, panels):
        if run is None:  # its experiment has no finished run (e.g. it diverged): say so in its place
            ax.text(0.5, 0.5, f"{name}\nno finished run", ha="center", va="center", transform=ax.transAxes)
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        mesh = draw_score_grid(ax, run, name, metric)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.colorbar(mesh, ax=axes.ravel().tolist(), label=f"score G (3.15), clipped to [{VMIN:g}, {VMAX:g}]")
    fig.suptitle(title, fontsize=11)
    return fig


@figure("lqr", "Saturated LQR on (3.14) linearised at 0: score (3.15) over Xi_plot", ("chapter3-lqr",))
def lqr_grid(results, profile):
    runs = _lqr_runs(results, profile)
    if not runs:
        raise MissingRuns(["chapter3-lqr"], profile, results.source)
    return _grid_figure([(t, r, "score") for t, r in runs], f"Classical baseline ({profile})", cols=2)


@figure("3.3", "Policies mu_j* learned on the virtual systems, over the state plane", ("chapter3-policy-maps",))
def policy_maps(results, profile):
    run = require(results, "chapter3-policy-maps", profile)[0]
    x1, x2 = run.axis("x1"), run.axis("x2")
    u1, u2 = np.unique(x1), np.unique(x2)
    fig, axes = plt.subplots(2, 4, figsize=(16, 6.5), squeeze=False)
    im = None
    for ax, name in zip(axes.flat, VIRTUAL):
        mu = run.evaluation(f"mu_{name}")
        grid = np.full((len(u1), len(u2)), np.nan)
        grid[np.searchsorted(u1, x1), np.searchsorted(u2, x2)] = mu
        im = ax.pcolormesh(u1, u2, grid.T, vmin=-1, vmax=1, cmap="coolwarm", shading="nearest")
        ax.plot([-np.pi, 0, np.pi], [0, 0, 0], "kx", ms=8)  # fixed points of (3.14)
        ax.set_title(f"mu_{name[1:]}*  (xi = {VIRTUAL[name]})", fontsize=9)
        ax.set_xlabel("x1")
        ax.set_ylabel("x2")
    fig.colorbar(im, ax=axes.ravel().tolist(), label="action")
    fig.suptitle(f"Fig. 3.3: pre-trained policies ({profile})")
    return fig


@figure("3.4", "Scores of the pre-trained policies over Xi_plot (+ LQR baseline panels)", ("chapter3-grid",))
def pretrained_scores(results, profile):
    run = require(results, "chapter3-grid", profile)[0]
    panels = [(f"mu_{n[1:]}* (xi = {VIRTUAL[n]})", run, f"score_{n}") for n in VIRTUAL if f"score_{n}" in run.metrics]
    panels += [(t, r, "score") for t, r in _lqr_runs(results, profile)]
    return _grid_figure(panels, f"Fig. 3.4: G(mu_j* | xi) over Xi_plot ({profile})")


def _experiment_panels(results, profile, names: dict[str, str]) -> list[tuple[str, RunResult, str]]:
    """One panel per experiment; one without a finished run is a panel saying so (None), unless all are."""
    runs = {e: results.runs(e, profile) for e in names}
    if not any(runs.values()):
        raise MissingRuns(list(names), profile, results.source)
    return [(label, runs[e][0] if runs[e] else None, "score") for e, label in names.items()]


def coverage_rows(results, profile) -> list[dict]:
    """For every method with grid scores: the fraction of Xi_plot with G > -2000 and the worst score."""
    rows = []
    for e, label in {**CASES, **SETS}.items():
        for r in results.runs(e, profile):
            s = r.evaluation("score")
            rows.append({"method": f"stage 2, {label}", "experiment": e, "good_fraction": float(np.mean(s > GOOD_SCORE)),
                         "worst_score": float(s.min()), "points": len(s)})
    for r in results.runs("chapter3-grid", profile):
        for m in sorted(k for k in r.metrics if k.startswith("score_")):
            s = r.evaluation(m)
            rows.append({"method": f"pre-trained mu_{m[7:]}*", "experiment": "chapter3-grid",
                         "good_fraction": float(np.mean(s > GOOD_SCORE)), "worst_score": float(s.min()), "points": len(s)})
    for title, r in _lqr_runs(results, profile):
        s = r.evaluation("score")
        rows.append({"method": title, "experiment": "chapter3-lqr", "good_fraction": float(np.mean(s > GOOD_SCORE)),
                     "worst_score": float(s.min()), "points": len(s)})
    return rows


@figure("3.6", "Stage-2 scores over Xi_plot for the cases of Table 3.1 (+ LQR); also writes the coverage table",
        tuple(CASES))
def stage2_cases(results, profile):
    panels = _experiment_panels(results, profile, CASES)
    panels += [(t, r, "score") for t, r in _lqr_runs(results, profile)]
    fig = _grid_figure(panels, f"Fig. 3.6: stage-2 scores, Table 3.1 cases ({profile})")
    fig._ctlrl_tables = {"coverage": coverage_rows(results, profile)}
    return fig


@figure("3.9", "Stage-2 scores over Xi_plot for {Q1,Q2}, {Q1,Q2,Q4} and all 8 (+ LQR)", tuple(SETS))
def stage2_sets(results, profile):
    panels = _experiment_panels(results, profile, SETS)
    panels += [(t, r, "score") for t, r in _lqr_runs(results, profile)]
    return _grid_figure(panels, f"Fig. 3.9: choice of basis functions ({profile})", cols=3)


def _response(run: RunResult, title: str, weights: bool = True):
    fig, axes = plt.subplots(3 if weights else 2, 1, figsize=(8, 7 if weights else 5), sharex=True)
    k, x1 = run.curve("x1")
    axes[0].plot(k, x1, label="x1")
    axes[0].plot(*run.curve("x2"), label="x2")
    axes[0].axhline(0, color="k", lw=0.5)
    axes[0].legend(loc="upper right")
    axes[0].set_ylabel("state")
    axes[1].plot(*run.curve("a"), color="tab:red")
    axes[1].set_ylabel("action a_k")
    if weights:
        for m in sorted(m for m in run.curves if m.startswith("w_")):
            axes[2].plot(*run.curve(m), label=f"w_{m[3:]}")
        axes[2].set_ylabel("w_j(k)")
        axes[2].legend(loc="upper right", ncol=4, fontsize=8)
    axes[-1].set_xlabel("k")
    fig.suptitle(title)
    return fig


def _variant(results, experiment, profile, variant) -> RunResult:
    runs = by_variant(require(results, experiment, profile))
    if variant not in runs:
        raise MissingRuns([experiment], profile, results.source)
    return runs[variant][0]


@figure("3.7", "Time response at xi = (0.95, 5.5), case 1, with w_j(k)", ("chapter3-response",))
def response_case1(results, profile):
    return _response(_variant(results, "chapter3-response", profile, "case1"),
                     f"Fig. 3.7: {{Q1..Q4}} at xi = (0.95, 5.5) ({profile})")


@figure("3.8", "Time response at xi = (0.95, 5.5), case 2, with w_j(k)", ("chapter3-response",))
def response_case2(results, profile):
    return _response(_variant(results, "chapter3-response", profile, "case2"),
                     f"Fig. 3.8: {{Q5..Q8}} at xi = (0.95, 5.5) ({profile})")


@figure("3.10", "Stage 2 with {Q1,Q2,Q4}, xi2 rising 5 -> 50 until k = 200", ("chapter3-varying",))
def varying_rising(results, profile):
    return _response(_variant(results, "chapter3-varying", profile, "rising"), f"Fig. 3.10: xi2 rising ({profile})")


@figure("3.11", "Stage 2 with {Q1,Q2,Q4}, xi2 falling 50 -> 5 until k = 200", ("chapter3-varying",))
def varying_falling(results, profile):
    return _response(_variant(results, "chapter3-varying", profile, "falling"), f"Fig. 3.11: xi2 falling ({profile})")


@figure("3.12", "Plain NAF without pre-training at xi = (0.95, 5.5)", ("chapter3-plain-naf",))
def plain_scratch(results, profile):
    return _response(_variant(results, "chapter3-plain-naf", profile, "scratch"),
                     f"Fig. 3.12: NAF from random weights ({profile})", weights=False)


@figure("3.13", "Plain NAF from theta_Q2, xi2 rising", ("chapter3-plain-naf",))
def plain_rising(results, profile):
    return _response(_variant(results, "chapter3-plain-naf", profile, "rising"),
                     f"Fig. 3.13: NAF from theta_Q2, xi2 rising ({profile})", weights=False)


@figure("3.14", "Plain NAF from theta_Q4, xi2 falling", ("chapter3-plain-naf",))
def plain_falling(results, profile):
    return _response(_variant(results, "chapter3-plain-naf", profile, "falling"),
                     f"Fig. 3.14: NAF from theta_Q4, xi2 falling ({profile})", weights=False)
