"""Plants, RK4, delays, extended states, rewards, Appendix A and the Gymnasium API."""

import math
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import ctlrl  # noqa: F401  (registers the environments)
from ctlrl import stl
from ctlrl.envs import NCSEnv, STLRobotEnv, XiPendulumEnv, rewards
from ctlrl.systems import continuous
from ctlrl.systems import linear_reconstruction as lr
from ctlrl.systems.action_queue import ActionQueue
from ctlrl.systems.delays import ActionDelay, Chapter4Delays, repair_order, sample_random_ca


def run_period(plant, x, u0, arrivals, actions, periods=1):
    """Integrate `periods` sampling periods with the kernel; arrivals/actions for one environment."""
    x = np.array([x], float)
    u = np.array([u0], float)
    q = ActionQueue(1, plant.n_u)
    for t, a in zip(arrivals, actions):
        q.push(np.array([t]), np.array([a], float))
    for k in range(periods):
        plant.period(x, u, np.array([k * 64]), 64, continuous.DELTA, plant.params, q.time, q.action, q.head, q.count)
    return x[0], u[0]


@pytest.mark.parametrize(
    "plant, x0, u",
    [
        (continuous.pendulum(), [2.0, -1.0], [0.7]),
        (continuous.lorenz(), [9.0, -9.0, 18.0], [1.5, -3.0]),
    ],
)
def test_rk4_matches_solve_ivp(plant, x0, u):
    x, _ = run_period(plant, x0, u, [], [], periods=16)  # 1 s of 1024 RK4 sub-steps

    def f(t, y):
        out = np.zeros(plant.n_x)
        plant.deriv(y, np.array(u, float), plant.params, out)
        return out

    ref = solve_ivp(f, (0, 1.0), x0, rtol=1e-12, atol=1e-12, method="DOP853").y[:, -1]
    np.testing.assert_allclose(x, ref, rtol=1e-8, atol=1e-8)


def test_input_switches_exactly_at_the_arrival_substep():
    p = continuous.pendulum()
    x, u = run_period(p, [0.3, 0.0], [0.0], arrivals=[10], actions=[[1.5]])
    assert u[0] == 1.5

    def f(uval):
        return lambda t, y: [y[1], 9.81 * math.sin(y[0]) - 0.05 * y[1] + uval]

    mid = solve_ivp(f(0.0), (0, 10 * continuous.DELTA), [0.3, 0.0], rtol=1e-12, atol=1e-13).y[:, -1]
    ref = solve_ivp(f(1.5), (10 * continuous.DELTA, continuous.PERIOD), mid, rtol=1e-12, atol=1e-13).y[:, -1]
    np.testing.assert_allclose(x, ref, atol=1e-11)
    late, _ = run_period(p, [0.3, 0.0], [0.0], arrivals=[11], actions=[[1.5]])
    assert np.abs(late - x).max() > 1e-6  # one sub-step later is measurably different


def test_delay_repair_rules_on_hand_built_sequences():
    first = np.array([False])
    # tau_sc falls from 320 to 192 < 320 - 64: repaired to 320 - 64 + 1; tau_ca = 300 needs no repair
    sc, ca = repair_order(np.array([192]), np.array([300]), np.array([320]), np.array([200]), 64, first)
    assert (sc[0], ca[0]) == (257, 300)
    # hat tau_sc = 300 - (250 - 64) = 114; tau_ca = 192 < 320 - 114: repaired to 320 - 114 + 1
    sc, ca = repair_order(np.array([300]), np.array([192]), np.array([250]), np.array([320]), 64, first)
    assert (sc[0], ca[0]) == (300, 207)
    # run through the process: the repaired action arrives exactly one sub-step after the previous one
    d = Chapter4Delays(1)
    a0 = d.arrival(np.array([0]), np.array([[250, 320]]))
    a1 = d.arrival(np.array([1]), np.array([[300, 192]]))
    assert a0[0] == 250 + 320 and a1[0] == a0[0] + 1


def test_delay_process_never_reorders_and_stays_in_bounds():
    K, steps = 50, 400
    d = Chapter4Delays(K)
    rng = np.random.default_rng(0)
    prev_arrival, prev_obs = None, None
    for k in range(steps):
        arr = d.arrival(np.full(K, k), rng.integers(192, 321, (K, 2)))
        obs = k * 64 + d.prev_sc
        if prev_arrival is not None:
            assert np.all(arr >= prev_arrival) and np.all(obs >= prev_obs)  # conditions 1 and 2
        assert np.all((d.prev_sc >= 129) & (d.prev_sc <= 320) & (d.prev_ca >= 1) & (d.prev_ca <= 320 + 128))
        prev_arrival, prev_obs = arr, obs


def test_zero_input_until_the_first_action_arrives():
    env = NCSEnv([0], plant="pendulum", delays=True)
    env.reset(x0=[[0.1, 0.0]])
    _, _, _, _, info = env.step(np.array([[2.0]]))
    assert info["u"][0, 0] == 0.0  # a_0 arrives at >= 6 Delta
    env2 = NCSEnv([0], plant="pendulum", delays=False)
    env2.reset(x0=[[0.1, 0.0]])
    _, _, _, _, info = env2.step(np.array([[2.0]]))
    assert info["u"][0, 0] == 2.0


def test_constant_action_delay_is_u_t_equals_a_t_minus_7():
    delay = ActionDelay(1, 1, d_sc=3, d_ca=4)
    applied = []
    for t in range(20):
        delay.send(np.array([t]), np.array([[float(t + 1)]]))
        applied.append(delay.input(np.array([t]))[0, 0])
    assert applied == [0.0] * 7 + [float(t - 7 + 1) for t in range(7, 20)]


def test_random_delay_drops_stale_actions_and_holds_the_latest():
    delay = ActionDelay(1, 1, d_sc=5, d_ca=None)
    d_ca = [4, 1, 1, 3, 1]  # a_0 arrives at 9, a_1 at 7, a_2 at 8, a_3 at 11, a_4 at 10
    out = []
    for t in range(12):
        if t < len(d_ca):
            delay.send(np.array([t]), np.array([[10.0 + t]]), np.array([d_ca[t]]))
        out.append(delay.input(np.array([t]))[0, 0])
    assert out == [0.0] * 7 + [11.0, 12.0, 12.0, 14.0, 14.0]  # a_0 (at 9) and a_3 (at 11) are stale
    draws = sample_random_ca(np.random.default_rng(0).uniform(size=200_000))
    freq = np.bincount(draws, minlength=6)[1:] / len(draws)
    np.testing.assert_allclose(freq, [1 / 4, 1 / 2, 1 / 8, 1 / 12, 1 / 24], atol=3e-3)


def test_fig_5_6_extended_state_with_d_sc_d_ca_1_and_d_3():
    env = STLRobotEnv([0], d_sc=1, d_ca=1, d=3)
    env.reset(x0=[[1.0, 1.0, 0.0]])
    acts = [np.array([[0.1 * (i + 1), -0.1 * (i + 1)]]) for i in range(6)]
    for k, a in enumerate(acts):
        obs, _, _, _, info = env.step(a)
        expect_u = acts[k - 2][0] if k >= 2 else np.zeros(2)
        np.testing.assert_allclose(info["u"][0], expect_u)  # x_{k+1} = f(x_k, a_{k-2}) = f(x_k, a^d[1])
        past = obs[0, -6:].reshape(3, 2)  # a^d = [a_{k-2}, a_{k-1}, a_k] after the step
        for j in range(3):
            i = k - 2 + j
            np.testing.assert_allclose(past[j], acts[i][0] if i >= 0 else np.zeros(2))


def test_extended_state_4_5_contents():
    env = NCSEnv([3], plant="lorenz", state="extended", tau=10)
    obs = env.reset()
    assert obs.shape == (1, 23) and np.all(obs[0, 3:] == 0)
    a1, a2 = np.array([[1.0, 2.0]]), np.array([[3.0, 4.0]])
    env.step(a1)
    obs, *_ = env.step(a2)
    np.testing.assert_array_equal(obs[0, 3:7], [3.0, 4.0, 1.0, 2.0])  # a_{k-1}, a_{k-2}
    np.testing.assert_allclose(obs[0, :3], env.observed[0] * [1, 1, 0.1])
    out = NCSEnv([3], plant="pendulum", state="output", tau=10, s=2)
    obs = out.reset(x0=[[0.5, 0.0]])
    assert obs.shape == (1, 3 + 12) and np.all(obs[0, :3] == 0.5)  # y_{<0} = y_0


@pytest.mark.parametrize(
    "make",
    [
        lambda seeds: NCSEnv(seeds, plant="pendulum"),
        lambda seeds: NCSEnv(seeds, plant="lorenz", state="output", s=3),
        lambda seeds: STLRobotEnv(seeds),
        lambda seeds: STLRobotEnv(seeds, d_sc=5, d_ca="random"),
    ],
)
def test_batched_stepping_equals_each_element_alone_and_is_deterministic(make):
    seeds = [0, 1, 2]
    batch = make(seeds)
    alone = [make([s]) for s in seeds]
    again = make(seeds)
    obs = [batch.reset(), again.reset()] + [e.reset() for e in alone]
    np.testing.assert_array_equal(obs[0], np.vstack(obs[2:]))
    rng = np.random.default_rng(5)
    for _ in range(30):
        a = rng.uniform(-1, 1, (3, batch.act_dim))
        out = batch.step(a)
        np.testing.assert_array_equal(out[0], again.step(a)[0])
        singles = [e.step(a[i : i + 1]) for i, e in enumerate(alone)]
        np.testing.assert_array_equal(out[0], np.vstack([s[0] for s in singles]))
        np.testing.assert_array_equal(out[1], np.concatenate([s[1] for s in singles]))


def test_stl_env_tracks_the_task_robustness_of_the_whole_trajectory():
    phi = "G[0,30] (F[0,9] (3.75 <= x <= 5 & 3.75 <= y <= 5) & F[0,9] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))"
    env = STLRobotEnv([0, 1], formula=phi)
    env.reset()
    xs = [env.x.copy()]
    rng = np.random.default_rng(0)
    for _ in range(env.episode_steps):
        *_, trunc, info = env.step(rng.uniform(-1, 1, (2, 2)))
        xs.append(info["x"])
    assert trunc.all() and env.episode_steps == stl.task(stl.parse(phi)).T
    traj = np.stack(xs, axis=1)
    np.testing.assert_allclose(info["task_robustness"], stl.parse(phi).robustness(traj))
    dims = {
        (m, p): STLRobotEnv([0], mdp=m, preprocess=p).obs_dim for m in ("tau", "tau-d", "tau-c") for p in (True, False)
    }
    assert dims == {
        ("tau", True): 5,
        ("tau", False): 300,
        ("tau-d", True): 25,
        ("tau-d", False): 320,
        ("tau-c", True): 5,
        ("tau-c", False): 300,
    }


def test_rewards_by_hand():
    x, a = np.array([[0.5, -2.0]]), np.array([[1.5]])
    assert rewards.pendulum_latest(x, a)[0] == pytest.approx(-(0.5 + 0.1 * 4.0) - 2.25)  # (4.11)
    past = np.full((1, 10, 1), 0.5)
    assert rewards.pendulum_extended(x, past, a)[0] == pytest.approx(-(0.5 + 0.4) - 2.25 - 0.05 * 10 * 0.5)
    xl, al, xn = np.zeros((1, 3)), np.array([[1.0, -2.0]]), np.array([[0.5, 0.0, -0.1]])
    assert rewards.lorenz_latest(xl, al, xn)[0] == pytest.approx(-(0.5 + 0 + 8 * 0.1) - (1.5 * 1 + 2.5 * 4))  # (4.13)
    assert rewards.area(np.array([[0.2, 3.0, 0], [2.0, 2.0, 0]])).tolist() == pytest.approx([-0.3, 0.0])  # (6.25)
    assert rewards.fuel(np.array([[0.5, -1.0]]))[0] == -1.25  # (6.26)


def test_chapter3_ramp_and_batched_xi():
    env = XiPendulumEnv([0, 1], xi=[[1.0, 5.0], [1.0, 5.0]], xi_ramp=("xi2", 5.0, 50.0, 200))
    env.reset()
    seen = []
    for _ in range(300):
        seen.append(env.xi()[0, 1])
        env.step(np.zeros((2, 1)))
    assert seen[0] == 5.0 and seen[100] == pytest.approx(27.5) and seen[200] == 50.0 and seen[299] == 50.0


def test_appendix_a_reconstruction_is_exact_on_the_linearised_pendulum():
    Ac, Bc, C = np.array([[0.0, 1.0], [9.81, -0.05]]), np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]])
    Ad, Bd = lr.discretise(Ac, Bc, 2**-4)
    for s in (2, 3, 5):
        Mu, My = lr.reconstruction_matrices(Ad, Bd, C, s)
        rng = np.random.default_rng(s)
        x, xs, us = rng.normal(size=2), [], []
        for _ in range(12):
            u = rng.normal(size=1)
            xs.append(x)
            us.append(u)
            x = Ad @ x + Bd @ u
        xs.append(x)
        k = 12
        u_past = np.array([us[k - 1 - i] for i in range(s)])
        y_past = np.array([C @ xs[k - 1 - i] for i in range(s)])
        np.testing.assert_allclose(lr.reconstruct(Mu, My, u_past, y_past), xs[k], atol=1e-9)
    with pytest.raises(ValueError, match="observability index"):
        lr.reconstruction_matrices(Ad, Bd, C, 1)


@pytest.mark.parametrize(
    "env_id", ["ctlrl/XiPendulum-v0", "ctlrl/NCSPendulum-v0", "ctlrl/NCSLorenz-v0", "ctlrl/STLRobot-v0"]
)
def test_gymnasium_env_checker(env_id):
    from gymnasium.utils.env_checker import check_env

    env = gym.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env.unwrapped)
    obs, _ = env.reset(seed=3)
    assert env.observation_space.contains(obs)


def test_xi_pendulum_spread_starts_draw_per_element_and_yield_to_an_explicit_x0():
    spread = [math.pi, 2.0]
    batch = XiPendulumEnv([3, 7], xi=(1.0, 5.0), x0_spread=spread)
    alone = XiPendulumEnv([7], xi=(1.0, 5.0), x0_spread=spread)
    starts = [batch.reset()[:, 2].copy() for _ in range(50)]  # x2 of each start
    assert np.all(np.abs(np.array(starts)) <= 2.0) and np.ptp(np.array(starts)) > 1.0
    for _ in range(50):
        alone.reset()
    for _ in range(3):
        batch.reset(mask=np.array([False, True]))
        alone.reset()
        assert np.array_equal(batch.x[1], alone.x[0])  # element 7 draws what it draws alone
    assert np.all(np.abs(batch.x[:, 0]) <= math.pi)
    assert np.allclose(batch.reset(x0=[math.pi, 0.0])[:, 1], -1.0)  # cos(pi): the explicit x0 (evaluation) wins
    assert set(batch.streams()) == {"x0"} and XiPendulumEnv([0], xi=(1.0, 5.0)).streams() == {}


@pytest.mark.slow
def test_the_rk4_kernel_is_compiled_once_then_loaded_from_numba_s_cache_in_a_new_process():
    """A closure kernel missed numba's disk cache in every process (about 10 s each); the module-level one hits."""
    script = (
        "import numpy as np\n"
        "from ctlrl.systems import continuous as c\n"
        "from ctlrl.systems.action_queue import ActionQueue\n"
        "for p in (c.pendulum(), c.lorenz()):\n"
        "    x, u, q = np.zeros((2, p.n_x)), np.zeros((2, p.n_u)), ActionQueue(2, p.n_u)\n"
        "    p.period(x, u, np.zeros(2, dtype=np.int64), 64, c.DELTA, p.params, q.time, q.action, q.head, q.count)\n"
        "print(sum(c._period.stats.cache_hits.values()), sum(c._period.stats.cache_misses.values()))\n"
    )
    runs = [subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True) for _ in "12"]
    hits, misses = map(int, runs[1].stdout.split())
    assert (hits, misses) == (1, 0), [r.stdout for r in runs]
