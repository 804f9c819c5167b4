"""The figure registry: one drawing function per figure number, reading stored results only.

Which experiments (and variants) a figure draws, and their legend labels, is experiments.yaml's
``figures:`` and ``label:`` keys (``results.feeding``); drawing code names no experiment.
"""

from . import chapter3, chapter4, chapter5, chapter6, peers  # noqa: F401  (registers the figures)
from .registry import FIGURES, FigureDef, MissingRuns, drawn, figure, file_stem, lookup, render

__all__ = ["FIGURES", "FigureDef", "MissingRuns", "drawn", "figure", "file_stem", "lookup", "render"]
