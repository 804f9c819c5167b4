"""``ctlrl list`` and ``ctlrl show``: the experiments and their resolved configs."""

from __future__ import annotations

import json
import sys
from enum import Enum

import typer
import yaml
from rich.table import Table

from ..spec import DEFAULT_PROFILE
from .common import (
    NARROW,
    NoAliases,
    Profile,
    app,
    catalog,
    guarded,
    out,
)


# -- list / show ------------------------------------------------------------------------------
class ListFormat(str, Enum):
    table = "table"
    json = "json"
    names = "names"


@app.command("list")
@guarded
def list_experiments(
    format: ListFormat = typer.Option(
        ListFormat.table, "--format", help="table; json (one object per experiment); names (one per line, for scripts)"
    ),
):
    """Experiments with the figures they feed, their variants, seeds and profiles."""
    cat = catalog()
    rows = [exp.summary() for exp in cat]
    if format == ListFormat.json:
        sys.stdout.write(json.dumps(rows, indent=1) + "\n")
        return
    if format == ListFormat.names:
        sys.stdout.write("".join(r["name"] + "\n" for r in rows))
        return
    narrow = out.width < NARROW  # a narrow terminal: name, figures, description ('ctlrl show' has the rest)
    table = Table(title=f"experiments in {cat.file}")
    table.add_column("name", no_wrap=True)  # the column a user copies never breaks: the description folds
    columns = ("figures",) if narrow else ("figures", "system / algorithm", "variants", "seeds (paper)", "profiles")
    for col in columns:
        table.add_column(col, overflow="fold", max_width=16 if narrow else None)
    table.add_column("description", overflow="fold", ratio=1)
    for r in rows:
        cells = {
            "figures": ", ".join(r["figures"]),
            "system / algorithm": f"{r['system']} / {r['algorithm']}",
            "variants": ", ".join(r["variants"]),
            "seeds (paper)": str(r["seeds_paper"]),
            "profiles": ", ".join(r["profiles"]),
        }
        table.add_row(r["name"], *(cells[c] for c in columns), r["description"])
    out.print(table)


@app.command()
@guarded
def show(
    name: str,
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    variant: str | None = typer.Option(None, help="only this variant"),
    settings: list[str] | None = typer.Option(None, "--set", help="KEY=VALUE, as 'ctlrl run --set' takes it"),
):
    """The fully resolved config of an experiment, per variant, with its run ids."""
    cat = catalog()
    exp, profile = (cat.overridden([name], settings) if settings else cat)[name], profile.value
    variants = [variant] if variant else exp.variant_names
    doc = {
        "experiment": exp.name,
        "description": exp.description,
        "figures": exp.figures,
        "profile": profile,
        "variants": {},
    }
    for v in variants:
        runs = exp.runs(profile, variants=[v])
        cfg = exp.resolve(v, profile)
        doc["variants"][v] = {**cfg, "runs": {r.seed: r.id for r in runs}}
    out.print(yaml.dump(doc, Dumper=NoAliases, sort_keys=False), highlight=False, markup=False)
