"""The Chapter 4 plants in continuous time: pendulum (4.7) and Lorenz (4.8), with outputs (4.16)/(4.18)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .rk4 import make_period_kernel

DELTA = 2.0**-10  # RK4 step (Appendix B)
PERIOD = 2.0**-4  # sampling period Delta
SUBSTEPS = 64


@njit(cache=True)
def pendulum_deriv(x, u, p, out):
    """(4.7): x1' = x2, x2' = g sin x1 - kappa x2 + u;  p = (g, kappa)."""
    out[0] = x[1]
    out[1] = p[0] * math.sin(x[0]) - p[1] * x[1] + u[0]


@njit(cache=True)
def lorenz_deriv(x, u, p, out):
    """(4.8) with B = [[1, 0], [2, 0], [0, 3]];  p = (p1, p2, p3)."""
    out[0] = p[0] * (x[1] - x[0]) + u[0]
    out[1] = -x[0] * x[2] + p[1] * x[0] - x[1] + 2.0 * u[0]
    out[2] = x[0] * x[1] - p[2] * x[2] + 3.0 * u[1]


class Plant:
    """A continuous-time plant: its kernel, sizes, bounds, initial-state box and network encoding."""

    def __init__(self, name, deriv, params, n_x, n_u, u_max, x0_low, x0_high, eval_x0):
        self.name, self.params = name, np.array(params, dtype=float)
        self.n_x, self.n_u, self.u_max = n_x, n_u, u_max
        self.x0_low, self.x0_high = np.array(x0_low, float), np.array(x0_high, float)
        self.eval_x0 = np.array(eval_x0, float)
        self.deriv = deriv
        self.period = make_period_kernel(deriv)

    def encode(self, x: np.ndarray) -> np.ndarray:
        """What the networks see (Sec. 4.3.1)."""
        if self.name == "pendulum":  # (sin x1, cos x1, x2), as Gymnasium's Pendulum (the text's OCR: '-sin x1 cos x1')
            return np.stack([np.sin(x[:, 0]), np.cos(x[:, 0]), x[:, 1]], -1)
        return x * np.array([1.0, 1.0, 0.1])  # Lorenz: [x1, x2, 0.1 x3]

    def output(self, x: np.ndarray) -> np.ndarray:
        """y_k = h(x(k Delta)): (4.16) y = x1 for the pendulum, (4.18) y = [x1, 0.1 x3] for Lorenz."""
        if self.name == "pendulum":
            return x[:, :1].copy()
        return np.stack([x[:, 0], 0.1 * x[:, 2]], -1)

    def observe(self, x: np.ndarray) -> np.ndarray:
        """The state as the sensor reports it: the pendulum angle wrapped into [-pi, pi)."""
        x = x.copy()
        if self.name == "pendulum":
            x[:, 0] = (x[:, 0] + math.pi) % (2 * math.pi) - math.pi
        return x


def pendulum(g: float = 9.81, kappa: float = 0.05) -> Plant:
    return Plant("pendulum", pendulum_deriv, (g, kappa), 2, 1, 2.0, (-math.pi, -3.0), (math.pi, 3.0), (math.pi, 0.0))


def lorenz(p1: float = 10.0, p2: float = 28.0, p3: float = 8.0 / 3.0) -> Plant:
    return Plant(
        "lorenz", lorenz_deriv, (p1, p2, p3), 3, 2, 7.0, (-15.0, -15.0, 10.0), (15.0, 15.0, 50.0), (9.0, -9.0, 18.0)
    )
