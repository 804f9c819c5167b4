"""Claims measured on part of their runs say which part is missing."""
import json
from pathlib import Path

from ctlrl.claims import evaluate
from ctlrl.results import ReferenceResults

SMOKE = Path(__file__).resolve().parents[1] / "results" / "reference" / "smoke.json"


def measured(path):
    return {v.claim.id: v.measured for v in evaluate(ReferenceResults(path), "smoke")}


def test_a_claim_about_both_algorithms_names_the_one_not_run(tmp_path):
    full = measured(SMOKE)
    doc = json.loads(SMOKE.read_text())
    doc["runs"] = [r for r in doc["runs"] if r["experiment"] not in ("chapter5-sac", "chapter5-preprocess-sac")]
    td3_only = tmp_path / "td3.json"
    td3_only.write_text(json.dumps(doc))
    part = measured(td3_only)
    for cid in ("5.13-taud-above-tau", "5.13-tau-flat", "5.15-preprocessing-needed"):
        assert "SAC" in full[cid] and "no runs" not in full[cid]
        assert "TD3" in part[cid] and part[cid].endswith("; SAC: no runs at smoke")
    assert part["5.13-td3-at-or-above-sac"].startswith("run: ")  # needs both: no data
