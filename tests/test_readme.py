"""README and docs/ state what the code does: the settings table (docs/choices.md) matches the resolved
configs, the claims tables (docs/claims.md) and README's per-chapter table are what `ctlrl verify --format
markdown` prints for the committed references, and README stays a short front door."""

from pathlib import Path

import pytest
import yaml

from ctlrl import claims, readme, reference, spec
from ctlrl.reference import ReferenceResults

REPO = Path(__file__).resolve().parent.parent
README = (REPO / "README.md").read_text()
CLAIMS = (REPO / "docs" / "claims.md").read_text()
HOME = REPO / "docs" / "index.md"
CHOICES = (REPO / "docs" / "choices.md").read_text()


def _settings_rows():
    block = readme.block(CHOICES, "settings")
    assert block is not None, "docs/choices.md has no <!-- settings --> block"
    rows = [line.strip().strip("|").split("|") for line in block.splitlines() if line.startswith("| `")]
    return [tuple(cell.strip().strip("`") for cell in row) for row in rows]


@pytest.mark.parametrize("experiment,variant,key,value", _settings_rows())
def test_a_setting_the_docs_state_is_the_one_the_spec_resolves(experiment, variant, key, value):
    cfg = spec.load(REPO / "ctlrl" / "experiments.yaml")[experiment].runs("paper", variants=[variant])[0].config
    for part in key.split("."):
        cfg = cfg[part]
    assert cfg == yaml.safe_load(value), f"docs say {experiment}/{variant} {key} = {value}, the spec has {cfg!r}"


REFERENCES = [
    "results/reference/quick",
    "results/reference/v1/quick.ref.xz",
    "results/reference/v1/paper.ref.xz",
    "results/reference/paper",
]


@pytest.mark.slow
@pytest.mark.parametrize("source", REFERENCES)
def test_the_claims_tables_are_the_verify_output(source, monkeypatch):
    monkeypatch.chdir(REPO)
    results = ReferenceResults(source)
    profile = results.data["profile"]
    verdicts = claims.evaluate(results, profile, claims.in_scope(results, profile))
    fix = f"ctlrl verify --from {source} --format markdown --into FILE --allow-missing"
    text = claims.markdown(verdicts, profile, source, results)
    assert readme.block(CLAIMS, readme.claims_block(profile, Path(source))) == text, (
        f"docs/claims.md's table of {source} is stale: {fix.replace('FILE', 'docs/claims.md')}"
    )
    chapters = readme.block(README, readme.claims_block(profile, Path(source), "chapters"))
    if source == REFERENCES[0]:  # README's and the site's home page's results tables read the quick reference
        assert chapters == claims.chapter_table(verdicts, profile, source, results), (
            f"README's results table is stale: {fix.replace('FILE', 'README.md')}"
        )
        home = readme.block(HOME.read_text(), readme.claims_block(profile, Path(source), "chapters"))
        assert home == claims.chapter_table(verdicts, profile, source, results, docs="."), (
            f"docs/index.md's results table is stale: {fix.replace('FILE', 'docs/index.md')}"
        )


def test_the_readme_is_a_short_front_door():
    assert len(README.encode()) <= 15000, "README is a front door: readings and tables belong under docs/"
    for link in ("docs/claims.md", "docs/choices.md", "docs/reproducibility.md", "docs/experiments.md"):
        assert f"]({link})" in README and (REPO / link).is_file()


@pytest.mark.slow
def test_the_cross_cpu_spread_the_docs_state_is_the_smoke_references():
    page = (REPO / "docs" / "reproducibility.md").read_text()
    source = "results/reference/smoke"
    data = reference.load(REPO / source)
    assert len(reference.native_pairs(data)) >= 1, "the smoke reference should hold two CPU types' native runs"
    assert readme.block(page, f"spread:{source}") == reference.spread_tables(data), (
        "docs/reproducibility.md's spread tables are stale: regenerate them with reference.spread_tables"
    )
    summary = readme.block(page, f"spread-summary:{source}")
    assert summary == reference.spread_summary(data), (
        "docs/reproducibility.md's spread lines are stale: reference.spread_summary"
    )


def test_the_speed_tables_are_the_stored_bench_runs():
    """docs/speed.md's tables are `ctlrl bench --from FILE --into docs/speed.md` of stored `--json` runs."""
    import re

    from ctlrl import benchmarks

    page = (REPO / "docs" / "speed.md").read_text()
    sources = re.findall(r"<!-- bench:(\S+) -->", page)
    assert sources, "docs/speed.md should show at least one stored bench run"
    for source in sources:
        assert readme.block(page, f"bench:{source}") == benchmarks.markdown(benchmarks.load(REPO / source)), (
            f"docs/speed.md's table of {source} is stale: ctlrl bench --from {source} --into docs/speed.md"
        )
