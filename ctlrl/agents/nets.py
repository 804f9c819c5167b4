"""Networks whose weights carry a leading axis of K independent members (seeds, or seeds x critics).

``BatchedMLP`` computes K MLPs at once with ``baddbmm``: x [K, B, in] -> [K, B, out]. Member i
is initialised from its own generator (seeded by ``member_seeds[i]``), exactly as a
``torch.nn.Linear`` stack would be (U(-1/sqrt(in), 1/sqrt(in)) for weights and biases), so
member i does not depend on which other members share the tensor.
"""

from __future__ import annotations

import hashlib
import itertools

import torch
from torch import nn


def member_seed(seed: int, name: str, index: int = 0) -> int:
    """A seed for one network member, from the run seed and the network's name (stable across K)."""
    h = hashlib.sha256(f"{seed}/{name}/{index}".encode()).digest()
    return int.from_bytes(h[:8], "little") & ((1 << 63) - 1)


class BatchedLinear(nn.Module):
    def __init__(self, member_seeds: list[int], n_in: int, n_out: int, layer: int):
        super().__init__()
        K = len(member_seeds)
        w, b = torch.empty(K, n_in, n_out), torch.empty(K, 1, n_out)
        bound = 1.0 / n_in**0.5
        for i, s in enumerate(member_seeds):
            g = torch.Generator().manual_seed(s + layer)
            w[i] = torch.empty(n_out, n_in).uniform_(-bound, bound, generator=g).T
            b[i, 0] = torch.empty(n_out).uniform_(-bound, bound, generator=g)
        self.weight, self.bias = nn.Parameter(w), nn.Parameter(b)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        rows = x.shape[1]
        if rows == 1:
            # One row per member (acting on one state): MKL computes a one-row product of a batch of
            # one member with another kernel than in a batch of several, and the last bits differ
            # (measured). Two identical rows take the same kernel for any K, so seed s acts alike
            # alone and in a batch.
            x = torch.cat([x, x], 1)
        if self.weight.shape[0] == 1 and self.weight.shape[2] == 1:
            # One member and one output (a critic's or a 1-d actor's head): a matrix-vector product,
            # which MKL computes for a batch of one with another kernel than for several, forward and
            # backward (measured on an AMD EPYC: member 0 of K = 3 and the same member alone differed
            # in the last bits; an Intel Xeon gave equal bits). Two identical members take the batched
            # kernel, and the copy's gradient is an exact zero, so seed s alone is seed s in a batch.
            two = (2, -1, -1)
            y = torch.baddbmm(self.bias.expand(*two), x.expand(*two), self.weight.expand(*two))[:1]
        else:
            y = torch.baddbmm(self.bias, x, self.weight)
        return y[:, :1] if rows == 1 else y


class BatchedMLP(nn.Module):
    """Linear layers with ReLU between them; no activation after the last."""

    def __init__(self, member_seeds: list[int], sizes: list[int]):
        super().__init__()
        self.layers = nn.ModuleList(
            BatchedLinear(member_seeds, a, b, 7919 * i) for i, (a, b) in enumerate(itertools.pairwise(sizes))
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        *hidden, last = self.layers
        for layer in hidden:  # forward() directly: no hooks here, and Module.__call__ cost ~4% of a K = 1 update
            x = torch.relu_(layer.forward(x))  # in place: ReLU's backward reads its output only
        return last.forward(x)

    def parameter_list(self) -> list[nn.Parameter]:
        """parameters() listed once (loading a state copies into these same tensors)."""
        if "_parameter_list" not in self.__dict__:
            self.__dict__["_parameter_list"] = list(self.parameters())
        return self.__dict__["_parameter_list"]


def make_mlp(seeds: list[int], name: str, sizes: list[int], copies: int = 1) -> BatchedMLP:
    """K * copies members ordered seed-major: member k * copies + c is copy c of seed k."""
    return BatchedMLP([member_seed(s, name, c) for s in seeds for c in range(copies)], sizes)


@torch.no_grad()
def soft_update(target: BatchedMLP, source: BatchedMLP, rate: float) -> None:
    """(2.18)/(6.9): theta^- <- rate theta + (1 - rate) theta^-."""
    torch._foreach_lerp_(target.parameter_list(), source.parameter_list(), rate)
