"""Where tasks execute: in the driver's own process, or in a pool of local processes.

Both speak the same small interface, ``run(tasks, handle, tick)``: every message a task
sends reaches ``handle`` in the driver, in order, and ``tick`` is called while waiting, so a
Ray (or any other) executor only has to deliver the same messages.
"""
from __future__ import annotations

import multiprocessing as mp
from multiprocessing.connection import wait
from typing import Callable, Protocol

from .worker import Task, execute_task, worker_main

Handle = Callable[[tuple], None]


class Executor(Protocol):
    def run(self, tasks: list[Task], handle: Handle, tick: Callable[[], None]) -> None: ...


class InlineExecutor:
    """One task after another in this process (the default for --jobs 1)."""

    def run(self, tasks, handle, tick):
        for task in tasks:
            handle(("started", task.id, {}))
            execute_task(task, handle)


class ProcessExecutor:
    """Up to ``jobs`` tasks at once, each in a fresh spawned process reporting over its own pipe.

    The driver blocks in ``multiprocessing.connection.wait`` on the pipes and the processes'
    sentinels (at most ``tick_s`` between ticks), so a message or an exit wakes it at once. A
    process that exits without saying 'finished' or 'error' (killed, out of memory, a crash in
    native code) is reported as ('crashed', task id, {'exitcode': n}) after what it sent is read;
    its runs resume later. ``Connection.send`` writes to the pipe before it returns, so nothing a
    worker reported is lost when it is killed right after.
    """

    def __init__(self, jobs: int, tick_s: float = 0.25):
        self.jobs, self.tick_s = jobs, tick_s

    def run(self, tasks, handle, tick):
        ctx = mp.get_context("spawn")
        pending, live = list(tasks), {}  # task id -> (process, reading end)
        done: set[str] = set()           # tasks that said 'finished' or 'error'
        try:
            while pending or live:
                while pending and len(live) < self.jobs:
                    task = pending.pop(0)
                    reader, writer = ctx.Pipe(duplex=False)
                    proc = ctx.Process(target=worker_main, args=(task, writer), daemon=True)
                    handle(("started", task.id, {}))
                    proc.start()
                    writer.close()  # the child holds its copy: the reader sees EOF once the child exits
                    live[task.id] = (proc, reader)
                ready = set(wait([c for _, c in live.values()] + [p.sentinel for p, _ in live.values()],
                                 timeout=self.tick_s))
                for task_id, (proc, reader) in list(live.items()):
                    if reader not in ready and proc.sentinel not in ready:
                        continue
                    eof = _read(reader, handle, done)
                    if eof or proc.exitcode is not None:  # it has exited: everything it sent is read
                        proc.join(timeout=5)
                        if task_id not in done:
                            handle(("crashed", task_id, {"exitcode": proc.exitcode}))
                        reader.close()
                        del live[task_id]
                tick()
        finally:
            for proc, _ in live.values():
                if proc.is_alive():
                    proc.terminate()
            for proc, reader in live.values():
                proc.join(timeout=5)
                reader.close()


def _read(reader, handle, done: set[str]) -> bool:
    """Hand on every message waiting on ``reader``; True at EOF (the writing process has exited)."""
    while reader.poll():
        try:
            msg = reader.recv()
        except EOFError:
            return True
        handle(msg)
        if msg[0] in ("finished", "error"):
            done.add(msg[1])
    return False


def make_executor(jobs: int) -> Executor:
    return InlineExecutor() if jobs <= 1 else ProcessExecutor(jobs)
