"""Every key a schema accepts changes the computation: a setting that changes nothing is refused, not ignored.

For each key of each environment system's schema and of each training algorithm's schema (and the
protocol they share), the test changes the key's value (in a context where the key applies, e.g.
`s` with the output-based state) and asserts that the first steps' numbers differ.
"""

import hashlib
import json

import numpy as np
import pytest

from ctlrl import envs
from ctlrl.algorithms.train import LEARNERS, TrainAlgorithm
from ctlrl.envs import SYSTEMS
from ctlrl.schema import resolve_params

SHORT_FORMULA = "G[0,10] (F[0,4] (x >= 1.5) & F[0,4] (y <= 1.0))"
EASY_FORMULA = "G[0,10] (F[0,4] (x >= 0.0) & F[0,4] (y >= 0.0))"  # satisfied from most initial states

# A context where each key matters, and the value to change it to (else: the generic change below).
SYSTEM_CONTEXT = {
    "xi-pendulum": {"x2_limit": ({}, 0.5), "xi2_ramp": ({}, [5.5, 40.0, 10]), "x0_spread": ({}, [1.0, 0.5])},
    "ncs-pendulum": {
        "s": ({"state": "output"}, 2),
        "tau": ({"state": "extended"}, 3),
        "output_encoding": ({"state": "output"}, "trig"),
        "output_actions": ({"state": "output", "s": 1}, "s"),
    },
    "ncs-lorenz": {
        "s": ({"state": "output"}, 2),
        "tau": ({"state": "extended"}, 3),
        "output_encoding": ({"state": "output"}, "trig"),
        "output_actions": ({"state": "output", "s": 1}, "s"),
    },
    "stl-robot": {
        "stl_reward": ({"mdp": "tau-c"}, "normalised"),
        "d": ({"mdp": "tau-d"}, 4),
        "formula": ({}, EASY_FORMULA),
        "d_ca": ({}, "random"),
        "beta": ({"formula": EASY_FORMULA}, 3.0),
    },
}
REFUSED = {("ncs-lorenz", "output_encoding"): "pendulum's angle"}  # (system, key): what the error says
ALGO_CONTEXT = {
    "noise_theta": ({"noise": "ou"}, 0.5),
    "noise_sigma": ({"noise": "gaussian"}, 0.6),
    "smoothing_clip": ({"smoothing_sigma": 3.0}, 0.1),
    "learning_starts": ({}, 30),
    "warmup_steps": ({}, 15),
    "replay_capacity": ({}, 12),
    "l_stl": ({}, 0.5),
    "noise": ({}, "gaussian"),
    "kappa_kp": ({"multiplier": "pid"}, 0.5),
    "kappa_ki": ({"multiplier": "pid"}, 1e-3),
    "kappa_kd": (
        {"multiplier": "pid"},
        0.5,
    ),  # the Chapter 4 schedules first differ from 'ou' at episode 50 / 401 (test_agents.py)
}
LAGRANGIAN = {
    "kappa_lr",
    "kappa0",
    "pretrain_updates",
    "handover_updates",
    "l_stl",
    "multiplier",
    "kappa_kp",
    "kappa_ki",
    "kappa_kd",
}


def _changed(field, value, key):
    """Another valid value of a field."""
    if field.choices:
        return next(c for c in field.choices if c != value)
    if field.kind == "bool":
        return not value
    if field.kind == "int" or (isinstance(value, int) and not isinstance(value, bool)):
        return (value or 0) + 3
    if field.kind in ("float", "angle"):
        return 0.5 if value is None else value * 1.5 + 0.1
    if field.kind == "rates":
        return [v * 3 for v in value] if isinstance(value, list) else value * 3
    if field.kind == "list[int]":
        return [6]
    if field.kind in ("list[angle]", "list[float]"):
        return [v * 0.5 + 0.3 for v in value]
    raise AssertionError(f"no generic change for {key} ({field.kind}); add one to the context tables")


def _digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
        h.update(b"|")
    return h.hexdigest()


def _env_numbers(name: str, params: dict) -> str:
    env = envs.make({"name": name, "params": resolve_params(SYSTEMS[name].params, params, "params")}, [0, 1])
    rng = np.random.default_rng(0)
    out = [env.reset()]
    for _ in range(40):
        a = rng.uniform(env.action_low, env.action_high, (2, env.act_dim))
        obs, r, term, trunc, info = env.step(a)
        out += [obs, r, term, trunc] + [info[k] for k in sorted(info)]
        if (term | trunc).any():
            out.append(env.reset())
    return _digest(*out)


def _base_system(name: str) -> dict:
    return {"stl-robot": {"formula": SHORT_FORMULA, "episode_steps": 30}}.get(name, {})


SYSTEM_KEYS = [(name, key) for name, info in sorted(SYSTEMS.items()) for key in sorted(info.params)]


@pytest.mark.parametrize("name,key", SYSTEM_KEYS)
def test_every_system_key_changes_the_environment(name, key):
    field = SYSTEMS[name].params[key]
    context, value = SYSTEM_CONTEXT.get(name, {}).get(key, ({}, 10 if key == "episode_steps" else None))
    base = {**_base_system(name), **context}
    current = resolve_params(SYSTEMS[name].params, base, "params")[key]
    if value is None:
        value = _changed(field, current, key)
    if (name, key) in REFUSED:  # a value this system has no meaning for: refused, naming why
        with pytest.raises(ValueError, match=REFUSED[name, key]):
            _env_numbers(name, {**base, key: value})
        return
    assert _env_numbers(name, base) != _env_numbers(name, {**base, key: value}), (
        f"system {name}: changing {key} from {current!r} to {value!r} changed nothing"
    )


class _Record:
    resume = None

    def __init__(self):
        self.numbers = []

    def curve(self, step, metrics):
        self.numbers += [step] + [np.asarray(metrics[k], float).ravel() for k in sorted(metrics)]

    def checkpoint(self, step, state):
        self.numbers.append(-step)

    def evaluations(self, seed, points, metrics):
        self.numbers += [np.asarray(metrics[k], float) for k in sorted(metrics)]

    def progress(self, *a, **k):
        pass

    def fail_member(self, *a):
        pass


def _train_numbers(job: type[TrainAlgorithm], system: str, system_params: dict, params: dict, protocol: dict) -> str:
    config = job.make_config(system, system_params, params, protocol)
    ctx = _Record()
    summary = job.job().build(config, [0]).run(ctx)
    return _digest(*ctx.numbers, *[v for s in summary.values() for _, v in sorted(s.items())])


def _setting(job, key):
    """(system, system params, agent params, protocol) of a short run where ``key`` applies."""
    params = {"hidden": [8], "batch_size": 8, "replay_capacity": 1000}
    protocol = {"steps": 60, "eval_every": 30, "eval_episodes": 2, "checkpoint_every": 20}
    if key in LAGRANGIAN:
        params.update({"l_stl": 0.5, "pretrain_updates": 10} if key != "l_stl" else {})
        if key == "pretrain_updates":
            params["pretrain_updates"] = 0
        return "stl-robot", {"formula": SHORT_FORMULA, "mdp": "tau-c", "episode_steps": 30}, params, protocol
    if key == "critic_action":  # scaling by the action bound needs a bound other than 1 (the NCS pendulum's 2)
        return "ncs-pendulum", {"tau": 3, "episode_steps": 20}, params, protocol
    return "xi-pendulum", {"episode_steps": 20}, params, protocol


_BASELINES: dict[str, str] = {}


def _baseline_numbers(algo: str, system: str, system_params: dict, params: dict, protocol: dict) -> str:
    """_train_numbers of the unchanged setting, computed once per worker: most keys share one baseline."""
    key = json.dumps([algo, system, system_params, params, protocol], sort_keys=True)
    if key not in _BASELINES:
        _BASELINES[key] = _train_numbers(LEARNERS[algo], system, system_params, params, protocol)
    return _BASELINES[key]


ALGO_KEYS = [(algo, key) for algo, job in sorted(LEARNERS.items()) for key in sorted(job.params)]
PROTOCOL_KEYS = sorted(TrainAlgorithm.protocol)


@pytest.mark.slow
@pytest.mark.parametrize("algo,key", ALGO_KEYS)
def test_every_algorithm_key_changes_the_first_steps(algo, key):
    job = LEARNERS[algo]
    system, sp, params, protocol = _setting(job, key)
    context, value = ALGO_CONTEXT.get(key, ({}, None))
    params = {**params, **context}
    current = resolve_params(job.params, params, "params")[key]
    if value is None:
        value = _changed(job.params[key], current, key)
    before = _baseline_numbers(algo, system, sp, params, protocol)
    after = _train_numbers(job, system, sp, {**params, key: value}, protocol)
    assert before != after, f"{algo}: changing {key} from {current!r} to {value!r} changed nothing"


@pytest.mark.parametrize("key", [k for k in PROTOCOL_KEYS if k != "steps"])
def test_every_protocol_key_changes_what_is_stored(key):
    job = LEARNERS["td3"]
    system, sp, params, protocol = _setting(job, key)
    if key in ("eval_episodes", "eval_seed"):  # they matter where initial states are drawn, not fixed
        system, sp = "ncs-pendulum", {"tau": 3, "episode_steps": 20}
    value = {
        "eval_x0": ["pi/2", 0.0],
        "record_trajectories": 1,
        "eval_steps": 7,
        "eval_every": 20,
        "checkpoint_every": 30,
        "eval_episodes": 3,
        "eval_seed": 7,
    }[key]
    assert _train_numbers(job, system, sp, params, protocol) != _train_numbers(
        job, system, sp, params, {**protocol, key: value}
    ), f"protocol.{key} changed nothing"
