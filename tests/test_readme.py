"""README states what the code does: its settings table matches the resolved configs, its claims tables
are what `ctlrl verify --format markdown` prints for the committed references."""
from pathlib import Path

import pytest
import yaml

from ctlrl import claims, readme, spec
from ctlrl.results import ReferenceResults

REPO = Path(__file__).resolve().parent.parent
README = (REPO / "README.md").read_text()


def _settings_rows():
    block = readme.block(README, "settings")
    assert block is not None, "README has no <!-- settings --> block"
    rows = [line.strip().strip("|").split("|") for line in block.splitlines() if line.startswith("| `")]
    return [tuple(cell.strip().strip("`") for cell in row) for row in rows]


@pytest.mark.parametrize("experiment,variant,key,value", _settings_rows())
def test_a_setting_readme_states_is_the_one_the_spec_resolves(experiment, variant, key, value):
    cfg = spec.load(REPO / "ctlrl" / "experiments.yaml")[experiment].runs("paper", variants=[variant])[0].config
    for part in key.split("."):
        cfg = cfg[part]
    assert cfg == yaml.safe_load(value), f"README says {experiment}/{variant} {key} = {value}, the spec has {cfg!r}"


REFERENCES = ["results/reference/quick.json", "results/reference/v1/quick.json", "results/reference/v1/paper.json"]


@pytest.mark.parametrize("source", REFERENCES)
def test_the_readme_claims_table_is_the_verify_output(source, monkeypatch):
    monkeypatch.chdir(REPO)
    results = ReferenceResults(source)
    profile = results.data["profile"]
    text = claims.markdown(claims.evaluate(results, profile, claims.in_scope(results, profile)), profile, source)
    assert readme.block(README, readme.claims_block(profile, Path(source))) == text, (
        f"README's claims table of {source} is stale: ctlrl verify --from {source} --format markdown "
        f"--into README.md --allow-missing")
