"""The process pool: a few processes take every task, one after another; a process that dies is
reported as a crash of its task and replaced for the next one."""

import os
from dataclasses import dataclass

import pytest

from ctlrl.executors import ProcessExecutor


@dataclass
class FakeTask:
    id: str


def fake_worker(pipe) -> None:
    """A pool process's loop with the task replaced by 'say which process ran it' (or die)."""
    while (task := pipe.recv()) is not None:
        if task.id.startswith("die"):
            os._exit(3)
        pipe.send(("finished", task.id, {"pid": os.getpid()}))


def _run(ids, jobs=2):
    messages = []
    ProcessExecutor(jobs, tick_s=0.05, target=fake_worker).run(
        [FakeTask(i) for i in ids], messages.append, lambda: None
    )
    return messages


@pytest.mark.slow
def test_a_pool_of_two_processes_runs_six_tasks():
    messages = _run([f"t{i}" for i in range(6)])
    finished = {m[1]: m[2]["pid"] for m in messages if m[0] == "finished"}
    assert sorted(finished) == [f"t{i}" for i in range(6)]
    assert len(set(finished.values())) <= 2
    assert [m[0] for m in messages].count("started") == 6


@pytest.mark.slow
def test_a_dead_process_is_a_crashed_task_and_the_rest_still_run():
    messages = _run(["t0", "die", "t1", "t2", "t3"])
    crashed = [m for m in messages if m[0] == "crashed"]
    assert [m[1] for m in crashed] == ["die"] and crashed[0][2]["exitcode"] == 3
    finished = {m[1]: m[2]["pid"] for m in messages if m[0] == "finished"}
    assert sorted(finished) == ["t0", "t1", "t2", "t3"]
    assert len(set(finished.values())) <= 3  # the two first processes and the one that replaced the dead one
