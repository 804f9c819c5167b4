"""Chapters 5 and 6: the robot (5.24)/(6.21) under an STL task, as a tau-MDP, tau-d-MDP or tau-CMDP.

- ``tau-d`` (Def. 5.2): delayed actions (u_t = a_{t - d_sc - d_ca}, or the random
  controller-to-actuator delay of Sec. 5.6); the agent sees the window and its last d actions.
- ``tau`` (Def. 5.1): the same plant and delays, without the past actions in the state.
- ``tau-c`` (Def. 6.1): no delays; two rewards, the control reward (6.24) and the STL reward.
With ``preprocess`` the window is replaced by the latest state and the flags (Algorithm 3 /
Algorithm 6), plus the extra past states of Table 5.1 when a sub-formula ends before tau - 1.
Network inputs shift x, y by -2.5 (Sec. 5.5); rewards use the raw state.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .. import stl
from ..schema import Field, FieldError
from ..systems import robot
from ..systems.delays import ActionDelay, sample_random_ca
from . import rewards
from .base import BatchedEnv
from .history import History
from .streams import Stream

CH5_FORMULA = "G[0,900] (F[0,99] (3.75 <= x <= 5 & 3.75 <= y <= 5) & F[0,99] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))"
MDPS = ("tau", "tau-d", "tau-c")
SIGNALS = ("x", "y", "theta")  # the names a formula uses for the robot's state
SHIFT = np.array([2.5, 2.5, 0.0])


def _d_ca(value):
    if value == "random" or (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
        return value
    raise FieldError(f"expected a non-negative integer or 'random' (Sec. 5.6), got {value!r}")


def _formula(value):
    """An STL formula over the robot's signals, parsed at load: a typo is exit 2 with its column."""
    if not isinstance(value, str):
        raise FieldError(f"expected an STL formula as a string, got {value!r}")
    try:
        _parses(value)
    except stl.STLSyntaxError as err:
        raise FieldError(f"not a valid STL formula: {err}") from None
    return value


@functools.lru_cache(maxsize=64)
def _parses(text: str) -> None:
    """Parse once per text: every variant and profile of every loaded catalogue repeats the same few
    formulas (63 parses, half of a `spec.load`); a text that fails is not cached and fails again."""
    stl.parse(text, signals=SIGNALS)


class STLRobotEnv(BatchedEnv):
    """The robot (5.24) under the task ``formula``.

    ============  =====================================================================================
    observation   the kept states (x - 2.5, y - 2.5, theta), oldest first: the whole window of tau states,
                  or with ``preprocess`` the latest (and Table 5.1's extra past states); then with
                  ``preprocess`` one flag per sub-formula (Algorithm 3); then, in the tau-d-MDP, the last
                  d actions, oldest first
    action        (u1, u2) in [-1, 1]^2
    reward        tau / tau-d: the STL reward (5.16) (or Phi2's normalised form); tau-c: the control reward
                  (6.24), with the STL reward in ``info['stl_reward']``
    episode       T = Te + tau - 1 steps of the formula (or ``episode_steps``); truncated, never terminated
    ============  =====================================================================================
    """

    act_dim = 2
    action_low, action_high = -np.ones(2), np.ones(2)
    params = {
        "formula": Field("str", CH5_FORMULA, check=_formula, doc="the STL task Phi, over signals x, y, theta"),
        "mdp": Field("str", "tau-d", choices=MDPS),
        "preprocess": Field("bool", True, doc="flags instead of the window (Algorithm 3 / 6)"),
        "beta": Field("float", 100.0, doc="the log-sum-exp sharpness of (5.13)/(5.14)"),
        "d_sc": Field("int", 3, doc="sensor-to-controller delay"),
        "d_ca": Field("d_ca", 4, check=_d_ca, doc="controller-to-actuator delay, or 'random' (Sec. 5.6)"),
        "d": Field("int", 10, doc="past actions in the tau-d-MDP state"),
        "x0_low": Field("list[angle]", [0.0, 0.0, -math.pi / 2], length=3),
        "x0_high": Field("list[angle]", [2.5, 2.5, math.pi / 2], length=3),
        "stl_reward": Field("str", "exp", choices=("exp", "normalised"), doc="(5.16), or Phi2's form of Ch. 6"),
        "episode_steps": Field("int", 0, doc="0: T = Te + tau - 1 of the formula"),
    }

    def __init__(self, seeds, **params):
        super().__init__(seeds)
        p = self.resolve(params)
        mdp, preprocess, beta, d_sc, d_ca, d = p["mdp"], p["preprocess"], p["beta"], p["d_sc"], p["d_ca"], p["d"]
        self.phi = stl.parse(p["formula"], signals=SIGNALS)
        self.task = stl.task(self.phi)
        self.mdp, self.preprocess, self.beta, self.stl_reward_kind = mdp, preprocess, beta, p["stl_reward"]
        self.tau = self.task.tau
        self.episode_steps = p["episode_steps"] or self.task.T
        self.x0_low, self.x0_high = np.array(p["x0_low"], float), np.array(p["x0_high"], float)
        K = self.batch
        self.monitor = stl.STLMonitor(self.phi, K, beta)
        kept = max(1, self.task.extra_past_states) if preprocess else self.tau
        self.states = History(K, kept, 3)  # the newest `kept` states (all tau without pre-processing)
        self.d = d if mdp == "tau-d" else 0
        self.past_actions = History(K, d, 2)  # the actuator-side truth is in self.delay
        self.random_ca = d_ca == "random"
        delayed = mdp != "tau-c"
        self.delay = ActionDelay(K, 2, d_sc if delayed else 0, 0 if (not delayed or self.random_ca) else int(d_ca))
        self.obs_dim = 3 * kept + (len(self.task.subformulae) if preprocess else 0) + 2 * self.d
        self.x = np.zeros((K, 3))
        self._x0 = Stream(self.seeds, "robot-x0", "uniform", 3)
        self._noise = Stream(self.seeds, "robot-noise", "normal", 3)
        self._ca = Stream(self.seeds, "robot-dca", "uniform", 1)
        self.window_min = np.zeros(K)  # running (5.7) over windows ending at t >= tau - 1

    @classmethod
    def constrained(cls, params):
        return params["mdp"] == "tau-c"

    def streams(self) -> dict:
        return {"x0": self._x0, "noise": self._noise, "d_ca": self._ca}

    def evaluation_metrics(self, info):
        """The success rate: robustness of Phi on the whole trajectory >= 0."""
        return {"success_rate": (info["task_robustness"] >= 0).astype(float)}

    def discounted_metrics(self):
        """In the tau-CMDP, the discounted STL-reward sum beside the control return (Sec. 6.4)."""
        return {"stl_reward": "stl_return"} if self.mdp == "tau-c" else {}

    # -- observation --------------------------------------------------------------------------
    def observation(self) -> np.ndarray:
        parts = [(self.states.items[:, ::-1] - SHIFT).reshape(self.batch, -1)]  # oldest .. newest
        if self.preprocess:
            parts.append(self.monitor.fhat)
        if self.d:
            parts.append(self.past_actions.items[:, ::-1].reshape(self.batch, -1))  # a_{k-d} .. a_{k-1}
        return np.concatenate(parts, axis=1)

    # -- dynamics -------------------------------------------------------------------------------
    def reset(self, mask=None, x0=None) -> np.ndarray:
        mask = self._mask(mask)
        draw = self.x0_low + (self.x0_high - self.x0_low) * self._x0.draw(mask)
        start = draw if x0 is None else np.broadcast_to(np.asarray(x0, float), self.x.shape)
        self.x[mask] = start[mask]
        self.k[mask] = 0
        self.states.fill(self.x, mask)
        self.past_actions.fill(0.0, mask)
        self.delay.reset(mask)
        self.monitor.reset(self.x, mask)
        self.window_min[mask] = np.inf if self.task.outer == "G" else -np.inf
        return self.observation()

    def _stl_reward(self, rho: np.ndarray) -> np.ndarray:
        if self.stl_reward_kind == "normalised":
            return stl.normalised_stl_reward(rho, self.beta)
        return stl.stl_reward(rho, self.task.outer, self.beta)

    def step(self, action):
        a = self.clip_action(action)
        rho = self.monitor.robustness()  # the window before the step (Algorithm 4)
        s = self._stl_reward(rho)
        control = rewards.chapter6(self.x, a)  # (6.24) on x_k = z[tau-1] and a_k
        d_ca = sample_random_ca(self._ca.draw()[:, 0]) if self.random_ca else None
        self.delay.send(self.k, a, d_ca)
        u = self.delay.input(self.k)
        self.x = robot.step(self.x, u, self._noise.draw())
        self.past_actions.push(a)
        self.states.push(self.x)
        self.monitor.push(self.x)
        self.k += 1
        after = self.monitor.robustness()
        counts = self.k >= self.tau - 1
        reduce = np.minimum if self.task.outer == "G" else np.maximum
        self.window_min = np.where(counts, reduce(self.window_min, after), self.window_min)
        truncated = self.k >= self.episode_steps
        info = {
            "x": self.x.copy(),
            "u": u,
            "stl_reward": s,
            "window_robustness": rho,
            "task_robustness": self.window_min.copy(),
        }
        reward = control if self.mdp == "tau-c" else s
        return self.observation(), reward, np.zeros(self.batch, bool), truncated, info
