"""Adam over parameters stacked along a leading K axis: exactly K independent Adams.

Adam is element-wise, so one optimiser over the stacked tensors is K optimisers; the
learning rate may differ per member ([K], e.g. the per-system rates of Sec. 3.3). Gradient
clipping, when used, is per member (its own global norm), never across members.
"""

from __future__ import annotations

import torch
from torch.optim.adam import adam as adam_update

ALIGN = 64  # elements: a multiple of every SIMD width torch's fused kernels use for float32


class BatchedAdam:
    """torch's Adam over the stacked tensors; a per-member learning rate rescales each member's step.

    The fused kernel rounds its vector body and its scalar tail differently, so on a tensor whose
    members are not a whole number of vectors a member's update depended on how many members share
    it (a SAC bias [K, 1, 4] drifted by one ulp after 175 updates at K = 2 against K = 1;
    measured). Tensors whose per-member size is a multiple of ALIGN (every weight and hidden bias
    here) keep the fused kernel, which is exact per member for any K and thread count (measured);
    the few others (output biases) take the foreach form, which rounds alike in both paths. All
    foreach cost 40% of TD3's K = 10 throughput (983 -> 586 seed-steps/s, measured).
    """

    def __init__(self, params, lr, betas=(0.9, 0.999), eps: float = 1e-8):
        self.params = [p for p in params]
        K = self.params[0].shape[0]
        self.lr = torch.as_tensor(lr, dtype=torch.float64).expand(K).clone()
        self.uniform = bool(torch.all(self.lr == self.lr[0]))
        top = float(self.lr.max())
        aligned = [p for p in self.params if (p.numel() // K) % ALIGN == 0]
        rest = [p for p in self.params if (p.numel() // K) % ALIGN != 0]
        self.inner = [
            torch.optim.Adam(group, lr=top, betas=betas, eps=eps, **kind)
            for group, kind in ((aligned, {"fused": True}), (rest, {"foreach": True}))
            if group
        ]
        self._ratio = [(self.lr / top).to(p.dtype).view(-1, *[1] * (p.dim() - 1)) for p in self.params]

    def zero_grad(self) -> None:
        for p in self.params:
            p.grad = None

    @staticmethod
    def _step(opt: torch.optim.Adam) -> None:
        """``opt.step()`` without the optimiser's per-call wrapper (profiler hooks, state look-up
        and grad-mode switches: 6% of a Chapter 4 DDPG step, measured), once its state exists; the
        same functional update with the same arguments, so the same numbers."""
        group = opt.param_groups[0]
        params = group["params"]
        if len(opt.state) < len(params) or any(p.grad is None for p in params):
            opt.step()
            return
        states = [opt.state[p] for p in params]
        adam_update(
            params,
            [p.grad for p in params],
            [s["exp_avg"] for s in states],
            [s["exp_avg_sq"] for s in states],
            [],
            [s["step"] for s in states],
            foreach=group["foreach"],
            fused=group["fused"],
            amsgrad=False,
            beta1=group["betas"][0],
            beta2=group["betas"][1],
            lr=group["lr"],
            weight_decay=0.0,
            eps=group["eps"],
            maximize=False,
        )

    @torch.no_grad()
    def clip_grad_norm(self, max_norm: float) -> torch.Tensor:
        """Scale each member's gradients so that their joint norm is at most max_norm; returns the norms [K]."""
        grads = [p.grad for p in self.params]
        norm = sum(g.pow(2).flatten(1).sum(1) for g in grads).sqrt()
        scale = (max_norm / (norm + 1e-6)).clamp(max=1.0)
        for g in grads:
            g.mul_(scale.view(-1, *[1] * (g.dim() - 1)))
        return norm

    @torch.no_grad()
    def step(self) -> None:
        if self.uniform:
            for opt in self.inner:
                self._step(opt)
            return
        old = [p.clone() for p in self.params]
        for opt in self.inner:
            self._step(opt)
        for p, o, r in zip(self.params, old, self._ratio):  # p = o + (lr_k / lr_max) (p - o)
            p.sub_(o).mul_(r).add_(o)

    def state_dict(self) -> dict:
        return {"groups": [opt.state_dict() for opt in self.inner]}

    def load_state_dict(self, state: dict) -> None:
        for opt, s in zip(self.inner, state["groups"], strict=True):
            opt.load_state_dict(s)
