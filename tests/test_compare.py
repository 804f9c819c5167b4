"""``ctlrl compare A B``: per-claim deltas and the rliable aggregates, checked against hand computations."""

import numpy as np
import pytest
from conftest import REPO

from ctlrl import compare as cmp


def test_the_iqm_is_the_mean_of_the_middle_half():
    assert cmp.iqm(np.arange(1.0, 9.0)) == pytest.approx(np.mean([3, 4, 5, 6]))
    assert cmp.iqm(np.array([0.0, 0.0, 0.0, 100.0])) == 0.0  # the outlier is trimmed


def test_the_probability_of_improvement_counts_ties_half():
    assert cmp.improvement(np.array([1.0, 2.0]), np.array([0.0, 3.0])) == 0.5
    assert cmp.improvement(np.array([2.0]), np.array([1.0, 2.0])) == 0.75
    assert cmp.improvement(np.ones(3), np.ones(4)) == 0.5


@pytest.mark.slow
def test_the_aggregates_normalise_per_task_and_bootstrap_within_tasks():
    raw = {
        "big/x": ("r", np.array([100.0, 200.0, 300.0]), np.array([0.0, 100.0, 200.0])),
        "small/y": ("r", np.array([0.3, 0.2, 0.1]), np.array([0.3, 0.2, 0.1])),
    }
    agg = cmp.aggregate(raw)
    a0, b0 = agg.tasks[0]
    np.testing.assert_allclose(a0, [1 / 3, 2 / 3, 1.0]) and np.testing.assert_allclose(b0, [0, 1 / 3, 2 / 3])
    assert agg.improvement[0] == pytest.approx((cmp.improvement(a0, b0) + 0.5) / 2)
    lo, hi = agg.improvement[1:]
    assert lo <= agg.improvement[0] <= hi
    assert cmp.aggregate(raw).iqm == agg.iqm  # seeded: the same intervals every time


@pytest.mark.expensive
def test_a_reference_against_itself_changes_nothing(cli):
    smoke = REPO / "results" / "reference" / "smoke"
    result = cli("compare", smoke, smoke, "--changed")
    assert result.exit_code == 0, result.output
    assert not [ln for ln in result.output.splitlines() if " -> " in ln]  # no claim changed status
    assert "P(A > B)            0.500 [" in result.output  # the bootstrap resamples each side apart


def test_compare_names_a_path_that_is_not_results(cli, tmp_path):
    result = cli("compare", tmp_path / "none.db", "results/reference/smoke")
    assert result.exit_code == 2 and "none.db" in result.output
