"""Fixed-length histories of actions, outputs or states for K environments (newest first)."""

from __future__ import annotations

import numpy as np


class History:
    """items[:, 0] is the newest, items[:, L-1] the oldest; push shifts by one (L <= a few hundred)."""

    def __init__(self, batch: int, length: int, width: int):
        self.items = np.zeros((batch, length, width))

    @property
    def length(self) -> int:
        return self.items.shape[1]

    def fill(self, value: np.ndarray, mask: np.ndarray) -> None:
        """Every slot of the masked environments := value [K, width] (or a scalar)."""
        v = np.broadcast_to(value, (self.items.shape[0], self.items.shape[2]))
        self.items[mask] = v[mask][:, None, :]

    def push(self, value: np.ndarray) -> None:
        if self.length:
            self.items[:, 1:] = self.items[:, :-1]
            self.items[:, 0] = value

    def flat(self) -> np.ndarray:
        """[K, L * width], newest first: [v_k, v_{k-1}, ...]."""
        return self.items.reshape(len(self.items), -1)
