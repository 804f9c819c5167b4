"""Chapter 4: the rewards as the text reads (x_k = [x1, x2, 0.1 x3] for Lorenz), the latest-state reward every
rollout reports, and the claims judged in the right direction on synthetic curves."""

import math

import numpy as np
import pytest

from ctlrl import spec
from ctlrl.claims import CLAIMS, chapter4
from ctlrl.envs import NCSEnv, rewards
from ctlrl.results import RunResult


def _step(env, a):
    x_before = env.observed.copy()
    past = env.actions.items.copy()
    _, r, _, _, info = env.step(np.full((env.batch, env.act_dim), a))
    return x_before, past, r, info


@pytest.mark.slow
def test_lorenz_rewards_weigh_x3_as_the_text_defines_x_k():
    env = NCSEnv([0], plant="lorenz", state="latest", delays=False)
    env.reset(x0=np.array([9.0, -9.0, 18.0]))
    x, _, r, info = _step(env, 1.0)
    scale = np.array([1.0, 1.0, 0.1])
    expected = rewards.lorenz_latest(x * scale, np.ones((1, 2)), info["x"] * scale)  # (4.13) on [x1, x2, 0.1 x3]
    raw = rewards.lorenz_latest(x, np.ones((1, 2)), info["x"])
    assert np.allclose(r, expected) and not np.allclose(r, raw)
    assert np.array_equal(info["latest_reward"], r)


def test_the_extended_reward_is_the_latest_reward_less_the_past_action_terms():
    env = NCSEnv([0], plant="pendulum", state="extended", tau=4, delays=True)
    env.reset(x0=np.array([math.pi, 0.0]))
    for a in (0.5, -1.0, 2.0, 0.3, -0.7):
        x, past, r, info = _step(env, a)
        assert np.allclose(info["latest_reward"], rewards.pendulum_latest(x, np.array([[a]])))  # (4.11)
        assert np.allclose(r, info["latest_reward"] - 0.05 * rewards.m(past).sum(axis=(1, 2)))  # (4.15)


def test_a_recorded_response_holds_the_wrapped_state_and_the_held_input():
    env = NCSEnv([0], plant="pendulum", state="latest", delays=True)
    env.reset(x0=np.array([math.pi, 0.0]))
    rec = env.recorded()
    assert set(rec) == {"state", "input"} and -math.pi <= rec["state"][0, 0] < math.pi
    assert rec["input"][0, 0] == 0.0  # u = 0 until the first action arrives (4.3)


# -- claims on synthetic curves ------------------------------------------------------------------------------


class Synthetic:
    """A Results view over hand-made runs: {(experiment, variant): [final level per seed]}."""

    source = "synthetic"

    def __init__(self, levels: dict, responses: dict | None = None):
        self.catalog = spec.load()
        self.levels, self.responses = levels, responses or {}

    def experiments(self, profile):
        return {e for e, _ in self.levels}

    def runs(self, experiment, profile):
        out = []
        for (e, v), finals in self.levels.items():
            if e != experiment:
                continue
            system = self.catalog[e].resolve(v, profile)["system"]
            for seed, level in enumerate(finals):
                steps = np.arange(1, 101) * 400
                curve = [(int(s), float(level - 5.0 * math.exp(-s / 8000))) for s in steps]
                response = self.responses.get((e, v), ({}, {}))
                points, metrics = response[seed] if isinstance(response, list) else response  # per seed, or one
                out.append(
                    RunResult(
                        e, v, profile, seed, f"{e}-{v}-{seed}", {}, {chapter4.METRIC: curve}, points, metrics, system
                    )
                )
        return out


def _judge(claim_id, results):
    return CLAIMS[claim_id].check(results, "quick")


@pytest.mark.slow
def test_latest_state_claims_judge_both_directions():
    learns = Synthetic(
        {
            ("chapter4-pendulum-latest", "no-delay"): [-2.0, -2.2, -1.9],
            ("chapter4-pendulum-latest", "delays"): [-9.0, -8.5, -9.4],
        }
    )
    assert _judge("4.6-no-delay-learns", learns).holds and _judge("4.6-delays-fail", learns).holds
    close = Synthetic(
        {
            ("chapter4-pendulum-latest", "no-delay"): [-2.0, -5.0, -3.0],
            ("chapter4-pendulum-latest", "delays"): [-3.5, -2.5, -6.0],
        }
    )
    assert not _judge("4.6-delays-fail", close).holds  # within the spreads: not "clearly below"
    never = Synthetic({("chapter4-pendulum-latest", "no-delay"): [-6.0, -6.5, -7.0]})
    assert not _judge("4.6-no-delay-learns", never).holds


@pytest.mark.slow
def test_the_peer_reads_4_12s_learn_line_and_the_parity_margin():
    """4.12-tau10-learns/sb3 is 4.12-algorithms' -4.0 line on SB3's runs; 4.7-peer-parity holds while the
    project's DDPG is within the margin of SB3's and fails when it is clearly below."""
    ours = ("chapter4-pendulum-extended", "default")
    peer = ("chapter4-pendulum-extended-sb3", "default")
    learns = Synthetic({ours: [-3.0, -3.1, -2.9], peer: [-3.2, -3.0, -3.1]})
    assert _judge("4.12-tau10-learns/sb3", learns).holds and _judge("4.7-peer-parity", learns).holds
    below = Synthetic({ours: [-5.0, -5.2, -4.9], peer: [-3.2, -3.0, -3.1]})  # ours 2 under SB3's: the gap is ours
    assert not _judge("4.7-peer-parity", below).holds
    stuck = Synthetic({ours: [-5.0, -5.2, -4.9], peer: [-5.1, -5.0, -5.3]})
    assert not _judge("4.12-tau10-learns/sb3", stuck).holds and _judge("4.7-peer-parity", stuck).holds


@pytest.mark.slow
def test_a_factor_variant_is_read_on_its_own_variant_against_the_peer():
    """The critic-scaled DDPG's claims read chapter4-pendulum-extended-factors/critic-scaled only: it learns
    and closes the gap to SB3 when its seeds end near SB3's; the project's default runs beside it change
    nothing; a variant stuck below the line and clearly under SB3 fails both."""
    factor = ("chapter4-pendulum-extended-factors", "critic-scaled")
    peer = ("chapter4-pendulum-extended-sb3", "default")
    ours = ("chapter4-pendulum-extended", "default")
    closes = Synthetic({factor: [-3.0, -3.1, -2.9], peer: [-3.2, -3.0, -3.1], ours: [-5.0, -5.2, -4.9]})
    assert _judge("4.12-tau10-learns/critic-scaled", closes).holds
    assert _judge("4.7-peer-parity/critic-scaled", closes).holds and not _judge("4.7-peer-parity", closes).holds
    stuck = Synthetic({factor: [-5.0, -5.2, -4.9], peer: [-3.2, -3.0, -3.1], ours: [-3.0, -3.1, -2.9]})
    assert not _judge("4.12-tau10-learns/critic-scaled", stuck).holds
    assert not _judge("4.7-peer-parity/critic-scaled", stuck).holds


@pytest.mark.slow
def test_the_tau_claims_need_short_tau_below_every_long_tau():
    good = {
        f"tau{t}": [v - 0.1, v, v + 0.1] for t, v in (("4", -9.0), ("6", -8.0), ("8", -2.3), ("10", -2.0), ("16", -2.6))
    }
    results = Synthetic({("chapter4-pendulum-tau", k): v for k, v in good.items()})
    assert _judge("4.12-long-tau-learns", results).holds and _judge("4.12-short-tau-fails", results).holds
    bad = {**good, "tau6": [-2.1, -2.2, -2.0]}  # tau = 6 learning as well: the claim fails
    assert not _judge(
        "4.12-short-tau-fails", Synthetic({("chapter4-pendulum-tau", k): v for k, v in bad.items()})
    ).holds
    lagging = {**good, "tau16": [-3.5, -3.6, -3.4]}  # more than MARGIN below tau = 10
    assert not _judge(
        "4.12-long-tau-learns", Synthetic({("chapter4-pendulum-tau", k): v for k, v in lagging.items()})
    ).holds


def _response(x_of_t):
    t = np.arange(401, dtype=float)
    x = np.array([x_of_t(k * 2.0**-4) for k in t])
    points = {"episode": [0.0] * len(t), "t": t.tolist()}
    return points, {f"state{j}": x[:, j].tolist() for j in range(x.shape[1])}


@pytest.mark.parametrize("settles", [True, False])
def test_a_response_claim_reads_the_last_five_seconds(settles):
    decay = (lambda t: [math.pi * math.exp(-t), 0.0]) if settles else (lambda t: [0.3 * math.sin(t), 0.0])
    results = Synthetic(
        {("chapter4-pendulum-extended", "default"): [-2.0] * 10},
        {("chapter4-pendulum-extended", "default"): _response(decay)},
    )
    # 10 of 10 seeds: the Wilson interval [0.72, 1] clears 2/3; 0 of 10: [0, 0.28] is below it
    assert _judge("4.8-response-settles", results).status == ("holds" if settles else "does not hold")
    few = Synthetic(
        {("chapter4-pendulum-extended", "default"): [-2.0] * 3},
        {("chapter4-pendulum-extended", "default"): _response(decay)},
    )
    m = _judge("4.8-response-settles", few)  # 3 of 3 settle: [0.44, 1] straddles 2/3
    assert m.status == ("undecided" if settles else "does not hold")
    assert m.tests[0].seeds_to_decide == (8 if settles else None)


@pytest.mark.slow
def test_the_balance_parity_reads_the_distance_from_rest_on_its_confirmation_seeds_only():
    """4.8-peer-balance: project - SB3 on the largest state norm over the last 5 s, at most 0.1. Project
    policies that keep swinging beside SB3 ones that settle fail it; both settled hold it. Registered on seeds
    3-7 (first_seed: declared after seeds 0-2 were seen): with seeds 0-2 alone it waits, whatever they show."""
    from ctlrl.claims import evaluate

    ours, peer = ("chapter4-pendulum-extended", "default"), ("chapter4-pendulum-extended-sb3", "default")
    swings = [_response(lambda t, s=s: [(2.5 + 0.1 * s) * math.sin(t), 0.0]) for s in range(8)]
    rests = [_response(lambda t, s=s: [math.pi * math.exp(-(1 + 0.1 * s) * t), 0.0]) for s in range(8)]
    levels = {ours: [-3.0] * 8, peer: [-3.0] * 8}
    assert not _judge("4.8-peer-balance", Synthetic(levels, {ours: swings, peer: rests})).holds
    assert _judge("4.8-peer-balance", Synthetic(levels, {ours: rests, peer: rests})).holds
    (v,) = evaluate(Synthetic(levels, {ours: swings, peer: rests}), "quick", [CLAIMS["4.8-peer-balance"]])
    assert v.status == "does not hold" and v.measurement.tests[0].seeds == (3, 4, 5, 6, 7)
    pilot = {ours: [-3.0] * 3, peer: [-3.0] * 3}
    (v,) = evaluate(Synthetic(pilot, {ours: swings, peer: rests}), "quick", [CLAIMS["4.8-peer-balance"]])
    assert v.status == "undecided" and "0 of the 5 registered seeds stored (seeds 3-7)" in v.measured


@pytest.mark.slow
def test_a_lorenz_response_settles_at_any_point_not_only_the_origin():
    still = _response(lambda t: [8.0 + 10 * math.exp(-t), 8.0, 27.0])
    chaotic = _response(lambda t: [10 * math.sin(3 * t), 10 * math.cos(2 * t), 25 + 8 * math.sin(t)])
    for response, expected in ((still, True), (chaotic, False)):
        results = Synthetic(
            {("chapter4-lorenz-extended", "default"): [-3.0] * 10},
            {("chapter4-lorenz-extended", "default"): response},
        )
        assert _judge("4.11-response-settles", results).holds is expected


def test_the_output_state_readings_change_the_state_not_the_reward():
    """output_encoding trig feeds (sin y, cos y) of the same outputs; output_actions s keeps s past actions
    instead of tau + s; the reward (4.17) reads y itself. The defaults are the stored runs' state."""
    from ctlrl import envs

    def make(**extra):
        params = {"state": "output", "s": 2, "tau": 10, **extra}
        return envs.make({"name": "ncs-pendulum", "params": envs.lookup("ncs-pendulum").entry.resolve(params)}, [3, 4])

    raw, trig, few = make(), make(output_encoding="trig"), make(output_actions="s")
    assert (raw.obs_dim, trig.obs_dim, few.obs_dim) == (3 + 12, 6 + 12, 3 + 2)
    rng = np.random.default_rng(0)
    o_raw, o_trig, o_few = raw.reset(), trig.reset(), few.reset()
    for _ in range(5):
        a = rng.uniform(-2, 2, (2, 1))
        (o_raw, r_raw, *_), (o_trig, r_trig, *_) = raw.step(a), trig.step(a)
        np.testing.assert_array_equal(r_raw, r_trig)
        y = o_raw[:, :3]
        np.testing.assert_allclose(o_trig[:, :6], np.stack([np.sin(y), np.cos(y)], -1).reshape(2, 6))
        np.testing.assert_array_equal(o_trig[:, 6:], o_raw[:, 3:])
    o_few, *_ = few.step(np.ones((2, 1)))
    assert o_few.shape == (2, 5)
    lorenz = envs.lookup("ncs-lorenz").entry.resolve({"state": "output", "output_encoding": "trig"})
    with pytest.raises(ValueError, match="pendulum"):
        envs.make({"name": "ncs-lorenz", "params": lorenz}, [0])


def test_an_environment_pickled_before_the_output_readings_existed_resumes_as_it_was():
    """A peer's checkpoint pickles its environment: one written before `output_encoding` existed has no
    `trig_outputs` (raw then) and stopped chapter4-pendulum-output-sb3's resume with an AttributeError. It
    now unpickles as the raw reading and steps on exactly as the environment it was taken from."""
    import pickle

    from ctlrl import envs

    params = envs.lookup("ncs-pendulum").entry.resolve({"state": "output", "s": 2, "tau": 10})
    env = envs.make({"name": "ncs-pendulum", "params": params}, [3])
    env.reset()
    for a in (0.5, -1.0, 2.0):
        env.step(np.full((1, 1), a))
    now = pickle.loads(pickle.dumps(env))
    del env.trig_outputs  # as a checkpoint of the code before the field
    old = pickle.loads(pickle.dumps(env))
    assert old.trig_outputs is False
    for a in (1.0, -0.3):
        (o_now, r_now, *_), (o_old, r_old, *_) = now.step(np.full((1, 1), a)), old.step(np.full((1, 1), a))
        np.testing.assert_array_equal(o_now, o_old)
        np.testing.assert_array_equal(r_now, r_old)
