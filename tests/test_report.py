"""The committed report (docs/report/) is what `ctlrl report --from results/reference/quick` writes now;
its images exist, are readable and sized for the web; with the docs extra, the site builds strictly."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ctlrl import report
from ctlrl.figures import FIGURES
from ctlrl.reference import ReferenceResults

pytestmark = pytest.mark.xdist_group("report")  # its module fixture is built once, on one worker (--dist loadgroup)

REPO = Path(__file__).resolve().parent.parent
SOURCE = "results/reference/quick"
COMMITTED = REPO / "docs" / "report"


@pytest.fixture(scope="module")
def generated(tmp_path_factory, monkeypatch_module):
    monkeypatch_module.chdir(REPO)
    out = tmp_path_factory.mktemp("report")
    report.write(ReferenceResults(SOURCE), "quick", SOURCE, out, images=False)
    return out


@pytest.fixture(scope="module")
def monkeypatch_module():
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


@pytest.mark.slow
def test_the_committed_pages_are_what_the_report_writes_now(generated):
    pages = sorted(p.name for p in generated.glob("*.md"))
    assert pages == ["chapter3.md", "chapter4.md", "chapter5.md", "chapter6.md", "index.md"]
    for name in pages:
        assert (COMMITTED / name).read_text() == (generated / name).read_text(), (
            f"docs/report/{name} is stale: ctlrl report --from {SOURCE}"
        )


def test_every_figure_the_project_draws_is_on_a_page_with_a_readable_image():
    from PIL import Image

    text = "".join((COMMITTED / f"chapter{n}.md").read_text() for n in (3, 4, 5, 6))
    images = re.findall(r"!\[[^\]]*\]\((figures/[^)]+\.png)\)", text)
    assert {f"## Fig. {n}" in text for n in FIGURES} == {True}
    assert len(images) == len(FIGURES)  # the quick reference draws every figure
    for rel in images:
        path = COMMITTED / rel
        assert path.stat().st_size < 300_000, f"{rel}: too large for a web page"
        with Image.open(path) as im:
            im.verify()
            assert min(im.size) > 100


@pytest.mark.slow
def test_a_reading_is_included_as_written(generated):
    reading = (REPO / "docs" / "readings" / "chapter6.md").read_text().strip()
    assert reading in (generated / "chapter6.md").read_text()


@pytest.mark.slow
def test_the_site_builds_with_strict_links(tmp_path):
    pytest.importorskip("mkdocs")
    shutil.copytree(REPO / "docs", tmp_path / "docs")
    shutil.copy(REPO / "mkdocs.yml", tmp_path / "mkdocs.yml")
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr


def test_the_readings_value_blocks_hold_what_the_reference_gives_now():
    """A number of a reading inside a value block is the stored runs' (readme.fill_values, which `ctlrl
    report` writes back): a stale block fails here; a block naming a claim without a verdict is refused."""
    import ctlrl.claims as cl
    from ctlrl import readme
    from ctlrl.errors import UsageError

    verdicts = {v.claim.id: v for v in cl.evaluate(ReferenceResults(REPO / "results/reference/quick"), "quick")}
    blocks = 0
    for reading in sorted((REPO / "docs" / "readings").glob("chapter*.md")):
        text = reading.read_text()
        blocks += len(readme.VALUE.findall(text))
        assert readme.fill_values(text, verdicts, str(reading)) == text, f"{reading}: run ctlrl report --from ..."
    assert blocks >= 10
    stale = "<!-- value:3.3-actions-near-zero/spread -->0.5 [0.4, 0.6]<!-- /value -->"
    assert readme.fill_values(stale, verdicts, "x") != stale  # the positive control: a stale number is rewritten
    with pytest.raises(UsageError, match="no-such-claim"):
        readme.fill_values("<!-- value:no-such-claim -->1<!-- /value -->", verdicts, "x")


@pytest.mark.slow
def test_each_chapter_page_lists_what_would_decide_its_own_open_claims(generated):
    """The index's table of open claims is split over the chapter pages: every row on the page of the
    claim's chapter, none elsewhere."""
    rows = lambda text: set(re.findall(r"^\| (\d\.[^ |]+) \| (?:undecided|partial) \|", text, re.M))  # noqa: E731
    everywhere = rows((generated / "index.md").read_text())
    assert everywhere, "the quick reference has open claims with runs still to do"
    for n in (3, 4, 5, 6):
        page = (generated / f"chapter{n}.md").read_text()
        assert rows(page) == {c for c in everywhere if c.startswith(f"{n}.")}
        assert ("## What would decide the open claims of Chapter" in page) == bool(rows(page))
