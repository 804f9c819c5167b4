"""``ctlrl rollout RUN``: the stored policy, loaded from the run's final checkpoint, gives back the response
the run recorded when it finished (the same initial state and length), and writes it with its figure."""

import csv

import numpy as np
import pytest

from ctlrl.store import Store


def _finished(cli, experiment: str, variant: str | None = None) -> str:
    pick = ["--variant", variant] if variant else []
    assert cli("run", experiment, "--profile", "smoke", *pick, "-q").exit_code == 0
    return Store(cli.db).runs(experiment=experiment, status="finished")[0]["id"]


@pytest.mark.slow
def test_a_rollout_from_the_evaluation_state_is_the_response_the_run_recorded(cli, tmp_path):
    run_id = _finished(cli, "chapter4-pendulum-latest", "delays")
    result = cli("rollout", run_id, "--x0", "pi, 0", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    with (tmp_path / f"rollout-{run_id}.csv").open() as f:
        rows = list(csv.DictReader(f))
    points, stored = Store(cli.db).evaluations(run_id)
    first = np.asarray(points["episode"]) == 0
    for name in ("state0", "state1", "input0"):
        np.testing.assert_array_equal([float(r[name]) for r in rows], np.asarray(stored[name])[first])
    assert (tmp_path / f"rollout-{run_id}.png").stat().st_size > 0


@pytest.mark.slow
def test_a_rollout_of_a_chosen_state_and_length(cli, tmp_path):
    run_id = _finished(cli, "chapter4-pendulum-latest", "delays")
    result = cli("rollout", run_id, "--x0", "pi/2, 1", "--steps", "50", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    with (tmp_path / f"rollout-{run_id}.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 51 and float(rows[0]["state0"]) == np.pi / 2 and float(rows[0]["state1"]) == 1.0


@pytest.mark.slow
def test_bad_rollouts_exit_2_naming_the_cause(cli, tmp_path):
    run_id = _finished(cli, "chapter4-pendulum-latest", "delays")
    for args, named in (
        (["nosuch"], "no run 'nosuch'"),
        ([run_id, "--x0", "1, 2, 3"], "not a state"),
        ([run_id, "--x0", "left"], "--x0 'left'"),
    ):
        result = cli("rollout", *args, "--out", tmp_path)
        assert result.exit_code == 2 and named in result.output, result.output
    lqr = _finished(cli, "chapter3-lqr")
    result = cli("rollout", lqr, "--out", tmp_path)
    assert result.exit_code == 2 and "trained policy" in result.output
