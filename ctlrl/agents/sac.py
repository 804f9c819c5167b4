"""Soft actor-critic (2.28)-(2.31) and SAC-Lagrangian (6.14)-(6.18), (6.20), K at once.

Tanh-squashed Gaussian actor (reparameterised), twin critics unless ``hp.twin`` is off (Fig.
6.15), learned temperature alpha = exp(log alpha) with target entropy H0. With
``hp.lagrangian`` the STL-reward critics estimate J_STL; during pre-training the actor follows
(6.20) and V_s keeps the entropy term, afterwards (6.16) and V_s = E[Q_s] (6.15).
"""

from __future__ import annotations

import math

import numpy as np
import torch
import torch.nn.functional as F

from .actor_critic import Critics, phase_weight
from .base import Agent, flat, per_member_mse
from .hyperparams import HyperParams
from .multiplier import Multiplier
from .nets import make_mlp, member_seed, soft_update
from .optim import BatchedAdam

LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


class SAC(Agent):
    name = "sac"

    def __init__(self, seeds, obs_dim: int, act_dim: int, hp: HyperParams, device: str = "cpu"):
        self.K, self.act_dim, self.hp, self.device = len(seeds), act_dim, hp, device
        self.actor = make_mlp(seeds, "actor", [obs_dim, *hp.hidden, 2 * act_dim]).to(device)
        self.lag = hp.lagrangian
        self.critics = Critics.of(seeds, obs_dim, act_dim, hp, 2 if self.lag else 1, device)
        self.actor_opt = BatchedAdam(self.actor.parameters(), hp.actor_lr)
        self.critic_opt = BatchedAdam(self.critics.net.parameters(), hp.critic_lr)
        self.log_alpha = torch.full((self.K,), math.log(hp.alpha0), device=device, requires_grad=True)
        self.alpha_opt = BatchedAdam([self.log_alpha], hp.alpha_lr)
        self.multiplier = Multiplier(self.K, self.lag, device)
        self.target_entropy = -float(act_dim) if hp.target_entropy is None else hp.target_entropy
        self.generators = [torch.Generator(device=device).manual_seed(member_seed(s, "policy-sampling")) for s in seeds]
        self.state_tensors = ("log_alpha", *self.multiplier.attach(self))
        self.updates = 0

    def modules(self):
        return {"actor": self.actor, "critic": self.critics.net, "critic_target": self.critics.target}

    def optimisers(self):
        return {"actor": self.actor_opt, "critic": self.critic_opt, "alpha": self.alpha_opt, "kappa": self.kappa_opt}

    @property
    def alpha(self) -> torch.Tensor:
        return self.log_alpha.detach().exp()

    @property
    def kappa(self) -> torch.Tensor:
        return self.log_kappa.detach().exp()

    def _eps(self, shape) -> torch.Tensor:
        """N(0, I) per member from its own generator: [K, *shape]."""
        return torch.stack([torch.randn(shape, generator=g, device=self.device) for g in self.generators])

    def sample(self, x: torch.Tensor, deterministic: bool = False):
        """Action [K, B, m] and log pi(a|x) [K, B] with the tanh change of variables."""
        out = self.actor(x)
        mean, log_std = out[..., : self.act_dim], out[..., self.act_dim :].clamp(LOG_STD_MIN, LOG_STD_MAX)
        if deterministic:
            return self.hp.act_scale * torch.tanh(mean), None
        std = log_std.exp()
        eps = self._eps(mean.shape[1:])
        u = mean + std * eps
        logp = (-0.5 * eps.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        logp = logp - (2 * (math.log(2) - u - F.softplus(-2 * u))).sum(-1) - self.act_dim * math.log(self.hp.act_scale)
        return self.hp.act_scale * torch.tanh(u), logp

    @torch.no_grad()
    def act(self, obs, explore: bool = False) -> np.ndarray:
        x, mid = flat(self.tensor(obs))
        a, _ = self.sample(x, deterministic=not explore)
        return a.reshape(self.K, *mid, self.act_dim).cpu().numpy()

    def update(self, batch):
        hp, obs, act, nxt = self.hp, batch["obs"], batch["action"], batch["next_obs"]
        not_done = 1 - batch["done"][..., 0]
        alpha = self.alpha[:, None]
        w = phase_weight(self.updates, self.lag)
        with torch.no_grad():
            a_next, logp_next = self.sample(nxt)
            q_next = self.critics(nxt, a_next, target=True).min(dim=2).values  # [K, heads, B]
            targets = [
                batch["reward"][..., 0] + hp.gamma * not_done * (q_next[:, 0] - alpha * logp_next)
            ]  # (2.29)/(6.14)
            if self.lag:
                v_s = q_next[:, 1] - (1 - w) * alpha * logp_next  # (6.20) text, then (6.15)
                targets.append(batch["stl_reward"][..., 0] + hp.gamma * not_done * v_s)
            target = torch.stack(targets, 1)
        q = self.critics(obs, act)
        critic_loss = per_member_mse(q, target.unsqueeze(2).expand_as(q))
        self.critic_opt.zero_grad()
        critic_loss.sum().backward()
        self.critic_opt.step()

        a_pi, logp = self.sample(obs)
        with self.critics.frozen():
            q_pi = self.critics(obs, a_pi).min(dim=2).values
        if self.lag:
            value = (1 - w) * q_pi[:, 1] + w * (q_pi[:, 0] + self.kappa[:, None] * q_pi[:, 1])  # (6.20)/(6.16)
        else:
            value = q_pi[:, 0]  # (2.30)
        actor_loss = (alpha * logp - value).mean(1)
        self.actor_opt.zero_grad()
        actor_loss.sum().backward()
        self.actor_opt.step()

        alpha_loss = (self.log_alpha.exp()[:, None] * (-logp.detach() - self.target_entropy)).mean(1)  # (2.31)/(6.18)
        self.alpha_opt.zero_grad()
        alpha_loss.sum().backward()
        self.alpha_opt.step()
        soft_update(self.critics.target, self.critics.net, hp.tau)
        self.updates += 1
        out = {"critic_loss": critic_loss.detach(), "actor_loss": actor_loss.detach(), "alpha": self.alpha}
        if self.lag and "init_obs" in batch and w > 0:
            out["kappa_loss"] = self.update_kappa(batch["init_obs"])
        return out

    def update_kappa(self, init_obs: torch.Tensor) -> torch.Tensor:
        """(6.17): kappa (min_c Q_s,c(z0, a ~ pi) - l_STL) over the initial-state batch (agents/multiplier.py)."""
        with torch.no_grad():
            a, _ = self.sample(init_obs)
            q_s = self.critics(init_obs, a)[:, 1].min(dim=1).values.mean(1)
        return self.multiplier.update(q_s)
