"""The batched environment interface every ctlrl agent trains on.

K environments step together: ``reset(mask)`` restarts the masked ones and returns all
observations [K, obs_dim]; ``step(actions [K, act_dim])`` returns (obs, reward, terminated,
truncated, info) with arrays over K. Environment i draws its randomness from streams seeded by
``seeds[i]`` alone, so it behaves the same in any batch.
"""
from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class BatchedEnv(ABC):
    obs_dim: int
    act_dim: int
    action_low: np.ndarray
    action_high: np.ndarray
    episode_steps: int

    def __init__(self, seeds):
        self.seeds = [int(s) for s in seeds]
        self.batch = len(self.seeds)
        self.k = np.zeros(self.batch, dtype=np.int64)

    def _mask(self, mask) -> np.ndarray:
        return np.ones(self.batch, bool) if mask is None else np.asarray(mask, bool)

    def streams(self) -> dict:
        """The random streams whose state a checkpoint must keep (at an episode boundary)."""
        return {}

    def clip_action(self, a: np.ndarray) -> np.ndarray:
        a = np.asarray(a, dtype=float).reshape(self.batch, self.act_dim)
        return np.clip(a, self.action_low, self.action_high)

    @abstractmethod
    def reset(self, mask=None, x0=None) -> np.ndarray:
        """Restart the masked environments (all when None), from x0 if given; observations [K, obs_dim]."""

    @abstractmethod
    def step(self, action):
        """(obs, reward, terminated, truncated, info) for actions [K, act_dim]."""
