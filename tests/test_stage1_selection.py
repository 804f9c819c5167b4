"""Stage 1 with selection (chapter3-pretrain-selected): the kept network is the best of its candidates
on its own virtual system, and each selection experiment scores on the system its candidates trained on."""

import shutil

import numpy as np
import pytest
from typer.testing import CliRunner

from ctlrl import reference, spec
from ctlrl.algorithms import ALGORITHMS
from ctlrl.cli import app
from ctlrl.store import Store


@pytest.mark.parametrize(
    "selection, trained",
    [
        ("chapter3-pretrain-selected", "chapter3-pretrain"),
        ("chapter3-pretrain-spread-selected", "chapter3-pretrain-l2-spread"),
    ],
)
def test_every_selection_scores_on_the_system_its_candidates_trained_on(selection, trained):
    cat = spec.load()
    selected, pretrain = cat[selection], cat[trained]
    assert selected.variant_names == pretrain.variant_names
    for v in selected.variant_names:
        mine, theirs = selected.resolve(v, "quick"), pretrain.resolve(v, "quick")
        assert mine["agent"]["params"]["pretrained"] == v and mine["agent"]["params"]["pretrain"] == trained
        assert {(e, s) for e, _, s in ALGORITHMS[selected.algo].requires(mine)} == {(trained, s) for s in (0, 1, 2)}
        assert [mine["system"]["params"][k] for k in ("xi1", "xi2", "x0")] == [
            theirs["system"]["params"][k] for k in ("xi1", "xi2", "x0")
        ]


@pytest.mark.slow
def test_the_kept_network_is_the_best_candidate_on_its_own_system(pretrained, tmp_path, monkeypatch):
    work = tmp_path / "w"
    shutil.copytree(pretrained, work)
    monkeypatch.chdir(work)
    args = ["--db", "results/ctlrl.db", "--experiments", str(work / "experiments.yaml")]
    result = CliRunner().invoke(
        app,
        [*args, "run", "chapter3-pretrain-selected", "--variant", "v5", "--profile", "smoke", "-q"],
        catch_exceptions=False,
    )
    assert result.exit_code == 0, result.output
    store = Store(work / "results" / "ctlrl.db")
    data = reference.build(store, spec.load(work / "experiments.yaml"), "smoke")
    store.close()
    (run,) = [r for r in data["runs"] if r["experiment"] == "chapter3-pretrain-selected"]
    seeds = run["evaluations"]["points"]["seed"]
    scores = np.array(run["evaluations"]["metrics"]["own_system_score"])
    assert seeds == [0.0, 1.0, 2.0] and len(set(scores.tolist())) == 3  # three different networks competed
    assert run["summary"]["own_system_score"] == scores.max()
    assert run["summary"]["chosen_seed"] == seeds[int(np.argmax(scores))]
    pretrain_seeds = {
        r["seed"] for r in data["runs"] if r["experiment"] == "chapter3-pretrain" and r["variant"] == "v5"
    }
    assert pretrain_seeds == {0, 1, 2}


@pytest.mark.slow
def test_a_diverged_candidate_is_left_out_of_the_selection(pretrained, tmp_path, monkeypatch):
    """A pre-training run that diverged (stored failed, jobs.Diverged) cannot be selected: the other
    candidates compete as before and the selection counts it; a candidate that failed otherwise still
    stops the selection with the command that reruns it."""
    work = tmp_path / "w"
    shutil.copytree(pretrained, work)
    monkeypatch.chdir(work)
    args = ["--db", "results/ctlrl.db", "--experiments", str(work / "experiments.yaml")]
    select = [*args, "run", "chapter3-pretrain-selected", "--variant", "v5", "--profile", "smoke", "-q"]
    cat = spec.load(work / "experiments.yaml")
    (run1,) = cat["chapter3-pretrain"].runs("smoke", [1], ["v5"])
    for error in ("RuntimeError: disk full", "Diverged: q_loss became non-finite at step 17"):
        store = Store(work / "results" / "ctlrl.db")
        store.set_status([run1.id], "failed", f"{error}\ntraceback")
        store.close()
        result = CliRunner().invoke(app, select, catch_exceptions=False)
        if error.startswith("RuntimeError"):
            assert result.exit_code != 0 and "chapter3-pretrain/v5" in result.output, result.output
    assert result.exit_code == 0, result.output
    store = Store(work / "results" / "ctlrl.db")
    data = reference.build(store, cat, "smoke")
    store.close()
    (run,) = [r for r in data["runs"] if r["experiment"] == "chapter3-pretrain-selected"]
    assert run["evaluations"]["points"]["seed"] == [0.0, 2.0]
    assert run["summary"]["diverged_candidates"] == 1.0 and run["summary"]["chosen_seed"] in (0.0, 2.0)
    assert run["summary"]["own_system_score"] == max(run["evaluations"]["metrics"]["own_system_score"])
