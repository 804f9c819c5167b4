"""A replay buffer [K, capacity, ...] on the training device, sampled independently per seed."""
from __future__ import annotations

import numpy as np
import torch

from ..envs.streams import Stream


class Replay:
    def __init__(self, seeds: list[int], capacity: int, fields: dict[str, int], device: str = "cpu"):
        self.K, self.capacity, self.device = len(seeds), capacity, device
        self.data = {k: torch.zeros(self.K, capacity, d, device=device) for k, d in fields.items()}
        self.ptr, self.size = 0, 0
        self._seeds = seeds
        self._streams: dict[int, Stream] = {}
        self._rows = torch.arange(self.K, device=device)[:, None]

    def add(self, **values: np.ndarray) -> None:
        """One transition per seed: each value [K, dim]."""
        for k, v in values.items():
            self.data[k][:, self.ptr] = torch.as_tensor(np.asarray(v, np.float32).reshape(self.K, -1), device=self.device)
        self.ptr = (self.ptr + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, batch: int) -> dict[str, torch.Tensor]:
        """batch transitions per seed, each seed drawing its own indices from its own stream: [K, batch, dim]."""
        if batch not in self._streams:
            self._streams[batch] = Stream(self._seeds, f"replay-{batch}", "uniform", batch)
        u = self._streams[batch].draw()
        idx = torch.as_tensor(np.minimum((u * self.size).astype(np.int64), self.size - 1), device=self.device)
        return {k: v[self._rows, idx] for k, v in self.data.items()}

    def state(self) -> dict:
        return {"data": {k: v[:, :self.size].clone() for k, v in self.data.items()}, "ptr": self.ptr, "size": self.size,
                "streams": {b: s.state() for b, s in self._streams.items()}}

    def load(self, state: dict) -> None:
        self.ptr, self.size = int(state["ptr"]), int(state["size"])
        for k, v in state["data"].items():
            self.data[k][:, :self.size] = v.to(self.device)
        for b, s in state["streams"].items():
            self._streams[int(b)] = Stream(self._seeds, f"replay-{int(b)}", "uniform", int(b))
            self._streams[int(b)].load(s)
