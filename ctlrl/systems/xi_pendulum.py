"""The Chapter 3 pendulum (3.14) with uncertain parameters xi = (xi1, xi2), batched.

Every function takes arrays with a leading batch axis: a batch of B systems, each with its own
xi, steps in one call. The 450 systems of Xi_plot are one batch.
"""

from __future__ import annotations

import numpy as np

G = 9.81
DT = 2.0**-4
R1 = np.diag([1.0, 0.1])  # reward weights of (3.2), Sec. 3.3
R2 = 10.0
GOOD_SCORE = -2000.0  # "performs well" iff G > -2000 (Sec. 3.3)


def wrap_angle(theta: np.ndarray) -> np.ndarray:
    """Wrap into (-pi, pi] with arctan2, as the authors' code does (DESIGN: facts, Ch. 3)."""
    return np.arctan2(np.sin(theta), np.cos(theta))


def step(x: np.ndarray, a: np.ndarray, xi: np.ndarray, g: float = G, dt: float = DT) -> np.ndarray:
    """One Euler step of (3.14). x: [B, 2], a: [B] (already in A = [-1, 1]), xi: [B, 2]."""
    x1, x2 = x[:, 0], x[:, 1]
    nx1 = x1 + dt * x2
    nx2 = x2 + dt * (g * np.sin(x1) - xi[:, 0] * x2 + xi[:, 1] * a)
    return np.stack([wrap_angle(nx1), nx2], axis=-1)


def reward(x: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(3.2) with x* = 0, R1 = diag(1, 0.1), R2 = 10: -x'R1x - a'R2a, per batch element."""
    return -(R1[0, 0] * x[:, 0] ** 2 + R1[1, 1] * x[:, 1] ** 2) - R2 * a**2


def linearised(xi: np.ndarray, g: float = G, dt: float = DT) -> tuple[np.ndarray, np.ndarray]:
    """(3.14) linearised at the origin: x' = A x + B a, batched over xi: A [B,2,2], B [B,2,1]."""
    n = xi.shape[0]
    A = np.zeros((n, 2, 2))
    A[:, 0, 0] = 1.0
    A[:, 0, 1] = dt
    A[:, 1, 0] = dt * g
    A[:, 1, 1] = 1.0 - dt * xi[:, 0]
    B = np.zeros((n, 2, 1))
    B[:, 1, 0] = dt * xi[:, 1]
    return A, B


def rollout_score(policy, xi: np.ndarray, x: np.ndarray, steps: int, g: float = G, dt: float = DT):
    """Run ``steps`` steps of (3.14) under ``policy(x) -> a``; return (x_end, sum of rewards).

    The sum covers R(x_k, mu(x_k)) for the ``steps`` states visited before x_end; the score
    (3.15) over k = 0..1000 is 1000 such steps plus the reward of the final state (see
    ``terminal_reward``).
    """
    total = np.zeros(x.shape[0])
    for _ in range(steps):
        a = np.clip(policy(x), -1.0, 1.0)
        total += reward(x, a)
        x = step(x, a, xi, g, dt)
    return x, total


def terminal_reward(policy, x: np.ndarray) -> np.ndarray:
    """R(x_K, mu(x_K)): the last term of the score (3.15), whose sum runs to k = K inclusive."""
    return reward(x, np.clip(policy(x), -1.0, 1.0))
