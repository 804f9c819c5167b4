"""Network delays: the Chapter 4 process of Appendix C and the discrete action delays of Chapter 5.

Chapter 4 delays are integer numbers of RK4 sub-steps delta (tau = eps delta, eps ~ DU(192, 320)
for Delta = 2^-4, delta = 2^-10), so an action's arrival falls exactly on a sub-step.
"""

from __future__ import annotations

import numpy as np


def repair_order(
    eps_sc: np.ndarray, eps_ca: np.ndarray, prev_sc: np.ndarray, prev_ca: np.ndarray, period: int, first: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Appendix C: keep outputs and actions in order, in sub-steps (period = Delta / delta).

    Condition 1 needs tau_sc,k+1 >= tau_sc,k - Delta; if a sample breaks it, tau_sc,k+1 =
    tau_sc,k - Delta + delta. Condition 2 needs tau_ca,k+1 >= tau_ca,k - hat tau_sc,k with
    hat tau_sc,k = tau_sc,k+1 - (tau_sc,k - Delta) (after the first repair); if broken,
    tau_ca,k+1 = tau_ca,k - hat tau_sc,k + delta. ``first`` marks k = 0 (nothing to repair).
    """
    sc = np.where(~first & (eps_sc < prev_sc - period), prev_sc - period + 1, eps_sc)
    hat_sc = sc - (prev_sc - period)
    ca = np.where(~first & (eps_ca < prev_ca - hat_sc), prev_ca - hat_sc + 1, eps_ca)
    return sc, ca


class Chapter4Delays:
    """Arrival sub-steps of each action for K environments under the Appendix C process.

    ``arrival(k, draws)`` returns, for the action a_k decided on x(k Delta), the global sub-step
    index k*period + eps_sc,k + eps_ca,k at which the actuator switches to it (4.3). With
    ``enabled`` False every action arrives at once (the no-delay baselines of Figs 4.6/4.9).
    """

    def __init__(self, batch: int, period: int = 64, low: int = 192, high: int = 320, enabled: bool = True):
        self.period, self.low, self.high, self.enabled = period, low, high, enabled
        self.prev_sc = np.zeros(batch, dtype=np.int64)
        self.prev_ca = np.zeros(batch, dtype=np.int64)

    def arrival(self, k: np.ndarray, eps: np.ndarray) -> np.ndarray:
        """k [K] step indices, eps [K, 2] raw DU(low, high) draws -> arrival sub-steps [K]."""
        k = np.asarray(k, dtype=np.int64)
        if not self.enabled:
            return k * self.period
        sc, ca = repair_order(
            eps[:, 0].astype(np.int64), eps[:, 1].astype(np.int64), self.prev_sc, self.prev_ca, self.period, k == 0
        )
        self.prev_sc, self.prev_ca = sc, ca
        return k * self.period + sc + ca


# P(d_ca = 1..5) of Sec. 5.6
RANDOM_CA_PROBS = (1 / 4, 1 / 2, 1 / 8, 1 / 12, 1 / 24)


class ActionDelay:
    """The discrete-time actuator of Chapter 5: u_t = the latest action that has arrived, 0 before.

    Action a_k arrives at t = k + d_sc + d_ca,k. With a constant d_ca this is u_t =
    a_{t - d_sc - d_ca} (5.6); with d_ca drawn per action (Sec. 5.6) an action that arrives
    after a newer one is dropped and the newest arrived action is held. Batched over K.
    """

    def __init__(self, batch: int, n_u: int, d_sc: int, d_ca: int | None, capacity: int = 32):
        self.d_sc, self.d_ca, self.capacity = d_sc, d_ca, capacity
        self.arrive = np.full((batch, capacity), -1, dtype=np.int64)
        self.index = np.full((batch, capacity), -1, dtype=np.int64)
        self.action = np.zeros((batch, capacity, n_u))
        self.held = np.zeros((batch, n_u))
        self.held_index = np.full(batch, -1, dtype=np.int64)

    def reset(self, mask: np.ndarray) -> None:
        self.arrive[mask] = -1
        self.index[mask] = -1
        self.held[mask] = 0.0
        self.held_index[mask] = -1

    def send(self, k: np.ndarray, a: np.ndarray, d_ca: np.ndarray | None = None) -> None:
        """Action a_k [K, n_u] leaves the controller; d_ca [K] per action when the delay is random."""
        delay = np.full(len(k), self.d_ca) if d_ca is None else d_ca
        slot = k % self.capacity
        rows = np.arange(len(k))
        self.arrive[rows, slot] = k + self.d_sc + delay
        self.index[rows, slot] = k
        self.action[rows, slot] = a

    def input(self, t: np.ndarray) -> np.ndarray:
        """u_t [K, n_u]: switch to the newest action arriving at t if it is newer than the held one."""
        arriving = self.arrive == t[:, None]
        newest = np.where(arriving, self.index, -1).max(axis=1)
        switch = newest > self.held_index
        if switch.any():
            rows = np.flatnonzero(switch)
            slot = newest[rows] % self.capacity
            self.held[rows] = self.action[rows, slot]
            self.held_index[rows] = newest[rows]
        return self.held.copy()


def sample_random_ca(uniform01: np.ndarray) -> np.ndarray:
    """Inverse-CDF draw of d_ca in 1..5 with the probabilities of Sec. 5.6 from U(0,1) draws [K]."""
    cdf = np.cumsum(RANDOM_CA_PROBS)
    cdf[-1] = 1.0
    return 1 + np.searchsorted(cdf, uniform01, side="right")
