"""Issue 47: the README's main command runs stage 2 on the authors' networks only; its Fig. 3.6 draws those
panels and names the sources it did not run, instead of boxes saying "no finished run"."""

import json

import matplotlib

matplotlib.use("Agg")

from ctlrl import reference
from ctlrl.figures import FIGURES
from ctlrl.reference import ReferenceResults


def test_fig_3_6_after_the_main_command_has_no_empty_panel(tmp_path):
    data = reference.load(reference.reference_path("smoke"))
    main = {"chapter3-lqr", "chapter3-case1", "chapter3-case2", "chapter3-case3", "chapter3-case4", "chapter3-case5"}
    keep = [
        r
        for r in data["runs"]
        if r["experiment"] in main and r["variant"] in ("authors", "nominal", "matched") and "digests" not in r
    ]
    path = tmp_path / "main.json"
    path.write_text(json.dumps({**data, "runs": keep, "failed": []}))
    fig = FIGURES["3.6"].draw(ReferenceResults(path), "smoke")
    shown = [ax for ax in fig.axes if ax.axison and ax.get_title()]
    assert len(shown) == 5 + 2  # the five cases on the authors' networks and the two LQR designs
    assert not any("no finished run" in t.get_text() for ax in fig.axes for t in ax.texts)
    (note,) = [t.get_text() for t in fig.texts if t.get_text().startswith("Not drawn")]
    assert "project's stage 1" in note and "--from results/reference/quick" in note
