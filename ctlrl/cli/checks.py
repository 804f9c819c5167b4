"""``ctlrl check``: the bit-for-bit regression check (the policy is ctlrl/checking.py)."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.markup import escape

from .. import checking
from .. import reference as ref
from .common import (
    CheckArithmetic,
    Profile,
    app,
    catalog,
    guarded,
    out,
    reference_file,
)


@app.command()
@guarded
def check(
    names: list[str] | None = typer.Argument(None, help="only these experiments (default: all)"),
    profile: Profile = typer.Option("smoke"),
    reference: Path | None = typer.Option(None, help="reference folder or file (default results/reference/PROFILE)"),
    jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="worker processes (the numbers do not depend on it)"),
    arithmetic: CheckArithmetic = typer.Option(
        CheckArithmetic.auto,
        "--arithmetic",
        help="portable: bit-identical on every x86-64 CPU (arithmetic.py, about half the speed); native: this "
        "machine type's own arithmetic, against the reference's runs of the same machine type; auto: native "
        "where the reference holds this machine type (or one stored by CPU name only that this machine "
        "matches, then portable if its bits differ), else portable",
    ),
    covering: bool = typer.Option(
        False,
        "--covering",
        help="only one run per code path (algorithm, system, MDP form, state, Lagrangian form), the "
        "cheapest, with what it loads (checking.covering): what CI checks",
    ),
):
    """Rerun every experiment (or NAMES and what they load) at PROFILE into a temporary database and
    compare the named ones, bit for bit, with the reference's runs of the same machine type (ctlrl/checking.py)."""
    profile = profile.value
    path = reference or ref.reference_path(profile)
    stored = reference_file(path, "--reference")
    result = checking.check(
        catalog(),
        stored,
        str(path),
        profile,
        names,
        jobs,
        arithmetic.value,
        lambda s: out.print(s, highlight=False),
        sample=covering,
    )
    for d in result.diffs:
        out.print(f"[red]differs[/] {escape(d)}", highlight=False)
    sample = ", the covering sample" if covering else ""
    out.print(
        f"check ({profile}, {result.arithmetic} arithmetic{sample}): {result.runs} runs compared with {path}'s "
        f"runs of machine type {', '.join(result.compared)}, bit for bit: "
        f"{'OK' if not result.diffs else f'{len(result.diffs)} differences'}",
        highlight=False,
    )
    if result.diffs:
        raise typer.Exit(1)
