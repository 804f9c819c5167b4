"""Score maps over a parameter grid, as in Figs 3.4, 3.6 and 3.9 (colour scale -4000 to -50)."""

from __future__ import annotations

import numpy as np

from ..results import RunResult
from ..systems.xi_pendulum import GOOD_SCORE

VMIN, VMAX = -4000.0, -50.0  # the authors' colour scale (REPRODUCTION.md, facts for Ch. 3)


def score_grid(run: RunResult, metric: str = "score") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(xi1 values, xi2 values, scores [len(xi1), len(xi2)]) of a grid run."""
    xi1, xi2, s = run.axis("xi1"), run.axis("xi2"), run.evaluation(metric)
    u1, u2 = np.unique(xi1), np.unique(xi2)
    grid = np.full((len(u1), len(u2)), np.nan)
    grid[np.searchsorted(u1, xi1), np.searchsorted(u2, xi2)] = s
    return u1, u2, grid


def draw_score_grid(ax, run: RunResult, title: str, metric: str = "score"):
    """One panel: xi2 across, xi1 up, score as colour, cells with G <= -2000 marked with a dot."""
    u1, u2, grid = score_grid(run, metric)
    mesh = ax.pcolormesh(
        _edges(u2), _edges(u1), np.clip(grid, VMIN, VMAX), vmin=VMIN, vmax=VMAX, cmap="viridis", shading="flat"
    )
    bad = np.argwhere(grid <= GOOD_SCORE)
    if len(bad):
        ax.plot(u2[bad[:, 1]], u1[bad[:, 0]], "r.", ms=3, label="G <= -2000")
    good = np.mean(grid > GOOD_SCORE)
    ax.set_title(f"{title}\nG > -2000 on {good:.0%} of {grid.size}", fontsize=9)
    ax.set_xlabel("xi2")
    ax.set_ylabel("xi1")
    return mesh


def _edges(centres: np.ndarray) -> np.ndarray:
    if len(centres) == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = (centres[1:] + centres[:-1]) / 2
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])
