"""Each batched environment as a ``gymnasium.Env`` (a batch of one), registered on ``import ctlrl``.

    import gymnasium as gym, ctlrl
    env = gym.make("ctlrl/NCSPendulum-v0", state="output", s=2)

Defaults are each chapter's main setting; keyword arguments select the variants.
"""
from __future__ import annotations

import gymnasium
import numpy as np

from .ncs import NCSEnv
from .stl_robot import STLRobotEnv
from .xi_pendulum import XiPendulumEnv


class GymEnv(gymnasium.Env):
    """A single environment of a ctlrl batched environment, with the Gymnasium API."""

    metadata = {"render_modes": []}

    def __init__(self, factory, **kwargs):
        self._factory, self._kwargs = factory, kwargs
        self._env = factory(seeds=[0], **kwargs)
        self.observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (self._env.obs_dim,), np.float32)
        self.action_space = gymnasium.spaces.Box(self._env.action_low.astype(np.float32),
                                                 self._env.action_high.astype(np.float32), dtype=np.float32)

    @property
    def batched(self):
        return self._env

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31 - 1))
        self._env = self._factory(seeds=[seed], **self._kwargs)
        x0 = None if not options or "x0" not in options else np.asarray(options["x0"], float)[None]
        obs = self._env.reset(x0=x0)
        return obs[0].astype(np.float32), {}

    def step(self, action):
        obs, reward, terminated, truncated, info = self._env.step(np.asarray(action, float)[None])
        info = {k: np.array(v[0]) for k, v in info.items()}
        return obs[0].astype(np.float32), float(reward[0]), bool(terminated[0]), bool(truncated[0]), info


def _xi_pendulum(seeds, xi=(0.95, 5.5), **kw):
    return XiPendulumEnv(seeds, xi=xi, **kw)


def _ncs_pendulum(seeds, **kw):
    return NCSEnv(seeds, plant="pendulum", **kw)


def _ncs_lorenz(seeds, **kw):
    return NCSEnv(seeds, plant="lorenz", **kw)


ENVIRONMENTS = {
    "ctlrl/XiPendulum-v0": (_xi_pendulum, "Ch. 3 pendulum (3.14), xi = (0.95, 5.5), from (pi, 0), reward (3.2)"),
    "ctlrl/NCSPendulum-v0": (_ncs_pendulum, "Ch. 4 pendulum (4.7), random delays, extended state (4.5), tau = 10"),
    "ctlrl/NCSLorenz-v0": (_ncs_lorenz, "Ch. 4 Lorenz (4.8), random delays, extended state (4.5), tau = 10"),
    "ctlrl/STLRobot-v0": (STLRobotEnv, "Ch. 5 robot, Phi (5.25), tau-d-MDP, d_sc = 3, d_ca = 4, d = 10, pre-processed"),
}


def register() -> None:
    for env_id, (factory, _) in ENVIRONMENTS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=GymEnv, kwargs={"factory": factory},
                               max_episode_steps=None, disable_env_checker=False)


