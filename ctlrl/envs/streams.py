"""Per-environment random streams, drawn in blocks so that a batch needs no Python loop per step.

Element i of a batch owns its generators (one per purpose: initial states, process noise,
delays, ...), spawned from its own seed, so element i of a batch of K draws exactly what it
would draw alone, and turning one source of randomness on or off never shifts another.
Draws come from pre-drawn blocks [K, block, n]; the loop over K happens once per block.
"""

from __future__ import annotations

import hashlib

import numpy as np

BLOCK = 1024


def purpose_words(purpose: str) -> list[int]:
    """The whole purpose, hashed (sha256) into eight 32-bit words: distinct purposes never share a stream."""
    digest = hashlib.sha256(purpose.encode()).digest()
    return [int.from_bytes(digest[i : i + 4], "little") for i in range(0, 32, 4)]


class Stream:
    """One purpose's random numbers for K environments: normal, uniform or integer draws of width n."""

    def __init__(self, seeds: list[int], purpose: str, kind: str, n: int, low=0, high=1):
        self.kind, self.n, self.low, self.high = kind, n, low, high
        tag = purpose_words(purpose)
        self.gens = [np.random.Generator(np.random.PCG64(np.random.SeedSequence([int(s), *tag]))) for s in seeds]
        self._buf = np.empty((len(seeds), 0, n))
        self._pos = np.zeros(len(seeds), dtype=np.int64)

    def _refill(self, rows: np.ndarray) -> None:
        if self._buf.shape[1] == 0:
            self._buf = np.empty((len(self.gens), BLOCK, self.n))
            rows = np.arange(len(self.gens))
        for i in rows:
            g = self.gens[i]
            if self.kind == "normal":
                self._buf[i] = g.standard_normal((BLOCK, self.n))
            elif self.kind == "uniform":
                self._buf[i] = g.uniform(self.low, self.high, (BLOCK, self.n))
            else:
                self._buf[i] = g.integers(self.low, self.high, (BLOCK, self.n), endpoint=True)
            self._pos[i] = 0

    def draw(self, mask: np.ndarray | None = None) -> np.ndarray:
        """One draw of width n for every environment (or only those where ``mask``): [K, n]."""
        rows = np.arange(len(self.gens)) if mask is None else np.flatnonzero(mask)
        empty = rows[self._pos[rows] >= self._buf.shape[1]] if self._buf.shape[1] else rows
        if len(empty):
            self._refill(empty)
        out = np.zeros((len(self.gens), self.n))
        out[rows] = self._buf[rows, self._pos[rows]]
        self._pos[rows] += 1
        return out

    def state(self) -> dict:
        """Everything needed to continue the stream exactly, as tensors and ints (checkpoints load weights_only)."""
        import torch  # here, not at the top: environments load without torch (spec loading, ``ctlrl list``)

        return {
            "gens": [g.bit_generator.state for g in self.gens],
            "buf": torch.from_numpy(self._buf.copy()),
            "pos": torch.from_numpy(self._pos.copy()),
        }

    def load(self, state: dict) -> None:
        for g, s in zip(self.gens, state["gens"]):
            g.bit_generator.state = s
        self._buf, self._pos = state["buf"].numpy().copy(), state["pos"].numpy().copy()
