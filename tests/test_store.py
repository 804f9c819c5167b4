import sqlite3

import pytest

from ctlrl import spec
from ctlrl.store import SCHEMA_VERSION, Store, StoreError, progress


def test_round_trip(tmp_path):
    store = Store(tmp_path / "r.db")
    run = spec.load()["chapter3-lqr"].runs("smoke")[0]
    with store.transaction():
        store.start_run(run, "task1", {"git_commit": "abc", "versions": "{}", "host": "h"})
        store.add_curve_points([{"run_id": run.id, "step": s, "metric": "m", "value": s / 10} for s in (1, 2, 3)])
        store.add_evaluations(run.id, {"xi1": [0.1, 0.2]}, {"score": [-1.5, -2.5]})
        store.set_summary(run.id, {"good_fraction": 0.5})
        store.set_status([run.id], "finished")
    store.close()
    store = Store(tmp_path / "r.db", create=False)
    assert store.run(run.id)["status"] == "finished"
    assert store.run(run.id)["git_commit"] == "abc"
    assert store.curves(run.id) == {"m": [(1, 0.1), (2, 0.2), (3, 0.3)]}
    assert store.evaluations(run.id) == ({"xi1": [0.1, 0.2]}, {"score": [-1.5, -2.5]})
    assert store.summary(run.id) == {"good_fraction": 0.5}
    assert store.db.journal_mode == "wal"


def test_resuming_a_dead_drivers_run_keeps_its_segment_wall_time(tmp_path):
    store = Store(tmp_path / "r.db")
    run = spec.load()["chapter3-lqr"].runs("smoke")[0]
    prov = {"git_commit": "", "versions": "{}", "host": ""}
    with store.transaction():
        store.start_run(run, "t", prov)
        store.db["runs"].update(run.id, {"wall_s": 50.0, "started_at": 1000.0, "heartbeat_at": 1300.0})
        store.start_run(run, "t", prov)  # its driver was killed mid-segment: 300 s to its last heartbeat
    assert store.run(run.id)["wall_s"] == 350.0
    with store.transaction():
        store.set_status([run.id], "interrupted")  # a segment that ended cleanly adds its time once
        wall = store.run(run.id)["wall_s"]
        store.start_run(run, "t", prov)
    assert store.run(run.id)["wall_s"] == wall


def test_failed_transaction_writes_nothing(tmp_path):
    store = Store(tmp_path / "r.db")
    run = spec.load()["chapter3-lqr"].runs("smoke")[0]
    with pytest.raises(RuntimeError):
        with store.transaction():
            store.start_run(run, "t", {"git_commit": "", "versions": "{}", "host": ""})
            raise RuntimeError("boom")
    assert store.run(run.id) is None


def test_newer_schema_is_a_clear_error(tmp_path):
    Store(tmp_path / "r.db").close()
    conn = sqlite3.connect(tmp_path / "r.db")
    conn.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", [str(SCHEMA_VERSION + 1)])
    conn.commit()
    conn.close()
    with pytest.raises(StoreError, match=f"schema version {SCHEMA_VERSION + 1}.*upgrade ctlrl"):
        Store(tmp_path / "r.db")


def test_foreign_database_is_refused(tmp_path):
    conn = sqlite3.connect(tmp_path / "other.db")
    conn.execute("CREATE TABLE songs (title TEXT)")
    conn.commit()
    conn.close()
    with pytest.raises(StoreError, match="not a ctlrl one"):
        Store(tmp_path / "other.db")


def test_missing_database_when_reading(tmp_path):
    with pytest.raises(StoreError, match="no results database"):
        Store(tmp_path / "none.db", create=False)


def test_the_regression_check_reads_a_stored_nan_as_nan():
    """A NaN goes through SQLite and JSON as None (Chapter 6's reward of the satisfying trajectories when none
    satisfies the formula): None against None is equal, None against a number is a difference."""
    from ctlrl import reference

    def doc(values):
        return {
            "profile": "smoke",
            "machine": {"cpu": "m"},
            "runs": [
                {
                    "experiment": "e",
                    "variant": "v",
                    "seed": 0,
                    "summary": {},
                    "curves": {"return_satisfying": {"step": [1, 2], "value": values}},
                    "evaluations": {},
                }
            ],
        }

    compared, diffs = reference.compare(doc([None, -3.0]), doc([None, -3.0]))
    assert len(compared) == 1 and diffs == []
    compared, diffs = reference.compare(doc([None, -3.0]), doc([-2.0, -3.0]))
    assert len(diffs) == 1 and "return_satisfying" in diffs[0]


def test_progress_counts_the_running_segment_and_estimates_the_time_left():
    row = {"status": "running", "wall_s": 100.0, "started_at": 1000.0, "heartbeat_at": 1300.0, "steps_done": 400}
    row["config"] = '{"protocol": {"steps": 1000}}'
    wall, left = progress(row)  # 100 s before a resume + 300 s since: 400 s for 400 steps, 600 to go
    assert wall == 400.0 and left == 600.0
    assert progress({**row, "status": "finished", "started_at": None, "wall_s": 450.0}) == (450.0, None)
    assert progress({**row, "steps_done": 0}) == (400.0, None)  # no rate yet
    assert progress({**row, "config": '{"protocol": {}}'}) == (400.0, None)  # a job without a step count
