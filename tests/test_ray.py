"""The Ray executor against a local Ray instance: the numbers of the inline executor (which
tests/test_job_seeds.py ties to the process executor), networks and checkpoints that travel as bytes,
and a Ray worker killed mid-task that leaves its run resumable to the same numbers. The experiments run
at a quarter of their smoke length (conftest.shrink)."""

from pathlib import Path

import pytest

ray = pytest.importorskip("ray", reason="the Ray extra is not installed (pip install -e '.[ray]')")

from conftest import experiments_file, shrink  # noqa: E402

from ctlrl import reference, runner, spec  # noqa: E402
from ctlrl.store import Store  # noqa: E402
from ctlrl.worker import FAULT_ENV  # noqa: E402

pytestmark = pytest.mark.xdist_group("ray")  # its module fixture is built once, on one worker (--dist loadgroup)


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


RUNS = {  # experiment: the variant the tests run
    "chapter3-case1": "authors",
    "chapter3-authors": "v1",
    "chapter5-td3": "taud-mdp",
    "chapter4-pendulum-latest": "no-delay",
}


def _experiments(tmp_path: Path) -> Path:
    path = experiments_file(tmp_path)
    for experiment, variant in RUNS.items():
        shrink(path, experiment, variant, 4)
    return path


def _numbers(db: Path, experiments_path: Path, experiments: set[str]) -> dict:
    store = Store(db)
    data = reference.build(store, spec.load(experiments_path), "smoke")
    store.close()
    return {
        r["run_id"]: (r["experiment"], r["summary"], reference.digests(r))
        for r in data["runs"]
        if r["experiment"] in experiments
    }


_INLINE: dict = {}  # (names, variants) -> numbers: every test writes the same experiments file


def _inline(experiments_path: Path, names: list[str], variants: list[str], tmp_path: Path) -> dict:
    """The inline executor's numbers of what ``ctlrl run NAMES --variant VARIANTS`` computes, here."""
    key = (tuple(names), tuple(variants), experiments_path.read_text())
    if key not in _INLINE:
        db = tmp_path / "inline.db"
        store = Store(db)
        for specs in spec.load(experiments_path).select(names, "smoke", variants=variants):
            runner.execute(store, runner.plan(store, specs), show_progress=False)
        store.close()
        _INLINE[key] = _numbers(db, experiments_path, set(names) | {"chapter3-authors"})
    return _INLINE[key]


@pytest.mark.expensive
def test_ray_stores_the_numbers_of_the_other_executors(local_ray, cli, tmp_path):
    """Chapter 3 stage 2 loads the authors' converted networks (shipped to the Ray task as bytes); Chapter 5
    trains TD3 and checkpoints (shipped back as bytes, landing in the driver's checkpoint directory)."""
    path = _experiments(tmp_path)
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
        experiments=path,
    )
    assert result.exit_code == 0, result.output
    names = {"chapter3-case1", "chapter3-authors", "chapter5-td3"}
    got = _numbers(cli.db, path, names)
    want = _inline(path, ["chapter3-case1", "chapter5-td3"], ["authors", "taud-mdp"], tmp_path)
    assert got and set(got) <= set(want) and {"chapter3-case1", "chapter5-td3"} <= {v[0] for v in got.values()}
    assert all(got[k] == want[k] for k in got)
    store = Store(cli.db)
    paths = [Path(c["path"]) for r in store.runs(profile="smoke") for c in [store.latest_checkpoint(r["id"])] if c]
    store.close()
    assert paths and all(p.is_file() and p.is_relative_to(cli.db.parent / "checkpoints") for p in paths)


@pytest.mark.expensive
def test_a_killed_ray_worker_leaves_its_run_resumable_to_the_same_numbers(local_ray, cli, monkeypatch, tmp_path):
    path = _experiments(tmp_path)
    args = ("run", "chapter5-td3", "--variant", "taud-mdp", "--profile", "smoke", "--executor", "ray", "-q")
    monkeypatch.setenv(FAULT_ENV, "exit@1")  # the Ray worker dies right after its first checkpoint
    cli(*args, experiments=path)
    store = Store(cli.db)
    (row,) = store.runs(experiment="chapter5-td3", profile="smoke")
    assert row["status"] == "interrupted" and store.latest_checkpoint(row["id"]) is not None
    store.close()
    monkeypatch.delenv(FAULT_ENV)
    result = cli(*args, experiments=path)  # resumes from the checkpoint that reached the driver
    assert result.exit_code == 0, result.output
    got = _numbers(cli.db, path, {"chapter5-td3"})
    want = _inline(path, ["chapter3-case1", "chapter5-td3"], ["authors", "taud-mdp"], tmp_path)  # as the first test
    assert len(got) == 1 and all(got[k] == want[k] for k in got)


@pytest.mark.slow
def test_with_a_shared_artifacts_directory_checkpoints_are_written_there(local_ray, cli, tmp_path):
    shared, path = tmp_path / "shared", _experiments(tmp_path)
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
        experiments=path,
    )
    assert result.exit_code == 0, result.output
    got = _numbers(cli.db, path, {"chapter4-pendulum-latest"})
    want = _inline(path, ["chapter4-pendulum-latest"], ["no-delay"], tmp_path)
    assert len(got) == 1 and all(got[k] == want[k] for k in got)
    store = Store(cli.db)
    (row,) = store.runs(experiment="chapter4-pendulum-latest", profile="smoke")
    path = Path(store.latest_checkpoint(row["id"])["path"])
    store.close()
    assert path.is_file() and path.is_relative_to(shared)
