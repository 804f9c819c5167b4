"""The figure registry: one drawing function per figure number, reading stored results only."""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..errors import CtlrlError, UsageError  # noqa: E402
from ..results import MissingRuns, Results, RunResult, require  # noqa: E402,F401


@dataclass(frozen=True)
class FigureDef:
    number: str
    title: str
    experiments: tuple[str, ...]
    draw: Callable[[Results, str], "plt.Figure"]


FIGURES: dict[str, FigureDef] = {}


def figure(number: str, title: str, experiments: tuple[str, ...]):
    def register(fn):
        FIGURES[number] = FigureDef(number, title, experiments, fn)
        return fn
    return register


def lookup(number: str) -> FigureDef:
    if number not in FIGURES:
        raise UsageError(f"no figure {number!r}; known figures: {', '.join(sorted(FIGURES))}")
    return FIGURES[number]


def render(fig_def: FigureDef, results: Results, profile: str, out_dir: Path) -> list[Path]:
    """Draw one figure and write it as PNG and PDF; returns the paths written."""
    fig = fig_def.draw(results, profile)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = f"fig-{fig_def.number.replace('.', '_')}-{profile}"
    paths = [out_dir / f"{stem}.png", out_dir / f"{stem}.pdf"]
    for p in paths:
        fig.savefig(p, dpi=150, bbox_inches="tight")
    for name, rows in getattr(fig, "_ctlrl_tables", {}).items():  # tables a figure carries, e.g. Fig. 3.6's coverage
        path = out_dir / f"{stem}-{name}.csv"
        with path.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["empty"])
            writer.writeheader()
            writer.writerows(rows)
        paths.append(path)
    plt.close(fig)
    return paths


from . import chapter3, chapter5  # noqa: E402,F401  (registers the figures)
