"""Where tasks execute: in the driver's own process, or in a pool of local processes.

Both speak the same small interface, ``run(tasks, handle, tick)``: every message a task
sends reaches ``handle`` in the driver, in order, and ``tick`` is called while waiting, so a
Ray (or any other) executor only has to deliver the same messages.
"""
from __future__ import annotations

import multiprocessing as mp
import time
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
    """Up to ``jobs`` tasks at once, each in a fresh spawned process reporting over one queue.

    A process that dies without saying 'finished' or 'error' (killed, out of memory, a crash in
    native code) is reported as ('crashed', task id, {'exitcode': n}); its runs resume later.
    The queue is a SimpleQueue: a put is written to the pipe before it returns, so nothing a
    worker reported is lost when it is killed right after (mp.Queue buffers in a thread).
    """

    def __init__(self, jobs: int, poll_s: float = 0.25):
        self.jobs, self.poll_s = jobs, poll_s

    def run(self, tasks, handle, tick):
        ctx = mp.get_context("spawn")
        queue = ctx.SimpleQueue()
        pending, live = list(tasks), {}
        done: set[str] = set()
        try:
            while pending or live:
                while pending and len(live) < self.jobs:
                    task = pending.pop(0)
                    proc = ctx.Process(target=worker_main, args=(task, queue), daemon=True)
                    handle(("started", task.id, {}))
                    proc.start()
                    live[task.id] = proc
                msg = _get(queue, self.poll_s)
                if msg is not None:
                    handle(msg)
                    if msg[0] in ("finished", "error"):
                        done.add(msg[1])
                    continue
                tick()
                for task_id, proc in list(live.items()):
                    if task_id in done:
                        proc.join(timeout=5)
                        del live[task_id]
                    elif proc.exitcode is not None:
                        self._drain(queue, handle, done)  # what it sent just before exiting
                        if task_id not in done:
                            handle(("crashed", task_id, {"exitcode": proc.exitcode}))
                        del live[task_id]
        finally:
            for proc in live.values():
                if proc.is_alive():
                    proc.terminate()
            for proc in live.values():
                proc.join(timeout=5)
            queue.close()


    @staticmethod
    def _drain(queue, handle, done: set[str]) -> None:
        while (msg := _get(queue, 0.0)) is not None:
            handle(msg)
            if msg[0] in ("finished", "error"):
                done.add(msg[1])


def _get(queue, timeout: float):
    """The next message, or None after ``timeout`` seconds without one."""
    deadline = time.monotonic() + timeout
    while queue.empty():
        if time.monotonic() >= deadline:
            return None
        time.sleep(0.01)
    return queue.get()


def make_executor(jobs: int) -> Executor:
    return InlineExecutor() if jobs <= 1 else ProcessExecutor(jobs)
