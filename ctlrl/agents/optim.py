"""Adam over parameters stacked along a leading K axis: exactly K independent Adams.

Adam is element-wise, so one optimiser over the stacked tensors is K optimisers; the
learning rate may differ per member ([K], e.g. the per-system rates of Sec. 3.3). Gradient
clipping, when used, is per member (its own global norm), never across members.
"""
from __future__ import annotations

import math

import torch


class BatchedAdam:
    def __init__(self, params, lr, betas=(0.9, 0.999), eps: float = 1e-8):
        self.params = [p for p in params]
        K = self.params[0].shape[0]
        self.lr = torch.as_tensor(lr, dtype=self.params[0].dtype).expand(K).clone()
        self.betas, self.eps = betas, eps
        self.m = [torch.zeros_like(p) for p in self.params]
        self.v = [torch.zeros_like(p) for p in self.params]
        self.t = 0

    def zero_grad(self) -> None:
        for p in self.params:
            p.grad = None

    @torch.no_grad()
    def clip_grad_norm(self, max_norm: float) -> torch.Tensor:
        """Scale each member's gradients so that their joint norm is at most max_norm; returns the norms [K]."""
        grads = [p.grad for p in self.params]
        sq = sum(g.pow(2).flatten(1).sum(1) for g in grads)
        norm = sq.sqrt()
        scale = (max_norm / (norm + 1e-6)).clamp(max=1.0)
        for g in grads:
            g.mul_(scale.view(-1, *[1] * (g.dim() - 1)))
        return norm

    @torch.no_grad()
    def step(self) -> None:
        b1, b2 = self.betas
        self.t += 1
        grads = [p.grad for p in self.params]
        torch._foreach_lerp_(self.m, grads, 1 - b1)
        torch._foreach_mul_(self.v, b2)
        torch._foreach_addcmul_(self.v, grads, grads, 1 - b2)
        bc1, bc2 = 1 - b1**self.t, 1 - b2**self.t
        denom = torch._foreach_sqrt(self.v)
        torch._foreach_div_(denom, math.sqrt(bc2))
        torch._foreach_add_(denom, self.eps)
        update = torch._foreach_div(self.m, denom)
        step = self.lr / bc1
        torch._foreach_mul_(update, [step.view(-1, *[1] * (p.dim() - 1)) for p in self.params])
        torch._foreach_sub_(self.params, update)

    def state_dict(self) -> dict:
        return {"m": [x.clone() for x in self.m], "v": [x.clone() for x in self.v], "t": self.t, "lr": self.lr.clone()}

    def load_state_dict(self, state: dict) -> None:
        for dst, src in zip(self.m + self.v, state["m"] + state["v"]):
            dst.copy_(src)
        self.t, self.lr = int(state["t"]), state["lr"].clone()
