"""``ctlrl report`` and ``ctlrl bench``: the pages generated from stored results and measurements."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer
from rich.table import Table

from .. import paths, readme
from ..errors import UsageError
from ..spec import DEFAULT_PROFILE
from .common import (
    Profile,
    app,
    err,
    guarded,
    headless_figures,
    out,
    results_of,
)


@app.command()
@guarded
def report(
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    from_file: Path | None = typer.Option(None, "--from", help="a reference folder or file instead of the database"),
    out_dir: Path = typer.Option(Path("docs") / "report", "--out", help="where the pages and figures go"),
    images: bool = typer.Option(True, "--images/--no-images", help="draw the figures (PNG for the web)"),
):
    """Write the stored results as Markdown: an index and one page per chapter with its figures, their
    captions, the verdicts of their claims and the chapter's reading (docs/readings/chapterN.md, whose
    value blocks it fills from the same verdicts, in the reading too)."""
    headless_figures()
    from .. import report as rp  # matplotlib: not at the CLI's start

    paths.writable_dir(out_dir, "--out")
    results, profile = results_of(profile, from_file)
    written = rp.write(results, profile, str(from_file or results.source), out_dir, images=images, update_readings=True)
    for p in written:
        out.print(f"wrote {p}")


# -- bench -------------------------------------------------------------------------------------
@app.command()
@guarded
def bench(
    only: str | None = typer.Option(None, help="one benchmark group"),
    as_json: bool = typer.Option(False, "--json", help="one JSON object per line"),
    from_file: Path | None = typer.Option(
        None, "--from", help="show a stored 'ctlrl bench --json' run instead of measuring"
    ),
    into: Path | None = typer.Option(
        None, "--into", help="with --from: write its table into the page's <!-- bench:FILE --> block"
    ),
):
    """Measure ctlrl against its own per-element baseline and its peers, side by side."""
    from .. import benchmarks  # torch and numba: not at the CLI's start

    if into is not None and from_file is None:
        raise UsageError("--into writes a stored run's table: give the run with --from FILE")
    if from_file is not None:
        paths.readable_file(from_file, "--from", hint="store a run with 'ctlrl bench --json > FILE'")
        try:
            records = benchmarks.load(from_file)
        except (ValueError, TypeError) as e:
            raise UsageError(f"--from {from_file}: not a 'ctlrl bench --json' run ({e})") from None
        if into is not None:
            paths.readable_file(into, "--into")
            readme.replace_block(into, f"bench:{from_file.as_posix()}", benchmarks.markdown(records))
            err.print(f"wrote block 'bench:{from_file.as_posix()}' into {into}")
            return
    else:
        records = benchmarks.run(only)
    if as_json:
        for r in records:
            sys.stdout.write(json.dumps(r.as_dict()) + "\n")
        return
    table = Table(title="ctlrl bench")
    for col in ("name", "value", "unit", "baseline", "ratio", "peak RSS MB"):
        table.add_column(col)
    for r in records:
        table.add_row(
            r.name,
            f"{r.value:,.0f}",
            r.unit,
            f"{r.baseline:,.0f} ({r.baseline_name})" if r.baseline else "-",
            f"{r.ratio:.3g}x" if r.ratio else "-",
            f"{r.peak_rss_mb:.0f}",
        )
    out.print(table)
