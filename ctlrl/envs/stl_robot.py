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

import math

import numpy as np

from .. import stl
from ..systems import robot
from ..systems.delays import ActionDelay, sample_random_ca
from . import rewards
from .base import BatchedEnv
from .history import History
from .streams import Stream

CH5_FORMULA = ("G[0,900] (F[0,99] (3.75 <= x <= 5 & 3.75 <= y <= 5) & "
               "F[0,99] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))")
MDPS = ("tau", "tau-d", "tau-c")
SIGNALS = ("x", "y", "theta")  # the names a formula uses for the robot's state
SHIFT = np.array([2.5, 2.5, 0.0])


class STLRobotEnv(BatchedEnv):
    act_dim = 2
    action_low, action_high = -np.ones(2), np.ones(2)

    def __init__(self, seeds, formula: str = CH5_FORMULA, mdp: str = "tau-d", preprocess: bool = True,
                 beta: float = 100.0, d_sc: int = 3, d_ca: int | str = 4, d: int = 10,
                 x0_low=(0.0, 0.0, -math.pi / 2), x0_high=(2.5, 2.5, math.pi / 2),
                 stl_reward: str = "exp", episode_steps: int | None = None):
        super().__init__(seeds)
        if mdp not in MDPS:
            raise ValueError(f"mdp must be one of {MDPS}, got {mdp!r}")
        if stl_reward not in ("exp", "normalised"):
            raise ValueError("stl_reward must be 'exp' (5.16) or 'normalised' (Phi2 of Ch. 6)")
        self.phi = stl.parse(formula, signals=SIGNALS)
        self.task = stl.task(self.phi)
        self.mdp, self.preprocess, self.beta, self.stl_reward_kind = mdp, preprocess, beta, stl_reward
        self.tau = self.task.tau
        self.episode_steps = self.task.T if episode_steps is None else episode_steps
        self.x0_low, self.x0_high = np.array(x0_low, float), np.array(x0_high, float)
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

    def streams(self) -> dict:
        return {"x0": self._x0, "noise": self._noise, "d_ca": self._ca}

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
        rho = self.monitor.robustness()          # the window before the step (Algorithm 4)
        s = self._stl_reward(rho)
        control = rewards.chapter6(self.x, a)    # (6.24) on x_k = z[tau-1] and a_k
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
        info = {"x": self.x.copy(), "u": u, "stl_reward": s, "window_robustness": rho,
                "task_robustness": self.window_min.copy()}
        reward = control if self.mdp == "tau-c" else s
        return self.observation(), reward, np.zeros(self.batch, bool), truncated, info
