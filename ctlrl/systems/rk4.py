"""RK4 (Appendix B) over one sampling period, with the held input switching at arrival sub-steps (4.3).

Compiled with numba: a control period of the Chapter 4 plants is 64 RK4 sub-steps of
delta = 2^-10 per environment, which numpy cannot do fast for small batches (per-call
overhead dominates), so the loop over sub-steps and environments runs compiled.
"""

from __future__ import annotations

import numpy as np


def make_period_kernel(deriv):
    """Build ``period(x, u, t0, substeps, delta, params, q_time, q_action, q_head, q_count)`` for ``deriv``.

    x [K, n] and u [K, m] are updated in place. Each environment has a FIFO of pending actions
    (q_time [K, Q] arrival sub-steps, q_action [K, Q, m], q_head [K], q_count [K]); at global
    sub-step t0[i] + s every action whose arrival is <= that sub-step becomes the held input
    before the RK4 step from it, so the switch happens exactly at the arrival sub-step.
    """
    from numba import njit  # here: numba costs 0.4 s to import, and only the Chapter 4 plants need it

    @njit(cache=True)
    def period(x, u, t0, substeps, delta, params, q_time, q_action, q_head, q_count):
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
                deriv(xi, ui, params, k1)
                for j in range(n):
                    tmp[j] = xi[j] + 0.5 * delta * k1[j]
                deriv(tmp, ui, params, k2)
                for j in range(n):
                    tmp[j] = xi[j] + 0.5 * delta * k2[j]
                deriv(tmp, ui, params, k3)
                for j in range(n):
                    tmp[j] = xi[j] + delta * k3[j]
                deriv(tmp, ui, params, k4)
                for j in range(n):
                    xi[j] += delta / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])

    return period


class ActionQueue:
    """Pending (arrival sub-step, action) pairs of K environments, in arrival order."""

    def __init__(self, batch: int, n_u: int, capacity: int = 32):
        self.time = np.zeros((batch, capacity), dtype=np.int64)
        self.action = np.zeros((batch, capacity, n_u))
        self.head = np.zeros(batch, dtype=np.int64)
        self.count = np.zeros(batch, dtype=np.int64)

    def reset(self, mask: np.ndarray) -> None:
        self.head[mask] = 0
        self.count[mask] = 0

    def push(self, arrival: np.ndarray, action: np.ndarray) -> None:
        """Append one action per environment; arrivals must not decrease (Appendix C's order)."""
        Q = self.time.shape[1]
        if np.any(self.count >= Q):
            raise OverflowError("more pending actions than the queue holds")
        rows = np.arange(len(arrival))
        slot = (self.head + self.count) % Q
        self.time[rows, slot] = arrival
        self.action[rows, slot] = action
        self.count += 1
