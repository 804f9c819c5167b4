"""The STL engine: parser, semantics (5.2)/(5.3), horizon (5.4), rewards, flags (5.17)-(5.23)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ctlrl import stl
from ctlrl.stl.evaluate import sliding

CH5 = "G[0,900] (F[0,99] (3.75 <= x <= 5 & 3.75 <= y <= 5) & F[0,99] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))"
FIG52 = "G[0,10] (F[0,3] (-2.5 <= x <= 0) & F[0,3] (0 <= x <= 2.5))"


def traj1(*xs):
    return np.array(xs, dtype=float)[:, None]


# -- parser -------------------------------------------------------------------------------------
def test_chapter5_formula_horizon_and_tau():
    phi = stl.parse(CH5)
    assert phi.horizon == 999
    t = stl.task(phi)
    assert (t.tau, t.Te, t.T, t.outer, len(t.subformulae)) == (100, 900, 999, "G", 2)
    phi2 = stl.parse(
        "F[0,450] (G[0,49] (3.5 <= x <= 4.5 & 3.5 <= y <= 4.5) | G[0,49] (3.5 <= x <= 4.5 & 1.5 <= y <= 2.5))"
    )
    assert stl.task(phi2).tau == 50 and stl.task(phi2).outer == "F"


def test_affine_terms_and_chained_ranges():
    p = stl.parse("x - 2*y <= 1", signals=("x", "y"))
    assert p.coef == (1.0, -2.0) and p.const == -1.0 and p.op == "<="
    chain = stl.parse("3.75 <= x <= 5", signals=("x",))
    assert isinstance(chain, stl.And)
    assert chain == stl.parse("x >= 3.75 & x <= 5", signals=("x",))
    assert stl.parse("2 x + (y) > -0.5", signals=("x", "y")) == stl.parse("2*x + y > -0.5", signals=("x", "y"))


@pytest.mark.parametrize(
    "text, column, words",
    [
        ("G[0,5] (x <= ", 14, "expected a number or a signal name"),
        ("x <= 1 &", 9, "expected a number or a signal name"),
        ("G[5,2] (x <= 1)", 6, "reversed interval"),
        ("F[-1,2] (x <= 1)", 4, "negative bound"),
        ("G[0,2.5] (x <= 1)", 5, "non-negative integer"),
        ("speed <= 1", 1, "unknown signal 'speed'"),
        ("x <= 1 )", 8, "expected '&', '|'"),
        ("1 <= 2", 1, "no signal"),
        ("0 <= x >= 1", 8, "chained comparison"),
        ("x <= 1 # y", 8, "unexpected character"),
    ],
)
def test_syntax_errors_name_the_column(text, column, words):
    with pytest.raises(stl.STLSyntaxError) as info:
        stl.parse(text)
    assert info.value.column == column and words in info.value.message
    assert "^" in str(info.value)


# -- semantics ----------------------------------------------------------------------------------
def test_hand_computed_robustness_of_each_operator():
    x = traj1(1.0, 3.0, 2.0, 0.5)
    P = stl.parse("x <= 2.5", ("x",))
    assert P.robustness(x, 0) == 1.5 and P.robustness(x, 1) == -0.5  # y - h(x)
    assert stl.parse("x >= 2.5", ("x",)).robustness(x, 1) == 0.5
    assert stl.parse("!(x <= 2.5)", ("x",)).robustness(x, 0) == -1.5
    assert stl.parse("x <= 2.5 & x >= 0.75", ("x",)).robustness(x, 0) == 0.25  # min(1.5, 0.25)
    assert stl.parse("x <= 0.5 | x >= 0.75", ("x",)).robustness(x, 0) == 0.25  # max(-0.5, 0.25)
    assert stl.parse("G[1,3] (x <= 2.5)", ("x",)).robustness(x, 0) == -0.5  # min(-0.5, 0.5, 2)
    assert stl.parse("F[1,3] (x <= 2.5)", ("x",)).robustness(x, 0) == 2.0  # max
    assert stl.parse("F[0,1] G[0,1] (x >= 1)", ("x",)).robustness(x, 0) == 1.0  # max(min(0,2), min(2,1))
    assert stl.parse("G[0,1] (x >= 1)", ("x",)).satisfied(x, 1) is True


def test_boolean_semantics_at_a_margin_of_exactly_zero():
    x = traj1(2.0)
    assert stl.parse("x <= 2", ("x",)).satisfied(x) is True
    assert stl.parse("!(x <= 2)", ("x",)).satisfied(x) is False
    assert stl.parse("x < 2", ("x",)).satisfied(x) is False
    assert stl.parse("x >= 2", ("x",)).satisfied(x) is True
    assert stl.parse("x > 2", ("x",)).satisfied(x) is False
    assert stl.indicator(0.0) == 1.0 and stl.indicator(-1e-12) == 0.0  # (5.9)


def test_a_short_trajectory_is_an_error_not_a_truncation():
    phi = stl.parse("G[0,5] (x <= 1)", ("x",))
    with pytest.raises(stl.STLError, match="needs t \\+ horizon \\+ 1 = 7"):
        phi.robustness(traj1(*range(6)), t=1)


def test_sliding_window_matches_naive():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(3, 37))
    for w in (1, 2, 5, 36, 37):
        naive = np.stack([x[:, t : t + w].min(-1) for t in range(37 - w + 1)], -1)
        np.testing.assert_array_equal(sliding(x, w, True), naive)
        b = x > 0
        naive_any = np.stack([b[:, t : t + w].any(-1) for t in range(37 - w + 1)], -1)
        np.testing.assert_array_equal(sliding(b, w, False), naive_any)


def test_chapter5_robustness_is_vectorised_over_a_batch():
    phi = stl.parse(CH5)
    rng = np.random.default_rng(1)
    batch = rng.uniform(0, 5, size=(4, 1000, 3))
    rho = phi.robustness(batch)
    assert rho.shape == (4,)
    for i in range(4):
        assert rho[i] == phi.robustness(batch[i])
    # (5.7): the task's robustness is the min over the per-window robustness of the inner formula
    t = stl.task(phi)
    windows = t.inner.robustness_signal(batch[0])
    assert windows.shape == (901,) and stl.task_robustness(windows, "G") == rho[0]


# -- Fig. 5.2 and Fig. 5.7 ---------------------------------------------------------------------
def monitor_with_window(phi, states):
    mon = stl.STLMonitor(phi, batch=1)
    mon.reset(np.array([[states[0]]]))
    for s in states[1:]:
        mon.push(np.array([[s]]))
    return mon


def test_fig_5_2_which_sub_goal_is_still_open():
    phi = stl.parse(FIG52, ("x",))
    assert stl.task(phi).tau == 4
    case1 = monitor_with_window(phi, [-0.5, 0.5, 1.0, 1.5])
    case2 = monitor_with_window(phi, [-1.5, -2.5, -0.5, 1.5])
    # flags (blue = region 1, green = region 2): case 1 saw blue only at the oldest state
    np.testing.assert_allclose(case1.fhat[0], [1 / 4 - 0.5, 0.5])
    np.testing.assert_allclose(case2.fhat[0], [3 / 4 - 0.5, 0.5])
    assert case1.robustness()[0] > 0 and case2.robustness()[0] > 0
    # staying at 1.5: case 1 loses the blue visit (it must go to blue right away), case 2 does not
    for mon in (case1, case2):
        mon.push(np.array([[1.5]]))
    assert case1.robustness()[0] < 0 and case1.fhat[0, 0] == -0.5
    assert case2.robustness()[0] > 0 and case2.fhat[0, 0] == pytest.approx(0.0)


def test_fig_5_7_flags_of_F_2_7_and_F_0_7():
    phi = stl.parse("G[0,10] (F[2,7] (x >= 0) & F[0,7] (x >= 0.2))", ("x",))
    subs = stl.task(phi).subformulae
    window = traj1(0.3, -1, -1, 0.1, -1, -1, -1, -1)[:, 0]
    f1 = stl.flag_values(subs[0], window >= 0)  # latest l in [2, 7] with x >= 0 is 3
    f2 = stl.flag_values(subs[1], window >= 0.2)  # latest l in [0, 7] with x >= 0.2 is 0
    assert f1 == pytest.approx((3 - 2 + 1) / 6) and f2 == pytest.approx(1 / 8)
    np.testing.assert_allclose(stl.transform_flags([f1, f2]), [2 / 6 - 0.5, 1 / 8 - 0.5])
    assert np.isneginf(stl.flag_values(subs[1], window >= 5.0))
    assert stl.transform_flags(-np.inf) == -0.5


def test_g_flag_is_the_trailing_run():
    sub = stl.SubFormula("G", 1, 5, stl.parse("x >= 0", ("x",)))
    sat = np.array([True, False, True, False, True, True])
    assert stl.flag_values(sub, sat) == pytest.approx(2 / 5)
    assert np.isneginf(stl.flag_values(sub, np.array([True] * 5 + [False])))


# -- rewards ------------------------------------------------------------------------------------
def test_stl_rewards():
    assert stl.stl_reward(0.3, "G", 100) == -math.exp(-100)
    assert stl.stl_reward(-0.3, "G", 100) == -1.0
    assert stl.stl_reward(0.3, "F", 2) == math.exp(2)
    assert stl.normalised_stl_reward(0.0, 35) == 1.0 and stl.normalised_stl_reward(-1, 35) == math.exp(-35)
    y = np.array([0.3, -0.2, 1.0])
    assert stl.lse_min(y, 50) == pytest.approx(-0.2, abs=math.log(3) / 50)
    assert stl.lse_max(y, 50) == pytest.approx(1.0, abs=math.log(3) / 50)
    assert stl.lse_min(np.array([1000.0, 1000.0]), 100) == pytest.approx(1000 - math.log(2) / 100)


# -- properties ---------------------------------------------------------------------------------
SIGS = ("x", "y")


def formulas(max_bound=3):
    preds = st.builds(
        lambda a, b, c, op: stl.parse(f"{a}*x + {b}*y {op} {c}", SIGS) if (a or b) else stl.parse(f"x {op} {c}", SIGS),
        st.integers(-2, 2),
        st.integers(-2, 2),
        st.integers(-3, 3),
        st.sampled_from(["<=", "<", ">=", ">"]),
    )
    bounds = st.tuples(st.integers(0, max_bound), st.integers(0, max_bound)).map(sorted)
    return st.recursive(
        preds,
        lambda kids: st.one_of(
            st.builds(stl.Not, kids),
            st.builds(stl.And, kids, kids),
            st.builds(stl.Or, kids, kids),
            st.builds(lambda ab, k, op: stl.Temporal(op, ab[0], ab[1], k), bounds, kids, st.sampled_from("GF")),
        ),
        max_leaves=6,
    )


trajs = st.integers(0, 2**32 - 1).map(lambda s: np.round(np.random.default_rng(s).uniform(-3, 3, (3, 20, 2)) * 4) / 4)


@settings(max_examples=150, deadline=None)
@given(formulas(), trajs)
def test_robustness_sign_agrees_with_satisfaction(phi, batch):
    rho, sat = phi.robustness(batch), phi.satisfied(batch)
    assert np.all(sat[rho > 0]) and not np.any(sat[rho < 0])


@settings(max_examples=100, deadline=None)
@given(formulas(), trajs)
def test_batched_equals_per_trajectory_and_text_round_trips(phi, batch):
    assert stl.parse(str(phi), SIGS) == phi
    rho = phi.robustness(batch)
    for i in range(len(batch)):
        assert rho[i] == phi.robustness(batch[i])
        assert phi.satisfied(batch)[i] == phi.satisfied(batch[i])


sub_bodies = st.sampled_from(["x >= 0", "x <= 0.5 & y >= -1", "!(y > 1)", "x + y < 0.25"])


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.sampled_from("GF"), st.integers(0, 6), sub_bodies), min_size=1, max_size=3),
    st.integers(0, 2**32 - 1),
)
def test_incremental_flags_equal_flags_recomputed_from_the_window(parts, seed):
    """(5.20)-(5.23) against (5.17)-(5.19) after every step, sub-formulae ending below tau - 1 included."""
    te = [6, 4, 5][: len(parts)]
    subs = [f"{op}[{min(ts, e)},{e}] ({body})" for (op, ts, body), e in zip(parts, te)]
    phi = stl.parse("G[0,30] (" + " & ".join(subs) + ")", SIGS)
    t = stl.task(phi)
    rng = np.random.default_rng(seed)
    states = [rng.uniform(-1.5, 1.5, (4, 2))]
    mon = stl.STLMonitor(phi, batch=4)
    mon.reset(states[0])
    hist = [states[0]] * t.tau
    for _ in range(25):
        x = np.round(rng.uniform(-1.5, 1.5, (4, 2)) * 4) / 4
        mon.push(x)
        hist = hist[1:] + [x]
        window = np.stack(hist, axis=1)  # [B, tau, 2]
        for i, s in enumerate(t.subformulae):
            sat = np.stack([s.body.satisfied(window, k) for k in range(t.tau)], -1)
            expect = stl.transform_flags(stl.flag_values(s, sat))
            np.testing.assert_allclose(mon.fhat[:, i], expect, atol=1e-12)
        np.testing.assert_array_equal(mon.robustness(), t.inner.robustness(window))
        np.testing.assert_array_equal(mon.reward(), stl.stl_reward(t.inner.robustness(window), "G", mon.beta))


def test_extra_past_states_of_table_5_1():
    assert stl.task(stl.parse(CH5)).extra_past_states == 0
    fig58 = stl.parse("G[0,10] (G[2,4] (x >= 0) & F[0,7] (x >= 1))", ("x",))
    assert stl.task(fig58).tau == 8 and stl.task(fig58).extra_past_states == 3


def test_axis_box_of_a_region_and_of_what_is_not_one():
    phi = stl.parse("G[0,50] (F[0,9] (3.75 <= x <= 5 & y >= 1.25 & 2*y <= 5) & G[0,3] (x + y <= 1))")
    (a, b) = stl.task(phi).subformulae
    assert stl.axis_box(a.body) == {"x": (3.75, 5.0), "y": (1.25, 2.5)}
    assert stl.axis_box(b.body) is None  # x + y <= 1 is not axis-aligned
    assert stl.axis_box(stl.parse("x <= 2 | y <= 1")) is None
    assert stl.axis_box(stl.parse("x <= 2")) == {"x": (-np.inf, 2.0)}
