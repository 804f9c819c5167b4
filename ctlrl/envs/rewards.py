"""Every reward of the dissertation, batched over a leading axis, each with its equation number.

m(v) = max(|v|, v^2) is the penalty shape of Chapter 4. Arguments are raw quantities (angles
and positions as the plant has them), never the network encodings.
"""

from __future__ import annotations

import numpy as np

from ..stl.rl import normalised_stl_reward, stl_reward  # (5.15)/(5.16) and the Phi2 form  # noqa: F401
from ..systems.xi_pendulum import reward as chapter3_reward  # (3.2)  # noqa: F401


def m(v: np.ndarray) -> np.ndarray:
    """max(|v|, v^2), elementwise."""
    return np.maximum(np.abs(v), v * v)


def pendulum_latest(x: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(4.11): -(m(x1) + 0.1 m(x2)) - m(a1)."""
    return -(m(x[:, 0]) + 0.1 * m(x[:, 1])) - m(a[:, 0])


def pendulum_extended(x: np.ndarray, past_actions: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(4.12), and (4.15) for any tau: (4.11) - 0.05 sum_l m(a_{k-l}) over the tau past actions [K, tau, 1]."""
    return pendulum_latest(x, a) - 0.05 * m(past_actions).sum(axis=(1, 2))


def pendulum_output(outputs: np.ndarray, past_actions: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(4.17): -sum_m m(y_{k-m}) over the s+1 outputs [K, s+1, 1] - 0.05 sum m(past actions) - m(a1)."""
    return -m(outputs).sum(axis=(1, 2)) - 0.05 * m(past_actions).sum(axis=(1, 2)) - m(a[:, 0])


def _lorenz_action(a: np.ndarray) -> np.ndarray:
    return 1.5 * m(a[:, 0]) + 2.5 * m(a[:, 1])


def lorenz_latest(x: np.ndarray, a: np.ndarray, x_next: np.ndarray) -> np.ndarray:
    """(4.13): -(m(dx1) + m(dx2) + 8 m(dx3)) - (1.5 m(a1) + 2.5 m(a2)), d = x' - x, on the x_k the caller
    passes (NCSEnv passes the text's x_k = [x1, x2, 0.1 x3])."""
    d = x_next - x
    return -(m(d[:, 0]) + m(d[:, 1]) + 8.0 * m(d[:, 2])) - _lorenz_action(a)


def lorenz_extended(x: np.ndarray, past_actions: np.ndarray, a: np.ndarray, x_next: np.ndarray) -> np.ndarray:
    """(4.14): (4.13) - 0.15 sum m over the past actions of z [K, tau, 2]."""
    return lorenz_latest(x, a, x_next) - 0.15 * m(past_actions).sum(axis=(1, 2))


def lorenz_output(outputs: np.ndarray, past_actions: np.ndarray, a: np.ndarray, outputs_next: np.ndarray) -> np.ndarray:
    """(4.19): -sum over the s+1 output slots of (m(dy1) + 8 m(dy2)) - 0.15 sum m(past actions) - action terms."""
    d = outputs_next - outputs
    return (
        -(m(d[..., 0]) + 8.0 * m(d[..., 1])).sum(axis=1) - 0.15 * m(past_actions).sum(axis=(1, 2)) - _lorenz_action(a)
    )


def area(x: np.ndarray, low: float = 0.5, high: float = 4.5) -> np.ndarray:
    """(6.25): min(x - 0.5, 4.5 - x, y - 0.5, 4.5 - y, 0): negative outside the working area Omega."""
    return np.minimum.reduce([x[:, 0] - low, high - x[:, 0], x[:, 1] - low, high - x[:, 1], np.zeros(len(x))])


def fuel(a: np.ndarray) -> np.ndarray:
    """(6.26): -||a||^2."""
    return -(a * a).sum(axis=1)


def chapter6(x: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(6.24): R_x(z[tau-1]) + R_a(a)."""
    return area(x) + fuel(a)
