import copy
import fcntl
import os
import shutil
from pathlib import Path

import pytest
import torch
import yaml
from typer.testing import CliRunner

# The CLI's tables take $COLUMNS as the terminal's width (cli/common.py); pytest-xdist's workers set it to
# their own, so the tests that read a table would see it folded: they read the 160 columns of a pipe.
os.environ.pop("COLUMNS", None)

from ctlrl import reference, spec
from ctlrl.cli import app
from ctlrl.store import Store

if os.environ.get("PYTEST_XDIST_WORKER"):
    # `pytest -n 2` on 2 cores: a test's own torch ops beside the other worker's get one thread, not
    # OpenMP's two that wait at every barrier for the taken core (ctlrl/threads.py; ~10x slower)
    torch.set_num_threads(1)

REPO = Path(__file__).resolve().parent.parent
SHIPPED = yaml.safe_load((REPO / "ctlrl" / "experiments.yaml").read_text())


@pytest.fixture
def experiments(tmp_path):
    """Write an experiments file (a modified copy of the shipped one) and return its path."""

    def write(data=None, text=None):
        path = tmp_path / "experiments.yaml"
        path.write_text(text if text is not None else yaml.safe_dump(data if data is not None else SHIPPED))
        return path

    return write


@pytest.fixture
def shipped():
    return copy.deepcopy(SHIPPED)


@pytest.fixture
def cli(tmp_path, monkeypatch):
    """Invoke ctlrl in a temporary working directory with its own database."""
    monkeypatch.chdir(tmp_path)
    runner = CliRunner()
    db = tmp_path / "results" / "ctlrl.db"

    def invoke(*args, experiments=None):
        pre = ["--db", str(db)] + (["--experiments", str(experiments)] if experiments else [])
        return runner.invoke(app, pre + [str(a) for a in args], catch_exceptions=False)

    invoke.db = db
    return invoke


# Jobs that no shipped experiment uses yet: a small experiment each (smoke-sized in its base).
def _example(algo: str, what: str) -> dict:
    """A test-only experiment: ``algo`` on the Chapter 4 pendulum, extended state, tau = 4, 300 steps."""
    return {
        "description": f"test only: {what} on the Chapter 4 pendulum",
        "system": {"name": "ncs-pendulum", "params": {"state": "extended", "tau": 4, "episode_steps": 50}},
        "agent": {"algo": algo, "params": {"hidden": [16, 16], "batch_size": 16, "replay_capacity": 1000}},
        "protocol": {
            "steps": 300,
            "eval_every": 150,
            "eval_episodes": 2,
            "checkpoint_every": 100,
            "eval_x0": ["pi", 0],
        },
        "seeds": [0],
    }


EXAMPLES = {
    "ddpg": _example("ddpg", "DDPG"),
    "sb3-td3": _example("sb3-td3", "SB3's TD3 (the peer no shipped experiment trains, jobs/peer.py)"),
}


def experiments_file(tmp_path):
    data = copy.deepcopy(SHIPPED)
    for job, body in EXAMPLES.items():
        data["experiments"][f"example-{job}"] = body
    path = tmp_path / "experiments.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="session")
def pretrained(tmp_path_factory, worker_id):
    """A directory whose store holds every stage-1 smoke run of both sources (the networks stage 2 loads).

    Read-only for the tests (they copy it). Computed once for the session: under xdist the first
    worker to need it builds it in the workers' shared temporary root, the others wait on the lock.
    """
    root = tmp_path_factory.getbasetemp() if worker_id == "master" else tmp_path_factory.getbasetemp().parent
    base = root / "pretrained"
    with open(root / "pretrained.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (base / "built").exists():
            shutil.rmtree(base, ignore_errors=True)
            base.mkdir()
            _pretrain(base)
            (base / "built").touch()
    return base


def smoke_run(workdir: Path, *args: str) -> None:
    """`ctlrl run ARGS --profile smoke -q` in workdir, on its experiments.yaml and its own database."""
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(workdir)
        result = CliRunner().invoke(
            app,
            ["--db", "results/ctlrl.db", "--experiments", str(workdir / "experiments.yaml"), "run", *args]
            + ["--profile", "smoke", "-q"],
            catch_exceptions=False,
        )
    assert result.exit_code == 0, result.output


def stored_runs(workdir: Path, experiment: str) -> list[dict]:
    """EXPERIMENT's smoke runs in workdir's database, as a reference file holds them."""
    store = Store(workdir / "results" / "ctlrl.db")
    runs = reference.build(store, spec.load(workdir / "experiments.yaml"), "smoke")["runs"]
    store.close()
    return [r for r in runs if r["experiment"] == experiment]


def _pretrain(base: Path) -> None:
    experiments_file(base)
    smoke_run(base, "chapter3-authors")
    smoke_run(base, "chapter3-pretrain", "--seeds", "0,1")  # stage-1 seed 1: what a stage1_seed change loads


def store_numbers(workdir, experiment, variant, *args) -> dict:
    """EXPERIMENT/VARIANT run at smoke by the CLI in workdir (its own database): its runs' numbers by run id."""
    smoke_run(workdir, experiment, "--variant", variant, *args)
    return {
        r["run_id"]: (r["seed"], r["summary"], r["curves"], r["evaluations"]) for r in stored_runs(workdir, experiment)
    }


SCALED_AGENT_KEYS = ("warmup_steps", "learning_starts", "pretrain_updates", "handover_updates")


def shrink(path: Path, experiment: str, variant: str, factor: int) -> None:
    """Divide EXPERIMENT/VARIANT's smoke length by ``factor`` in the experiments file at ``path``: its steps,
    episode length, evaluation and checkpoint periods, warm-up, learning start and pre-training updates, with
    one evaluation episode. For the tests that compare two ways of computing one run (-j, executors,
    batching): a short run differs as a long one would."""
    data = yaml.safe_load(path.read_text())
    resolved = next(e for e in spec.load(path) if e.name == experiment).resolve(variant, "smoke")

    def divided(block: dict, keys) -> dict:
        return {k: max(1, block[k] // factor) for k in keys if block.get(k)}

    protocol = divided(resolved["protocol"], ("steps", "eval_every", "checkpoint_every"))
    if resolved["protocol"].get("eval_episodes"):
        protocol["eval_episodes"] = 1
    agent = divided(resolved["agent"]["params"], SCALED_AGENT_KEYS)
    episode = divided(resolved["system"]["params"], ("episode_steps",))
    exp = data["experiments"][experiment] = copy.deepcopy(data["experiments"][experiment])  # YAML anchors share
    body = exp.get("variants", {}).get(variant, exp)  # an experiment without variants: its implicit one
    if episode:  # not a size a profile may change: the variant's own system
        body.setdefault("system", {}).setdefault("params", {}).update(episode)
    smoke = body.setdefault("profiles", {}).setdefault("smoke", {})
    smoke["protocol"] = {**smoke.get("protocol", {}), **protocol}
    if agent:
        smoke["agent"] = {**smoke.get("agent", {}), "params": {**smoke.get("agent", {}).get("params", {}), **agent}}
    path.write_text(yaml.safe_dump(data))


def pytest_collection_modifyitems(config, items):
    """An expensive test is slow too, so that -m 'not slow' leaves out both tiers above the quick one."""
    for item in items:
        if item.get_closest_marker("expensive") and not item.get_closest_marker("slow"):
            item.add_marker(pytest.mark.slow)
