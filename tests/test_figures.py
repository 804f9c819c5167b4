"""Every figure the committed references can draw has both axes of each panel with data labelled and a
title (issue 47)."""

import matplotlib.pyplot as plt
import pytest

from ctlrl import figures  # noqa: F401  (registers the figures)
from ctlrl.figures.registry import FIGURES
from ctlrl.reference import ReferenceResults, reference_path
from ctlrl.results import MissingRuns

SOURCES = {p: reference_path(p) for p in ("smoke", "quick")}


@pytest.fixture(scope="module")
def results():
    return {p: ReferenceResults(path) for p, path in SOURCES.items()}


def _drawn(results, number):
    """The figure from the smoke reference, else from the quick one (the figures smoke cannot fill)."""
    for profile in ("smoke", "quick"):
        try:
            return FIGURES[number].draw(results[profile], profile)
        except MissingRuns:
            continue
    return None


def _has_data(ax) -> bool:
    return bool(ax.lines or ax.collections or ax.images) and ax.get_visible() and ax.axison


@pytest.mark.slow
@pytest.mark.parametrize("number", sorted(FIGURES))
def test_every_panel_with_data_has_labelled_axes(results, number):
    fig = _drawn(results, number)
    if fig is None:
        pytest.skip(f"no reference holds runs for figure {number}")
    try:
        panels = [ax for ax in fig.axes if _has_data(ax) and ax.get_label() != "<colorbar>"]
        assert panels, f"figure {number} drew no panel with data"
        for ax in panels:
            where = f"figure {number}, panel {ax.get_title()!r}"
            assert ax.get_ylabel().strip(), f"{where}: no y label"
            shared = ax.get_shared_x_axes().get_siblings(ax)  # a column of shared x: the bottom one is labelled
            assert any(a.get_xlabel().strip() for a in shared), f"{where}: no x label"
        assert fig.get_suptitle() or any(ax.get_title() for ax in fig.axes), f"figure {number}: no title"
    finally:
        plt.close(fig)


@pytest.mark.slow
def test_a_figure_s_registered_table_is_written_beside_it(results, tmp_path):
    """Fig. 3.6's coverage (figures/chapter3.coverage_rows, registered with figure_table) comes out as a CSV
    beside the image, one row per stage-2 and LQR run the figure draws."""
    import csv

    from ctlrl.figures.registry import render

    written = render(FIGURES["3.6"], results["smoke"], "smoke", tmp_path, formats=("png",))
    (table,) = [p for p in written if p.suffix == ".csv"]
    assert table.name == "fig-3_6-smoke-coverage.csv"
    rows = list(csv.DictReader(table.open()))
    assert rows and all(0.0 <= float(r["good_fraction"]) <= 1.0 for r in rows)
    assert {r["experiment"] for r in rows} >= {"chapter3-case1", "chapter3-lqr"}
