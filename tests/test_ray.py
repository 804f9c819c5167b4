"""The Ray executor against a local Ray instance: the numbers of the inline and process executors (the
committed smoke reference, which tests/test_job_seeds.py ties to both), networks and checkpoints that
travel as bytes, and a Ray worker killed mid-task that leaves its run resumable to the same numbers."""

from pathlib import Path

import pytest

ray = pytest.importorskip("ray", reason="the Ray extra is not installed (pip install -e '.[ray]')")

from ctlrl import reference, runner, spec  # noqa: E402
from ctlrl.provenance import machine_key, run_machine  # noqa: E402
from ctlrl.store import Store  # noqa: E402
from ctlrl.worker import FAULT_ENV  # noqa: E402

SMOKE = Path(__file__).resolve().parents[1] / "results" / "reference" / "smoke.ref.xz"


@pytest.fixture(scope="module")
def local_ray():
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        configure_logging=False,
        _system_config={"worker_niceness": 0},
    )  # as the executor starts a local Ray
    yield
    ray.shutdown()


def _numbers(db: Path, experiments: set[str]) -> dict:
    store = Store(db)
    data = reference.build(store, spec.load(), "smoke")
    store.close()
    return {r["run_id"]: (r["summary"], reference.digests(r)) for r in data["runs"] if r["experiment"] in experiments}


def _reference(experiments: set[str], tmp_path: Path) -> dict:
    """This machine type's native numbers of ``experiments``: the smoke reference's where it holds this machine
    type, else computed here by the inline executor (so no CPU model is needed)."""
    doc = reference.load(SMOKE)
    mine = machine_key(run_machine({}))
    if mine not in doc["machines"]:
        store = Store(tmp_path / "inline.db")
        for specs in spec.load().select(sorted(experiments), "smoke"):
            runner.execute(store, runner.plan(store, specs), show_progress=False)
        store.close()
        return _numbers(tmp_path / "inline.db", experiments)
    return {  # digests: the reference keeps a native run's arrays as digests where a portable run carries them
        r["run_id"]: (r["summary"], reference.digests(r))
        for r in doc["runs"]
        if r["experiment"] in experiments and r["machine"] == mine
    }


def test_ray_stores_the_numbers_of_the_other_executors(local_ray, cli):
    """Chapter 3 stage 2 loads the authors' converted networks (shipped to the Ray task as bytes); Chapter 5
    trains TD3 and checkpoints (shipped back as bytes, landing in the driver's checkpoint directory)."""
    result = cli(
        "run",
        "chapter3-case1",
        "--variant",
        "authors",
        "chapter5-td3",
        "--variant",
        "taud-mdp",
        "--profile",
        "smoke",
        "--executor",
        "ray",
        "-j",
        "2",
        "-q",
    )
    assert result.exit_code == 0, result.output
    names = {"chapter3-case1", "chapter3-authors", "chapter5-td3"}
    got, want = _numbers(cli.db, names), _reference(names, cli.db.parent)
    assert got and set(got) <= set(want)
    assert all(got[k] == want[k] for k in got)
    store = Store(cli.db)
    paths = [Path(c["path"]) for r in store.runs(profile="smoke") for c in [store.latest_checkpoint(r["id"])] if c]
    store.close()
    assert paths and all(p.is_file() and p.is_relative_to(cli.db.parent / "checkpoints") for p in paths)


def test_a_killed_ray_worker_leaves_its_run_resumable_to_the_same_numbers(local_ray, cli, monkeypatch):
    args = ("run", "chapter5-td3", "--variant", "taud-mdp", "--profile", "smoke", "--executor", "ray", "-q")
    monkeypatch.setenv(FAULT_ENV, "exit@1")  # the Ray worker dies right after its first checkpoint
    cli(*args)
    store = Store(cli.db)
    (row,) = store.runs(experiment="chapter5-td3", profile="smoke")
    assert row["status"] == "interrupted" and store.latest_checkpoint(row["id"]) is not None
    store.close()
    monkeypatch.delenv(FAULT_ENV)
    result = cli(*args)  # resumes from the checkpoint that reached the driver
    assert result.exit_code == 0, result.output
    got, want = _numbers(cli.db, {"chapter5-td3"}), _reference({"chapter5-td3"}, cli.db.parent)
    assert len(got) == 1 and all(got[k] == want[k] for k in got)


def test_with_a_shared_artifacts_directory_checkpoints_are_written_there(local_ray, cli, tmp_path):
    shared = tmp_path / "shared"
    result = cli(
        "run",
        "chapter4-pendulum-latest",
        "--variant",
        "no-delay",
        "--profile",
        "smoke",
        "--executor",
        "ray",
        "--artifacts",
        shared,
        "-q",
    )
    assert result.exit_code == 0, result.output
    got, want = _numbers(cli.db, {"chapter4-pendulum-latest"}), _reference({"chapter4-pendulum-latest"}, tmp_path)
    assert len(got) == 1 and all(got[k] == want[k] for k in got)
    store = Store(cli.db)
    (row,) = store.runs(experiment="chapter4-pendulum-latest", profile="smoke")
    path = Path(store.latest_checkpoint(row["id"])["path"])
    store.close()
    assert path.is_file() and path.is_relative_to(shared)
