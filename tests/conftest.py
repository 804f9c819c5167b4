import copy
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from ctlrl.cli import app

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
