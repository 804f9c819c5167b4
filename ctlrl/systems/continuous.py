"""The Chapter 4 plants in continuous time: pendulum (4.7) and Lorenz (4.8), with outputs (4.16)/(4.18).

Compiled with numba: a control period of the Chapter 4 plants is 64 RK4 sub-steps of
delta = 2^-10 per environment, which numpy cannot do fast for small batches (per-call
overhead dominates), so the loop over sub-steps and environments runs compiled.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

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


PENDULUM, LORENZ = 0, 1  # a plant's kind: which derivative the compiled kernel calls


@njit(cache=True)
def _deriv(kind, x, u, p, out):
    """f(x, u) of plant ``kind``; a new plant adds its derivative and a branch here."""
    if kind == PENDULUM:
        pendulum_deriv(x, u, p, out)
    else:
        lorenz_deriv(x, u, p, out)


# The kernel is one module-level function of the plant's kind, not a closure over the derivative:
# numba keys a closure's disk cache by its pickled cells, and a dispatcher pickles with a per-process
# id, so every process compiled it again (about 10 s each). Here every function the kernel calls is
# in this file, so editing any of them invalidates the cache (numba checks the defining file only).


@njit(cache=True)
def _period(kind, x, u, t0, substeps, delta, params, q_time, q_action, q_head, q_count):
    """RK4 (Appendix B) over one sampling period, the held input switching at arrival sub-steps (4.3).

    x [K, n] and u [K, m] are updated in place. Each environment has a FIFO of pending actions
    (q_time [K, Q] arrival sub-steps, q_action [K, Q, m], q_head [K], q_count [K]); at global
    sub-step t0[i] + s every action whose arrival is <= that sub-step becomes the held input
    before the RK4 step from it, so the switch happens exactly at the arrival sub-step.
    """
    n = x.shape[1]
    Q = q_time.shape[1]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    for i in range(x.shape[0]):
        xi = x[i]
        ui = u[i]
        for s in range(substeps):
            step = t0[i] + s
            while q_count[i] > 0 and q_time[i, q_head[i]] <= step:
                ui[:] = q_action[i, q_head[i]]
                q_head[i] = (q_head[i] + 1) % Q
                q_count[i] -= 1
            _deriv(kind, xi, ui, params, k1)
            for j in range(n):
                tmp[j] = xi[j] + 0.5 * delta * k1[j]
            _deriv(kind, tmp, ui, params, k2)
            for j in range(n):
                tmp[j] = xi[j] + 0.5 * delta * k2[j]
            _deriv(kind, tmp, ui, params, k3)
            for j in range(n):
                tmp[j] = xi[j] + delta * k3[j]
            _deriv(kind, tmp, ui, params, k4)
            for j in range(n):
                xi[j] += delta / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])


class Plant:
    """A continuous-time plant: its kernel, sizes, bounds, initial-state box and network encoding."""

    def __init__(self, name, kind, deriv, params, n_x, n_u, u_max, x0_low, x0_high, eval_x0):
        self.name, self.kind, self.params = name, kind, np.array(params, dtype=float)
        self.n_x, self.n_u, self.u_max = n_x, n_u, u_max
        self.x0_low, self.x0_high = np.array(x0_low, float), np.array(x0_high, float)
        self.eval_x0 = np.array(eval_x0, float)
        self.deriv = deriv

    def period(self, x, u, t0, substeps, delta, params, q_time, q_action, q_head, q_count) -> None:
        """One sampling period of K environments in place (the kernel above)."""
        _period(self.kind, x, u, t0, substeps, delta, params, q_time, q_action, q_head, q_count)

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
    return Plant(
        "pendulum", PENDULUM, pendulum_deriv, (g, kappa), 2, 1, 2.0, (-math.pi, -3.0), (math.pi, 3.0), (math.pi, 0.0)
    )


def lorenz(p1: float = 10.0, p2: float = 28.0, p3: float = 8.0 / 3.0) -> Plant:
    return Plant(
        "lorenz", LORENZ, lorenz_deriv, (p1, p2, p3), 3, 2, 7.0, (-15, -15, 10.0), (15, 15, 50.0), (9.0, -9.0, 18.0)
    )
