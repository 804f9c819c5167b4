"""Chapter 3 on independent stage-1 seeds (issue 44): which networks a stage-2 run loads, and its noise."""

import numpy as np
import pytest

from ctlrl import spec
from ctlrl.algorithms.chapter3 import LinearQAlgorithm, SelectedNAFAlgorithm
from ctlrl.jobs.chapter3 import Exploration
from ctlrl.schema import FieldError


def test_a_selection_seed_competes_its_own_disjoint_candidates():
    assert SelectedNAFAlgorithm.candidate_seeds([0, 1, 2], 0) == [0, 1, 2]
    assert SelectedNAFAlgorithm.candidate_seeds([0, 1, 2], 1) == [3, 4, 5]
    assert SelectedNAFAlgorithm.candidate_seeds([0, 1, 2], 3) == [9, 10, 11]
    (r,) = spec.load()["chapter3-pretrain-selected"].runs("quick", [2], ["v4"])
    assert [k for k in r.config["inputs"]] == [f"chapter3-pretrain/v4/{s}" for s in (6, 7, 8)]


def test_stage2_on_stage1_seed_k_loads_seed_k_of_its_source():
    cat = spec.load()
    for variant, source in (("reproduced-s2", "chapter3-pretrain"), ("selected-s2", "chapter3-pretrain-selected")):
        (r,) = cat["chapter3-case1"].runs("quick", [0], [variant])
        assert sorted(r.config["inputs"]) == [f"{source}/{v}/2" for v in ("v1", "v2", "v3", "v4")]
    (r,) = cat["chapter3-case1"].runs("quick", [0], ["reproduced"])
    assert "stage1_seed" not in r.config["agent"]["params"] or r.config["agent"]["params"]["stage1_seed"] == 0
    assert sorted(r.config["inputs"]) == [f"chapter3-pretrain/{v}/0" for v in ("v1", "v2", "v3", "v4")]


def test_the_added_stage1_seed_leaves_the_stored_run_ids_and_the_smoke_runs_as_they_were():
    """stage1_seed is declared `added` (default 0): a run on seed 0 keeps its id; the new variants declare
    no seeds at smoke, so `ctlrl check` reruns exactly the runs it did."""
    cat = spec.load()
    assert cat["chapter3-case1"].runs("smoke", variants=["reproduced-s1"]) == []
    assert cat["chapter3-case1"].resolve("reproduced-s1", "quick")["seeds"] == [0, 1, 2]
    with pytest.raises(FieldError, match="stage1_seed"):
        LinearQAlgorithm.check_config({"agent": {"params": {"stage1": "authors", "stage1_seed": 1}}})


def test_the_noise_of_another_stage1_seed_is_drawn_apart_and_seed_0_is_unchanged():
    p = {"noise": "decay", "noise_scale": 0.1, "noise_until": 400, "gate": 0.05}
    x = np.ones((2, 2))
    zero, default, one = (Exploration(p, [0, 1], "stage2-noise", k) for k in (0, 0, 1))
    a, b, c = zero(0, x), default(0, x), one(0, x)
    assert np.array_equal(a, b) and not np.allclose(a, c)
