"""Chapter 3 figures: score maps over Xi_plot."""
from __future__ import annotations

import matplotlib.pyplot as plt

from ..results import by_variant
from . import figure, require
from .grids import draw_score_grid

LQR_TITLES = {"nominal": "LQR designed on xi = (0.5, 27.5)", "matched": "LQR designed on each system's xi"}


@figure("lqr", "Saturated LQR on (3.14) linearised at 0: score (3.15) over Xi_plot", ("chapter3-lqr",))
def lqr_grid(results, profile):
    runs = by_variant(require(results, "chapter3-lqr", profile))
    fig, axes = plt.subplots(1, len(runs), figsize=(5 * len(runs), 3.6), squeeze=False)
    mesh = None
    for ax, (variant, rs) in zip(axes[0], sorted(runs.items(), reverse=True)):
        mesh = draw_score_grid(ax, rs[0], LQR_TITLES.get(variant, variant))
    fig.colorbar(mesh, ax=axes[0].tolist(), label="score G (3.15)")
    fig.suptitle(f"Classical baseline ({profile})", fontsize=10, y=1.06)
    return fig
