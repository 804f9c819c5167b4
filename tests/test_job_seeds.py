"""Every registered job: a run id fixes its numbers, whatever -j, the executor or the seeds beside it.

For each job the test takes one shipped experiment that uses it (or, for a job no experiment uses
yet, the small example below) at a quarter of its `smoke` length (conftest.shrink) and stores it twice:

- a job that batches seeds: `--seeds 0-1 -j 1` (one task, seeds 0 and 1 as one batch, in this
  process) and `--seeds 0-1 -j 2` (two worker processes, each seed alone);
- a job that cannot batch them: the same two commands (each seed is its own task either way);
- a deterministic job: `-j 1` and `-j 2` with its one seed, and `--seeds 0-1` is refused (exit 2,
  naming the experiment).

Both stores must hold identical numbers under identical run ids. A job registered without a
shipped experiment and without an example here fails the test: no job is exempt.
"""

import shutil
from pathlib import Path

import pytest
from conftest import EXAMPLES, shrink, store_numbers, stored_runs
from conftest import experiments_file as _experiments_file
from typer.testing import CliRunner

from ctlrl import spec
from ctlrl.algorithms import ALGORITHMS
from ctlrl.cli import app
from ctlrl.store import Store


def _experiment_for(job: str) -> tuple[str, str]:
    """(experiment, variant) of the first shipped experiment that runs ``job`` at smoke."""
    cat = spec.load()
    for exp in cat:
        for v in exp.variant_names:
            if exp.resolve(v, "smoke")["agent"]["algo"] == job:
                return exp.name, v
    if job in EXAMPLES:
        return f"example-{job}", "default"
    pytest.fail(
        f"job {job!r} is registered but no shipped experiment uses it and tests/test_job_seeds.py "
        "has no example for it: add one, so that its seeds and -j are tested"
    )


def _computed_inputs(pretrained: Path, path: Path, experiment: str, variant: str) -> set[tuple[str, str]]:
    """The (experiment, variant)s whose runs EXPERIMENT/VARIANT loads and the stage-1 store lacks (a
    selection's candidate seeds 1 and 2): each workdir computes them."""
    cat, store = spec.load(path), Store(pretrained / "results" / "ctlrl.db")
    have = {r["id"] for r in store.runs(profile="smoke") if r["status"] == "finished"}
    store.close()
    return {
        (e, v)
        for run in cat[experiment].runs("smoke", None, [variant])
        for e, v, seed in run.algorithm.requires(run.config)
        for need in cat[e].runs("smoke", [seed], [v])
        if need.id not in have
    }


@pytest.mark.expensive
@pytest.mark.parametrize("job", sorted(ALGORITHMS))
def test_a_run_id_fixes_its_numbers_whatever_j_and_the_seeds_beside_it(job, pretrained, tmp_path, monkeypatch):
    experiment, variant = _experiment_for(job)
    one, two = tmp_path / "j1", tmp_path / "j2"
    for workdir in (one, two):  # the stage-1 runs themselves are computed, not found
        if experiment in ("chapter3-pretrain", "chapter3-authors"):
            workdir.mkdir()
            _experiments_file(workdir)
        else:
            shutil.copytree(pretrained, workdir)
        shrink(workdir / "experiments.yaml", experiment, variant, 4)
        for needed, of in _computed_inputs(pretrained, workdir / "experiments.yaml", experiment, variant):
            shrink(workdir / "experiments.yaml", needed, of, 4)  # computed here either way: shorter
    if ALGORITHMS[job].deterministic:
        monkeypatch.chdir(one)
        refused = CliRunner().invoke(
            app,
            [
                "--db",
                "results/ctlrl.db",
                "--experiments",
                str(one / "experiments.yaml"),
                "run",
                experiment,
                "--profile",
                "smoke",
                "--seeds",
                "0-1",
            ],
        )
        assert refused.exit_code == 2 and experiment in refused.output and "deterministic" in refused.output
        seeds = ["--seeds", "0"]
    else:
        seeds = ["--seeds", "0-1"]
    alone = store_numbers(one, experiment, variant, *seeds, "-j", "1")
    apart = store_numbers(two, experiment, variant, *seeds, "-j", "2")
    assert len(alone) == (1 if ALGORITHMS[job].deterministic else 2)
    assert alone.keys() == apart.keys()
    for run_id in alone:
        assert alone[run_id] == apart[run_id], f"{experiment}/{variant} run {run_id} differs between -j 1 and -j 2"
    if len(alone) == 2:  # two seeds computed two different things
        (s0, *first), (s1, *second) = alone.values()
        assert s0 != s1 and first != second


@pytest.mark.expensive
def test_variants_batched_as_members_compute_what_each_computes_alone(tmp_path, monkeypatch):
    """chapter3-pretrain's v2, v5, v6 share a learning rate and differ in xi only: one task of three
    members (their episodes end apart, at |x2| > 15) stores what each variant run alone stores."""
    together, alone = tmp_path / "together", tmp_path / "alone"
    for workdir in (together, alone):
        workdir.mkdir()
        _experiments_file(workdir)
    batched = {}
    for v in ("v2", "v5", "v6"):
        batched.update(store_numbers(alone, "chapter3-pretrain", v, "-j", "1"))
    monkeypatch.chdir(together)
    result = CliRunner().invoke(
        app,
        [
            "--db",
            "results/ctlrl.db",
            "--experiments",
            str(together / "experiments.yaml"),
            "run",
            "chapter3-pretrain",
            "--variant",
            "v2",
            "--variant",
            "v5",
            "--variant",
            "v6",
            "--profile",
            "smoke",
        ],
        catch_exceptions=False,
    )
    assert result.exit_code == 0 and "chapter3-pretrain/v2,v5,v6 (smoke)" in result.output, result.output
    members = {
        r["run_id"]: (r["seed"], r["summary"], r["curves"], r["evaluations"])
        for r in stored_runs(together, "chapter3-pretrain")
    }
    assert members.keys() == batched.keys() and len(members) == 3
    for run_id in members:
        assert members[run_id] == batched[run_id], f"run {run_id} differs batched with other variants"
