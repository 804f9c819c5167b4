"""The two-wheeled robot of Chapters 5 and 6, (5.24)/(6.21), batched."""

from __future__ import annotations

import numpy as np

DT = 0.1  # Delta
NOISE = 0.01  # Delta_w = 0.01 I_3


def step(x: np.ndarray, u: np.ndarray, noise: np.ndarray, dt: float = DT, noise_scale: float = NOISE) -> np.ndarray:
    """x' = x + dt [u0 cos th, u0 sin th, u1] + noise_scale w, w ~ N(0, I3) given as ``noise`` [K, 3].

    The heading is wrapped into [-pi, pi) after every step (the authors' code; without it no
    seed learned in a check run here, see REPRODUCTION.md).
    """
    th = x[:, 2]
    nxt = x + dt * np.stack([u[:, 0] * np.cos(th), u[:, 0] * np.sin(th), u[:, 1]], -1) + noise_scale * noise
    nxt[:, 2] = (nxt[:, 2] + np.pi) % (2 * np.pi) - np.pi
    return nxt
