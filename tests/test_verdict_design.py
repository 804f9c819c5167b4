"""Issue 43: verdicts that come from the data, not from the design of their checks. One test per defect the
independent recomputation found; each fails on the behaviour before the fix (said in its docstring)."""

import math
import random

import numpy as np
import pytest

from ctlrl import reference
from ctlrl.claims import (
    CLAIMS,
    CONTROL_FAILS,
    PARTIAL,
    Claim,
    Measurement,
    Verdict,
    apply_registry,
    evaluate,
    family,
    registry,
    undeclared_seeds,
)
from ctlrl.claims.chapter3 import _grows_then_learns
from ctlrl.claims.rule import FAILS, HOLDS, UNDECIDED, exact, mean, share, wilson
from ctlrl.reference import ReferenceResults
from ctlrl.results import MissingRuns, RunResult

QUICK, PAPER = reference.reference_path("quick"), reference.reference_path("paper")


class _Runs:
    """A results view of hand-made runs (the claims' checks read only these)."""

    def __init__(self, runs, catalog):
        self._runs, self.catalog, self.source = runs, catalog, "hand-made runs"

    def runs(self, experiment, profile):
        return [r for r in self._runs if r.experiment == experiment]


def _run(experiment, variant, seed, curves):
    steps = range(10_000, 10_000 * (1 + len(next(iter(curves.values())))), 10_000)
    return RunResult(
        experiment,
        variant,
        "quick",
        seed,
        f"{variant}{seed}",
        {},
        {m: list(zip(steps, v, strict=True)) for m, v in curves.items()},
        {},
        {},
    )


def test_a_run_that_never_learns_does_not_enter_the_correlation():
    """6.11: a run whose only nonzero success is its first evaluation gave r = 1.000 by construction and
    was averaged in (before: three runs counted, the mean pulled up by the artifact)."""
    from ctlrl.spec import load

    learned = dict(stl_return=[-60, -40, -30, -20, -10, -5], success_rate=[0.0, 0.2, 0.5, 0.6, 0.9, 1.0])
    noisy = dict(stl_return=[-60, -50, -30, -40, -20, -25], success_rate=[0.0, 0.1, 0.6, 0.3, 0.4, 0.8])
    never = dict(stl_return=[-30, -70, -70, -70, -70, -70], success_rate=[0.18, 0.0, 0.0, 0.0, 0.0, 0.0])
    runs = [
        _run("chapter6-phi2", "case2", 0, learned),
        _run("chapter6-phi2", "case2", 1, noisy),
        _run("chapter6-phi2", "case1", 5, never),
    ]
    assert np.corrcoef(never["stl_return"], never["success_rate"])[0, 1] == pytest.approx(1.0)
    m = CLAIMS["6.11-success-follows"].check(_Runs(runs, load()), "quick")
    (test,) = m.tests
    assert set(test.seeds) == {"case2 0", "case2 1"}  # the never-learning run is not counted
    assert next(iter(m.values.values())) == 1


def test_no_spread_is_read_by_the_sign_and_more_agreeing_seeds_never_make_it_harder():
    """Before: 2-3 identical seeds held on a zero-width t interval while 10 perfect seeds of a share did not,
    and one seed off the common value made the interval wide (a test got harder to hold with seeds)."""
    assert mean("x", {0: 1.0, 1: 1.0}, 1.0, ">=").status == UNDECIDED
    assert mean("x", {0: 1.0, 1: 1.0, 2: 1.0}, 1.0, ">=").status == UNDECIDED
    for n in range(4, 25):
        assert mean("x", dict.fromkeys(range(n), 1.0), 1.0, ">=").status == HOLDS
        assert mean("x", dict.fromkeys(range(n), 0.5), 1.0, ">=").status == FAILS
    assert mean("x", {0: 1.0, 1: 1.0, 2: 1.0, 3: 1.0}, 1.0, ">=").seeds_to_decide is None  # decided
    assert mean("x", {0: 1.0, 1: 1.0, 2: 1.0}, 1.0, ">=").seeds_to_decide == 4


def test_would_decide_means_an_80_percent_chance_and_says_which_way_it_leans():
    """Before: the n at which the interval would just clear the threshold at the measured mean, a chance of
    about one half of deciding, and no word on the direction. Simulated at the measured mean and spread,
    the printed n decides at least about 80% of the time."""
    rng = np.random.default_rng(0)
    for mu, sd, thr, sense in ((0.7, 0.2, 0.5, ">="), (-5.1, 0.3, -4.9, ">="), (3.0, 4.0, 0.0, ">")):
        values = {i: v for i, v in enumerate(mu + sd * np.array([-1.0, 0.0, 1.0]))}
        t = mean("x", values, thr, sense)
        n = t.seeds_to_decide
        assert t.status == UNDECIDED and n is not None
        assert t.leaning == (HOLDS if (mu >= thr if sense == ">=" else mu > thr) else FAILS)
        decided = sum(
            mean("x", dict(enumerate(rng.normal(mu, sd, n))), thr, sense).status != UNDECIDED for _ in range(600)
        )
        assert decided / 600 >= 0.72, (mu, sd, n, decided)
    assert "leans" in t.describe()


def test_a_p_value_below_005_exactly_when_a_test_is_decided():
    rnd = random.Random(3)
    for _ in range(300):
        n = rnd.randint(2, 8)
        values = {i: rnd.gauss(rnd.uniform(-2, 2), rnd.uniform(0.1, 2)) for i in range(n)}
        t = mean("x", values, 0.0, rnd.choice([">=", "<"]))
        assert (t.p_value < 0.05) == (t.status != UNDECIDED), (values, t.p_value, t.status)
    for k in range(11):
        s = share("x", {i: i < k for i in range(10)}, 0.8)
        assert (s.p_value < 0.05) == (s.status != UNDECIDED), k


@pytest.mark.slow
def test_every_claim_can_reach_both_verdicts_with_the_seeds_its_profile_gives():
    """Decidable by design: with the registered seed count (or, where a test is not registered, the seeds it
    reads), every seed passing by a margin must give `holds` and every seed failing `does not hold`. Before:
    a share of 3 seeds against 2/3 (Wilson [0.44, 1] at 3 of 3) and of 10 against 0.8 ([0.72, 1]) could
    never hold. Smoke runs one seed: it checks that the code runs, not the claims."""
    registered = registry.load()
    for source, profile in ((QUICK, "quick"), (PAPER, "paper")):
        results = ReferenceResults(source)
        for v in evaluate(results, profile):
            if v.measurement is None:
                continue
            for t in v.measurement.tests:
                entry = registered.get(profile, {}).get(v.claim.id, {}).get(t.name)
                n = entry["n"] if entry else min(len(t.values), len(t.baseline) or len(t.values))
                assert t.reachable(n) == (HOLDS, FAILS), (profile, v.claim.id, t.name, n, t.reachable(n))


def test_a_share_needs_the_seeds_wilson_can_clear():
    assert share("x", dict.fromkeys(range(10), True), 0.8).design_min == 16
    assert share("x", dict.fromkeys(range(3), True), 2 / 3).design_min == 8
    lo, _ = wilson(16, 16)
    assert lo > 0.8


def test_a_registered_test_reads_exactly_its_seeds_and_waits_for_them():
    t = mean("r", {0: 0.9, 1: 0.8, 2: 0.95, 3: 0.1, 4: 0.2}, 0.5, ">=")
    m = Measurement((t,), "r >= 0.5")
    cut = apply_registry(m, {"r": {"n": 3}}).tests[0]
    assert cut.values == (0.9, 0.8, 0.95) and cut.seeds == (0, 1, 2)  # the first n, never the later ones
    waiting = apply_registry(m, {"r": {"n": 8}}).tests[0]
    assert waiting.status == UNDECIDED and "5 of the 8 registered seeds" in waiting.undecidable
    assert "registered: 8 seeds" in waiting.describe(8)


def test_a_confirmation_reads_only_the_seeds_from_its_first_seed_on():
    """A test declared after its pilot was seen (registry ``first_seed``) reads n seeds per side from that seed
    on, never the pilot's; the plan asks for exactly those seeds."""
    from ctlrl.claims.rule import difference
    from ctlrl.plan import registered_seeds

    t = difference("d", {s: float(s) for s in range(8)}, {s: 0.5 * s for s in range(6)}, 0.0, ">")
    m = Measurement((t,), "d > 0")
    cut = apply_registry(m, {"d": {"n": 3, "first_seed": 3}}).tests[0]
    assert cut.seeds == (3, 4, 5) and cut.baseline_seeds == (3, 4, 5) and cut.values == (3.0, 4.0, 5.0)
    waiting = apply_registry(m, {"d": {"n": 5, "first_seed": 3}}).tests[0]  # the baseline has seeds 3-5 only
    assert waiting.status == UNDECIDED and waiting.undecidable == "3 of the 5 registered seeds stored (seeds 3-7)"
    assert apply_registry(m, {"d": {"n": 3}}).tests[0].seeds == (0, 1, 2)  # without first_seed: as before
    assert registered_seeds([{"n": 5, "first_seed": 3}, {"n": 3}]) == {0, 1, 2, 3, 4, 5, 6, 7}


def test_registering_again_keeps_every_entry_as_it_was():
    class V:
        def __init__(self, cid, test):
            self.claim, self.measurement = type("C", (), {"id": cid})(), Measurement((test,), "")

    first = registry.propose([V("a", mean("x", {0: 1.0, 1: 3.0, 2: 2.0}, 1.9))], "quick", "pilot", {})
    assert first["quick"]["a"]["x"]["n"] > 3
    moved = V("a", mean("x", {0: 10.0, 1: 30.0, 2: 20.0}, 1.9))  # new data cannot move a registered n
    assert registry.propose([moved], "quick", "later", first) == first


def test_the_committed_registry_fixes_chapter4_shares_and_chapter3_stage1_seeds():
    quick = registry.load()["quick"]
    assert quick["4.8-response-settles"]["share of seeds settled"]["n"] == 8
    assert quick["3.7-case1-stabilises"]["||x|| at the end"]["n"] == 4  # 4 stage-1 seeds (experiments.yaml)


def test_seeds_declared_but_not_stored_make_a_claim_partial():
    """Before: paper 6.7 held on 3 and 2 seeds against the 10 its profile declares, and 6.6 dropped the
    unpaired Case 1 seed 2 without a word."""
    results = ReferenceResults(PAPER)
    short = undeclared_seeds(results, ("chapter6-phi1",), "paper")
    assert any(s.startswith("chapter6-phi1/case2: 2 of its 10") for s in short), short
    verdicts = {v.claim.id: v for v in evaluate(results, "paper", [CLAIMS["6.7-case1-kappa-larger"]])}
    assert verdicts["6.7-case1-kappa-larger"].status == PARTIAL
    m = CLAIMS["6.6-case2-sooner"].check(results, "paper")
    assert m.missing == ("the other case of seed 2",)


@pytest.mark.slow
def test_a_control_without_data_leaves_a_failure_claim_undecided(monkeypatch):
    """Before: a holding failure claim whose control had no data read `control fails` (exit 1)."""

    def no_data(results, profile):
        raise MissingRuns(["chapter3-lqr"], profile, "nowhere")

    def holds(results, profile):
        return Measurement((exact("x", 1.0, 0.0, ">"),), "x > 0")

    control = Claim("t-control", "lqr", "control", "test", ("chapter3-lqr",), no_data)
    fails = Claim("t-fails", "lqr", "fails", "test", ("chapter3-lqr",), holds, control="t-control")
    monkeypatch.setitem(CLAIMS, "t-control", control)
    (v,) = evaluate(ReferenceResults(QUICK), "quick", [fails])
    assert v.status == UNDECIDED and "no data" in v.message
    broken = Claim("t-control", "lqr", "control", "test", ("chapter3-lqr",), lambda r, p: 1 / 0)
    monkeypatch.setitem(CLAIMS, "t-control", broken)
    (v,) = evaluate(ReferenceResults(QUICK), "quick", [fails])
    assert v.status == UNDECIDED and v.status != CONTROL_FAILS


def test_fig_3_10_needs_the_norm_to_leave_0_05_after_k_200_and_come_back():
    """Before: the check read only ||x_1000|| < 0.05, and passed runs that never left 0.05 after k = 200
    (max 0.041 over 10 seeds of the project's runs): adaptation was never seen."""
    k = np.arange(1001)
    quiet = np.where(k < 150, 1.0, 0.04)
    adapts = np.where(k < 150, 1.0, np.where((k > 250) & (k < 400), 0.3, 0.01))
    stays_out = np.where(k < 150, 1.0, 0.3)
    assert not _grows_then_learns(k, quiet)
    assert _grows_then_learns(k, adapts)
    assert not _grows_then_learns(k, stays_out)


def test_the_family_keeps_what_benjamini_hochberg_keeps():
    def verdict(cid, p_target):
        # a mean of three seeds whose t p-value is p_target: pick the spread from the t quantile
        from ctlrl.claims.rule import t_quantile

        tq = t_quantile(1 - p_target / 2, 2)
        values = {0: 1.0 - 1 / tq * math.sqrt(3), 1: 1.0, 2: 1.0 + 1 / tq * math.sqrt(3)}
        m = Measurement((mean("x", {s: v + 1.0 / 1 for s, v in values.items()}, 1.0, ">"),), "")
        c = Claim(cid, "f", "t", "s", (), lambda r, p: m)
        return Verdict(c, m.status, m)

    vs = [verdict("a", 0.001), verdict("b", 0.03), verdict("c", 0.045)]
    assert [v.status for v in vs] == [HOLDS, HOLDS, HOLDS]
    assert family(vs) == {"a": HOLDS, "b": HOLDS, "c": HOLDS}  # rank 3: 0.045 <= 3/3 x 0.05
    undecided = [verdict(f"u{i}", 0.5) for i in range(3)]  # measured, p >= 0.05: in the family too
    assert all(v.status == UNDECIDED for v in undecided)
    fam = family(vs + undecided)  # m = 6: a (0.001 <= 1/6 x 0.05) survives, b (0.03 > 2/6 x 0.05) and c do not
    assert fam["a"] == HOLDS and fam["b"] == UNDECIDED and fam["c"] == UNDECIDED


@pytest.mark.slow
def test_plan_prints_a_schedule_within_its_budget_and_as_json(tmp_path, monkeypatch):
    """`ctlrl plan --profile quick --budget 20`: tasks within the budget, each with its command, cost and the
    registered claims it helps decide; --json the same as data."""
    import json as js
    from pathlib import Path

    from typer.testing import CliRunner

    from ctlrl.cli import app

    monkeypatch.chdir(Path(__file__).resolve().parent.parent)
    db = tmp_path / "none.db"  # no database: rates come from the bench
    result = CliRunner().invoke(app, ["--db", str(db), "plan", "--profile", "quick", "--budget", "20", "--json"])
    assert result.exit_code == 0, result.output
    tasks = js.loads(result.output)
    assert tasks and sum(t["core_hours"] for t in tasks) <= 20
    assert all(t["command"].startswith("ctlrl run ") and t["claims"] for t in tasks)
    assert any(t["experiment"] == "chapter4-pendulum-extended" for t in tasks)  # 4.8 registered at 8 seeds
    text = CliRunner().invoke(app, ["--db", str(db), "plan", "--profile", "quick", "--budget", "20"])
    assert text.exit_code == 0 and "core-hours" in text.output and not db.exists()


@pytest.mark.slow
def test_careless_scope_and_seed_input_exits_2(tmp_path, monkeypatch):
    """Issue 47's probes: `verify --chapter 9` exited 3 (missing data) and `run --seeds 3-1` exited 0
    having run nothing; both are bad input."""
    from pathlib import Path

    from typer.testing import CliRunner

    from ctlrl.cli import app

    monkeypatch.chdir(Path(__file__).resolve().parent.parent)
    r = CliRunner().invoke(app, ["verify", "--chapter", "9", "--from", "results/reference/quick"])
    assert r.exit_code == 2 and "--chapter 9" in r.output
    db = tmp_path / "x.db"
    r = CliRunner().invoke(app, ["--db", str(db), "run", "chapter3-lqr", "--profile", "smoke", "--seeds", "3-1"])
    assert r.exit_code == 2 and "3-1" in r.output and not db.exists()


def test_a_sample_that_splits_into_learned_and_not_is_read_by_the_typical_seed():
    """6.10's Case 2 at quick ended at 29.2, 34.3 and 0.0: a t interval over such a sample (t = 4.30 at n = 3)
    reads its spread, not its seeds. The claim is now the share of seeds ending near 35, against one half
    (before: a mean, whose interval straddled the line whatever the learned seeds did)."""
    from ctlrl.spec import load

    def case2(seed, final):
        flat = [0.5] * 10
        curves = {"stl_return": [-50.0] * 5 + [final] * 5, "success_rate": flat}
        return _run("chapter6-phi2", "case2", seed, curves | {"return_satisfying": flat, "violation_share": flat})

    runs = [case2(0, 29.2), case2(1, 34.3), case2(2, 0.0)]
    (test,) = CLAIMS["6.10-case2-near"].check(_Runs(runs, load()), "quick").tests
    assert test.kind == "share" and test.values == (0.0, 1.0, 0.0) and test.threshold == 0.5
    learned = [case2(s, 33.0 + s % 3) for s in range(6)]
    assert CLAIMS["6.10-case2-near"].check(_Runs(learned, load()), "quick").tests[0].status == HOLDS


def test_the_plan_rates_a_peer_by_the_sb3_rows_of_the_bench_one_process_per_seed(tmp_path):
    """The agents bench measures SB3 beside each learner: a peer task costs seeds x steps at that rate, not
    at a batched one; the project's learner is read at the bench's largest mini-batch, interpolated in k."""
    import json as js

    from ctlrl import plan as pl

    rows = [
        {
            "name": f"agents/ddpg/k{k}/b{b}",
            "value": v,
            "unit": "seed-steps/s",
            "baseline": sb,
            "baseline_name": "SB3 DDPG",
        }
        for k, b, v, sb in (
            (1, 64, 300.0, 200.0),
            (10, 64, 700.0, 200.0),
            (1, 256, 160.0, 140.0),
            (10, 256, 240.0, 140.0),
        )
    ]
    (tmp_path / "2026-01-01-x-agents.jsonl").write_text("\n".join(js.dumps(r) for r in rows))
    rates = pl.bench_rates(tmp_path)
    assert pl._bench_rate(rates, "sb3-ddpg", 3) == pl._bench_rate(rates, "sb3-ddpg", 1) == 140.0
    assert pl._bench_rate(rates, "ddpg", 1) == 160.0 and pl._bench_rate(rates, "ddpg", 10) == 240.0
    assert 160.0 < pl._bench_rate(rates, "ddpg", 3) < 240.0
    assert pl._bench_rate(rates, "naf", 3) is None


@pytest.mark.slow
def test_a_registered_claim_without_data_is_planned_at_its_registered_count(monkeypatch):
    """4.8-response-settles/sb3 is registered at 8 seeds before any peer run: the plan schedules 8 seeds of
    its one-variant experiment, not only the 3 the profile declares."""
    from pathlib import Path

    from ctlrl import plan as pl
    from ctlrl.reference import ReferenceResults

    class WithoutThePeer(ReferenceResults):  # the reference as it was before any peer run was exported
        def runs(self, experiment, profile):
            return [] if experiment == "chapter4-pendulum-extended-sb3" else super().runs(experiment, profile)

    monkeypatch.chdir(Path(__file__).resolve().parent.parent)
    results = WithoutThePeer("results/reference/quick")
    tasks = {(t.experiment, t.variant): t for t in pl.plan(results.catalog, results, "quick")}
    peer = tasks[("chapter4-pendulum-extended-sb3", "default")]
    assert peer.seeds == list(range(8)) and "4.8-response-settles/sb3" in peer.claims
    assert peer.rate_from == "bench sb3-ddpg k=8" and peer.core_hours > 0
    # each claim is charged its own seeds of the task: 3 of the 8 for a claim registered at 3 (SB3 runs one
    # process per seed, so 3/8 of the task's hours), the 8 for the share registered at 8
    need = pl.budgets(list(tasks.values()))
    assert need["4.8-response-settles/sb3"] == pytest.approx(peer.core_hours)
    assert peer.claim_hours["4.12-tau10-learns/sb3"] == pytest.approx(peer.core_hours * 3 / 8)
    assert need["4.12-tau10-learns/sb3"] < need["4.8-response-settles/sb3"]


@pytest.mark.slow
def test_a_declared_run_helps_only_the_claims_that_read_its_variant(monkeypatch):
    """4.13-s2-learns/s2-trig reads the s2-trig variant of the readings experiment alone: the runs its sibling
    s2-s-actions lacks do not help decide it (the plan charged them to every open claim naming the
    experiment, and the report priced s2-trig, whose 3 registered seeds are stored, at their 1.7 core-hours).
    Its row now says its registered seeds are all in and how many would decide it."""
    from pathlib import Path

    from ctlrl import plan as pl
    from ctlrl import report
    from ctlrl.reference import ReferenceResults

    readings = "chapter4-pendulum-output-readings"

    class WithoutSActions(ReferenceResults):  # s2-s-actions and the output peer not yet run, s2-trig stored
        def runs(self, experiment, profile):
            runs = [] if experiment == "chapter4-pendulum-output-sb3" else super().runs(experiment, profile)
            return [r for r in runs if r.variant != "s2-s-actions"] if experiment == readings else runs

    monkeypatch.chdir(Path(__file__).resolve().parent.parent)
    results = WithoutSActions("results/reference/quick")
    tasks = {(t.experiment, t.variant): t for t in pl.plan(results.catalog, results, "quick")}
    assert tasks[(readings, "s2-s-actions")].claims == ["4.13-s2-learns/s2-s-actions"]  # by name: no data yet
    verdicts = [v for v in evaluate(results, "quick") if v.claim.id.startswith("4.13-s2-learns/s2-")]
    trig = next(v for v in verdicts if v.claim.id == "4.13-s2-learns/s2-trig")
    assert trig.status == UNDECIDED and trig.measurement is not None
    need = pl.budgets(list(tasks.values()))
    assert "4.13-s2-learns/s2-trig" not in need and "4.13-s2-learns/s2-s-actions" in need
    peer = tasks[("chapter4-pendulum-output-sb3", "s2")]  # seeds 0-7; the confirmation reads 3-7 alone
    assert peer.seeds == list(range(8))
    assert peer.claim_hours["4.14-peer-balance"] == pytest.approx(peer.core_hours * 5 / 8)
    table = report.decide_section(need, "quick", verdicts)
    rows = {line.split(" | ")[0][2:]: line for line in table if line[:3] == "| 4"}
    assert " | all stored | " in rows["4.13-s2-learns/s2-trig"] and rows["4.13-s2-learns/s2-trig"].endswith(" seeds |")
    assert " | all stored | " not in rows["4.13-s2-learns/s2-s-actions"]
