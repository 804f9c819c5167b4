"""The figure registry: ``figure`` registers one drawing function per figure number; ``render`` writes it."""

from __future__ import annotations

import csv
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt

from ..errors import UsageError
from ..results import MissingRuns, Results, feeding


@dataclass(frozen=True)
class FigureDef:
    number: str
    title: str
    draw: Callable[[Results, str], plt.Figure]


FIGURES: dict[str, FigureDef] = {}
TABLES: dict[str, dict[str, Callable[[Results, str], list[dict]]]] = {}  # figure -> {name: rows}, written beside it


def figure(number: str, title: str):
    def register(fn):
        if number in FIGURES:
            raise ValueError(f"figure {number!r} registered twice")
        FIGURES[number] = FigureDef(number, title, fn)
        return fn

    return register


def figure_table(number: str, name: str):
    """Register ``fn(results, profile) -> rows`` as a CSV table written beside figure ``number``
    (``fig-N_M-PROFILE-NAME.csv``): the numbers a reader of the figure would otherwise read off it."""

    def register(fn):
        TABLES.setdefault(number, {})[name] = fn
        return fn

    return register


def drawn(results: Results, number: str, profile: str, algo: str | None = None):
    """``feeding`` of figure ``number``, only the experiments running ``algo`` when given; MissingRuns when
    none of them has a finished run (the message names them all)."""
    parts = [(exp, runs) for exp, runs in feeding(results, number, profile) if algo is None or exp.algo == algo]
    if not any(runs for _, runs in parts):
        raise MissingRuns(
            [exp.name for exp, _ in parts] or [f"(no experiment declares figure {number})"], profile, results.source
        )
    return parts


def lookup(number: str) -> FigureDef:
    if number not in FIGURES:
        raise UsageError(f"no figure {number!r}; known figures: {', '.join(sorted(FIGURES))}")
    return FIGURES[number]


def file_stem(number: str, profile: str) -> str:
    return f"fig-{number.replace('.', '_')}-{profile}"


def render(
    fig_def: FigureDef,
    results: Results,
    profile: str,
    out_dir: Path,
    formats: tuple[str, ...] = ("png", "pdf"),
    dpi: int = 150,
) -> list[Path]:
    """Draw one figure and write it in ``formats`` (PNG and PDF at 150 dpi; the report's web images are PNG at
    a lower dpi); returns the paths written."""
    fig = fig_def.draw(results, profile)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = file_stem(fig_def.number, profile)
    paths = [out_dir / f"{stem}.{ext}" for ext in formats]
    for p in paths:
        fig.savefig(p, dpi=dpi, bbox_inches="tight")
    for name, table in TABLES.get(fig_def.number, {}).items():
        rows = table(results, profile)
        path = out_dir / f"{stem}-{name}.csv"
        with path.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["empty"])
            writer.writeheader()
            writer.writerows(rows)
        paths.append(path)
    plt.close(fig)
    return paths
