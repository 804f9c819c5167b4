"""Drivers that share a database or die: two real drivers never compute a run twice; a driver killed on this
host is seen as dead at once, one on another host once its heartbeat is stale (store.alive)."""

import os
import signal
import subprocess
import sys
import time

import pytest
from conftest import experiments_file, shrink
from test_runner import numbers, smoke_runs, uninterrupted

from ctlrl import runner
from ctlrl.store import Store

pytestmark = pytest.mark.xdist_group("drivers")  # its module fixture is built once, on one worker (--dist loadgroup)


@pytest.mark.slow
def test_a_dead_driver_here_is_resumed_at_once_one_elsewhere_once_its_heartbeat_is_stale(tmp_path):
    expected = uninterrupted(tmp_path)
    db = tmp_path / "r.db"
    env = {**os.environ, "CTLRL_FAULT": "exit@2"}
    cmd = [sys.executable, "-m", "ctlrl", "--db", str(db), "run", "chapter3-lqr", "--profile", "smoke", "-q"]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    assert proc.returncode == 86
    store = Store(db)
    (row,) = store.runs()
    assert row["status"] == "running" and row["driver"]  # host, boot, pid and start time of the dead driver
    fresh = runner.plan(store, smoke_runs())  # its driver's process is gone: resumed now, not in 120 s
    assert not fresh.skipped and list(fresh.resumed.values()) == [200]

    store.db["runs"].update(row["id"], {"driver": "another-host 0000 4242 17", "heartbeat_at": time.time()})
    later = runner.plan(store, smoke_runs())  # on another host only the heartbeat can tell
    assert any("running in another process" in why for _, why in later.skipped)
    proc = subprocess.run(cmd, env={**os.environ, "CTLRL_HEARTBEAT_STALE_S": "0"}, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert numbers(Store(db)) == expected


@pytest.mark.expensive
def test_a_driver_killed_with_sigkill_is_resumed_by_the_next_command_at_once(tmp_path):
    expected = uninterrupted(tmp_path)
    db = tmp_path / "r.db"
    cmd = [sys.executable, "-m", "ctlrl", "--db", str(db), "run", "chapter3-lqr", "--profile", "smoke", "-q", "-j", "2"]
    driver = subprocess.Popen(
        cmd, env={**os.environ, "CTLRL_FAULT": "pause@3"}, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.time() + 120
    while time.time() < deadline:  # both workers have written their third checkpoint and sleep
        if db.exists():
            rows = Store(db).db.execute("SELECT COUNT(*) FROM checkpoints WHERE step = 300").fetchone()[0]
            if rows == 2:
                break
        time.sleep(0.2)
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    assert [r["status"] for r in Store(db).runs()] == ["running", "running"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)  # at once: no heartbeat wait
    assert proc.returncode == 0, proc.stderr
    assert "running in another process" not in proc.stderr and "2 finished" in proc.stderr
    assert numbers(Store(db)) == expected


SHARED = ["chapter3-lqr", "chapter4-pendulum-latest"]  # 4 runs, one after another: later ones queue


@pytest.fixture(scope="module")
def shared_experiments(tmp_path_factory):
    """The shipped experiments with the pendulum's two runs at half their smoke length: two drivers take
    about 9-10 s here, so at each offset one still meets a run the other has claimed or is computing
    (the test asserts that they met)."""
    path = experiments_file(tmp_path_factory.mktemp("shared"))
    for variant in ("no-delay", "delays"):
        shrink(path, "chapter4-pendulum-latest", variant, 2)
    return path


@pytest.fixture(scope="module")
def computed_alone(tmp_path_factory, shared_experiments):
    db = tmp_path_factory.mktemp("alone") / "alone.db"
    subprocess.run(
        [sys.executable, "-m", "ctlrl", "--db", str(db), "--experiments", str(shared_experiments), "run", *SHARED,
         "--profile", "smoke", "-q"],
        check=True,
        capture_output=True,
    )  # fmt: skip
    return numbers(Store(db), shared_experiments)


@pytest.mark.expensive
@pytest.mark.parametrize("offset", [0.0, 1.0, 2.0])
def test_two_drivers_on_one_database_never_compute_a_run_twice(tmp_path, offset, shared_experiments, computed_alone):
    """Two real drivers, the second started ``offset`` s after the first, each running the runs one after
    another (-j 1, so the later runs wait in its queue): each run id is computed once (one finished row,
    curves not doubled: the numbers of one driver alone) and both exit 0. Before claims were atomic the
    second driver computed the queued runs again at each of these offsets."""
    db = tmp_path / "shared.db"
    cmd = [sys.executable, "-m", "ctlrl", "--db", str(db), "--experiments", str(shared_experiments), "run", *SHARED,
           "--profile", "smoke", "-q"]  # fmt: skip
    first = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(offset)
    second = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    outputs = [p.communicate(timeout=300)[1] for p in (first, second)]
    assert [first.returncode, second.returncode] == [0, 0], outputs
    store = Store(db)
    assert [r["status"] for r in store.runs()] == ["finished"] * 4
    assert numbers(store, shared_experiments) == computed_alone
    finished = sum(int(out.rsplit(" finished,", 1)[0].split()[-1]) for out in outputs)
    assert finished == 4, outputs  # one driver computed each run; the other skipped it
    assert any(f"in another {who}" in out for out in outputs for who in ("driver", "process")), outputs  # they met
