"""The pending actions of K networked plants: (arrival sub-step, action) pairs in arrival order (4.3)."""

from __future__ import annotations

import numpy as np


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
