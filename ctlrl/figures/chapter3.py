"""Chapter 3 figures: policy maps, score maps over Xi_plot, time responses with w_j(k)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..results import RunResult, feeding, variant_systems
from ..systems.xi_pendulum import GOOD_SCORE
from .grids import VMAX, VMIN, draw_score_grid
from .registry import drawn, figure, figure_table


def _lqr_runs(results, number: str, profile: str) -> list[tuple[str, RunResult]]:
    """The LQR baseline panels a figure declares, when that experiment has been run (extra panels, never required)."""
    return [
        (exp.variant_label(v), runs[0])
        for exp, by_v in feeding(results, number, profile)
        if exp.algo == "lqr"
        for v, runs in by_v.items()
    ]


def _bases(results, number: str, profile: str) -> dict[str, tuple[float, float]]:
    """The xi of each stage-1 network a figure draws: the variants of its stage-1 experiments."""
    return {
        v: (p["xi1"], p["xi2"])
        for algo in ("naf", "naf-published", "naf-select")
        for v, p in variant_systems(results, number, profile, algo).items()
    }


def _basis_title(name: str, xi: dict) -> str:
    return f"mu_{name[1:]}*  (xi = {xi[name]})" if name in xi else f"mu_{name}*"


def _by_source(results, number: str, profile: str, algo: str) -> list[tuple[str, RunResult | None, object]]:
    """(variant label, first run or None, experiment) of every variant the figure draws of ``algo``, variant-major
    (the stage-1 sources in rows), experiments in their experiments.yaml order; MissingRuns if none ran."""
    parts = drawn(results, number, profile, algo)
    variants = list(dict.fromkeys(v for exp, _ in parts for v in exp.feeds(number)))
    return [
        (exp.variant_label(v), by_v[v][0] if v in by_v else None, exp)
        for v in variants
        for exp, by_v in parts
        if v in exp.feeds(number)
    ]


def _grid_figure(panels: list[tuple[str, RunResult | None, str]], title: str, cols: int = 4, number: str = ""):
    """A panel per run that exists; the panels without a finished run (a stage-1 source not run here, e.g.
    after the README's main command, which runs the authors' networks only) are left out and named under
    the figure with the command that lists them, so no panel is an empty box (issue 47)."""
    absent = [name for name, run, _ in panels if run is None]
    panels = [p for p in panels if p[1] is not None]
    rows = -(-len(panels) // cols)
    height = 3.9 * rows + (0.5 if absent else 0)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, height), squeeze=False)
    fig.subplots_adjust(hspace=0.55, wspace=0.3, top=1 - 1.25 / height)  # the title just above the panels' titles
    mesh = None
    for ax, (name, run, metric) in zip(axes.flat, panels):
        mesh = draw_score_grid(ax, run, name, metric)
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    fig.colorbar(mesh, ax=axes.ravel().tolist(), label=f"score G (3.15), clipped to [{VMIN:g}, {VMAX:g}]")
    fig.suptitle(
        f"{title}\nred dot: a system with G <= {GOOD_SCORE:g} (one the policy fails on)",
        fontsize=11,
        y=1 - 0.1 / height,
        va="top",
    )
    if absent:
        grouped: dict[str, list[str]] = {}  # "case 1, project's stage 1" -> {"project's stage 1": ["case 1"]}
        for n in absent:
            what, _, source = n.replace("\n", " ").partition(", ")
            grouped.setdefault(source or what, []).append(what if source else "")
        names = "; ".join(f"{src} ({', '.join(w for w in ws if w)})" if any(ws) else src for src, ws in grouped.items())
        fig.text(
            0.01,
            0.005,
            f"Not drawn, no finished run here: {names}. "
            f"'ctlrl plot --fig {number or '?'} --from results/reference/quick' draws every panel from the committed "
            f"runs; 'ctlrl list' names the experiments and variants that make them.",
            fontsize=7,
            wrap=True,
        )
    return fig


@figure("lqr", "Saturated LQR on (3.14) linearised at 0: score (3.15) over Xi_plot")
def lqr_grid(results, profile):
    drawn(results, "lqr", profile)
    return _grid_figure(
        [(t, r, "score") for t, r in _lqr_runs(results, "lqr", profile)], f"Classical baseline ({profile})", cols=2
    )


@figure("3.3", "Policies mu_j* learned on the virtual systems, over the state plane, per stage-1 source")
def policy_maps(results, profile):
    xi = _bases(results, "3.3", profile)
    sources = [(label, run) for label, run, _ in _by_source(results, "3.3", profile, "naf-policy-map")]
    panels = [
        (label, run, name[3:])
        for label, run in sources
        if run is not None
        for name in run.metrics
        if name.startswith("mu_")
    ]
    rows = -(-len(panels) // 4)
    fig, axes = plt.subplots(rows, 4, figsize=(16, 3.3 * rows), squeeze=False)
    fig.subplots_adjust(hspace=0.6)
    im = None
    for ax, (label, run, name) in zip(axes.flat, panels):
        x1, x2 = run.axis("x1"), run.axis("x2")
        u1, u2 = np.unique(x1), np.unique(x2)
        grid = np.full((len(u1), len(u2)), np.nan)
        grid[np.searchsorted(u1, x1), np.searchsorted(u2, x2)] = run.evaluation(f"mu_{name}")
        im = ax.pcolormesh(u1, u2, grid.T, vmin=-1, vmax=1, cmap="coolwarm", shading="nearest")
        ax.plot([-np.pi, 0, np.pi], [0, 0, 0], "kx", ms=8)  # fixed points of (3.14)
        ax.set_title(f"{label}: {_basis_title(name, xi)}", fontsize=8)
        ax.set_xlabel("x1")
        ax.set_ylabel("x2")
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    fig.colorbar(im, ax=axes.ravel().tolist(), label="action")
    fig.suptitle(f"Fig. 3.3: pre-trained policies ({profile})")
    return fig


@figure("3.4", "Scores of the pre-trained policies over Xi_plot, per stage-1 source (+ LQR baseline panels)")
def pretrained_scores(results, profile):
    xi = _bases(results, "3.4", profile)
    panels = [
        (f"{label}: {_basis_title(m[6:], xi)}", run, m)
        for label, run, _ in _by_source(results, "3.4", profile, "naf-score")
        if run is not None
        for m in run.metrics
        if m.startswith("score_")
    ]
    panels += [(t, r, "score") for t, r in _lqr_runs(results, "3.4", profile)]
    return _grid_figure(panels, f"Fig. 3.4: G(mu_j* | xi) over Xi_plot ({profile})", number="3.4")


def _stage2_panels(results, number: str, profile: str) -> list[tuple[str, RunResult | None, str]]:
    """One panel per stage-2 experiment and stage-1 source of the figure (a row per source); one without
    a finished run is a panel saying so (None), unless all are (MissingRuns)."""
    return [
        (f"{exp.label or exp.name}, {label}", run, "score")
        for label, run, exp in _by_source(results, number, profile, "linear-q")
    ]


def _row(method: str, experiment: str, s: np.ndarray, seed: int = 0) -> dict:
    return {
        "method": method,
        "experiment": experiment,
        "seed": seed,
        "good_fraction": float(np.mean(s > GOOD_SCORE)),
        "worst_score": float(s.min()),
        "points": len(s),
    }


@figure_table("3.6", "coverage")
def coverage_rows(results, profile) -> list[dict]:
    """For every method with grid scores (Figs 3.4, 3.6, 3.9): the fraction of Xi_plot with G > -2000 and
    the worst score."""
    rows = []
    for number in ("3.6", "3.9"):
        for exp, by_v in feeding(results, number, profile):
            if exp.algo == "linear-q":
                rows += [
                    _row(
                        f"stage 2, {exp.label or exp.name}, {exp.variant_label(v)}",
                        exp.name,
                        r.evaluation("score"),
                        r.seed,
                    )
                    for v, runs in by_v.items()
                    for r in runs
                ]
    for exp, by_v in feeding(results, "3.4", profile):
        if exp.algo == "naf-score":
            rows += [
                _row(f"pre-trained mu_{m[7:]}*, {exp.variant_label(v)}", exp.name, r.evaluation(m), r.seed)
                for v, runs in by_v.items()
                for r in runs
                for m in sorted(k for k in r.metrics if k.startswith("score_"))
            ]
    rows += [
        _row(title, r.experiment, r.evaluation("score"), r.seed) for title, r in _lqr_runs(results, "3.6", profile)
    ]
    return rows


@figure("stage1", "Stage-1 training: each run's score (3.15) on its own virtual system against steps, per setting")
def stage1_training(results, profile):
    """One panel per virtual system; a line per run (colour: experiment, style: seed). A line flat from the
    first evaluation at a very low score is a policy saturated at +-1 (README, Chapter 3 reading)."""
    parts = drawn(results, "stage1", profile, "naf")
    names = list(dict.fromkeys(v for exp, by_v in parts for v in by_v))
    xi = _bases(results, "stage1", profile)
    fig, axes = plt.subplots(-(-len(names) // 4), 4, figsize=(16, 3.4 * -(-len(names) // 4)), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, name in zip(axes.flat, names):
        for i, (exp, by_v) in enumerate(parts):
            for run in by_v.get(name, []):
                steps, g = run.curve("total_reward")
                ax.plot(
                    steps,
                    g,
                    color=colours[i % len(colours)],
                    ls=("-", "--", ":", "-.")[run.seed % 4],
                    marker=".",
                    label=f"{exp.label or exp.name}, seed {run.seed}",
                )
        ax.axhline(GOOD_SCORE, color="0.5", lw=0.7, ls="--")
        ax.set_yscale("symlog", linthresh=100.0)
        ax.set_title(_basis_title(name, xi), fontsize=9)
        ax.set_xlabel("steps")
        ax.set_ylabel("G on its own system")
    axes[0, 0].legend(fontsize=6)
    for ax in list(axes.flat)[len(names) :]:
        ax.axis("off")
    fig.suptitle(
        f"Stage-1 training: score G (3.15) from (pi, 0) on its own system; dashed grey: G = {GOOD_SCORE:g} ({profile})",
        fontsize=10,
    )
    fig.tight_layout()
    return fig


@figure("3.6", "Stage-2 scores over Xi_plot for the cases of Table 3.1 (+ LQR); also writes the coverage table")
def stage2_cases(results, profile):
    panels = _stage2_panels(results, "3.6", profile)
    panels += [(t, r, "score") for t, r in _lqr_runs(results, "3.6", profile)]
    return _grid_figure(panels, f"Fig. 3.6: stage-2 scores, Table 3.1 cases ({profile})", cols=5, number="3.6")


@figure("3.9", "Stage-2 scores over Xi_plot for {Q1,Q2}, {Q1,Q2,Q4} and all 8 (+ LQR)")
def stage2_sets(results, profile):
    panels = _stage2_panels(results, "3.9", profile)
    panels += [(t, r, "score") for t, r in _lqr_runs(results, "3.9", profile)]
    return _grid_figure(panels, f"Fig. 3.9: choice of basis functions ({profile})", cols=3, number="3.9")


def _response(results, number: str, profile: str, title: str, weights: bool = True):
    """x, a (and w_j) over k of the first seed of every variant the figure draws, one column each (the
    stage-1 sources side by side)."""
    cols = [(exp.variant_label(v), runs) for exp, by_v in drawn(results, number, profile) for v, runs in by_v.items()]
    seeds_row = any(len(runs) > 1 for _, runs in cols)  # several noise seeds: ||x|| of every one, with the 0.05 line
    rows = (3 if weights else 2) + seeds_row
    fig, axes = plt.subplots(rows, len(cols), figsize=(7 * len(cols), 2.4 * rows + 0.8), sharex=True, squeeze=False)
    for col, (label, runs) in zip(axes.T, cols):
        run = runs[0]
        k, x1 = run.curve("x1")
        col[0].plot(k, np.unwrap(x1), label="x1 [rad], unwrapped (upright: 2 pi k)")  # stored wrapped to (-pi, pi]
        col[0].plot(*run.curve("x2"), label="x2 [rad/s]")
        col[0].axhline(0, color="k", lw=0.5)
        col[0].legend(loc="upper right", fontsize=8)
        col[0].set_ylabel("state")
        seeds = f"seed {run.seed} of {len(runs)}" if len(runs) > 1 else f"seed {run.seed}"
        col[0].set_title(f"{label} ({seeds})", fontsize=10)
        col[1].plot(*run.curve("a"), color="tab:red")
        col[1].set_ylabel("action a_k")
        if weights:
            for m in sorted(m for m in run.curves if m.startswith("w_")):
                col[2].plot(*run.curve(m), label=f"w_{m[3:]}")
            col[2].set_ylabel("w_j(k)")
            col[2].legend(loc="upper right", ncol=4, fontsize=8)
        if seeds_row:
            for r in runs:
                col[-1].semilogy(*r.curve("norm"), lw=0.7)
            col[-1].axhline(0.05, color="k", ls="--", lw=0.7)
            col[-1].set_ylabel(f"||x||, {len(runs)} seeds")
        col[-1].set_xlabel("time step k")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


@figure("3.7", "Time response at xi = (0.95, 5.5), case 1, with w_j(k)")
def response_case1(results, profile):
    return _response(results, "3.7", profile, f"Fig. 3.7: {{Q1..Q4}} at xi = (0.95, 5.5) ({profile})")


@figure("3.8", "Time response at xi = (0.95, 5.5), case 2, with w_j(k)")
def response_case2(results, profile):
    return _response(results, "3.8", profile, f"Fig. 3.8: {{Q5..Q8}} at xi = (0.95, 5.5) ({profile})")


@figure("3.10", "Stage 2 with {Q1,Q2,Q4}, xi2 rising 5 -> 50 until k = 200")
def varying_rising(results, profile):
    return _response(results, "3.10", profile, f"Fig. 3.10: xi2 rising ({profile})")


@figure("3.11", "Stage 2 with {Q1,Q2,Q4}, xi2 falling 50 -> 5 until k = 200")
def varying_falling(results, profile):
    return _response(results, "3.11", profile, f"Fig. 3.11: xi2 falling ({profile})")


@figure("3.12", "Plain NAF without pre-training at xi = (0.95, 5.5)")
def plain_scratch(results, profile):
    return _response(results, "3.12", profile, f"Fig. 3.12: NAF from random weights ({profile})", weights=False)


@figure("3.13", "Plain NAF from theta_Q2, xi2 rising")
def plain_rising(results, profile):
    return _response(results, "3.13", profile, f"Fig. 3.13: NAF from theta_Q2, xi2 rising ({profile})", weights=False)


@figure("3.14", "Plain NAF from theta_Q4, xi2 falling")
def plain_falling(results, profile):
    return _response(results, "3.14", profile, f"Fig. 3.14: NAF from theta_Q4, xi2 falling ({profile})", weights=False)
