"""Claims: partial when measured on part of what they name, never passing empty, broken checks as errors,
failure claims only with a holding positive control."""

import json
from pathlib import Path

import pytest

from ctlrl import claims, reference
from ctlrl.claims import (
    CONTROL_FAILS,
    ERROR,
    HOLDS,
    NO_DATA,
    PARTIAL,
    UNDECIDED,
    Measurement,
    Summary,
    evaluate,
)
from ctlrl.claims.rule import exact
from ctlrl.reference import ReferenceResults

SMOKE = Path(__file__).resolve().parents[1] / "results" / "reference" / "smoke"


def _without(tmp_path, *experiments, edit=None):
    doc = reference.load(SMOKE)
    doc["runs"] = [r for r in doc["runs"] if r["experiment"] not in experiments]
    for r in doc["runs"]:
        if edit:
            edit(r)
    path = tmp_path / "ref.json"
    path.write_text(json.dumps(doc))
    return ReferenceResults(path)


def _verdicts(results):
    return {v.claim.id: v for v in evaluate(results, "smoke")}


@pytest.mark.slow
def test_a_claim_about_both_algorithms_measured_on_one_is_partial(tmp_path):
    full = _verdicts(ReferenceResults(SMOKE))
    part = _verdicts(_without(tmp_path, "chapter5-sac", "chapter5-preprocess-sac"))
    for cid in ("5.13-taud-above-tau", "5.13-tau-flat", "5.15-preprocessing-needed"):
        assert full[cid].status != PARTIAL and "SAC" in full[cid].measured
        assert part[cid].status == PARTIAL and part[cid].measurement.missing == ("SAC",)
        assert "no runs of SAC" in part[cid].measured
    assert part["5.13-td3-at-or-above-sac"].status == NO_DATA  # a comparison of the two needs both


@pytest.mark.slow
def test_claims_are_data_rendered_into_text():
    v = _verdicts(ReferenceResults(SMOKE))["3.6-cases-1-5-everywhere"]
    d = v.as_dict()["measurement"]
    assert [t["name"] for t in d["tests"]] == ["case 1 good fraction", "case 5 good fraction"]
    assert all(t["threshold"] == 1.0 and t["sense"] == ">=" and len(t["per_seed"]) == 1 for t in d["tests"])
    assert d["comparison"] == "every good fraction == 1"
    assert v.status == UNDECIDED and all(t["status"] == UNDECIDED for t in d["tests"])  # one seed each
    for t in d["tests"]:
        assert t["name"] in v.measured and "one seed" in v.measured


@pytest.mark.slow
def test_an_empty_reference_verifies_nothing_and_never_exits_0(tmp_path, cli):
    path = tmp_path / "empty.json"
    path.write_text(json.dumps({"profile": "smoke", "runs": [], "failed": []}))
    for extra in ([], ["--allow-missing"], ["--chapter", "3"], ["chapter3-case1"]):
        result = cli("verify", "--from", path, *extra)
        assert result.exit_code == 3, (extra, result.output)


@pytest.mark.slow
def test_missing_data_in_scope_fails_unless_allowed(tmp_path, cli):
    doc = reference.load(SMOKE)
    doc["runs"] = [r for r in doc["runs"] if r["experiment"] != "chapter3-case5"]
    path = tmp_path / "ref.json"
    path.write_text(json.dumps(doc))
    result = cli("verify", "--from", path, "chapter3-case1", "chapter3-case5", "--format", "json")
    out = json.loads(result.output)
    status = {c["id"]: c["status"] for c in out["claims"]}
    assert status["3.6-cases-1-5-everywhere"] == PARTIAL
    assert result.exit_code in (1, 3)
    allowed = cli("verify", "--from", path, "chapter3-case1", "chapter3-case5", "--allow-missing")
    assert allowed.exit_code in (0, 1) and allowed.exit_code != 3


@pytest.mark.slow
def test_a_broken_check_is_an_error_not_a_result(monkeypatch):
    def broken(results, profile):
        raise IndexError("index 0 is out of bounds")

    c = claims.CLAIMS["3.7-case1-stabilises"]
    monkeypatch.setitem(claims.CLAIMS, c.id, claims.Claim(c.id, c.figure, c.text, c.source, c.experiments, broken))
    v = _verdicts(ReferenceResults(SMOKE))[c.id]
    assert v.status == ERROR and "IndexError" in v.message
    assert Summary.of([v]).exit_code() == 1


@pytest.mark.slow
def test_a_failure_claim_holds_only_with_its_control(monkeypatch):
    fails = claims.CLAIMS["3.8-case2-does-not"]
    assert fails.control == "3.7-case1-stabilises"
    results = ReferenceResults(SMOKE)
    for control_holds, expected in ((True, HOLDS), (False, CONTROL_FAILS)):

        def check(r, p, holds=control_holds):
            return Measurement((exact("x", 1.0 if holds else 0.0, 1.0, ">="),), "x == 1")

        ctl = claims.CLAIMS[fails.control]
        monkeypatch.setitem(
            claims.CLAIMS, ctl.id, claims.Claim(ctl.id, ctl.figure, ctl.text, ctl.source, ctl.experiments, check)
        )
        monkeypatch.setitem(
            claims.CLAIMS,
            fails.id,
            claims.Claim(
                fails.id,
                fails.figure,
                fails.text,
                fails.source,
                fails.experiments,
                lambda r, p: Measurement((exact("y", 0.0, 0.0, "<="),), "y == 0"),
                fails.control,
            ),
        )
        (v,) = evaluate(results, "smoke", [claims.CLAIMS[fails.id]])
        assert v.status == expected


@pytest.mark.parametrize("cid", sorted(c.id for c in claims.CLAIMS.values() if c.control))
def test_every_failure_claims_control_is_a_registered_claim_without_its_own_control(cid):
    control = claims.CLAIMS[claims.CLAIMS[cid].control]
    assert control.control is None


@pytest.mark.slow
def test_a_failed_seed_is_never_silently_dropped(tmp_path):
    """A run that failed (diverged) leaves its claim partial, naming it, whatever the survivors show."""
    doc = reference.load(SMOKE)
    (gone,) = [r for r in doc["runs"] if r["experiment"] == "chapter5-random-delay" and "digests" not in r]
    doc["runs"] = [r for r in doc["runs"] if r is not gone and r["experiment"] != "chapter5-random-delay"]
    doc["failed"].append({**{k: gone[k] for k in ("experiment", "variant", "seed", "machine")}, "error": "diverged"})
    path = tmp_path / "ref.json"
    reference.write(doc, path)
    verdicts = _verdicts(ReferenceResults(path))
    assert verdicts["5.16-random-delay-learns"].status == NO_DATA  # no finished run at all
    doc["runs"].append(gone)  # another seed of it finished: measured, but the failed one is named
    doc["failed"][-1] = {**doc["failed"][-1], "seed": 7}
    reference.write(doc, path)
    v = _verdicts(ReferenceResults(path))["5.16-random-delay-learns"]
    assert v.status == PARTIAL and "chapter5-random-delay/default seed 7" in v.message
