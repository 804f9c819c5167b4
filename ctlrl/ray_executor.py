"""Tasks on a Ray cluster (``ctlrl run ... --executor ray``): the same messages as the process executor.

Each task (a seed batch) is one Ray remote task with its CPU (threads) and GPU (``--device cuda``)
needs. It reports through a Ray queue; the driver alone writes the database, exactly as with local
processes. Nodes share no disk with the driver unless ``--artifacts DIR`` names one they all reach:
otherwise what a task loads (the trained networks of ``Task.inputs``, the checkpoint it resumes from)
travels to its node as bytes with the task, and every checkpoint it writes travels back as bytes in
its 'checkpoint' message and lands in the driver's checkpoint directory before the driver sees the
message, so the store points at local files as it does with local processes. A task whose Ray worker
dies (killed, out of memory, a lost node) is reported 'crashed'; the next run resumes it from the last
checkpoint that reached the driver. Ray is imported here only (``pip install -e '.[ray]'``).
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import tempfile
import time
from pathlib import Path

from . import arithmetic
from .errors import UsageError
from .threads import cores
from .worker import FAULT_ENV, Task, execute_task

INSTALL = "pip install -e '.[ray]'"
FLUSH_S = 0.5
URGENT = ("started", "checkpoint", "member_failed", "finished", "error")


def import_ray():
    try:
        import ray
    except ImportError:
        raise UsageError(f"--executor ray needs Ray, which is not installed; install it with: {INSTALL}") from None
    return ray


def _node_task(task: Task, files: dict, queue, fault: str, shared: bool) -> None:
    """On the node: put what the task loads on local disk (unless the disk is shared), run it, and send
    every message through ``queue``, a checkpoint with its file's bytes (the local file then goes)."""
    work = None
    if not shared:
        work = Path(tempfile.mkdtemp(prefix=f"ctlrl-{task.id}-"))
        inputs = {}
        for key, meta in task.inputs.items():
            path = work / "inputs" / f"{len(inputs)}.pt"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(files["inputs"][key])
            inputs[key] = {**meta, "path": str(path)}
        resume = None
        if task.resume_path:
            resume = work / "resume.pt"
            resume.write_bytes(files["resume"])
        task = dataclasses.replace(
            task, checkpoint_dir=str(work / "checkpoints"), inputs=inputs, resume_path=str(resume) if resume else None
        )

    batch, last = [], [time.monotonic()]

    def flush() -> None:
        if batch:
            queue.put(list(batch))
            batch.clear()
        last[0] = time.monotonic()

    def send(msg: tuple) -> None:
        """Messages go in batches (one queue call costs a round trip to the queue actor): at the latest every
        FLUSH_S, and at once with a checkpoint, a failure or the end, so what a checkpoint covers arrives
        with it; a worker that dies loses only what came after its last checkpoint, which the resume redoes."""
        kind, tid, payload = msg
        if kind == "checkpoint" and not shared:
            path = Path(payload["path"])
            payload = {**payload, "data": path.read_bytes()}
            path.unlink()
        batch.append((kind, tid, payload))
        if kind in URGENT or time.monotonic() - last[0] >= FLUSH_S:
            flush()

    if fault:
        os.environ[FAULT_ENV] = fault
    try:
        execute_task(task, send)
    finally:
        flush()
        os.environ.pop(FAULT_ENV, None)
        if work is not None:
            shutil.rmtree(work, ignore_errors=True)


def _land(msg: tuple, task: Task) -> tuple:
    """A checkpoint that came as bytes, written atomically where the driver keeps the task's checkpoints."""
    kind, tid, payload = msg
    if kind != "checkpoint" or "data" not in payload:
        return msg
    directory = Path(task.checkpoint_dir) / task.id
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / Path(payload["path"]).name
    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(payload["data"])
    os.replace(tmp, path)
    return kind, tid, {"step": payload["step"], "path": str(path), "bytes": path.stat().st_size}


class RayExecutor:
    """Up to ``jobs`` tasks at once on the Ray cluster at ``address`` (None: a local Ray with this
    machine's cores, started and stopped here; 'auto': the cluster this machine belongs to)."""

    def __init__(self, jobs: int, address: str | None = None, artifacts: str | None = None, tick_s: float = 0.25):
        self.jobs, self.address, self.artifacts, self.tick_s = max(1, jobs), address, artifacts, tick_s

    def _files(self, task: Task) -> dict:
        if self.artifacts:
            return {}
        return {
            "inputs": {k: Path(m["path"]).read_bytes() for k, m in task.inputs.items()},
            "resume": Path(task.resume_path).read_bytes() if task.resume_path else None,
        }

    def run(self, tasks, handle, tick):
        ray = import_ray()
        from ray.util.queue import Queue

        started_here = not ray.is_initialized()
        if started_here:
            # a local Ray: workers at niceness 0, not Ray's default 15, which starves them beside any other
            # busy process (measured: importing torch took 39 s instead of 1.9 s beside two training runs)
            kwargs = (
                {"address": self.address}
                if self.address
                else {"num_cpus": cores(), "_system_config": {"worker_niceness": 0}}
            )
            ray.init(include_dashboard=False, log_to_driver=False, configure_logging=False, **kwargs)
        queue = Queue()
        remote = ray.remote(max_retries=0)(_node_task)
        fault = os.environ.get(FAULT_ENV, "")
        by_id = {t.id: t for t in tasks}
        pending, live, done = list(tasks), {}, set()  # live: object ref -> task id

        def drain():
            while not queue.empty():
                for msg in queue.get():
                    handle(_land(msg, by_id[msg[1]]))
                    if msg[0] in ("finished", "error"):
                        done.add(msg[1])

        try:
            while pending or live:
                while pending and len(live) < self.jobs:
                    task = pending.pop(0)
                    if handle(("started", task.id, {})) is False:  # another driver claimed it first
                        continue
                    options = {
                        "num_cpus": task.fixed_threads or task.threads,
                        "num_gpus": 1 if task.device.startswith("cuda") else 0,
                    }
                    if task.arithmetic != "native":  # a fresh worker process, started with the pins
                        options["runtime_env"] = {"env_vars": arithmetic.environment(task.arithmetic, {})}
                    live[
                        remote.options(**options).remote(task, self._files(task), queue, fault, bool(self.artifacts))
                    ] = task.id
                ready, _ = ray.wait(list(live), num_returns=1, timeout=self.tick_s)
                drain()
                for ref in ready:
                    task_id = live.pop(ref)
                    error = None
                    try:
                        ray.get(ref)
                    except Exception as err:  # the worker or its node died (Ctrl-C is not an Exception)
                        error = err
                    drain()  # everything it sent before it ended
                    if task_id not in done:
                        handle(("crashed", task_id, {"exitcode": f"ray: {type(error).__name__ if error else 'ended'}"}))
                tick()
        finally:
            for ref in live:
                ray.cancel(ref, force=True)
            if started_here:
                ray.shutdown()
