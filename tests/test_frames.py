"""``ctlrl.load``: stored results as a pandas DataFrame, the same numbers as the long CSV export."""

import csv
import io

import pytest

import ctlrl
from ctlrl.errors import CtlrlError

pd = pytest.importorskip("pandas")


@pytest.mark.expensive
def test_a_database_loads_as_the_rows_the_csv_export_writes(cli):
    assert cli("run", "chapter4-pendulum-latest", "--profile", "smoke", "-q").exit_code == 0
    exported = cli("export", "--profile", "smoke", "--format", "csv")
    rows = list(csv.DictReader(io.StringIO(exported.output)))
    df = ctlrl.load(cli.db, profile="smoke")
    assert len(df) == len(rows) > 0
    assert list(df.columns) == list(rows[0])
    curve = df[(df.kind == "curve") & (df.metric == "average_latest_reward")]
    assert curve.step.dtype == "Int64" and set(curve.variant) == {"no-delay", "delays"}
    first = next(r for r in rows if r["kind"] == "curve" and r["metric"] == "average_latest_reward")
    match = curve[(curve.run_id == first["run_id"]) & (curve.step == int(first["step"]))]
    assert float(match.value.iloc[0]) == float(first["value"])


@pytest.mark.slow
def test_a_reference_folder_loads_one_carrier_per_run():
    df = ctlrl.load("results/reference/smoke", experiment="chapter3-lqr")
    assert set(df.experiment) == {"chapter3-lqr"}
    assert df.groupby(["variant", "seed"]).machine.nunique().max() == 1  # one machine type's numbers per run


def test_a_wrong_profile_or_path_names_what_is_there(tmp_path):
    with pytest.raises(CtlrlError, match="holds profile 'smoke'"):
        ctlrl.load("results/reference/smoke", profile="quick")
    with pytest.raises(CtlrlError, match="neither a results database"):
        ctlrl.load(tmp_path / "nothing")
