"""Spec -> runs -> tasks -> results in the store: the driver, the only writer of the database.

``plan`` decides, for each run of an experiment, whether it is finished (skipped), resumable
from a checkpoint (interrupted, or 'running' with a stale heartbeat), a copy (another run with
the same work key, i.e. the same computation under another name, finished or runs in this
plan), or new; it groups the
seeds of a variant into tasks (seeds are a batch dimension), splitting groups when more
worker processes than tasks are asked for. ``execute`` hands the tasks to an executor and
turns every message it gets back into one database transaction.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from .errors import CtlrlError
from .executors import make_executor
from .provenance import run_provenance
from .spec import RunSpec
from .store import HEARTBEAT_EVERY_S, Store, alive, now
from .threads import cores
from .worker import Task


class MissingInputs(CtlrlError):
    """A run needs another experiment's trained networks first."""


@dataclass
class Copy:
    """A run whose work key equals another's: it gets that run's results instead of computing them."""

    spec: RunSpec
    source_id: str
    source: str  # experiment/variant seed N of the source, for messages
    waits: bool  # the source runs in this plan: copied when it finishes


@dataclass
class Plan:
    tasks: list[Task] = field(default_factory=list)
    skipped: list[tuple[RunSpec, str]] = field(default_factory=list)
    resumed: dict[str, int] = field(default_factory=dict)  # task id -> checkpoint step
    copies: list[Copy] = field(default_factory=list)
    seen: dict[str, tuple] = field(default_factory=dict)  # run id -> Store.snapshot of its row when planned

    @property
    def runs(self) -> list[RunSpec]:
        return [r for t in self.tasks for r in t.runs]


@dataclass
class Outcome:
    finished: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    interrupted: list[str] = field(default_factory=list)
    skipped: list[tuple[RunSpec, str]] = field(default_factory=list)
    copied: list[str] = field(default_factory=list)

    def merge(self, other: Outcome) -> None:
        for name in ("finished", "failed", "interrupted", "skipped", "copied"):
            getattr(self, name).extend(getattr(other, name))


def task_id(runs: list[RunSpec]) -> str:
    return hashlib.sha256(",".join(sorted(r.id for r in runs)).encode()).hexdigest()[:16]


def core_sharing(store: Store, plan_: Plan, jobs: int) -> str | None:
    """A warning when this command's worker processes and the live runs of other drivers on the
    same database are more processes than cores: each then gets a fraction of a core and the
    cores' throughput drops (context switches, cache), so the whole finishes later than with
    one process per core."""
    mine = min(jobs, len(plan_.tasks)) if plan_.tasks else 0
    others = {
        r["task"]: f"{r['experiment']}/{r['variant']}"
        for r in store.runs(status="running")
        if alive(r) and r["task"] not in {t.id for t in plan_.tasks}
    }
    cores = os.cpu_count() or 1
    if mine == 0 or mine + len(others) <= cores:
        return None
    elsewhere = (
        f" and {len(others)} training in other processes ({', '.join(sorted(set(others.values())))})" if others else ""
    )
    return (
        f"{mine} worker process(es) of this command{elsewhere} on {cores} cores: each task drops to one "
        f"thread when the others keep the cores busy (threads.py), but more processes than cores still "
        f"share them and finish later in all than {cores} at a time would; lower -j or wait for the others"
    )


def _split(runs: list[RunSpec], parts: int) -> list[list[RunSpec]]:
    size = math.ceil(len(runs) / parts)
    return [runs[i : i + size] for i in range(0, len(runs), size)]


def plan(
    store: Store,
    specs: list[RunSpec],
    jobs: int = 1,
    force: bool = False,
    threads: int | None = None,
    retry: bool = False,
) -> Plan:
    """What to do with each of ``specs`` (one execution: every spec computes on the same device and
    arithmetic, see RunSpec.execution). ``retry``: a run that failed by an error (not by diverging, which
    is a result) resumes from its last checkpoint, as an interrupted one does (from scratch where none)."""
    out = Plan()
    executions = {json.dumps(s.execution, sort_keys=True) for s in specs}
    if len(executions) > 1:
        raise ValueError(f"one plan computes with one execution, got {sorted(executions)}")
    execution = specs[0].execution if specs else {"device": "cpu", "arithmetic": "native"}
    device, arith = execution["device"], execution["arithmetic"]
    fresh: dict[tuple[str, str], list[RunSpec]] = {}  # (experiment, variant) -> runs
    resumable: dict[tuple[str, str], list[RunSpec]] = {}
    computing: dict[str, RunSpec] = {}  # work key -> the run of this plan that computes it
    for spec in specs:
        row = store.run(spec.id)
        out.seen[spec.id] = store.snapshot(row)
        status = None if row is None or force else row["status"]
        if retry and status == "failed" and not _diverged(row):
            status = "interrupted"  # the error fixed since: what it finished and checkpointed stands
        live = status == "running" and alive(row)
        if not force and status not in ("finished", "failed") and not live:
            twin = store.twin(spec)
            if twin is not None:
                out.copies.append(Copy(spec, twin["id"], _label(twin), waits=False))
                continue
            twin = store.twin(spec, "running")
            if alive(twin):
                out.skipped.append(
                    (
                        spec,
                        f"the same computation as {_label(twin)}, running in another process; "
                        "run this again after it finishes to copy it",
                    )
                )
                continue
            if spec.work_key in computing:
                first = computing[spec.work_key]
                out.copies.append(Copy(spec, first.id, _label(first.__dict__), waits=True))
                continue
            computing[spec.work_key] = spec
        if status is None:
            fresh.setdefault(_batch(spec), []).append(spec)
            continue
        if status == "finished":
            out.skipped.append((spec, "finished"))
        elif status == "failed":
            again = "--force reruns it" + ("" if _diverged(row) else ", --retry resumes it from its last checkpoint")
            out.skipped.append((spec, f"failed earlier ({(row['error'] or '').splitlines()[0][:80]}); {again}"))
        elif live:
            out.skipped.append(
                (spec, f"running in another process (heartbeat {now() - row['heartbeat_at']:.0f} s ago)")
            )
        else:  # interrupted, or running with a stale heartbeat: a crashed driver
            ckpt = store.latest_checkpoint(spec.id)
            if ckpt is not None and Path(ckpt["path"]).is_file():
                resumable.setdefault((row["task"], ckpt["path"]), []).append(spec)
            else:
                fresh.setdefault(_batch(spec), []).append(spec)
    for (old_task, path), runs in resumable.items():
        ckpt_runs = {r["id"] for r in store.db.query("SELECT id FROM runs WHERE task = ?", [old_task])}
        if {r.id for r in runs} == ckpt_runs:
            t = Task(old_task, runs, str(store.checkpoint_dir), resume_path=path, device=device, arithmetic=arith)
            out.tasks.append(t)
            out.resumed[t.id] = store.latest_checkpoint(runs[0].id)["step"]
        else:  # the checkpoint covers other runs too: start these again
            for r in runs:
                fresh.setdefault(_batch(r), []).append(r)
    groups = []
    for runs in fresh.values():  # a job that cannot batch its seeds gets one task per seed
        groups.extend([runs] if runs[0].algorithm.batches_seeds(runs[0].config) else [[r] for r in runs])
    while groups and len(groups) + len(out.tasks) < jobs and max(len(g) for g in groups) > 1:
        biggest = max(range(len(groups)), key=lambda i: len(groups[i]))
        groups[biggest : biggest + 1] = _split(groups[biggest], 2)
    for runs in groups:
        out.tasks.append(Task(task_id(runs), runs, str(store.checkpoint_dir), device=device, arithmetic=arith))
    share = max(1, cores() // max(1, min(jobs, len(out.tasks))))  # at most: the free cores decide (threads.py)
    for t in out.tasks:  # portable arithmetic pins one thread per library (arithmetic.PINS)
        t.threads, t.fixed_threads = share, 1 if arith == "portable" else threads
        t.inputs = _inputs(store, t.runs[0])
    return out


def _batch(spec: RunSpec) -> tuple[str, str]:
    """The runs that may share a task: one experiment's runs with the same ``Algorithm.batch_key``."""
    return spec.experiment, spec.algorithm.batch_key(spec.config)


def _label(run: dict) -> str:
    return f"{run['experiment']}/{run['variant']} seed {run['seed']}"


def _inputs(store: Store, spec: RunSpec) -> dict[str, dict]:
    """The final checkpoints of the runs this run loads, {key: {path, run}}, ``run`` being the id the
    checkpoint knows the network by (a copy's source: its checkpoint is the source task's); a missing
    one is an error naming the command."""
    out = {}
    for key, run_id in spec.config.get("inputs", {}).items():
        row = store.run(run_id)
        if row and row["status"] == "failed" and spec.algorithm.takes_diverged_inputs and _diverged(row):
            out[key] = {"run": row["id"], "diverged": row["error"].splitlines()[0]}
            continue
        ckpt = store.latest_checkpoint(run_id) if row and row["status"] == "finished" else None
        if ckpt is None or not Path(ckpt["path"]).is_file():
            experiment, variant, _ = key.split("/")
            state = f"is {row['status']}" if row else "has not run"
            fix = f"ctlrl run {experiment} --variant {variant} --profile {spec.profile}" + (
                " --force" if row and row["status"] == "failed" else ""
            )
            raise MissingInputs(
                f"{spec.experiment}/{spec.variant} loads the trained networks of {experiment}/{variant} "
                f"({spec.profile}), which {state} in {store.path}; run first: {fix}"
            )
        while row["copied_from"]:
            row = store.run(row["copied_from"])
        out[key] = {"path": ckpt["path"], "run": row["id"]}
    return out


def _diverged(row: dict) -> bool:
    """Whether a failed run failed by diverging (a NaN loss or state, jobs.Diverged), not by an error."""
    return (row["error"] or "").startswith("Diverged")


@dataclass
class PlannedRun:
    """One line of ``ctlrl run --dry-run``: what would happen to a run, and roughly how long it takes."""

    spec: RunSpec
    action: str  # 'run', 'resume', 'copy', 'skip', or 'after stage N' (its inputs come first)
    detail: str = ""
    task: str = ""  # the task (seed batch) it would run in
    estimate_s: float | None = None  # from the stored wall time per step of finished runs of its experiment


def _seconds_per_step(store: Store, spec: RunSpec) -> float | None:
    return seconds_per_step(store, spec.experiment, spec.profile)


def seconds_per_step(store: Store, experiment: str, profile: str) -> float | None:
    """The median wall time per step of the finished, computed (not copied) runs of ``experiment`` at
    ``profile`` in the store, else at any profile (a step costs alike at every size of one experiment)."""
    for at in (profile, None):
        rates = sorted(
            r["wall_s"] / r["steps_done"]
            for r in store.runs(experiment, at, "finished")
            if r["steps_done"] and r["wall_s"] and not r["copied_from"]
        )
        if rates:
            return rates[len(rates) // 2]
    return None


def dry_run(
    store: Store, stages: list[list[RunSpec]], jobs: int = 1, force: bool = False, retry: bool = False
) -> list[PlannedRun]:
    """What ``ctlrl run`` would do with ``stages`` (Catalog.select), run by run, with nothing run or written:
    each stage planned as the driver would plan it; a stage whose inputs an earlier stage of this command
    makes is shown as waiting for it."""
    out: list[PlannedRun] = []
    for n, specs in enumerate(stages, 1):
        try:
            p = plan(store, specs, jobs=jobs, force=force, retry=retry)
        except MissingInputs:
            out.extend(PlannedRun(s, f"after stage {n - 1}", "loads networks an earlier stage trains") for s in specs)
            continue
        for t in p.tasks:
            rate = _seconds_per_step(store, t.runs[0])
            steps = t.runs[0].config["protocol"].get("steps")
            resumed = p.resumed.get(t.id)
            left = (steps - (resumed or 0)) if isinstance(steps, int) else None
            estimate = rate * left if rate is not None and left is not None else None
            for r in t.runs:
                out.append(
                    PlannedRun(
                        r,
                        "resume" if resumed is not None else "run",
                        f"from step {resumed}" if resumed is not None else "",
                        t.label,
                        estimate,
                    )
                )
        out.extend(PlannedRun(c.spec, "copy", f"of {c.source}") for c in p.copies)
        out.extend(PlannedRun(s, "skip", why) for s, why in p.skipped)
    return out


class Driver:
    """Receives the messages of running tasks and writes them to the store."""

    def __init__(self, store: Store, plan_: Plan, console: Console | None = None, show_progress: bool = True):
        self.store, self.plan = store, plan_
        self.tasks = {t.id: t for t in plan_.tasks}
        self.console = console or Console(stderr=True)
        self.outcome = Outcome(skipped=list(plan_.skipped))
        self.failed: dict[str, set[int]] = {}  # task id -> indices into task.runs that diverged
        self.active: set[str] = set()
        self._last_beat = 0.0
        self._steps: dict[str, int] = {}
        self.progress = Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            TextColumn("{task.completed}/{task.total}"),
            TextColumn("{task.fields[info]}"),
            TimeElapsedColumn(),
            TimeRemainingColumn(),
            console=self.console,
            disable=not show_progress,
        )
        self._bars: dict[str, int] = {}
        self.followers: dict[str, list[Copy]] = {}
        for c in plan_.copies:  # runs of this plan whose twin computes in it
            if c.waits:
                self.followers.setdefault(c.source_id, []).append(c)

    def copy(self, c: Copy) -> None:
        if not self._unchanged(c.spec.id):
            self.outcome.skipped.append((c.spec, "taken by another driver since this one planned it"))
            return
        self.store.copy_run(c.source_id, c.spec, run_provenance(c.spec.execution))
        self.outcome.copied.append(c.spec.id)

    def _unchanged(self, run_id: str) -> bool:
        """Whether the run's row is as the plan saw it (no other driver has claimed, finished or copied it since)."""
        return self.store.snapshot(self.store.run(run_id)) == self.plan.seen.get(run_id, (None,))

    def _live_ids(self, task: Task) -> list[str]:
        failed = self.failed.get(task.id, set())
        return [r.id for i, r in enumerate(task.runs) if i not in failed]

    # -- messages -----------------------------------------------------------------------
    def handle(self, msg: tuple):
        """One message, one transaction; files go only after the commit that stops referring to them.
        Returns the handler's answer (for 'started': False when the task must not run)."""
        kind, tid, payload = msg
        task = self.tasks[tid]
        self._after_commit: list[Path] = []
        with self.store.transaction():
            answer = getattr(self, f"_on_{kind}")(task, **payload)
        for path in self._after_commit:
            shutil.rmtree(path, ignore_errors=True) if path.is_dir() else path.unlink(missing_ok=True)
        self.tick()
        return answer

    def _on_started(self, task: Task) -> bool:
        """Claim the task's runs, atomically: inside this write transaction each row must still be as the plan
        saw it (so no other driver has started, finished or copied it since); else nothing is touched and the
        task is skipped. A fresh start's old checkpoint folder goes after the commit."""
        taken = [r for r in task.runs if not self._unchanged(r.id)]
        if taken:
            for r in task.runs:
                row = self.store.run(r.id)
                why = f"{row['status']} in another driver" if row else "changed"
                self.outcome.skipped.append((r, f"{why} since this one planned it (claimed there first)"))
            return False
        prov = run_provenance(task.runs[0].execution)
        resume_step = self.plan.resumed.get(task.id)
        if resume_step is None:
            self._after_commit.append(Path(task.checkpoint_dir) / task.id)
        for r in task.runs:
            self.store.delete_results(r.id, after_step=-1 if resume_step is None else resume_step)
            self.store.start_run(r, task.id, prov)
        self.active.add(task.id)
        self._bars[task.id] = self.progress.add_task(task.label, total=None, info="")
        if resume_step is not None:
            self.progress.update(self._bars[task.id], completed=resume_step, info=f"resumed at {resume_step}")

    def _on_threads(self, task: Task, used: list[int]) -> None:
        self.store.record_threads(self._live_ids(task), used)

    def _on_progress(self, task: Task, step: int, total: int, fields: dict) -> None:
        self._steps[task.id] = step
        info = "  ".join(f"{k} {v:.4g}" for k, v in fields.items())
        self.progress.update(self._bars[task.id], completed=step, total=total, info=info)
        self.store.heartbeat(self._live_ids(task), steps_done=step)

    def _on_curve(self, task: Task, step: int, metrics: dict) -> None:
        rows = [
            {"run_id": r.id, "step": step, "metric": m, "value": vals[i]}
            for m, vals in metrics.items()
            for i, r in enumerate(task.runs)
            if i not in self.failed.get(task.id, set())
        ]
        self.store.add_curve_points(rows)

    def _on_evaluations(self, task: Task, member: int, points: dict, metrics: dict) -> None:
        self.store.add_evaluations(task.runs[member].id, points, metrics)

    def _on_checkpoint(self, task: Task, step: int, path: str, bytes: int) -> None:
        old_paths = set()
        for rid in self._live_ids(task):
            old_paths |= {c["path"] for c in self.store.older_checkpoints(rid, step)}
            self.store.add_checkpoint(rid, step, path, bytes)
            self.store.drop_checkpoint_rows(rid, step)
        # keep only the latest checkpoint of a task: the older files go once the commit no longer names them
        self._after_commit.extend(Path(p) for p in old_paths - {path} if not self.store.referenced(p))

    def _on_member_failed(self, task: Task, member: int, error: str) -> None:
        self.failed.setdefault(task.id, set()).add(member)
        self.store.set_status([task.runs[member].id], "failed", error)
        self.outcome.failed.append(task.runs[member].id)

    def _on_finished(self, task: Task, summaries: dict) -> None:
        for member, summary in summaries.items():
            rid = task.runs[int(member)].id
            if int(member) in self.failed.get(task.id, set()):
                continue
            self.store.set_summary(rid, summary)
            self.store.set_status([rid], "finished")
            self.outcome.finished.append(rid)
            for c in self.followers.pop(rid, []):
                self.copy(c)
        self._close(task, "done")

    def _on_error(self, task: Task, error: str, traceback: str) -> None:
        ids = self._live_ids(task)
        self.store.set_status(ids, "failed", f"{error}\n{traceback}")
        self.outcome.failed.extend(ids)
        self._close(task, f"[red]failed: {error}")

    def _on_crashed(self, task: Task, exitcode: int) -> None:
        ids = self._live_ids(task)
        self.store.set_status(
            ids,
            "interrupted",
            f"worker process exited with code {exitcode}; 'ctlrl run' resumes it from its last checkpoint",
        )
        self.outcome.interrupted.extend(ids)
        self._close(task, f"[yellow]worker died (exit {exitcode})")

    def _close(self, task: Task, info: str) -> None:
        self.active.discard(task.id)
        self.progress.update(self._bars[task.id], info=info)

    # -- liveness -----------------------------------------------------------------------
    def tick(self) -> None:
        if now() - self._last_beat < HEARTBEAT_EVERY_S:
            return
        self._last_beat = now()
        with self.store.transaction():
            for tid in self.active:
                self.store.heartbeat(self._live_ids(self.tasks[tid]))

    def interrupt(self) -> None:
        """Ctrl-C: every run still active is marked interrupted (resumable), nothing is lost."""
        with self.store.transaction():
            for tid in list(self.active):
                ids = self._live_ids(self.tasks[tid])
                self.store.set_status(ids, "interrupted", "interrupted by the user (Ctrl-C)")
                self.outcome.interrupted.extend(ids)
        self.active.clear()


def execute(
    store: Store, plan_: Plan, jobs: int = 1, console: Console | None = None, show_progress: bool = True, executor=None
) -> Outcome:
    """Run the plan (on ``executor``, default this machine's with ``jobs`` workers); on Ctrl-C mark active
    runs interrupted and re-raise KeyboardInterrupt."""
    driver = Driver(store, plan_, console, show_progress)
    with store.transaction():
        for c in plan_.copies:
            if not c.waits:
                driver.copy(c)
    if plan_.tasks:
        with driver.progress:
            try:
                arith = plan_.tasks[0].arithmetic
                (executor or make_executor(jobs, arith)).run(plan_.tasks, driver.handle, driver.tick)
            except KeyboardInterrupt:
                driver.interrupt()
                raise
    for waiting in driver.followers.values():  # their source failed or was interrupted
        for c in waiting:
            driver.outcome.skipped.append((c.spec, f"the same computation as {c.source}, which did not finish"))
    return driver.outcome


def run_stages(
    store: Store,
    stages: list[list[RunSpec]],
    jobs: int = 1,
    force: bool = False,
    threads: int | None = None,
    checkpoint_dir: str | None = None,
    console: Console | None = None,
    show_progress: bool = True,
    executor=None,
    retry: bool = False,
) -> Outcome:
    """``ctlrl run``: plan and execute each stage in turn (an experiment that loads another's networks runs
    in a later stage), saying on ``console`` what is skipped or copied and when the cores are crowded.
    ``checkpoint_dir``: where every task writes its checkpoints (a directory every Ray node reaches).
    Ctrl-C re-raises KeyboardInterrupt after the active runs are marked interrupted."""
    say = console.print if console is not None else (lambda *a, **k: None)
    outcome = Outcome()
    for specs in stages:
        plan_ = plan(store, specs, jobs=jobs, force=force, threads=threads, retry=retry)
        for task in plan_.tasks if checkpoint_dir else []:
            task.checkpoint_dir = checkpoint_dir
        for spec, why in plan_.skipped:
            say(f"skip {spec.experiment}/{spec.variant} seed {spec.seed}: {why}", highlight=False)
        for c in plan_.copies:
            later = " (copied when it finishes)" if c.waits else ""
            what = f"{c.spec.experiment}/{c.spec.variant} seed {c.spec.seed}"
            say(f"copy {what}: the same computation as {c.source}{later}", highlight=False)
        crowded = core_sharing(store, plan_, jobs)
        if crowded:
            say(f"[yellow]warning:[/] {crowded}", highlight=False)
        done = execute(store, plan_, jobs=jobs, console=console, show_progress=show_progress, executor=executor)
        for spec, why in done.skipped[len(plan_.skipped) :]:
            say(f"skip {spec.experiment}/{spec.variant} seed {spec.seed}: {why}", highlight=False)
        outcome.merge(done)
    return outcome
