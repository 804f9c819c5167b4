"""A replay buffer [K, capacity, ...] on the training device, sampled independently per seed."""

from __future__ import annotations

import numpy as np
import torch

from ..envs.streams import Stream


class Replay:
    """All fields live side by side in one tensor [K, capacity, sum of widths], so a sample is one gather."""

    def __init__(
        self, seeds: list[int], capacity: int, fields: dict[str, int], device: str = "cpu", purpose: str = "replay"
    ):
        self.K, self.capacity, self.device = len(seeds), capacity, device
        self.fields, offset = {}, 0
        for name, width in fields.items():
            self.fields[name] = (offset, offset + width)
            offset += width
        self.storage = torch.zeros(self.K, capacity, offset, device=device)
        self.ptr, self.size = 0, 0
        self._seeds, self.purpose = seeds, purpose  # each buffer samples from its own streams
        self._streams: dict[int, Stream] = {}
        self._rows = torch.arange(self.K, device=device)[:, None]

    def add(self, **values: np.ndarray) -> None:
        """One transition per seed: each value [K, width]."""
        row = np.concatenate([np.asarray(values[name], np.float32).reshape(self.K, -1) for name in self.fields], axis=1)
        self.storage[:, self.ptr] = torch.from_numpy(row).to(self.device)
        self.ptr = (self.ptr + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def extend(self, **values: np.ndarray) -> None:
        """n transitions per seed at once: each value [K, n, width] (n within the free capacity)."""
        rows = np.concatenate(
            [np.asarray(values[name], np.float32).reshape(self.K, -1, b - a) for name, (a, b) in self.fields.items()],
            axis=2,
        )
        n = rows.shape[1]
        if self.ptr + n > self.capacity:
            raise ValueError(f"{n} rows do not fit: {self.capacity - self.ptr} free")
        self.storage[:, self.ptr : self.ptr + n] = torch.from_numpy(rows).to(self.device)
        self.ptr = (self.ptr + n) % self.capacity
        self.size = min(self.size + n, self.capacity)

    def sample(self, batch: int) -> dict[str, torch.Tensor]:
        """batch transitions per seed, each seed drawing its own indices from its own stream: [K, batch, width]."""
        if batch not in self._streams:
            self._streams[batch] = Stream(self._seeds, f"{self.purpose}-{batch}", "uniform", batch)
        u = self._streams[batch].draw()
        idx = torch.from_numpy(np.minimum((u * self.size).astype(np.int64), self.size - 1)).to(self.device)
        rows = self.storage[self._rows, idx]
        return {name: rows[..., a:b] for name, (a, b) in self.fields.items()}

    def state(self) -> dict:
        return {
            "storage": self.storage[:, : self.size].clone(),
            "ptr": self.ptr,
            "size": self.size,
            "streams": {b: s.state() for b, s in self._streams.items()},
        }

    def load(self, state: dict) -> None:
        self.ptr, self.size = int(state["ptr"]), int(state["size"])
        self.storage[:, : self.size] = state["storage"].to(self.device)
        for b, s in state["streams"].items():
            self._streams[int(b)] = Stream(self._seeds, f"{self.purpose}-{int(b)}", "uniform", int(b))
            self._streams[int(b)].load(s)
