"""Exploration noise: the discrete Ornstein-Uhlenbeck process (Secs. 3.3, 4.3, 5.5) with the Chapter 4
schedules (4.9)/(4.10), and Gaussian noise."""

from __future__ import annotations

import numpy as np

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
        import torch  # here, not at the top: the spec loader reads NOISES without torch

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


def pendulum_schedule(episode: int, sigma: float) -> tuple[float, float]:
    """(4.9): p_N = sigma (0.3) throughout; from episode 400 on the generated noise is weighted by 400 / ep."""
    return sigma, 1.0 if episode <= 400 else 400.0 / episode


def lorenz_schedule(episode: int, sigma: float) -> tuple[float, float]:
    """(4.10) and the text around it: p_N = 0.5 before the 50th episode, then sigma (0.3); the generated
    noise doubled before the 400th episode, then weighted by 800 / ep (2 at ep = 400: continuous)."""
    p_n = 0.5 if episode < 50 else sigma
    return p_n, 2.0 if episode < 400 else 800.0 / episode


def constant_schedule(episode: int, sigma: float) -> tuple[float, float]:
    return sigma, 1.0


# The ``noise`` choices of the training loop: the process and, for Chapter 4, its schedule over episodes
# (1-based, as the text counts them). "Weight the generated noise" is read as scaling the OU process's
# output eps'_k = w eps_k, not its state: the process itself runs with p_N alone (README notes).
SCHEDULES = {
    "ou": constant_schedule,
    "ou-4.9": pendulum_schedule,
    "ou-4.10": lorenz_schedule,
    "gaussian": constant_schedule,
}
NOISES = (*SCHEDULES, "none")
