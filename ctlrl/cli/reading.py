"""``ctlrl export``, ``plot``, ``verify``, ``register`` and ``plan``: what the stored results say."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from .. import claims as cl
from .. import compare as cmp
from .. import paths, readme
from .. import plan as pl
from .. import reference as ref
from .. import rollout as ro
from ..claims import evaluate, registry
from ..claims.rule import fmt
from ..errors import UsageError
from ..reference import ReferenceResults
from ..results import StoreResults
from ..spec import DEFAULT_PROFILE
from ..store import Store, default_db_path
from .common import (
    Arithmetic,
    ClaimFormat,
    Device,
    ExecutorKind,
    ExportFormat,
    Profile,
    app,
    catalog,
    err,
    fail,
    guarded,
    headless_figures,
    open_store,
    out,
    profile_hint,
    results_of,
    state,
)
from .running import run


# -- export ------------------------------------------------------------------------------------
@app.command()
@guarded
def export(
    name: str | None = typer.Argument(
        None, help="experiment (all when omitted); with --reference the other experiments' files stay as they are"
    ),
    format: ExportFormat = typer.Option(ExportFormat.csv, "--format"),
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    out_file: Path | None = typer.Option(None, "--out", help="file to write (default: stdout)"),
    reference: bool = typer.Option(
        False, "--reference", help="write results/reference/PROFILE/ (one file per experiment; --out: elsewhere)"
    ),
    replace: bool = typer.Option(
        False,
        "--replace",
        help="--reference: only the database's runs (default: also keep the "
        "file's runs the database lacks, where their run ids still stand)",
    ),
):
    """Export stored results: summaries, curves and per-grid-point evaluations."""
    profile = profile.value
    if out_file is not None and not (reference and ref.is_folder(out_file)):
        paths.writable_file(out_file, "--out")
    cat = catalog()
    store = open_store(create=False)
    data = ref.build(store, cat, profile)
    if reference:
        path = out_file or ref.reference_path(profile)
        if ref.is_folder(path):
            paths.writable_dir(path, "--out" if out_file else "the reference folder")
        else:
            paths.writable_file(path, "--out" if out_file else "the reference file")
        if name is not None:
            cat[name]
        data, counts, written = ref.export(data, path, cat, profile, replace, [name] if name else None)
        err.print(
            f"wrote {len(data['runs'])} runs to {path}: {counts['database']} from {store.path}, "
            f"{counts['kept']} kept from the reference, {counts['dropped']} of its runs dropped "
            f"(their run ids no longer in experiments.yaml); files rewritten: "
            f"{', '.join(p.name for p in written) or 'none'}",
            highlight=False,
        )
        return
    if name is not None:
        cat[name]
        data["runs"] = [r for r in data["runs"] if r["experiment"] == name]
    if not data["runs"]:
        held = profile_hint(StoreResults(store, cat), profile, [name] if name else None)
        what = f" of {name}" if name else ""
        raise UsageError(f"no finished runs{what} at profile {profile!r} in {store.path}{held}")
    text = ref.as_text(data, format.value)
    if out_file:
        out_file.parent.mkdir(parents=True, exist_ok=True)
        tmp = out_file.with_suffix(out_file.suffix + ".tmp")
        tmp.write_text(text)
        tmp.replace(out_file)
        err.print(f"wrote {out_file}")
    else:
        sys.stdout.write(text)


@app.command()
@guarded
def plot(
    fig: str | None = typer.Option(None, "--fig", help="figure number, e.g. 3.4"),
    all_: bool = typer.Option(False, "--all", help="every figure that has data"),
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    out_dir: Path = typer.Option(Path("plots"), "--out"),
    from_file: Path | None = typer.Option(None, "--from", help="a reference folder or file instead of the database"),
    formats: str = typer.Option("png,pdf", "--formats", help="comma-separated: png, pdf or both"),
    dpi: int = typer.Option(150, "--dpi", min=10, max=1200, help="raster resolution of the PNGs"),
    running: bool = typer.Option(
        False, "--running", help="also the runs still training (or interrupted), up to their last stored point"
    ),
):
    """Draw figures from stored runs (PNG and PDF), or from a reference file's runs."""
    headless_figures()
    from ..figures import FIGURES, MissingRuns, lookup, render  # matplotlib: not at the CLI's start

    if (fig is None) == (not all_):
        raise UsageError("give either --fig N or --all")
    kinds = tuple(dict.fromkeys(f.strip() for f in formats.split(",") if f.strip()))
    if not kinds or set(kinds) - {"png", "pdf"}:
        raise UsageError(f"--formats {formats!r}: give png, pdf or png,pdf")
    paths.writable_dir(out_dir, "--out")
    results, profile = results_of(profile, from_file, live=running)
    if hasattr(results, "machine_names"):
        err.print(f"runs read from: {results.machine_names()}", highlight=False)
    if fig is not None:
        try:
            written = render(lookup(fig), results, profile, out_dir, kinds, dpi)
        except MissingRuns as e:
            hint = profile_hint(results, profile, e.experiments)
            raise MissingRuns(e.experiments, profile, results.source, hint) from None
        for p in written:
            out.print(f"wrote {p}")
        return
    drawn = 0
    for fdef in FIGURES.values():
        try:
            written = render(fdef, results, profile, out_dir, kinds, dpi)
        except MissingRuns as e:
            err.print(f"skip figure {fdef.number}: {e}", highlight=False)
            continue
        drawn += 1
        for p in written:
            out.print(f"wrote {p}")
    if not drawn:
        raise UsageError(f"no figure has data at profile {profile!r}{profile_hint(results, profile)}")


@app.command()
@guarded
def verify(
    names: list[str] | None = typer.Argument(None, help="only the claims reading these experiments"),
    chapter: int | None = typer.Option(None, help="only the claims of this chapter"),
    fig: str | None = typer.Option(None, "--fig", help="only the claims of this figure"),
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    from_file: Path | None = typer.Option(None, "--from", help="a reference folder or file instead of the database"),
    format: ClaimFormat = typer.Option(
        ClaimFormat.table, "--format", help="compact: one line per claim (id, status, estimate [interval], threshold)"
    ),
    status: list[str] | None = typer.Option(None, "--status", help="only claims with this status (repeatable)"),
    show_missing: bool = typer.Option(
        False, "--show-missing", help="table from the database: also list the claims without runs"
    ),
    allow_missing: bool = typer.Option(
        False, "--allow-missing", help="claims without data or measured in part do not fail the exit code"
    ),
    into: Path | None = typer.Option(
        None,
        "--into",
        help="with --format markdown: replace this source's "
        "blocks in this file (the claims table in docs/claims.md, the "
        "per-chapter table in README.md)",
    ),
):
    """Check the dissertation's claims over stored numbers.

    Scope: the claims of NAMES, --chapter or --fig; by default those of every experiment with a run.
    Exit 0 every claim in scope holds; 1 one does not hold, its positive control fails, or a check
    broke; 3 claims without data or measured in part (unless --allow-missing), and always when
    nothing in scope was measured.
    """
    if into is not None:
        paths.readable_file(into, "--into")
        paths.writable_file(into, "--into")
    results, profile = results_of(profile, from_file)
    for n in names or []:
        catalog()[n]  # an unknown experiment is exit 2, naming it
    try:
        verdicts = cl.selected(results, profile, chapter, fig, names, status)
    except cl.NothingInScope as e:
        fail(str(e), 3)
    summary = cl.Summary.of(verdicts)
    if format == ClaimFormat.compact:
        sys.stdout.write(cl.compact(verdicts) + f"\n{summary.line()}\n")
    elif format == ClaimFormat.json:
        sys.stdout.write(json.dumps(cl.as_json(verdicts, profile, results), indent=1) + "\n")
    elif format == ClaimFormat.markdown and into is not None:
        for name in readme.write_claim_blocks(into, verdicts, profile, from_file, results):
            err.print(f"wrote block '{name}' into {into}")
    elif format == ClaimFormat.markdown:
        sys.stdout.write(cl.markdown(verdicts, profile, results.source, results))
    else:  # after a run, the table lists the claims of what it ran, not of the variants it did not
        unmade = [v for v in verdicts if v.status == cl.NO_DATA] if from_file is None and not show_missing else []
        out.print(cl.rich_table([v for v in verdicts if v not in unmade], profile, results.source))
        if unmade:
            out.print(
                f"{len(unmade)} claims in scope read runs this database lacks (not listed; --show-missing "
                f"lists them with the command that makes each): {', '.join(v.claim.id for v in unmade)}",
                highlight=False,
            )
        out.print(summary.line(), highlight=False)
        if hasattr(results, "machine_names"):
            out.print(f"runs read from: {results.machine_names()}", highlight=False)
    if verdicts and all(v.status == cl.NO_DATA for v in verdicts):
        err.print(f"no claim has data at profile {profile!r}{profile_hint(results, profile)}", soft_wrap=True)
    code = summary.exit_code(allow_missing)
    if code:
        raise typer.Exit(code)


@app.command()
@guarded
def register(
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    from_file: Path | None = typer.Option(None, "--from", help="the pilot (default: results/reference/PROFILE)"),
):
    """Fix the seed counts of the tests the pilot cannot decide (claims/registered.yaml), before their runs:
    entries are added for tests without one, never changed (claims/registry.py)."""
    source = from_file or ref.reference_path(profile.value)
    results, profile_ = results_of(profile, source)
    before = registry.load()
    after = registry.propose(evaluate(results, profile_), profile_, str(source), before)
    added = sum(len(t) for t in after.get(profile_, {}).values()) - sum(
        len(t) for t in before.get(profile_, {}).values()
    )
    registry.write(after)
    err.print(f"registered {added} tests at {profile_} from {source} in {registry.REGISTRY}", highlight=False)


@app.command()
@guarded
def plan(
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    budget: float = typer.Option(20.0, min=0.0, help="core-hours of training to spend"),
    from_file: Path | None = typer.Option(None, "--from", help="what is stored (default: results/reference/PROFILE)"),
    as_json: bool = typer.Option(False, "--json", help="the schedule as JSON"),
    execute: bool = typer.Option(False, "--run", help="run the schedule, task by task (each resumable)"),
):
    """The runs that decide the most registered claims per core-hour within BUDGET (ctlrl/plan.py)."""
    source = from_file or ref.reference_path(profile.value)
    results, profile_ = results_of(profile, source)
    db = open_store(create=False) if (state.db or default_db_path()).is_file() else None  # its wall times, if any
    tasks = pl.plan(catalog(), results, profile_, budget, store=db)
    if as_json:
        sys.stdout.write(json.dumps([t.as_dict() for t in tasks], indent=1) + "\n")
    else:
        out.print(pl.table(tasks, budget, profile_), markup=False, highlight=False, soft_wrap=True)
    for t in tasks if execute else []:  # one task at a time, each as 'ctlrl run' does it (resumable)
        run(
            [t.experiment],
            profile=Profile(profile_),
            seeds=",".join(map(str, t.seeds)),
            variant=[t.variant],
            jobs=1,
            device=Device.cpu,
            arithmetic=Arithmetic.native,
            threads=None,
            force=False,
            with_deps=True,
            executor=ExecutorKind.process,
            address=None,
            artifacts=None,
            quiet=False,
            dry_run=False,
        )


@app.command()
@guarded
def rollout(
    run_id: str = typer.Argument(..., help="a finished run's id (ctlrl status lists them)"),
    x0: str | None = typer.Option(None, "--x0", help="initial state, e.g. 'pi, 0' (default: drawn from its p0)"),
    steps: int = typer.Option(0, "--steps", min=0, help="episode length (default: the run's evaluation length)"),
    out_dir: Path = typer.Option(Path("plots"), "--out"),
):
    """Roll a stored policy out from a chosen initial state: its response as CSV and a figure (ctlrl/rollout.py)."""
    headless_figures()
    paths.writable_dir(out_dir, "--out")
    response = ro.rollout(open_store(create=False), run_id, ro.parse_x0(x0) if x0 else None, steps)
    for p in ro.write(response, out_dir):
        out.print(f"wrote {p}")
    out.print(", ".join(f"{k} {v:.6g}" for k, v in response.metrics.items()), highlight=False)


def _source(path: Path, profile: str):
    """A database (.db) at ``profile``, or a reference file/folder at its own profile: (results, profile)."""
    if path.suffix == ".db":
        paths.readable_file(path, "compare")
        return StoreResults(Store(path, create=False), catalog()), profile
    paths.readable_reference(path, "compare", hint="a .db file, or a reference such as results/reference/quick")
    results = ReferenceResults(path)
    return results, results.data["profile"]


@app.command()
@guarded
def compare(
    a: Path = typer.Argument(..., help="results A: a .db file or a reference file/folder"),
    b: Path = typer.Argument(..., help="results B: the same kinds"),
    profile: Profile = typer.Option(DEFAULT_PROFILE, help="the profile of a database A (a reference has its own)"),
    profile_b: Profile | None = typer.Option(None, "--profile-b", help="the profile of a database B (default: A's)"),
    changed: bool = typer.Option(False, "--changed", help="only the claims whose status differs"),
):
    """A and B side by side: each claim's verdicts and estimates, then the rliable aggregates (IQM,
    performance profile, probability of improvement) with 95% stratified bootstrap intervals (ctlrl/compare.py)."""
    ra, pa = _source(a, profile.value)
    rb, pb = _source(b, (profile_b or profile).value)
    rows = cmp.claim_deltas(cl.evaluate(ra, pa), cl.evaluate(rb, pb))
    width = max((len(r["claim"]) for r in rows), default=10)
    out.print(f"A: {a} ({pa})   B: {b} ({pb})", highlight=False)
    for r in rows:
        if changed and r["a"] == r["b"]:
            continue
        shown = "; ".join(f"{fmt(x)} -> {fmt(y)} ({fmt(y - x)})" for _, x, y in r["tests"][:2]) or "-"
        more = f" (+{len(r['tests']) - 2} tests)" if len(r["tests"]) > 2 else ""
        out.print(f"{r['claim']:<{width}}  {r['a']:<13} -> {r['b']:<13}  {shown}{more}", highlight=False)
    agg = cmp.aggregate(cmp.scores(ra, pa, rb, pb))
    if agg is None:
        out.print("no experiment/variant has finished runs in both: no aggregate", highlight=False)
        return
    iv = lambda t: f"{t[0]:.3f} [{t[1]:.3f}, {t[2]:.3f}]"  # noqa: E731
    out.print(
        f"aggregates over {len(agg.tasks)} tasks (final values, min-max normalised per task over A and B; "
        f"95% stratified bootstrap, {cmp.BOOTSTRAP} resamples):",
        highlight=False,
    )
    out.print(f"  IQM                 A {iv(agg.iqm[0])}   B {iv(agg.iqm[1])}", highlight=False)
    for tau, (sa, sb) in agg.profile.items():
        out.print(f"  share above {tau:<5}   A {iv(sa)}   B {iv(sb)}", highlight=False)
    out.print(f"  P(A > B)            {iv(agg.improvement)}", highlight=False)
