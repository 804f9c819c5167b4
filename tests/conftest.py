import copy
import os
from pathlib import Path

import pytest
import torch
import yaml
from typer.testing import CliRunner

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
EXAMPLES = {
    "ddpg": {
        "description": "test only: DDPG on the Chapter 4 pendulum",
        "system": {"name": "ncs-pendulum", "params": {"state": "extended", "tau": 4, "episode_steps": 50}},
        "agent": {"algo": "ddpg", "params": {"hidden": [16, 16], "batch_size": 16, "replay_capacity": 1000}},
        "protocol": {
            "steps": 300,
            "eval_every": 150,
            "eval_episodes": 2,
            "checkpoint_every": 100,
            "eval_x0": ["pi", 0],
        },
        "seeds": [0],
    },
}


def experiments_file(tmp_path):
    data = copy.deepcopy(SHIPPED)
    for job, body in EXAMPLES.items():
        data["experiments"][f"example-{job}"] = body
    path = tmp_path / "experiments.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="session")
def pretrained(tmp_path_factory):
    """A directory whose store holds every stage-1 smoke run of both sources (the networks stage 2 loads)."""
    base = tmp_path_factory.mktemp("pretrained")
    path = experiments_file(base)
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(base)
        result = CliRunner().invoke(
            app,
            [
                "--db",
                "results/ctlrl.db",
                "--experiments",
                str(path),
                "run",
                "chapter3-pretrain",
                "chapter3-authors",
                "--profile",
                "smoke",
                "-q",
            ],
            catch_exceptions=False,
        )
    assert result.exit_code == 0, result.output
    return base


def store_numbers(workdir, monkeypatch, experiment, variant, *args) -> dict:
    """EXPERIMENT/VARIANT run at smoke by the CLI in workdir (its own database): its runs' numbers by run id."""
    monkeypatch.chdir(workdir)
    path = workdir / "experiments.yaml"
    result = CliRunner().invoke(
        app,
        [
            "--db",
            "results/ctlrl.db",
            "--experiments",
            str(path),
            "run",
            experiment,
            "--variant",
            variant,
            "--profile",
            "smoke",
            "-q",
            *args,
        ],
        catch_exceptions=False,
    )
    assert result.exit_code == 0, result.output
    store = Store(workdir / "results" / "ctlrl.db")
    data = reference.build(store, spec.load(path), "smoke")
    store.close()
    return {
        r["run_id"]: (r["seed"], r["summary"], r["curves"], r["evaluations"])
        for r in data["runs"]
        if r["experiment"] == experiment
    }
