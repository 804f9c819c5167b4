"""Adam over parameters stacked along a leading K axis: exactly K independent Adams.

Adam is element-wise, so one optimiser over the stacked tensors is K optimisers; the
learning rate may differ per member ([K], e.g. the per-system rates of Sec. 3.3). Gradient
clipping, when used, is per member (its own global norm), never across members.
"""

from __future__ import annotations

import torch

ALIGN = 64  # elements: a multiple of every SIMD width torch's fused kernels use for float32


def _eager_optimizer_methods() -> None:
    """Spare each process the import of torch._dynamo (about 2.5 s on 2 cores, measured): torch.optim's
    ``add_param_group``, ``state_dict``, ``load_state_dict`` and ``zero_grad`` import it on their first
    call only to keep themselves out of torch.compile's graphs (torch/_compile.py caches that "disabled"
    function on the original as ``__dynamo_disable``). ctlrl never compiles, so the disabled function is
    the function itself; calls and numbers are unchanged (tests/test_agents.py)."""
    for name in ("add_param_group", "state_dict", "load_state_dict", "zero_grad"):
        fn = getattr(getattr(torch.optim.Optimizer, name, None), "__wrapped__", None)
        if fn is not None and getattr(fn, "__dynamo_disable", None) is None:
            setattr(fn, "__dynamo_disable", fn)


_eager_optimizer_methods()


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
        self._states = [None] * len(self.inner)
        self._ratio = [(self.lr / top).to(p.dtype).view(-1, *[1] * (p.dim() - 1)) for p in self.params]

    def zero_grad(self) -> None:
        for p in self.params:
            p.grad = None

    def _state(self, i: int, opt: torch.optim.Adam):
        """Group i's (exp_avgs, exp_avg_sqs, steps). Where torch's Adam has none yet, it is made here as
        Adam._init_group makes it on the first step (torch 2.13: a float32 step on the parameter's
        device for the fused kernel, else a CPU step of the default float dtype; zero moments), so no
        ``opt.step()`` is needed: its wrapper imports torch._dynamo (about 2.5 s per process)."""
        if self._states[i] is None:
            group = opt.param_groups[0]
            scalar = torch.float64 if torch.get_default_dtype() == torch.float64 else torch.float32
            for p in group["params"]:
                state = opt.state[p]
                if not state:
                    fused = group["fused"]
                    state["step"] = torch.zeros(
                        (), dtype=torch.float32 if fused else scalar, device=p.device if fused else "cpu"
                    )
                    state["exp_avg"] = torch.zeros_like(p, memory_format=torch.preserve_format)
                    state["exp_avg_sq"] = torch.zeros_like(p, memory_format=torch.preserve_format)
            states = [opt.state[p] for p in group["params"]]
            self._states[i] = tuple([s[k] for s in states] for k in ("exp_avg", "exp_avg_sq", "step"))
        return self._states[i]

    def _step(self, i: int, opt: torch.optim.Adam) -> None:
        """``opt.step()`` with torch's own kernels called directly once its state exists: the wrapper
        (profiler hooks, grad-mode switches, state look-up, device grouping) cost more than the kernels
        on the small tensors here (measured in docs/speed.md). The fused group calls ``_fused_adam_``
        as torch.optim.adam._fused_adam does; the rest runs _multi_tensor_adam's foreach sequence for
        CPU tensors without weight decay (torch 2.13): the same kernels with the same scalars, so the
        same bits (tests/test_agents.py compares them with ``opt.step()``)."""
        group = opt.param_groups[0]
        params, grads = group["params"], [p.grad for p in group["params"]]
        state = self._state(i, opt)
        if any(g is None for g in grads):  # a member without a gradient: torch's own step skips it
            opt.step()
            return
        exp_avgs, exp_avg_sqs, steps = state
        (beta1, beta2), lr, eps = group["betas"], group["lr"], group["eps"]
        if group["fused"]:
            torch._foreach_add_(steps, 1)
            torch._fused_adam_(
                params, grads, exp_avgs, exp_avg_sqs, [], steps,
                amsgrad=False, lr=lr, beta1=beta1, beta2=beta2, weight_decay=0.0, eps=eps, maximize=False,
                grad_scale=None, found_inf=None,
            )  # fmt: skip
            return
        torch._foreach_add_(steps, 1)
        torch._foreach_lerp_(exp_avgs, grads, 1 - beta1)
        torch._foreach_mul_(exp_avg_sqs, beta2)
        torch._foreach_addcmul_(exp_avg_sqs, grads, grads, 1 - beta2)
        n = [s.item() for s in steps]
        step_size = [(lr / (1 - beta1**k)) * -1 for k in n]
        denom = torch._foreach_sqrt(exp_avg_sqs)
        torch._foreach_div_(denom, [(1 - beta2**k) ** 0.5 for k in n])
        torch._foreach_add_(denom, eps)
        torch._foreach_addcdiv_(params, exp_avgs, denom, step_size)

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
            for i, opt in enumerate(self.inner):
                self._step(i, opt)
            return
        old = [p.clone() for p in self.params]
        for i, opt in enumerate(self.inner):
            self._step(i, opt)
        for p, o, r in zip(self.params, old, self._ratio):  # p = o + (lr_k / lr_max) (p - o)
            p.sub_(o).mul_(r).add_(o)

    def state_dict(self) -> dict:
        return {"groups": [opt.state_dict() for opt in self.inner]}

    def load_state_dict(self, state: dict) -> None:
        for opt, s in zip(self.inner, state["groups"], strict=True):
            opt.load_state_dict(s)
        self._states = [None] * len(self.inner)  # the loaded state has new tensors
