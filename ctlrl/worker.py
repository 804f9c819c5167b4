"""The worker side of a run: the task it is given and the context it reports through.

Workers never write the database: everything goes back to the driver as messages
``(kind, task_id, payload)``; checkpoint files are the one thing a worker writes, atomically,
before it tells the driver about them.
"""

from __future__ import annotations

import os
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from . import arithmetic
from .algorithms import ALGORITHMS
from .spec import RunSpec
from .threads import ThreadPolicy

Send = Callable[[tuple], None]
FAULT_ENV = "CTLRL_FAULT"  # test hook, after checkpoint N: 'exit@N' kills the process, 'interrupt@N' raises
# KeyboardInterrupt, 'error@N' a RuntimeError (a code error: the run fails), 'pause@N' sleeps
# Ctrl-C, 'pause@N' sleeps (for a test to kill the driver while the run is half done)


@dataclass
class Task:
    id: str
    runs: list[RunSpec]
    checkpoint_dir: str
    resume_path: str | None = None
    device: str = "cpu"
    arithmetic: str = "native"  # arithmetic.py: 'portable' pins the CPU code paths of the worker
    threads: int = 1  # at most this many torch threads (its share of the cores)
    fixed_threads: int | None = None  # --threads N: exactly this many
    inputs: dict = field(
        default_factory=dict
    )  # "experiment/variant/seed" -> {path: final checkpoint, run: its id there}
    seeds: list[int] = field(init=False)

    def __post_init__(self):
        self.seeds = [r.seed for r in self.runs]

    @property
    def config(self) -> dict:
        """The config shared by every seed of the task (seed-independent part)."""
        return self.runs[0].config

    @property
    def label(self) -> str:
        r = self.runs[0]
        variants = ",".join(dict.fromkeys(x.variant for x in self.runs))
        seeds = ",".join(map(str, dict.fromkeys(self.seeds)))
        return f"{r.experiment}/{variants} ({r.profile}) seeds {seeds}"


class RunContext:
    """What a job reports through: progress, curves, evaluations, checkpoints, failed members."""

    def __init__(self, task: Task, send: Send):
        self.task, self._send = task, send
        self.threads = ThreadPolicy(task.threads, task.fixed_threads)
        self._checkpoints = 0
        self.resume: dict | None = None
        self.resume_step = 0
        if task.resume_path:
            import torch  # here and below, not at the top: the driver and the CLI import this module without torch

            state = torch.load(task.resume_path, weights_only=True)
            ids = [r.id for r in task.runs]
            if state.get("seeds") != task.seeds or state.get("runs", ids) != ids:
                raise RuntimeError(
                    f"checkpoint {task.resume_path} is for runs {state.get('runs')} (seeds "
                    f"{state.get('seeds')}), not {ids} (seeds {task.seeds})"
                )
            self.resume, self.resume_step = state["job"], int(state["step"])

    def send(self, kind: str, **payload) -> None:
        self._send((kind, self.task.id, payload))

    def progress(self, step: int, total: int, **fields: float) -> None:
        if self.threads.adjust() is not None:  # between updates: the free cores changed
            self.send("threads", used=list(self.threads.used))
        self.send("progress", step=step, total=total, fields=fields)

    def curve(self, step: int, metrics: dict[str, list[float]]) -> None:
        """One point per member of each metric at ``step``: metrics[name][i] belongs to task.runs[i]."""
        self.send("curve", step=step, metrics={k: [float(v) for v in vals] for k, vals in metrics.items()})

    def evaluations(self, member: int, points: dict[str, list[float]], metrics: dict[str, list[float]]) -> None:
        """Per-grid-point results of one member (task.runs[member]): points[axis][p], metrics[name][p]."""
        self.send("evaluations", member=member, points=points, metrics=metrics)

    def fail_member(self, member: int, error: str) -> None:
        """task.runs[member] diverged: it is stored as failed; the others go on."""
        self.send("member_failed", member=member, error=error)

    def checkpoint(self, step: int, state: dict) -> None:
        """Write ``state`` (tensors, numbers, lists, dicts only) atomically, then tell the driver."""
        directory = Path(self.task.checkpoint_dir) / self.task.id
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / f"step-{step:09d}.pt"
        tmp = path.with_suffix(".tmp")
        import torch

        torch.save({"seeds": self.task.seeds, "runs": [r.id for r in self.task.runs], "step": step, "job": state}, tmp)
        os.replace(tmp, path)
        self.send("checkpoint", step=step, path=str(path), bytes=path.stat().st_size)
        self._checkpoints += 1
        self._maybe_fault()

    def _maybe_fault(self) -> None:
        fault = os.environ.get(FAULT_ENV, "")
        if "@" not in fault:
            return
        what, _, n = fault.partition("@")
        if int(n) != self._checkpoints:
            return
        if what == "exit":
            os._exit(86)
        if what == "interrupt":
            raise KeyboardInterrupt
        if what == "error":
            raise RuntimeError(f"{FAULT_ENV}: an error after checkpoint {n}")
        if what == "pause":
            import time

            time.sleep(600)


def execute_task(task: Task, send: Send) -> None:
    """Run one task to the end, reporting through ``send``; never raises except on Ctrl-C."""
    import torch

    # Subnormal floats (|x| < 1.2e-38) that build up in trained networks and their Adam moments take
    # the CPU's slow path: a TD3 update after 3.5e5 steps cost 14.6 ms instead of 7.2 ms. Flushing
    # them to zero changes no number above that size; every task runs with it (inline and in workers).
    torch.set_flush_denormal(True)
    try:
        arithmetic.verify(task.arithmetic)
        ctx = RunContext(task, send)
        ctx.threads.start()
        send(("threads", task.id, {"used": list(ctx.threads.used)}))
        job = ALGORITHMS[task.runs[0].algo].job()
        summaries = job.run(task, ctx)
        send(("finished", task.id, {"summaries": summaries}))
    except KeyboardInterrupt:
        raise
    except Exception as err:  # jobs.Diverged (NaN) included: the driver stores it on the run rows
        send(("error", task.id, {"error": f"{type(err).__name__}: {err}", "traceback": traceback.format_exc()}))


def _exit_with_parent(parent: int) -> None:
    """A worker whose driver is gone (killed, even with SIGKILL) stops instead of running on as an orphan."""
    import threading
    import time

    def watch():
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)

    threading.Thread(target=watch, daemon=True).start()


def worker_main(pipe) -> None:
    """Entry point of a pool process: runs the tasks it is sent until it is sent None; Ctrl-C is the
    driver's to handle."""
    import signal

    _exit_with_parent(os.getppid())
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            task = pipe.recv()
        except EOFError:  # the driver is gone
            return
        if task is None:
            return
        execute_task(task, pipe.send)
