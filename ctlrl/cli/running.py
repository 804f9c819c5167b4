"""``ctlrl run`` (and its ``--dry-run`` plan) and ``ctlrl status``."""

from __future__ import annotations

import signal
import tempfile
from pathlib import Path

import typer
from rich.markup import escape
from rich.table import Table

from .. import paths, runner
from .. import watch as w
from ..errors import UsageError
from ..ray_executor import RayExecutor, import_ray
from ..schema import FieldError
from ..spec import DEFAULT_PROFILE, parse_seeds
from ..store import Store, default_db_path
from .common import (
    Arithmetic,
    Device,
    ExecutorKind,
    Profile,
    app,
    catalog,
    err,
    guarded,
    open_store,
    out,
    state,
    terminate,
)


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
    retry: bool = typer.Option(
        False, "--retry", help="resume runs that failed by an error (not diverged ones) from their last checkpoint"
    ),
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
    settings: list[str] | None = typer.Option(
        None, "--set", help="KEY=VALUE over every variant of NAMES, e.g. agent.params.actor_lr=3e-4 (enters the run id)"
    ),
):
    """Run experiments: skip finished runs, resume interrupted ones, store everything."""
    profile, device = profile.value, device.value
    pool = _pool(executor, jobs, address, artifacts)
    if device == "cuda":
        import torch

        if not torch.cuda.is_available():
            raise UsageError("--device cuda: no CUDA device is available here; use --device cpu")
    try:
        seed_list = parse_seeds(seeds) if seeds is not None else None
    except FieldError as e:
        raise UsageError(f"--seeds: {e}") from None
    execution = {"device": device, "arithmetic": arithmetic.value}
    cat = catalog()
    if settings:
        cat = cat.overridden(names, settings)
    stages = cat.select(names, profile, seed_list, variant, with_deps, execution)
    if dry_run:
        return print_plan(stages, jobs, force, retry)
    store = open_store()
    signal.signal(signal.SIGTERM, terminate)  # kill / a scheduler's stop: the same clean path as Ctrl-C
    try:
        checkpoints = str(artifacts.resolve()) if artifacts else None
        outcome = runner.run_stages(store, stages, jobs, force, threads, checkpoints, err, not quiet, pool, retry)
    except KeyboardInterrupt:
        err.print("[yellow]interrupted: finished results are stored; rerun the same command to resume[/]")
        raise typer.Exit(130) from None
    _render_outcome(store, outcome)


def _pool(executor: ExecutorKind, jobs: int, address: str | None, artifacts: Path | None):
    """The Ray executor for ``--executor ray`` (None: this machine's processes); its options refused elsewhere."""
    if executor != ExecutorKind.ray:
        if address or artifacts:
            raise UsageError("--address and --artifacts are options of --executor ray")
        return None
    import_ray()  # exit 2 with the install command when it is missing
    if artifacts:
        paths.writable_dir(artifacts, "--artifacts")
    return RayExecutor(jobs, address, str(artifacts.resolve()) if artifacts else None)


def _render_outcome(store: Store, outcome) -> None:
    """The counts, then each failed run with the first line of its error; exit 1 on a failure or an interruption."""
    err.print(
        f"{len(outcome.finished)} finished, {len(outcome.copied)} copied, {len(outcome.failed)} failed, "
        f"{len(outcome.interrupted)} interrupted, {len(outcome.skipped)} skipped -> {store.path}"
    )
    for rid in outcome.failed:
        row = store.run(rid)
        err.print(
            f"[red]failed[/] {row['experiment']}/{row['variant']} seed {row['seed']}: "
            f"{(row['error'] or '').splitlines()[0]}",
            highlight=False,
        )
    if outcome.failed or outcome.interrupted:
        raise typer.Exit(1)


def print_plan(stages, jobs: int, force: bool, retry: bool = False) -> None:
    """``ctlrl run --dry-run``: the plan against the database (an empty one if there is none), nothing written."""
    path = state.db or default_db_path()
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(path, create=False) if path.exists() else Store(Path(tmp) / "empty.db")
        rows = runner.dry_run(store, stages, jobs=jobs, force=force, retry=retry)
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
    store = open_store(create=False)
    table = Table(title=str(store.path))
    for col in w.STATUS_COLUMNS:
        table.add_column(col, overflow="fold")
    for row in w.status_rows(store, name, profile.value if profile else None):
        table.add_row(*row)
    out.print(table)


@app.command()
@guarded
def watch(
    name: str = typer.Argument(..., help="experiment"),
    profile: Profile = typer.Option(DEFAULT_PROFILE),
    metric: str | None = typer.Option(None, help="curve to follow (default: the one its claims read)"),
    every: float = typer.Option(30.0, "--every", min=1.0, help="seconds between refreshes"),
    once: bool = typer.Option(False, "--once", help="print the view once and exit"),
):
    """The learning curves of NAME's runs as they train (text sparklines from the store, ctlrl/watch.py);
    Ctrl-C leaves. 'ctlrl plot --running' draws the same runs as a figure."""
    import time

    from rich.live import Live

    cat = catalog()
    cat[name]  # an unknown experiment: exit 2, naming it, before the database is opened
    store = open_store(create=False)

    def view() -> Table:
        table = Table(title=f"{name} ({profile.value}) in {store.path}, {time.strftime('%H:%M:%S')}")
        for col in ("run", "status", "steps", "metric", "last", "best", "curve", "left"):
            table.add_column(col, no_wrap=col in ("run", "curve"))
        for r in w.rows(store, cat, name, profile.value, metric):
            fmt = lambda v: "-" if v is None else f"{v:.4g}"  # noqa: E731
            left = "" if r.left_s is None else f"~{r.left_s / 60:.0f} min"
            table.add_row(r.run, r.status, r.steps, r.metric, fmt(r.last), fmt(r.best), r.curve, left)
        return table

    if once:
        out.print(view())
        return
    try:
        with Live(view(), console=out, refresh_per_second=1) as live:
            while True:
                time.sleep(every)
                live.update(view())
    except KeyboardInterrupt:
        return
