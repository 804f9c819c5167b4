"""Continuous deep Q-learning with a normalized advantage function (NAF), (2.19)-(2.22), K at once.

One network per member outputs V(x), mu(x) = act_scale tanh(.) and the lower-triangular L(x)
with an exponentiated diagonal; P(x) = L L^T and
Q(x, a) = V(x) - 1/2 (a - mu)^T P (a - mu). The greedy action is mu(x) analytically.

``mu_penalty`` (the project's, beyond the text; 0 is the text's loss) adds lambda * mean(pre^2) of
mu's pre-activation to each member's loss. Without it the pre-activation can run away under Adam
once the replayed actions sit at the bounds: Adam moves it at full speed however small tanh's
slope, so mu ends at +-1 on every state with no gradient left (Chapter 3's v1, v5, v6 on some
seeds, median |pre| 87-206 where the authors' networks stay under 7; README, Chapter 3 reading).
"""

from __future__ import annotations

import copy

import numpy as np
import torch

from .base import Agent, flat, per_member_mse
from .hyperparams import HyperParams
from .nets import make_mlp, soft_update
from .optim import BatchedAdam


class NAF(Agent):
    name = "naf"

    def __init__(self, seeds, obs_dim: int, act_dim: int, hp: HyperParams, device: str = "cpu"):
        self.K, self.act_dim, self.hp, self.device = len(seeds), act_dim, hp, device
        self.n_l = act_dim * (act_dim + 1) // 2
        self.net = make_mlp(seeds, "naf", [obs_dim, *hp.hidden, 1 + act_dim + self.n_l]).to(device)
        self.target = copy.deepcopy(self.net)
        self.opt = BatchedAdam(self.net.parameters(), torch.as_tensor(hp.lr, dtype=torch.float32))
        self.tril = torch.tril_indices(act_dim, act_dim).to(device)
        self.diag = self.tril[0] == self.tril[1]
        self.updates = 0

    def modules(self):
        return {"net": self.net, "target": self.target}

    def optimisers(self):
        return {"opt": self.opt}

    def heads(self, x: torch.Tensor, net=None):
        """V [K, B], mu [K, B, m], P [K, B, m, m] for x [K, B, obs]."""
        return self._heads((net or self.net)(x))

    def _heads(self, out: torch.Tensor):
        v = out[..., 0]
        mu = self.hp.act_scale * torch.tanh(out[..., 1 : 1 + self.act_dim])
        entries = out[..., 1 + self.act_dim :]
        entries = torch.where(self.diag, torch.exp(entries), entries)
        L = torch.zeros(*out.shape[:-1], self.act_dim, self.act_dim, device=out.device, dtype=out.dtype)
        L[..., self.tril[0], self.tril[1]] = entries
        return v, mu, L @ L.transpose(-1, -2)

    def q(self, x: torch.Tensor, a: torch.Tensor, net=None) -> torch.Tensor:
        """(2.19)-(2.20): Q(x, a) [K, B]."""
        return self._q(self.heads(x, net), a)

    @staticmethod
    def _q(heads, a: torch.Tensor) -> torch.Tensor:
        v, mu, P = heads
        d = (a - mu).unsqueeze(-1)
        return v - 0.5 * (d.transpose(-1, -2) @ P @ d)[..., 0, 0]

    @torch.no_grad()
    def act(self, obs, explore: bool = False) -> np.ndarray:
        x, mid = flat(self.tensor(obs))
        _, mu, _ = self.heads(x)
        return mu.reshape(self.K, *mid, self.act_dim).cpu().numpy()

    def update(self, batch):
        with torch.no_grad():
            v_next, _, _ = self.heads(batch["next_obs"], self.target)
            target = batch["reward"][..., 0] + self.hp.gamma * (1 - batch["done"][..., 0]) * v_next  # (2.21)
        out = self.net(batch["obs"])
        loss = per_member_mse(self._q(self._heads(out), batch["action"]), target)
        if self.hp.mu_penalty > 0:
            loss = loss + self.hp.mu_penalty * out[..., 1 : 1 + self.act_dim].pow(2).flatten(1).mean(1)
        self.opt.zero_grad()
        loss.sum().backward()
        if self.hp.grad_clip is not None:
            self.opt.clip_grad_norm(self.hp.grad_clip)
        self.opt.step()
        soft_update(self.target, self.net, self.hp.tau)  # (2.18)
        self.updates += 1
        return {"q_loss": loss.detach()}
