"""Where tasks execute: in the driver's own process, or in a pool of local processes.

Both speak the same small interface, ``run(tasks, handle, tick)``: every message a task
sends reaches ``handle`` in the driver, in order, and ``tick`` is called while waiting, so a
Ray (or any other) executor only has to deliver the same messages.
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable
from multiprocessing.connection import wait
from typing import Protocol

from . import arithmetic
from .worker import Task, execute_task, worker_main

Handle = Callable[[tuple], None]


class Executor(Protocol):
    def run(self, tasks: list[Task], handle: Handle, tick: Callable[[], None]) -> None: ...


class InlineExecutor:
    """One task after another in this process (the default for --jobs 1)."""

    def run(self, tasks, handle, tick):
        for task in tasks:
            if handle(("started", task.id, {})) is not False:  # False: another driver claimed it first
                execute_task(task, handle)


class ProcessExecutor:
    """Up to ``jobs`` tasks at once in a pool of spawned processes, each reporting over its own pipe.

    A pool process takes one task after another (starting one costs seconds of imports and, once
    per machine, numba's compile of the RK4 kernel, which short tasks paid again each time), so
    what a process ran before must not change a number: the same holds in-process (-j 1), and
    the tests compare the two. The driver blocks in ``multiprocessing.connection.wait`` on the
    pipes and the processes' sentinels (at most ``tick_s`` between ticks), so a message or an
    exit wakes it at once. A process that exits without saying 'finished' or 'error' for its
    task (killed, out of memory, a crash in native code) is reported as ('crashed', task id,
    {'exitcode': n}) after what it sent is read, and a fresh process takes the next task; the
    crashed runs resume later. ``Connection.send`` writes to the pipe before it returns, so
    nothing a worker reported is lost when it is killed right after.
    """

    def __init__(self, jobs: int, tick_s: float = 0.25, target: Callable = worker_main, arithmetic: str = "native"):
        self.jobs, self.tick_s, self.target = jobs, tick_s, target  # target: what a pool process runs
        self.arithmetic = arithmetic  # the environment its processes start with (arithmetic.environment)

    def run(self, tasks, handle, tick):
        with arithmetic.applied(self.arithmetic):  # spawned processes take os.environ as it is at start
            self._run(tasks, handle, tick)

    def _run(self, tasks, handle, tick):
        ctx = mp.get_context("spawn")
        pending = list(tasks)
        pool: list[_PoolProcess] = []
        try:
            while pending or any(w.task for w in pool):
                for w in pool:
                    while pending and w.task is None:
                        w.assign(pending.pop(0), handle)
                while pending and len(pool) < self.jobs:
                    task = pending.pop(0)
                    if handle(("started", task.id, {})) is False:  # another driver claimed it first
                        continue
                    pool.append(_PoolProcess(ctx, self.target))
                    pool[-1].run(task)
                ready = set(wait([c for w in pool for c in (w.conn, w.proc.sentinel)], timeout=self.tick_s))
                for w in list(pool):
                    if w.conn in ready or w.proc.sentinel in ready:
                        if w.read(handle) or w.proc.exitcode is not None:  # it has exited: all it sent is read
                            w.close(handle)
                            pool.remove(w)
                tick()
            for w in pool:
                w.conn.send(None)  # no more tasks: the process returns
                w.proc.join(timeout=5)
        finally:  # after Ctrl-C or an error in the driver, the tasks still running stop here
            for w in pool:
                if w.proc.is_alive():
                    w.proc.terminate()
                w.proc.join(timeout=5)
                w.conn.close()


class _PoolProcess:
    """One pool process, its end of the duplex pipe and the task it runs (None: idle)."""

    def __init__(self, ctx, target: Callable):
        self.conn, child = ctx.Pipe(duplex=True)
        self.proc = ctx.Process(target=target, args=(child,), daemon=True)
        self.proc.start()
        child.close()  # the child holds its copy: this end sees EOF once the child exits
        self.task: str | None = None

    def assign(self, task: Task, handle: Handle) -> None:
        """Claim ``task`` through the driver and, when it is ours, send it to this process."""
        if handle(("started", task.id, {})) is not False:
            self.run(task)

    def run(self, task: Task) -> None:
        self.task = task.id
        self.conn.send(task)

    def read(self, handle: Handle) -> bool:
        """Hand on every message waiting; True at EOF (the process has exited)."""
        while self.conn.poll():
            try:
                msg = self.conn.recv()
            except EOFError:
                return True
            handle(msg)
            if msg[0] in ("finished", "error") and msg[1] == self.task:
                self.task = None
        return False

    def close(self, handle: Handle) -> None:
        self.proc.join(timeout=5)
        if self.task is not None:
            handle(("crashed", self.task, {"exitcode": self.proc.exitcode}))
        self.conn.close()


def make_executor(jobs: int, arithmetic: str = "native") -> Executor:
    """In this process for one job of native arithmetic; else a pool of ``jobs`` processes (portable
    arithmetic must be in a process's environment before it loads torch, so it always spawns)."""
    if jobs <= 1 and arithmetic == "native":
        return InlineExecutor()
    return ProcessExecutor(jobs, arithmetic=arithmetic)
