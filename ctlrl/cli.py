"""The ``ctlrl`` command line: list, show, run, status, export, plot, verify, register, plan, check, report,
bench.

Exit codes: 0 success; 1 a claim with data does not hold / a regression check differs / a run
failed; 2 bad input (experiments file, unknown figure, missing runs, unusable database); 3 ``verify``
found claims without data, measured in part or undecided (0 with --allow-missing); 130 interrupted
(Ctrl-C; the interrupted runs resume with the same command).
"""

from __future__ import annotations

import csv
import io
import json
import signal
import sys
import tempfile
from enum import Enum
from pathlib import Path

import typer
import yaml
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from . import paths, readme
from . import reference as ref
from .errors import CtlrlError, UsageError
from .schema import FieldError
from .spec import DEFAULT_PROFILE, PROFILES, load, parse_seeds
from .store import Store, alive, default_db_path, progress

# ``runner`` (and with it torch) is imported by the commands that run something: ``ctlrl list``,
# ``show``, ``status`` and ``--help`` load no torch (docs/layout.md).

app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Run, store, plot and verify the experiments of the dissertation."
)
_WIDTH = None if sys.stdout.isatty() else 160  # rich would wrap tables at 80 columns in pipes and CI
out = Console(width=_WIDTH)
err = Console(stderr=True, width=_WIDTH)


class State:
    experiments: Path | None = None
    db: Path | None = None


state = State()


@app.callback()
def _global(
    experiments: Path | None = typer.Option(
        None, "--experiments", help="experiments file (default: ./experiments.yaml, else the packaged copy)"
    ),
    db: Path | None = typer.Option(None, "--db", help="results database (default: $CTLRL_DB or results/ctlrl.db)"),
):
    state.experiments, state.db = experiments, db


def _catalog():
    return load(state.experiments)


def _store(create: bool = True) -> Store:
    return Store(state.db, create=create)


class _NoAliases(yaml.SafeDumper):
    """YAML without anchors: a config shown whole, not as '&id001' / '*id001' references."""

    def ignore_aliases(self, data):
        return True


Profile = Enum("Profile", {p: p for p in PROFILES}, type=str)
"""smoke, quick or paper (spec.PROFILES): Typer checks the choice and lists them in --help."""


class Device(str, Enum):
    cpu = "cpu"
    cuda = "cuda"


class Arithmetic(str, Enum):
    native = "native"
    portable = "portable"


class CheckArithmetic(str, Enum):
    auto = "auto"
    native = "native"
    portable = "portable"


class ExecutorKind(str, Enum):
    process = "process"
    ray = "ray"


class ExportFormat(str, Enum):
    csv = "csv"
    json = "json"


class ClaimFormat(str, Enum):
    table = "table"
    compact = "compact"
    json = "json"
    markdown = "markdown"


def _terminate(signum, frame):
    raise KeyboardInterrupt


def _fail(message: str, code: int = 2):
    err.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def guarded(fn):
    """Turn the errors a user can act on into one clear message and exit code 2."""
    import functools

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except CtlrlError as e:
            _fail(str(e))
        except OSError as e:  # a path that passed its check and still could not be used (a race, a full disk)
            if e.filename is None:
                raise
            _fail(f"{e.filename}: {e.strerror or e}")

    return wrapper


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
    cat = _catalog()
    rows = [exp.summary() for exp in cat]
    if format == ListFormat.json:
        sys.stdout.write(json.dumps(rows, indent=1) + "\n")
        return
    if format == ListFormat.names:
        sys.stdout.write("".join(r["name"] + "\n" for r in rows))
        return
    table = Table(title=f"experiments in {cat.file}")
    table.add_column("name", no_wrap=True)  # the column a user copies never breaks: the description folds
    for col in ("figures", "system / algorithm", "variants", "seeds (paper)", "profiles"):
        table.add_column(col, overflow="fold")
    table.add_column("description", overflow="fold", ratio=1)
    for r in rows:
        table.add_row(
            r["name"],
            ", ".join(r["figures"]),
            f"{r['system']} / {r['algorithm']}",
            ", ".join(r["variants"]),
            str(r["seeds_paper"]),
            ", ".join(r["profiles"]),
            r["description"],
        )
    out.print(table)


@app.command()
@guarded
def show(
    name: str,
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    variant: str | None = typer.Option(None, help="only this variant"),
):
    """The fully resolved config of an experiment, per variant, with its run ids."""
    exp, profile = _catalog()[name], profile.value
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
    out.print(yaml.dump(doc, Dumper=_NoAliases, sort_keys=False), highlight=False, markup=False)


# -- run / status ------------------------------------------------------------------------------
@app.command()
@guarded
def run(
    names: list[str] = typer.Argument(..., help="experiment names (see 'ctlrl list')"),
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    seeds: str | None = typer.Option(None, help="seeds to run instead of the spec's, e.g. '0,1' or '0-4'"),
    variant: list[str] | None = typer.Option(None, help="only these variants (repeatable)"),
    jobs: int = typer.Option(1, "--jobs", "-j", min=1, help="worker processes (1: run in this process)"),
    device: Device = typer.Option(Device.cpu, help="cuda: a run of its own (the device enters the run id)"),
    arithmetic: Arithmetic = typer.Option(
        Arithmetic.native,
        "--arithmetic",
        help="portable: the CPU-independent arithmetic of 'ctlrl check' (about half the speed; enters the run id)",
    ),
    threads: int | None = typer.Option(
        None,
        "--threads",
        min=1,
        help="torch threads per task (default: the cores other processes leave free, re-checked as it runs)",
    ),
    force: bool = typer.Option(False, "--force", help="rerun finished and failed runs from scratch"),
    with_deps: bool = typer.Option(
        True, "--with-deps/--no-deps", help="also run the runs whose trained networks these load"
    ),
    executor: ExecutorKind = typer.Option(
        ExecutorKind.process, "--executor", help="process: this machine (-j workers); ray: a Ray cluster"
    ),
    address: str | None = typer.Option(
        None, "--address", help="ray: the cluster (auto or HOST:PORT); default a local Ray"
    ),
    artifacts: Path | None = typer.Option(
        None, "--artifacts", help="ray: a directory every node reaches, for checkpoints (default: they travel as bytes)"
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bars"),
    dry_run: bool = typer.Option(
        False, "--dry-run", help="print the plan (runs, stored or to run, dependencies, estimates) and run nothing"
    ),
):
    """Run experiments: skip finished runs, resume interrupted ones, store everything."""
    from . import runner

    profile, device = profile.value, device.value
    pool = None
    if executor == ExecutorKind.ray:
        from .ray_executor import RayExecutor, import_ray

        import_ray()  # exit 2 with the install command when it is missing
        pool = RayExecutor(jobs, address, str(artifacts.resolve()) if artifacts else None)
    elif address or artifacts:
        raise UsageError("--address and --artifacts are options of --executor ray")
    if artifacts:
        paths.writable_dir(artifacts, "--artifacts")
    if device == "cuda":
        import torch

        if not torch.cuda.is_available():
            raise UsageError("--device cuda: no CUDA device is available here; use --device cpu")
    try:
        seed_list = parse_seeds(seeds) if seeds is not None else None
    except FieldError as e:
        raise UsageError(f"--seeds: {e}") from None
    execution = {"device": device, "arithmetic": arithmetic.value}
    stages = _catalog().select(names, profile, seed_list, variant, with_deps, execution)
    if dry_run:
        return _print_plan(stages, jobs, force)
    store = _store()
    outcome = runner.Outcome()
    signal.signal(signal.SIGTERM, _terminate)  # kill / a scheduler's stop: the same clean path as Ctrl-C
    for specs in stages:  # an experiment that loads another's networks runs in a later stage
        plan = runner.plan(store, specs, jobs=jobs, force=force, threads=threads)
        if artifacts:  # checkpoints go where every node reads and writes them
            for task in plan.tasks:
                task.checkpoint_dir = str(artifacts.resolve())
        for spec, why in plan.skipped:
            err.print(f"skip {spec.experiment}/{spec.variant} seed {spec.seed}: {why}", highlight=False)
        for c in plan.copies:
            err.print(
                f"copy {c.spec.experiment}/{c.spec.variant} seed {c.spec.seed}: the same computation as "
                f"{c.source}{' (copied when it finishes)' if c.waits else ''}",
                highlight=False,
            )
        crowded = runner.core_sharing(store, plan, jobs)
        if crowded:
            err.print(f"[yellow]warning:[/] {crowded}", highlight=False)
        try:
            done = runner.execute(store, plan, jobs=jobs, console=err, show_progress=not quiet, executor=pool)
        except KeyboardInterrupt:
            err.print("[yellow]interrupted: finished results are stored; rerun the same command to resume[/]")
            raise typer.Exit(130) from None
        for spec, why in done.skipped[len(plan.skipped) :]:
            err.print(f"skip {spec.experiment}/{spec.variant} seed {spec.seed}: {why}", highlight=False)
        outcome.merge(done)
    err.print(
        f"{len(outcome.finished)} finished, {len(outcome.copied)} copied, {len(outcome.failed)} failed, "
        f"{len(outcome.interrupted)} interrupted, {len(outcome.skipped)} skipped -> {store.path}"
    )
    if outcome.failed:
        for rid in outcome.failed:
            row = store.run(rid)
            err.print(
                f"[red]failed[/] {row['experiment']}/{row['variant']} seed {row['seed']}: "
                f"{(row['error'] or '').splitlines()[0]}",
                highlight=False,
            )
        raise typer.Exit(1)
    if outcome.interrupted:
        raise typer.Exit(1)


def _print_plan(stages, jobs: int, force: bool) -> None:
    """``ctlrl run --dry-run``: the plan against the database (an empty one if there is none), nothing written."""
    from . import runner
    from .store import default_db_path

    path = state.db or default_db_path()
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(path, create=False) if path.exists() else Store(Path(tmp) / "empty.db")
        rows = runner.dry_run(store, stages, jobs=jobs, force=force)
        store.close()
    table = Table(title=f"ctlrl run --dry-run: {len(rows)} runs against {path}{'' if path.exists() else ' (none yet)'}")
    for col in ("experiment / variant", "seed", "action", "detail", "task (seed batch)", "estimate"):
        table.add_column(col, overflow="fold")
    estimates: dict[str, float] = {}
    for r in rows:
        if r.estimate_s is not None:
            estimates[r.task] = r.estimate_s
        table.add_row(
            f"{r.spec.experiment}/{r.spec.variant}",
            str(r.spec.seed),
            r.action,
            escape(r.detail),
            escape(r.task),
            f"{r.estimate_s / 60:.1f} min" if r.estimate_s is not None else "-",
        )
    out.print(table)
    todo = sum(r.action in ("run", "resume") for r in rows)
    unknown = len({r.task for r in rows if r.action in ("run", "resume") and r.estimate_s is None})
    total = sum(estimates.values())
    out.print(
        f"{todo} to compute in {len({r.task for r in rows if r.action in ('run', 'resume')})} tasks, "
        f"{sum(r.action == 'copy' for r in rows)} copies, {sum(r.action == 'skip' for r in rows)} skipped, "
        f"{sum(r.action.startswith('after') for r in rows)} after an earlier stage; "
        + (
            f"estimate {total / 60:.0f} min of task time from the stored wall time per step (-j {jobs} runs "
            f"{jobs} tasks at once)"
            if estimates
            else "no stored rates to estimate from"
        )
        + (f"; {unknown} tasks with no stored rate" if unknown and estimates else ""),
        highlight=False,
    )


@app.command()
@guarded
def status(name: str | None = typer.Argument(None), profile: Profile | None = typer.Option(None)):
    """Stored runs with their status, steps, wall time (a running run's so far, and an estimate of the time
    left at its rate so far) and provenance."""
    store = _store(create=False)
    table = Table(title=str(store.path))
    for col in (
        "experiment",
        "variant",
        "profile",
        "seed",
        "status",
        "steps",
        "wall s",
        "left",
        "threads",
        "commit",
        "id",
        "error",
    ):
        table.add_column(col, overflow="fold")
    for r in store.runs(experiment=name, profile=profile.value if profile else None):
        note = (r["error"] or "").splitlines()[0][:60] if r["error"] else ""
        if r["copied_from"]:
            note = f"copy of {r['copied_from']} (the same computation)"
        summary = store.summary(r["id"]) if r["status"] == "finished" else {}
        if summary.get("fallback_solves"):  # stage 2's departure from (3.7), counted (agents/stage2.py)
            note = (note + "; " if note else "") + (
                f"stage-2 fallback to sum w_j mu_j: {summary['fallback_solves']:.0f} "
                f"solves on {summary['fallback_systems']:.0f} systems"
            )
        status_ = r["status"]
        wall, left = progress(r)
        if status_ == "running" and not alive(r):
            status_, left = "stale", None  # its driver is gone; 'ctlrl run' resumes it
        table.add_row(
            r["experiment"],
            r["variant"],
            r["profile"],
            str(r["seed"]),
            status_,
            str(r["steps_done"]),
            f"{wall:.1f}",
            "" if left is None else f"~{left / 60:.0f} min",
            r["threads"] or "",
            (r["git_commit"] or "")[:10],
            r["id"],
            note,
        )
    out.print(table)


# -- export ------------------------------------------------------------------------------------
@app.command()
@guarded
def export(
    name: str | None = typer.Argument(None, help="experiment (all when omitted)"),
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
    cat = _catalog()
    store = _store(create=False)
    data = ref.build(store, cat, profile)
    if reference:
        path = out_file or ref.reference_path(profile)
        if ref.is_folder(path):
            paths.writable_dir(path, "--out" if out_file else "the reference folder")
        else:
            paths.writable_file(path, "--out" if out_file else "the reference file")
        if replace or not (path.is_file() or ref.folder_files(path)):
            counts = {"database": len(data["runs"]), "kept": 0, "dropped": 0}
        else:
            try:
                existing = ref.load(path)
                data, counts = ref.merge(data, existing, cat, profile)
            except (ValueError, KeyError, TypeError, AttributeError) as e:
                raise UsageError(f"{path}: not a ctlrl reference file ({e}); --replace writes it anew") from None
        written = ref.write(data, path)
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
        raise UsageError(f"no finished runs{' of ' + name if name else ''} at profile {profile!r} in {store.path}")
    buf = io.StringIO()
    if format == ExportFormat.json:
        json.dump(data, buf, indent=1, sort_keys=True)
    else:
        w = csv.DictWriter(buf, fieldnames=ref.LONG_COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(ref.long_rows(data))
    if out_file:
        out_file.parent.mkdir(parents=True, exist_ok=True)
        tmp = out_file.with_suffix(out_file.suffix + ".tmp")
        tmp.write_text(buf.getvalue())
        tmp.replace(out_file)
        err.print(f"wrote {out_file}")
    else:
        sys.stdout.write(buf.getvalue())


# -- plot / verify / check ------------------------------------------------------------------------
def _results(profile: Profile, from_file: Path | None):
    """The results to read, and their profile: the database's at ``profile``, or a reference file's own."""
    from .reference import ReferenceResults
    from .results import StoreResults

    profile = profile.value
    if from_file is None:
        return StoreResults(_store(create=False), _catalog()), profile
    paths.readable_reference(from_file, "--from", hint="the committed results are results/reference/quick")
    try:
        results = ReferenceResults(from_file)
        return results, results.data["profile"]
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        raise UsageError(f"--from {from_file}: not a ctlrl reference file ({type(e).__name__}: {e})") from None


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
):
    """Draw figures from stored runs (PNG and PDF), or from a reference file's runs."""
    from .figures import FIGURES, MissingRuns, lookup, render

    if (fig is None) == (not all_):
        raise UsageError("give either --fig N or --all")
    kinds = tuple(dict.fromkeys(f.strip() for f in formats.split(",") if f.strip()))
    if not kinds or set(kinds) - {"png", "pdf"}:
        raise UsageError(f"--formats {formats!r}: give png, pdf or png,pdf")
    paths.writable_dir(out_dir, "--out")
    results, profile = _results(profile, from_file)
    if hasattr(results, "machine_names"):
        err.print(f"runs read from: {results.machine_names()}", highlight=False)
    if fig is not None:
        for p in render(lookup(fig), results, profile, out_dir, kinds, dpi):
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
        raise UsageError(f"no figure has data at profile {profile!r}")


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
    from . import claims as cl

    if into is not None:
        paths.readable_file(into, "--into")
        paths.writable_file(into, "--into")
    results, profile = _results(profile, from_file)
    cat = _catalog()
    for n in names or []:
        cat[n]  # an unknown experiment is exit 2, naming it
    chapters = sorted({c.chapter for c in cl.CLAIMS.values()})
    if chapter is not None and chapter not in chapters:
        raise UsageError(f"--chapter {chapter}: no claims of that chapter; chapters with claims: {chapters}")
    if fig is not None and fig not in {c.figure for c in cl.CLAIMS.values()}:
        raise UsageError(f"--fig {fig}: no claim reads that figure (ctlrl list shows each experiment's figures)")
    scope = cl.in_scope(results, profile, chapter, fig, names)
    if not scope:
        why = (
            "no claim matches the scope given"
            if names or chapter or fig
            else f"nothing has run at profile {profile!r} in {results.source}"
        )
        _fail(f"no claim in scope: {why}; nothing was verified", 3)
    verdicts = cl.evaluate(results, profile, scope)
    for s_ in status or []:
        if s_ not in cl.STATUSES:
            raise UsageError(f"--status {s_!r}: expected one of {', '.join(cl.STATUSES)}")
    if status:
        verdicts = [v for v in verdicts if v.status in status]
    summary = cl.Summary.of(verdicts)
    if format == ClaimFormat.compact:
        sys.stdout.write(cl.compact(verdicts) + f"\n{summary.line()}\n")
    elif format == ClaimFormat.json:
        doc = {
            "profile": profile,
            "source": results.source,
            "summary": summary.counts | {"controlled": summary.controlled},
            "machines": getattr(results, "used", {}),
            "claims": [v.as_dict() for v in verdicts],
        }
        sys.stdout.write(json.dumps(doc, indent=1) + "\n")
    elif format == ClaimFormat.markdown:
        text = cl.markdown(verdicts, profile, results.source, results)
        if into is not None:
            tables = {
                readme.claims_block(profile, from_file): text,
                readme.claims_block(profile, from_file, "chapters"): cl.chapter_table(
                    verdicts, profile, results.source, results
                ),
            }
            found = [name for name in tables if readme.block(into.read_text(), name) is not None]
            if not found:
                raise UsageError(f"--into {into}: no block '<!-- {' -->' or '<!-- '.join(tables)} -->' to replace")
            for name in found:
                readme.replace_block(into, name, tables[name])
                err.print(f"wrote block '{name}' into {into}")
        else:
            sys.stdout.write(text)
    else:
        table = Table(title=f"claims ({profile}) from {results.source}")
        for col in ("claim", "fig", "measured", "status"):
            table.add_column(col, overflow="fold")
        colour = {
            cl.HOLDS: "green",
            cl.FAILS: "red",
            cl.UNDECIDED: "yellow",
            cl.CONTROL_FAILS: "red",
            cl.ERROR: "magenta",
        }
        unmade = [v for v in verdicts if v.status == cl.NO_DATA] if from_file is None and not show_missing else []
        for v in verdicts:
            if v in unmade:
                continue
            table.add_row(
                escape(f"{v.claim.id}: {v.claim.text} ({v.claim.source})"),
                v.claim.figure,
                escape(v.measured),
                f"[{colour.get(v.status, 'yellow')}]{v.status}[/]",
            )
        out.print(table)
        if unmade:  # after a run: the claims of what it ran, not of the variants it did not
            out.print(
                f"{len(unmade)} claims in scope read runs this database lacks (not listed; --show-missing "
                f"lists them with the command that makes each): {', '.join(v.claim.id for v in unmade)}",
                highlight=False,
            )
        out.print(summary.line(), highlight=False)
        if hasattr(results, "machine_names"):
            out.print(f"runs read from: {results.machine_names()}", highlight=False)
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
    from .claims import evaluate, registry

    source = from_file or ref.reference_path(profile.value)
    results, profile_ = _results(profile, source)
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
    from . import plan as pl

    source = from_file or ref.reference_path(profile.value)
    results, profile_ = _results(profile, source)
    db = _store(create=False) if (state.db or default_db_path()).is_file() else None  # its wall times, if any
    tasks = pl.plan(_catalog(), results, profile_, budget, store=db)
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
):
    """Rerun every experiment (or NAMES and what they load) at PROFILE into a temporary database and
    compare the named ones, bit for bit, with the reference's runs of the same machine type."""
    from .provenance import machine_key, machine_label, run_machine

    profile = profile.value
    path = reference or ref.reference_path(profile)
    stored = _reference_file(path, "--reference")
    name_only = None  # a machine type of the file stored by CPU name only, that this machine matches
    if arithmetic == CheckArithmetic.auto:  # exact either way; native where it can be is twice as fast
        here = run_machine({})
        if machine_key(here) not in stored["machines"]:
            name_only = ref.name_only_match(stored, here)
        native_here = machine_key(here) in stored["machines"] or name_only is not None
        arithmetic = CheckArithmetic.native if native_here else CheckArithmetic.portable
    execution = {"arithmetic": arithmetic.value}
    mine = name_only or machine_key(run_machine(execution))
    if mine not in stored["machines"]:
        held = ", ".join(f"{k} ({machine_label(m)})" for k, m in stored["machines"].items())
        raise UsageError(
            f"{path} holds no runs of this machine type with {arithmetic.value} arithmetic ({mine}); "
            f"it holds: {held or 'none'}. Compare with '--arithmetic portable', or add this "
            f"machine's runs: ctlrl run ... --profile {profile} --arithmetic {arithmetic.value} "
            f"then ctlrl export --reference --profile {profile}"
        )
    cat = _catalog()
    if names:
        for n in names:
            cat[n]
        stored = _named(stored, names)
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(Path(tmp) / "check.db")
        if name_only:  # the bits stored under a CPU name may be another CPU's: a short native probe decides first
            probe = next(e.name for e in cat if not names or e.name in names)
            probed = ref.as_machine(_rerun(store, cat, [probe], profile, execution, jobs), name_only)
            _, diffs = ref.compare(_named(stored, [probe]), probed)
            if not diffs:  # the probe's runs are finished in the store: the full rerun skips them
                fresh = ref.as_machine(_rerun(store, cat, names, profile, execution, jobs), name_only)
                compared, diffs = ref.compare(stored, fresh)
                if not diffs:
                    out.print(f"this machine gave every bit of {name_only}, a machine type stored by CPU name only")
            if diffs:  # the same name, another CPU generation: exactness needs the portable arithmetic
                out.print(
                    f"{len(diffs)} differences against {name_only}, a machine type stored by CPU name only "
                    f"(another CPU of the same name gives other bits: docs/reproducibility.md); comparing in "
                    "portable arithmetic instead",
                    highlight=False,
                )
                arithmetic, execution = CheckArithmetic.portable, {"arithmetic": "portable"}
                store.close()
                store = Store(Path(tmp) / "portable.db")
        if arithmetic != CheckArithmetic.native or not name_only:
            fresh = _rerun(store, cat, names, profile, execution, jobs)
            compared, diffs = ref.compare(stored, fresh)
        store.close()
    for d in diffs:
        out.print(f"[red]differs[/] {escape(d)}", highlight=False)
    out.print(
        f"check ({profile}, {arithmetic.value} arithmetic): {len(fresh['runs'])} runs compared with {path}'s "
        f"runs of machine type {', '.join(compared)}, bit for bit: "
        f"{'OK' if not diffs else f'{len(diffs)} differences'}",
        highlight=False,
    )
    if diffs:
        raise typer.Exit(1)


def _rerun(store: Store, cat, names: list[str] | None, profile: str, execution: dict, jobs: int) -> dict:
    """The named experiments (default all) and what they load, run at ``profile`` with ``execution`` into
    ``store`` (runs finished there already are skipped): a reference document of the named ones' runs
    (failures included)."""
    from . import runner

    for specs in cat.select(names or [e.name for e in cat], profile, execution=execution):
        runner.execute(store, runner.plan(store, specs, jobs=jobs), jobs=jobs, show_progress=False)
    fresh = ref.build(store, cat, profile)  # failures are compared like results
    return _named(fresh, names) if names else fresh


def _named(doc: dict, names: list[str]) -> dict:
    """``doc`` with only the runs and failures of the experiments ``names``."""
    keep = lambda rows: [r for r in rows if r["experiment"] in names]  # noqa: E731
    return {**doc, "runs": keep(doc["runs"]), "failed": keep(doc["failed"])}


def _reference_file(path: Path, option: str) -> dict:
    """A reference file read and normalised (reference.load), or exit 2 naming ``option`` and the path."""
    paths.readable_reference(path, option, hint="write one with 'ctlrl export --reference'")
    try:
        return ref.load(path)
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        raise UsageError(f"{option} {path}: not a ctlrl reference file ({type(e).__name__}: {e})") from None


@app.command()
@guarded
def report(
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    from_file: Path | None = typer.Option(None, "--from", help="a reference folder or file instead of the database"),
    out_dir: Path = typer.Option(Path("docs") / "report", "--out", help="where the pages and figures go"),
    images: bool = typer.Option(True, "--images/--no-images", help="draw the figures (PNG for the web)"),
):
    """Write the stored results as Markdown: an index and one page per chapter with its figures, their
    captions, the verdicts of their claims and the chapter's reading (docs/readings/chapterN.md)."""
    from . import report as rp

    paths.writable_dir(out_dir, "--out")
    results, profile = _results(profile, from_file)
    written = rp.write(results, profile, str(from_file or results.source), out_dir, images=images)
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
    from . import benchmarks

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


def main():
    app()
