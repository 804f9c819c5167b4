"""Skipping by config hash, crash and Ctrl-C recovery, failed runs, copies: the driver's promises."""

import copy
import os
import time

import pytest

from ctlrl import reference, runner, spec
from ctlrl.store import Store


def numbers(store, experiments=None):
    """Everything a figure or claim could read, per run (experiment/variant/seed); ``experiments``: the
    file the runs were made from (default the shipped one)."""
    data = reference.build(store, spec.load(experiments), "smoke")
    return {
        (r["experiment"], r["variant"], r["seed"]): (r["summary"], r["curves"], r["evaluations"]) for r in data["runs"]
    }


def smoke_runs():
    return spec.load()["chapter3-lqr"].runs("smoke")


def uninterrupted(tmp_path):
    store = Store(tmp_path / "clean.db")
    runner.execute(store, runner.plan(store, smoke_runs()), show_progress=False)
    return numbers(store)


@pytest.mark.slow
def test_finished_runs_are_skipped_by_config_hash(tmp_path):
    store = Store(tmp_path / "r.db")
    first = runner.plan(store, smoke_runs())
    assert len(first.runs) == 2 and not first.skipped
    runner.execute(store, first, show_progress=False)
    second = runner.plan(store, smoke_runs())
    assert not second.tasks and [why for _, why in second.skipped] == ["finished", "finished"]
    forced = runner.plan(store, smoke_runs(), force=True)
    assert len(forced.runs) == 2


@pytest.mark.expensive
def test_killed_worker_resumes_to_the_same_numbers(tmp_path, monkeypatch):
    expected = uninterrupted(tmp_path)
    store = Store(tmp_path / "r.db")
    monkeypatch.setenv("CTLRL_FAULT", "exit@3")  # each worker dies right after its 3rd checkpoint
    outcome = runner.execute(store, runner.plan(store, smoke_runs(), jobs=2), jobs=2, show_progress=False)
    assert len(outcome.interrupted) == 2 and not outcome.finished
    for run in smoke_runs():
        row = store.run(run.id)
        assert row["status"] == "interrupted" and "exited with code 86" in row["error"]
        assert [s for s, _ in store.curves(run.id)["settled_fraction"]] == [100, 200, 300]  # finished rows intact
        assert store.latest_checkpoint(run.id)["step"] == 300
    monkeypatch.delenv("CTLRL_FAULT")
    again = runner.plan(store, smoke_runs(), jobs=2)
    assert sorted(again.resumed.values()) == [300, 300]
    outcome = runner.execute(store, again, jobs=2, show_progress=False)
    assert len(outcome.finished) == 2
    assert numbers(store) == expected


@pytest.mark.slow
def test_ctrl_c_marks_interrupted_and_the_same_command_resumes(cli, tmp_path, monkeypatch):
    expected = uninterrupted(tmp_path)
    monkeypatch.setenv("CTLRL_FAULT", "interrupt@4")
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    assert result.exit_code == 130 and "interrupted" in result.output
    store = Store(cli.db)
    assert [r["status"] for r in store.runs()] == ["interrupted"]
    monkeypatch.delenv("CTLRL_FAULT")
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    assert result.exit_code == 0, result.output
    assert numbers(Store(cli.db)) == expected


@pytest.mark.slow
def test_a_run_failed_by_an_error_resumes_from_its_checkpoint_with_retry(cli, tmp_path, monkeypatch):
    """A code error after a checkpoint fails the run; once fixed, `--retry` resumes it from that checkpoint
    to the numbers of an uninterrupted run (before: only --force, from scratch). Without --retry a failed
    run is not run again, and the message says both ways."""
    expected = uninterrupted(tmp_path)
    monkeypatch.setenv("CTLRL_FAULT", "error@2")
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    assert result.exit_code == 1
    assert {r["status"] for r in Store(cli.db).runs()} == {"failed"}
    monkeypatch.delenv("CTLRL_FAULT")
    again = cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    assert "--retry resumes it from its last checkpoint" in " ".join(again.output.split())
    assert {r["status"] for r in Store(cli.db).runs()} == {"failed"}
    retried = runner.plan(Store(cli.db), smoke_runs(), retry=True)
    assert sorted(retried.resumed.values()) == [200, 200]
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "-q", "--retry")
    assert result.exit_code == 0, result.output
    assert numbers(Store(cli.db)) == expected


@pytest.mark.slow
def test_diverging_run_is_stored_as_failed(cli, experiments, shipped):
    exp = shipped["experiments"]["chapter3-lqr"]
    exp["grid"] = {"xi1": [-50.0], "xi2": [5.5]}  # negative damping: the state overflows
    exp["profiles"] = {}
    path = experiments(shipped)
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "-q", "--variant", "nominal", experiments=path)
    assert result.exit_code == 1 and "non-finite" in result.output
    row = Store(cli.db).runs()[0]
    assert row["status"] == "failed" and "Diverged" in row["error"]
    again = cli("run", "chapter3-lqr", "--profile", "smoke", "-q", "--variant", "nominal", experiments=path)
    assert "failed earlier" in again.output and "--force" in again.output
    assert "--retry" not in again.output  # a divergence is a result: retrying would diverge again
    nominal = [r for r in spec.load(path)["chapter3-lqr"].runs("smoke") if r.variant == "nominal"]
    assert not runner.plan(Store(cli.db), nominal, retry=True).tasks


def test_tasks_never_mix_experiments_or_variants(tmp_path, experiments, shipped):
    other = copy.deepcopy(shipped["experiments"]["chapter3-lqr"])
    other["protocol"]["steps"] = 900  # another computation, else it would be a copy (below)
    shipped["experiments"]["chapter3-lqr-copy"] = other
    cat = spec.load(experiments(shipped))
    specs = cat["chapter3-lqr"].runs("smoke") + cat["chapter3-lqr-copy"].runs("smoke")
    tasks = runner.plan(Store(tmp_path / "r.db"), specs).tasks
    assert len(tasks) == 4
    assert all(len({(r.experiment, r.variant) for r in t.runs}) == 1 for t in tasks)


def _twin_catalog(experiments, shipped):
    shipped["experiments"]["chapter3-lqr-twin"] = copy.deepcopy(shipped["experiments"]["chapter3-lqr"])
    return spec.load(experiments(shipped))


@pytest.mark.slow
def test_the_same_computation_under_another_name_runs_once(tmp_path, experiments, shipped):
    cat = _twin_catalog(experiments, shipped)
    source, twin = cat["chapter3-lqr"].runs("smoke"), cat["chapter3-lqr-twin"].runs("smoke")
    assert [s.work_key for s in source] == [t.work_key for t in twin] and source[0].id != twin[0].id
    store = Store(tmp_path / "r.db")
    p = runner.plan(store, source + twin)
    assert len(p.tasks) == 2 and [c.waits for c in p.copies] == [True, True]
    outcome = runner.execute(store, p, show_progress=False)
    assert len(outcome.finished) == 2 and sorted(outcome.copied) == sorted(t.id for t in twin)
    for s, t in zip(source, twin):
        row = store.run(t.id)
        assert row["status"] == "finished" and row["copied_from"] == s.id and row["experiment"] == "chapter3-lqr-twin"
        assert store.curves(t.id) == store.curves(s.id) and store.summary(t.id) == store.summary(s.id)
        assert store.evaluations(t.id) == store.evaluations(s.id) and store.summary(t.id)
        own = store.latest_checkpoint(t.id)["path"]
        assert own != store.latest_checkpoint(s.id)["path"] and os.path.isfile(own)
    again = runner.plan(store, source + twin)
    assert not again.tasks and not again.copies and len(again.skipped) == 4
    runner.execute(store, runner.plan(store, source, force=True), show_progress=False)  # new source checkpoints
    assert all(os.path.isfile(store.latest_checkpoint(t.id)["path"]) for t in twin)


@pytest.mark.slow
def test_a_finished_twin_is_copied_without_running(tmp_path, experiments, shipped):
    cat = _twin_catalog(experiments, shipped)
    store = Store(tmp_path / "r.db")
    runner.execute(store, runner.plan(store, cat["chapter3-lqr"].runs("smoke")), show_progress=False)
    p = runner.plan(store, cat["chapter3-lqr-twin"].runs("smoke", variants=["matched"]))
    assert not p.tasks and [(c.waits, c.source) for c in p.copies] == [(False, "chapter3-lqr/matched seed 0")]
    assert len(runner.execute(store, p, show_progress=False).copied) == 1
    forced = runner.plan(store, cat["chapter3-lqr-twin"].runs("smoke"), force=True)
    assert len(forced.runs) == 2 and not forced.copies  # --force computes
    source = cat["chapter3-lqr"].runs("smoke", variants=["nominal"])[0]
    store.db["runs"].update(source.id, {"status": "running", "heartbeat_at": time.time()})  # another driver
    waiting = runner.plan(store, cat["chapter3-lqr-twin"].runs("smoke", variants=["nominal"]))
    assert not waiting.tasks and "running in another process" in waiting.skipped[0][1]


@pytest.mark.slow
def test_schema_1_database_is_migrated_with_work_keys(tmp_path):
    db = tmp_path / "r.db"
    store = Store(db)
    runner.execute(store, runner.plan(store, smoke_runs()), show_progress=False)
    for sql in (
        "DROP INDEX idx_runs_work_key_status",
        "ALTER TABLE runs DROP COLUMN work_key",
        "ALTER TABLE runs DROP COLUMN copied_from",
        "ALTER TABLE runs DROP COLUMN threads",
        "ALTER TABLE runs DROP COLUMN machine",
        "ALTER TABLE runs DROP COLUMN driver",
        "UPDATE meta SET value = '1' WHERE key = 'schema_version'",
    ):
        store.db.execute(sql)
    store.close()
    migrated = Store(db)
    assert {r["id"]: r["work_key"] for r in migrated.runs()} == {s.id: s.work_key for s in smoke_runs()}
    assert not runner.plan(migrated, smoke_runs()).tasks
    assert all("threads" in r and "driver" in r for r in migrated.runs())  # and on to schema 4


def test_independent_experiments_share_a_stage():
    stages = [
        {e.name for e in st}
        for st in spec.load().stages(
            ["chapter3-case1", "chapter3-lqr", "chapter3-pretrain", "chapter3-grid", "chapter5-td3"]
        )
    ]
    assert stages == [{"chapter3-lqr", "chapter3-pretrain", "chapter5-td3"}, {"chapter3-grid", "chapter3-case1"}]
    with_deps = [sorted({r.experiment for r in st}) for st in spec.load().select(["chapter3-case1"], "smoke")]
    # the selected stage-1 sources read the networks of the pre-training runs: a stage of their own between
    # those and stage 2
    assert with_deps == [
        ["chapter3-authors", "chapter3-pretrain", "chapter3-pretrain-l2-spread"],
        ["chapter3-pretrain-selected", "chapter3-pretrain-spread-selected"],
        ["chapter3-case1"],
    ]
    alone = spec.load().select(["chapter3-case1"], "smoke", with_dependencies=False)
    assert [{r.experiment for r in st} for st in alone] == [{"chapter3-case1"}]


@pytest.mark.slow
def test_more_processes_than_cores_is_warned_about(tmp_path, monkeypatch):
    store = Store(tmp_path / "r.db")
    both = runner.plan(store, smoke_runs(), jobs=2)
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    assert len(both.tasks) == 2 and runner.core_sharing(store, both, jobs=2) is None
    assert runner.core_sharing(store, both, jobs=3) is None  # 2 tasks make 2 workers, whatever -j says
    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    assert "2 worker process(es) of this command on 1 cores" in runner.core_sharing(store, both, jobs=2)
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    nominal, matched = (spec.load()["chapter3-lqr"].runs("smoke", variants=[v]) for v in ("nominal", "matched"))
    runner.execute(store, runner.plan(store, nominal), show_progress=False)
    elsewhere = "another-host 0000 4242 17"  # a driver on another host: its heartbeat tells whether it lives
    store.db["runs"].update(nominal[0].id, {"status": "running", "heartbeat_at": time.time(), "driver": elsewhere})
    one = runner.plan(store, matched)
    assert runner.core_sharing(store, one, jobs=1) is None  # 1 + 1 processes on 2 cores
    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    warning = runner.core_sharing(store, one, jobs=1)
    assert "1 training in other processes (chapter3-lqr/nominal) on 1 cores" in warning
    store.db["runs"].update(nominal[0].id, {"heartbeat_at": time.time() - 3600})  # its driver is gone
    assert runner.core_sharing(store, one, jobs=1) is None


def test_tasks_flush_subnormal_floats(tmp_path):
    """Subnormals take the CPU's slow path (a trained TD3 update ran at half speed); tasks flush them."""
    import torch

    torch.set_flush_denormal(False)  # an earlier test's task may have turned it on in this process
    tiny = torch.tensor([1e-40], dtype=torch.float32)
    assert (tiny * 1.0).item() != 0.0
    store = Store(tmp_path / "r.db")
    runner.execute(store, runner.plan(store, smoke_runs()[:1]), show_progress=False)
    assert (tiny * 1.0).item() == 0.0


def test_the_thread_policy_takes_the_cores_other_processes_leave_free():
    from ctlrl.threads import ThreadPolicy, cores

    policy = ThreadPolicy(limit=2)
    n = cores()
    # (time, busy ticks, total ticks, own ticks): others kept one core of n busy over the interval
    before, after = (0.0, 0, 0, 0), (1.0, 100, 100 * n, 0)
    assert abs(policy.free_cores(before, after) - (n - 1)) < 1e-9
    assert policy.choose(n - 1) == min(2, max(1, n - 1))
    mine = (1.0, 100, 100 * n, 100)  # the busy ticks were this process's own
    assert policy.free_cores(before, mine) == n and policy.choose(n) == 2
    assert policy.choose(0.2) == 1  # never fewer than one
    assert ThreadPolicy(limit=4, fixed=3).start() == 3


def test_a_run_records_the_threads_it_used(cli):
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "-q", "--variant", "nominal", "--threads", "1")
    assert result.exit_code == 0, result.output
    (row,) = Store(cli.db).runs()
    assert row["threads"] == "1"
