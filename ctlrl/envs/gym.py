"""Each registered system as a ``gymnasium.Env`` (a batch of one), registered on ``import ctlrl`` by the
string entry point ``ctlrl.envs.gym:GymEnv`` (envs/registry.py), so the registry never imports this module.

    import gymnasium as gym, ctlrl
    env = gym.make("ctlrl/NCSPendulum-v0", state="output", s=2)

Keyword arguments are the system's ``params`` (experiments.yaml's ``system.params``); their
defaults are each chapter's main setting, and an unknown one raises at ``make``.
"""

from __future__ import annotations

import gymnasium
import numpy as np

from .registry import lookup


class GymEnv(gymnasium.Env):
    """A single environment of a registered ctlrl system (envs/registry.System), with the Gymnasium API."""

    metadata = {"render_modes": []}

    def __init__(self, system: str, **params):
        self._system = lookup(system)
        self._params = self._system.entry.resolve(params)
        self._env = self._system.make([0], self._params)
        self.observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (self._env.obs_dim,), np.float32)
        self.action_space = gymnasium.spaces.Box(
            self._env.action_low.astype(np.float32), self._env.action_high.astype(np.float32), dtype=np.float32
        )

    @property
    def batched(self):
        return self._env

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31 - 1))
        self._env = self._system.make([seed], self._params)
        x0 = None if not options or "x0" not in options else np.asarray(options["x0"], float)[None]
        obs = self._env.reset(x0=x0)
        return obs[0].astype(np.float32), {}

    def step(self, action):
        obs, reward, terminated, truncated, info = self._env.step(np.asarray(action, float)[None])
        info = {k: np.array(v[0]) for k, v in info.items()}
        return obs[0].astype(np.float32), float(reward[0]), bool(terminated[0]), bool(truncated[0]), info
