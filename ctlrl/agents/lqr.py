"""Discrete-time LQR, batched over many linear models at once.

The classical baseline a control engineer would try first on Chapter 3: minimise
sum_k x_k' Q x_k + a_k' R a_k, the negative of the reward (3.2), for x' = A x + B a.
"""

from __future__ import annotations

import numpy as np


class RiccatiDidNotConverge(RuntimeError):
    pass


def solve_dare(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, tol: float = 1e-12, max_iter: int = 100_000
) -> np.ndarray:
    """Solve P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA by fixed-point iteration, batched.

    A: [N, n, n], B: [N, n, m], Q: [n, n], R: [m, m]. Returns P: [N, n, n].
    """
    P = np.broadcast_to(Q, A.shape).copy()
    At = A.transpose(0, 2, 1)
    for _ in range(max_iter):
        K = gain(A, B, R, P)
        P_next = Q + At @ P @ (A - B @ K)
        P_next = 0.5 * (P_next + P_next.transpose(0, 2, 1))
        change = np.abs(P_next - P).max(axis=(1, 2)) / np.abs(P_next).max(axis=(1, 2))
        P = P_next
        if np.all(change < tol):
            return P
    raise RiccatiDidNotConverge(f"Riccati iteration did not converge in {max_iter} steps (is (A, B) stabilisable?)")


def gain(A: np.ndarray, B: np.ndarray, R: np.ndarray, P: np.ndarray) -> np.ndarray:
    """K = (R + B'PB)^-1 B'PA, so that a = -K x. Shapes [N, m, n]."""
    BtP = B.transpose(0, 2, 1) @ P
    return np.linalg.solve(R + BtP @ B, BtP @ A)


def lqr_gain(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The infinite-horizon LQR gain K [N, m, n] for each of the N models."""
    return gain(A, B, R, solve_dare(A, B, Q, R))
