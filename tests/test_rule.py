"""The verdict rule (claims/rule.py): intervals with known values, the three readings, one seed undecided,
the seeds that would decide, and claims that no longer reward less data."""

import math
from pathlib import Path

import numpy as np
import pytest

from ctlrl.claims import CLAIMS, evaluate
from ctlrl.claims import rule as r
from ctlrl.reference import ReferenceResults

QUICK = Path(__file__).resolve().parents[1] / "results" / "reference" / "quick"


@pytest.mark.parametrize(
    ("df", "q"), [(1, 12.706204736), (2, 4.302652730), (9, 2.262157163), (29, 2.045229642), (1e6, 1.959966)]
)
def test_student_t_quantiles_match_the_tables(df, q):
    assert r.t_quantile(0.975, df) == pytest.approx(q, rel=1e-6)


def test_wilson_interval_matches_the_formula_and_stays_in_0_1():
    lo, hi = r.wilson(10, 10)
    assert lo == pytest.approx(0.7225, abs=1e-4) and hi == 1.0
    lo, hi = r.wilson(0, 3)
    assert lo == 0.0 and hi == pytest.approx(0.5615, abs=1e-4)


def test_a_mean_reads_holds_fails_or_undecided_by_where_its_interval_lies():
    assert r.mean("m", {0: 1.0, 1: 1.1, 2: 0.9}, 0.5).status == r.HOLDS
    assert r.mean("m", {0: 0.1, 1: 0.2, 2: 0.0}, 0.5).status == r.FAILS
    wide = r.mean("m", {0: 0.1, 1: 0.9, 2: 0.6}, 0.5)
    lo, hi = wide.interval
    assert lo < 0.5 < hi and wide.status == r.UNDECIDED
    # the t interval by hand: mean 0.5333, sd 0.4041, t(2) 4.3027
    assert hi - lo == pytest.approx(2 * 4.302653 * np.std([0.1, 0.9, 0.6], ddof=1) / math.sqrt(3), rel=1e-6)


def test_one_seed_on_a_side_is_undecided_whatever_the_number():
    assert r.mean("m", {0: 100.0}, 0.5).status == r.UNDECIDED
    assert r.difference("d", {0: 100.0, 1: 101.0}, {0: 0.0}, 0.0, ">").status == r.UNDECIDED
    assert r.exact("lqr", 100.0, 0.5).status == r.HOLDS  # no seed moves an exact number


@pytest.mark.slow
def test_a_bounded_mean_or_difference_cuts_its_interval_to_the_range_and_never_moves_a_verdict():
    """6.11 at quick read a correlation as 0.97 [0.88, 1.06]: a mean (or difference) of a quantity with a range
    reports its interval cut to it, and because the threshold lies inside the range the verdict and the seeds
    to decide are those of the uncut interval, whatever the values (random draws of 2-6 seeds near the ends)."""
    cut = r.mean("r", {0: 1.0, 1: 1.0, 2: 0.88, 3: 0.98}, 0.7, bounds=r.SIGNED_RANGE)
    assert r.mean("r", {0: 1.0, 1: 1.0, 2: 0.88, 3: 0.98}, 0.7).interval[1] > 1.0 and cut.interval[1] == 1.0
    assert cut.status == r.HOLDS and cut.as_dict()["bounds"] == [-1.0, 1.0]
    rng = np.random.default_rng(0)

    def draw():  # 2-6 seeds of a share, spread from none to wide, often against an end of [0, 1]
        n = int(rng.integers(2, 7))
        return dict(enumerate(np.clip(rng.normal(rng.uniform(0, 1), rng.uniform(0, 0.6), n), 0, 1).tolist()))

    for _ in range(300):
        t, sense = float(rng.uniform(-0.9, 0.9)), str(rng.choice(r.SENSES))
        a, b = draw(), draw()
        for kind, args in (("mean", (a, abs(t))), ("difference", (a, b, t))):
            make = r.mean if kind == "mean" else r.difference
            bound = r.SHARE_RANGE if kind == "mean" else r.SIGNED_RANGE
            free, bounded = make("x", *args, sense), make("x", *args, sense, bounds=bound)
            if bounded.interval is not None:
                assert bound[0] <= bounded.interval[0] <= bounded.interval[1] <= bound[1]
            assert (bounded.status, bounded.seeds_to_decide) == (free.status, free.seeds_to_decide)
    for bad in ((0.0, 1.0), (0.7, 1.0)):  # the threshold on or outside the range: refused
        with pytest.raises(ValueError, match="bounds"):
            r.mean("r", {0: 0.5, 1: 0.6}, 1.0 if bad == (0.0, 1.0) else 0.6, bounds=bad)
    with pytest.raises(ValueError, match="bounds"):
        r.Test("s", "share", (1.0, 0.0), 0.5, ">=", bounds=r.SHARE_RANGE)


def test_welch_interval_of_a_difference():
    a, b = {0: 1.0, 1: 1.2, 2: 1.1}, {0: 0.0, 1: 0.5, 2: 0.3, 3: 0.1}
    t = r.difference("d", a, b, 0.0, ">")
    va, vb = np.var([*a.values()], ddof=1) / 3, np.var([*b.values()], ddof=1) / 4
    df = (va + vb) ** 2 / (va**2 / 2 + vb**2 / 3)
    half = r.t_quantile(0.975, df) * math.sqrt(va + vb)
    assert t.interval == pytest.approx((t.estimate - half, t.estimate + half))
    assert t.estimate == pytest.approx(1.1 - 0.225) and t.status == r.HOLDS


def test_the_seeds_to_decide_are_the_first_n_with_an_80_percent_chance_of_deciding():
    """(Issue 43: was the first n whose interval at the measured mean clears the threshold, a chance of
    about one half.)"""
    t = r.mean("m", {0: -4.56, 1: -5.40, 2: -4.10}, -3.52)  # 4.7's extended state at quick
    n = t.seeds_to_decide
    assert t.status == r.UNDECIDED and n is not None and t.leaning == r.FAILS
    assert t.decide_chance(n) >= r.POWER > t.decide_chance(n - 1)
    assert t._read(t._interval(n)) == r.FAILS  # at the measured mean it decides, the way it leans
    assert r.mean("m", {0: 0.5, 1: 0.4, 2: 0.6}, 0.5).seeds_to_decide is None  # the mean on the threshold


@pytest.mark.expensive
def test_the_seeds_to_decide_equal_a_scan_of_every_n_and_the_quantile_the_full_bisection():
    """seeds_to_decide bisects over n (the chance of deciding grows with n for a mean or difference) and
    t_quantile stops halving once its ends stop moving: the same numbers as scanning n = 2, 3, ... and as
    all 200 halvings."""
    rng = np.random.default_rng(7)
    for _ in range(60):
        kind = rng.choice(["mean", "difference", "share"])
        a = dict(enumerate(rng.normal(0, 1, rng.integers(2, 5))))
        b = dict(enumerate(rng.normal(rng.normal(0, 0.5), 1, rng.integers(2, 5))))
        if kind == "mean":
            t = r.mean("m", a, float(rng.normal(0, 0.4)))
        elif kind == "difference":
            t = r.difference("d", a, b, float(rng.normal(0, 0.4)), ">")
        else:
            t = r.share("s", {k: float(v > 0) for k, v in a.items()}, float(rng.uniform(0.2, 0.8)))
        if t.status != r.UNDECIDED:
            continue
        n = t.seeds_to_decide
        if kind == "share":  # the binomial's chance is a saw-tooth in n: the bisection's n has the chance
            assert n is None or t.decide_chance(n) >= r.POWER, t
            continue
        scan = next((n for n in range(max(2, len(t.values)), r.MAX_SEEDS + 1) if t.decide_chance(n) >= r.POWER), None)
        assert n == scan, t
    for p, df in [(0.975, 1.0), (0.975, 2.7), (0.9, 30.0), (0.5, 3.0), (0.025, 4.5)]:
        lo, hi = -1e3, 1e3
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if r.t_cdf(mid, df) < p else (lo, mid)
        assert r.t_quantile(p, df) == 0.5 * (lo + hi)


def test_a_claim_of_several_tests_combines_them():
    assert r.combine([r.HOLDS, r.HOLDS]) == r.HOLDS
    assert r.combine([r.HOLDS, r.UNDECIDED]) == r.UNDECIDED
    assert r.combine([r.UNDECIDED, r.FAILS]) == r.FAILS


def test_a_flatness_claim_no_longer_fails_more_easily_with_more_seeds():
    """5.13-tau-flat was a maximum over every seed, which rises with their number; it is now the mean of
    the per-seed peaks, whose interval narrows instead."""
    rng = np.random.default_rng(0)
    peaks = rng.uniform(0.1, 0.3, 40)  # every seed's peak well under 0.4
    few = r.mean("peak", dict(enumerate(peaks[:3])), 0.4, "<=")
    many = r.mean("peak", dict(enumerate(peaks)), 0.4, "<=")
    assert many.status == r.HOLDS and few.interval[1] >= many.interval[1]


@pytest.mark.slow
def test_verify_json_carries_per_seed_values_and_an_interval_for_every_measured_claim(cli):
    import json

    out = json.loads(cli("verify", "--from", QUICK, "--format", "json").output)
    measured = [c for c in out["claims"] if c["measurement"]]
    assert len(measured) >= 90
    for c in measured:
        for t in c["measurement"]["tests"]:
            assert t["per_seed"], c["id"]
            if (
                t["kind"] != "exact"
                and len(t["per_seed"]) >= 2
                and t.get("baseline_per_seed", [0, 0])
                and (len(t.get("baseline_per_seed", [0, 0])) >= 2)
            ):
                assert t["interval"] is not None and t["interval"][0] <= t["estimate"] <= t["interval"][1], c["id"]
    # no verdict rests on one seed a side: every test of a holding or failing claim has two or more
    for c in measured:
        if c["status"] in ("holds", "does not hold"):
            for t in c["measurement"]["tests"]:
                if t["kind"] != "exact" and t["status"] != "undecided":
                    assert len(t["per_seed"]) >= 2 and len(t.get("baseline_per_seed", [0, 0])) >= 2, c["id"]


@pytest.mark.slow
def test_6_5_is_read_from_its_runs_and_the_kappa_bound_is_shown_beside():
    """Issue 43: a budget no longer replaces what 6.5 measures (before: 'out of budget' at quick whatever the
    runs did); the bound is context: quick's 3e5 steps - 1e4 allow kappa <= e^(1e-5 * 290000) = 18."""
    results = ReferenceResults(QUICK)
    (v,) = evaluate(results, "quick", [CLAIMS["6.5-case1-trades-reward"]])
    assert v.status in ("holds", "does not hold", "undecided", "partial")
    assert v.status == v.measurement.status or v.status == "partial"
    (bound,) = [val for k, val in v.measurement.values.items() if k.startswith("largest kappa 290000")]
    assert round(bound) == 18


def test_a_figure_band_is_the_interval_the_verdicts_read():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ctlrl.figures.curves import shaded
    from ctlrl.results import RunResult

    def run(seed, values):
        curve = [(1000 * (k + 1), float(v)) for k, v in enumerate(values)]
        return RunResult("x", "v", "quick", seed, f"r{seed}", {}, {"m": curve}, {}, {})

    runs = [run(0, [1.0, 2.0]), run(1, [2.0, 2.5]), run(2, [4.0, 3.0])]
    fig, ax = plt.subplots()
    line = shaded(ax, runs, "m", "three")
    band = ax.collections[0].get_paths()[0].vertices[:, 1]
    expected = r.mean("step 1000", {0: 1.0, 1: 2.0, 2: 4.0}, 0.0).interval
    assert min(band) == pytest.approx(expected[0]) and max(band) == pytest.approx(
        max(expected[1], r.mean("s", {0: 2.0, 1: 2.5, 2: 3.0}, 0.0).interval[1])
    )
    assert "3 seeds, 95% t-interval of the mean" in line.get_label()
    fig2, ax2 = plt.subplots()
    one = shaded(ax2, runs[:1], "m", "one")
    assert not ax2.collections and "1 seed, no interval" in one.get_label()  # no band from one seed
    fig3, ax3 = plt.subplots()
    two = shaded(ax3, runs[:2], "m", "two")
    band = ax3.collections[0].get_paths()[0].vertices[:, 1]
    assert min(band) == pytest.approx(r.mean("s", {0: 1.0, 1: 2.0}, 0.0).interval[0])  # the full interval, t = 12.7
    assert len(ax3.lines) == 3 and "2 seeds" in two.get_label() and "seeds thin" in two.get_label()
    low, high = ax3.get_ylim()
    assert low > min(band) and 0.9 < low and high < 2.7  # the axes follow the seeds' curves, not the band
    for f in (fig, fig2, fig3):
        plt.close(f)


@pytest.mark.slow
def test_the_quantiles_agree_with_scipy_at_real_degrees_of_freedom():
    stats = pytest.importorskip("scipy.stats")
    for df in (1.3, 2.0, 2.7, 4.5, 17.0, 250.0):
        assert r.t_quantile(0.975, df) == pytest.approx(stats.t.ppf(0.975, df), rel=1e-9)
        assert r.t_cdf(1.7, df) == pytest.approx(stats.t.cdf(1.7, df), rel=1e-9)
