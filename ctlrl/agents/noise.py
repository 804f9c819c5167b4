"""Exploration noise: the discrete Ornstein-Uhlenbeck forms and schedules of the text, Gaussian."""
from __future__ import annotations

import numpy as np
import torch

from ..envs.streams import Stream


class OUNoise:
    """eps_{k+1} = eps_k + theta (mu - eps_k) + sigma N(0, 1), eps_0 = 0 (Secs. 3.3, 4.3, 5.5), per seed."""

    def __init__(self, seeds, dim: int, theta: float = 0.15, mu: float = 0.0, sigma: float = 0.3, purpose="ou"):
        self.theta, self.mu, self.sigma = theta, mu, sigma
        self.stream = Stream(seeds, purpose, "normal", dim)
        self.eps = np.zeros((len(seeds), dim))

    def reset(self, mask=None) -> None:
        self.eps[slice(None) if mask is None else np.asarray(mask, bool)] = 0.0

    def sample(self, sigma: float | None = None) -> np.ndarray:
        s = self.sigma if sigma is None else sigma
        self.eps = self.eps + self.theta * (self.mu - self.eps) + s * self.stream.draw()
        return self.eps.copy()

    def state(self) -> dict:
        return {"eps": torch.from_numpy(self.eps.copy()), "stream": self.stream.state()}

    def load(self, state: dict) -> None:
        self.eps = state["eps"].numpy().copy()
        self.stream.load(state["stream"])


class GaussianNoise:
    def __init__(self, seeds, dim: int, sigma: float, purpose="gauss"):
        self.sigma, self.stream = sigma, Stream(seeds, purpose, "normal", dim)

    def reset(self, mask=None) -> None:
        pass

    def sample(self, sigma: float | None = None) -> np.ndarray:
        return (self.sigma if sigma is None else sigma) * self.stream.draw()

    def state(self) -> dict:
        return {"stream": self.stream.state()}

    def load(self, state: dict) -> None:
        self.stream.load(state["stream"])


def stage2_scale(k: int, start: float = 0.1, until: int = 400) -> float:
    """(3.17): 0.1 max(400 - k, 0) / 400, the weight of N(0, 1) stage-2 noise at step k."""
    return start * max(until - k, 0) / until


def pendulum_episode_weight(episode: int) -> float:
    """(4.9): after 400 episodes the OU noise is weighted by 400 / ep."""
    return 1.0 if episode <= 400 else 400.0 / episode


def lorenz_noise(episode: int) -> tuple[float, float]:
    """(4.10) and the text around it: (p_N, weight) for the Lorenz OU noise at an episode."""
    p_n = 0.5 if episode < 50 else 0.3
    weight = 2.0 if episode < 400 else 800.0 / episode
    return p_n, weight
