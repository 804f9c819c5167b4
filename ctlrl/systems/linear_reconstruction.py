"""Appendix A: the state of an observable linear system from past inputs and outputs, x_k = M_u u + M_y y (A-10)."""

from __future__ import annotations

import numpy as np


def discretise(Ac: np.ndarray, Bc: np.ndarray, dt: float, terms: int = 40) -> tuple[np.ndarray, np.ndarray]:
    """A_d = exp(Ac dt), B_d = int_0^dt exp(Ac s) ds Bc, by the block-matrix exponential (series + squaring)."""
    n, m = Bc.shape
    big = np.zeros((n + m, n + m))
    big[:n, :n], big[:n, n:] = Ac * dt, Bc * dt
    squarings = max(0, int(np.ceil(np.log2(max(np.abs(big).sum(1).max(), 1e-16)))) + 1)
    scaled = big / 2**squarings
    term, exp = np.eye(n + m), np.eye(n + m)
    for k in range(1, terms):
        term = term @ scaled / k
        exp = exp + term
    for _ in range(squarings):
        exp = exp @ exp
    return exp[:n, :n], exp[:n, n:]


def reconstruction_matrices(Ad: np.ndarray, Bd: np.ndarray, Cd: np.ndarray, s: int) -> tuple[np.ndarray, np.ndarray]:
    """M_u, M_y of (A-10) for s past steps, with M_c, M_o, T of (A-5)/(A-6) and M_o^+ of (A-8).

    u = [u_{k-1}; ...; u_{k-s}] and y = [y_{k-1}; ...; y_{k-s}] (newest first).
    """
    n, m = Bd.shape
    p = Cd.shape[0]
    powers = [np.linalg.matrix_power(Ad, i) for i in range(s + 1)]
    Mc = np.hstack([powers[i] @ Bd for i in range(s)])  # [B, AB, ..., A^{s-1}B]
    Mo = np.vstack([Cd @ powers[s - 1 - r] for r in range(s)])  # rows y_{k-1} .. y_{k-s}
    T = np.zeros((s * p, s * m))
    for r in range(s):  # y_{k-1-r} depends on u_{k-2-r}, ..., u_{k-s}
        for c in range(r + 1, s):
            T[r * p : (r + 1) * p, c * m : (c + 1) * m] = Cd @ powers[c - r - 1] @ Bd
    if np.linalg.matrix_rank(Mo) < n:
        raise ValueError(f"s = {s} is below the observability index: M_o has rank {np.linalg.matrix_rank(Mo)} < {n}")
    Mo_plus = np.linalg.solve(Mo.T @ Mo, Mo.T)
    My = powers[s] @ Mo_plus
    Mu = Mc - powers[s] @ Mo_plus @ T
    return Mu, My


def reconstruct(Mu: np.ndarray, My: np.ndarray, u_past: np.ndarray, y_past: np.ndarray) -> np.ndarray:
    """(A-10): x_k from u_past [s, m] and y_past [s, p], each newest first."""
    return Mu @ u_past.reshape(-1) + My @ y_past.reshape(-1)
