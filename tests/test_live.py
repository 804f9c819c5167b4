"""The live view: a run that has not finished shows its stored curve in ``ctlrl watch`` and in
``ctlrl plot --running``, while claims and plain figures read finished runs only."""

import numpy as np
import pytest

from ctlrl.watch import sparkline


@pytest.fixture
def half_run(cli, monkeypatch):
    """chapter4-pendulum-latest at smoke, interrupted right after its first checkpoint (step 400 of 800)."""
    monkeypatch.setenv("CTLRL_FAULT", "interrupt@1")
    result = cli("run", "chapter4-pendulum-latest", "--profile", "smoke", "-q")
    assert result.exit_code == 130, result.output
    monkeypatch.delenv("CTLRL_FAULT")
    return cli


@pytest.mark.slow
def test_watch_shows_an_unfinished_run_with_its_stored_curve(half_run):
    result = half_run("watch", "chapter4-pendulum-latest", "--profile", "smoke", "--once")
    assert result.exit_code == 0, result.output
    assert "interrupted" in result.output and "/800" in result.output
    assert "average_latest_reward" in result.output


@pytest.mark.slow
def test_plot_running_draws_what_a_plain_plot_refuses(half_run, tmp_path):
    plain = half_run("plot", "--fig", "4.6", "--profile", "smoke", "--out", tmp_path / "p")
    assert plain.exit_code == 2  # no finished run
    live = half_run(
        "plot", "--fig", "4.6", "--profile", "smoke", "--running", "--out", tmp_path / "p", "--formats", "png"
    )
    assert live.exit_code == 0, live.output
    assert (tmp_path / "p" / "fig-4_6-smoke.png").stat().st_size > 0


def test_watch_names_an_unknown_experiment(cli):
    result = cli("watch", "no-such-experiment", "--once")
    assert result.exit_code == 2 and "no-such-experiment" in result.output


def test_a_sparkline_spans_the_bars_from_lowest_to_highest():
    line = sparkline(np.array([0.0, 1.0, 2.0, 3.0]))
    assert line[0] == "▁" and line[-1] == "█" and len(line) == 4
    assert sparkline(np.array([5.0, 5.0])) == "▁▁" and sparkline(np.array([np.nan])) == ""
    assert len(sparkline(np.arange(1000.0), width=32)) == 32
