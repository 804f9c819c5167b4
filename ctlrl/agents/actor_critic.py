"""DDPG (2.23)-(2.24) and TD3 (2.25)-(2.27), and their Lagrangian forms (6.7)-(6.11), K at once.

TD3 is DDPG with twin critics, target policy smoothing and delayed actor/target updates; the
switches live in HyperParams. With ``hp.lagrangian`` the critic ensemble has a second head
(the STL-reward critic, (6.8)); the actor maximises Q_s only for the first K_pre updates
(6.19) and Q_r + kappa Q_s afterwards (6.10); kappa = exp(log kappa) >= 0 follows (6.11) on
initial states (agents/multiplier.py, or its PID form). The Lagrangian actor and kappa read
min(Q1, Q2) of a twin critic (TD3-Lagrangian, the authors' code).
"""

from __future__ import annotations

import copy

import numpy as np
import torch

from .base import Agent, flat, per_member_mse
from .hyperparams import HyperParams
from .multiplier import Multiplier
from .nets import make_mlp, member_seed, soft_update
from .optim import BatchedAdam


class Critics:
    """An ensemble of heads x copies critics per member in one BatchedMLP: Q [K, heads, copies, B]. Each
    reads the action divided by ``action_scale`` (1: in action units, the project's; the action bound:
    in [-1, 1], as Stable-Baselines3's critics read it, ``critic_action: scaled``)."""

    def __init__(self, seeds, obs_dim, act_dim, hidden, heads: int, copies: int, device, action_scale: float = 1.0):
        self.heads, self.copies, self.action_scale = heads, copies, action_scale
        self.net = make_mlp(seeds, "critic", [obs_dim + act_dim, *hidden, 1], copies=heads * copies).to(device)
        self.target = copy.deepcopy(self.net)

    @classmethod
    def of(cls, seeds, obs_dim, act_dim, hp: HyperParams, heads: int, device) -> Critics:
        """The critics ``hp`` asks for: twin copies or one, the action input ``hp.critic_action``."""
        scale = hp.act_scale if hp.critic_action == "scaled" else 1.0
        return cls(seeds, obs_dim, act_dim, hp.hidden, heads, 2 if hp.twin else 1, device, scale)

    def frozen(self):
        """Context: differentiate through the critics w.r.t. actions only (the actor's loss)."""
        return _NoWeightGrad(self.net)

    def __call__(self, obs, act, target: bool = False) -> torch.Tensor:
        K, B, _ = obs.shape
        if self.action_scale != 1.0:
            act = act / self.action_scale
        x = torch.cat([obs, act], -1).repeat_interleave(self.heads * self.copies, 0)
        q = (self.target if target else self.net)(x)
        return q.view(K, self.heads, self.copies, B)


class _NoWeightGrad:
    def __init__(self, net):
        self.params = net.parameter_list()

    def __enter__(self):
        for p in self.params:
            p.requires_grad_(False)

    def __exit__(self, *exc):
        for p in self.params:
            p.requires_grad_(True)


def phase_weight(updates: int, lag) -> float:
    """0 while pre-training, 1 once fine-tuning, a linear ramp over the hand-over updates."""
    if lag is None:
        return 1.0
    if updates < lag.pretrain_updates:
        return 0.0
    if lag.handover_updates <= 0:
        return 1.0
    return min(1.0, (updates - lag.pretrain_updates + 1) / lag.handover_updates)


class DeterministicActorCritic(Agent):
    name = "ddpg"

    def __init__(self, seeds, obs_dim: int, act_dim: int, hp: HyperParams, device: str = "cpu"):
        self.K, self.act_dim, self.hp, self.device = len(seeds), act_dim, hp, device
        self.actor = make_mlp(seeds, "actor", [obs_dim, *hp.hidden, act_dim]).to(device)
        self.actor_target = copy.deepcopy(self.actor)
        self.lag = hp.lagrangian
        self.critics = Critics.of(seeds, obs_dim, act_dim, hp, 2 if self.lag else 1, device)
        self.actor_opt = BatchedAdam(self.actor.parameters(), hp.actor_lr)
        self.critic_opt = BatchedAdam(self.critics.net.parameters(), hp.critic_lr)
        self.multiplier = Multiplier(self.K, self.lag, device)
        self.generators = [
            torch.Generator(device=device).manual_seed(member_seed(s, "target-smoothing")) for s in seeds
        ]
        self.state_tensors = self.multiplier.attach(self)
        self.updates = 0

    def modules(self):
        return {
            "actor": self.actor,
            "actor_target": self.actor_target,
            "critic": self.critics.net,
            "critic_target": self.critics.target,
        }

    def optimisers(self):
        return {"actor": self.actor_opt, "critic": self.critic_opt, "kappa": self.kappa_opt}

    @property
    def kappa(self) -> torch.Tensor:
        return self.log_kappa.detach().exp()

    def policy(self, x, target: bool = False) -> torch.Tensor:
        return self.hp.act_scale * torch.tanh((self.actor_target if target else self.actor)(x))

    @torch.no_grad()
    def act(self, obs, explore: bool = False) -> np.ndarray:
        """The deterministic policy; exploration noise (OU, Gaussian) is added by the training loop (2.22)."""
        x, mid = flat(self.tensor(obs))
        return self.policy(x).reshape(self.K, *mid, self.act_dim).cpu().numpy()

    def _smoothing(self, shape) -> torch.Tensor:
        """(2.26): clip(N(0, sigma^2), -c, c), drawn per member from its own generator."""
        noise = torch.stack([torch.randn(shape[1:], generator=g, device=self.device) for g in self.generators])
        return (self.hp.smoothing_sigma * noise).clamp(-self.hp.smoothing_clip, self.hp.smoothing_clip)

    def update(self, batch):
        hp, obs, act, nxt = self.hp, batch["obs"], batch["action"], batch["next_obs"]
        not_done = 1 - batch["done"][..., 0]
        with torch.no_grad():
            a_next = self.policy(nxt, target=True)
            if hp.smoothing_sigma > 0:
                a_next = (a_next + self._smoothing(a_next.shape)).clamp(-hp.act_scale, hp.act_scale)
            q_next = self.critics(nxt, a_next, target=True).min(dim=2).values  # [K, heads, B]
            rewards = [batch["reward"][..., 0]] + ([batch["stl_reward"][..., 0]] if self.lag else [])
            target = torch.stack([r + hp.gamma * not_done * q_next[:, h] for h, r in enumerate(rewards)], 1)
        q = self.critics(obs, act)  # [K, heads, copies, B]
        critic_loss = per_member_mse(q, target.unsqueeze(2).expand_as(q))  # (2.23)/(2.25)/(6.7)/(6.8)
        self.critic_opt.zero_grad()
        critic_loss.sum().backward()
        self.critic_opt.step()
        out = {"critic_loss": critic_loss.detach()}
        self.updates += 1
        if self.updates % hp.policy_delay == 0:
            with self.critics.frozen():
                q_all = self.critics(obs, self.policy(obs))
            # Q1 of each head (2.27); the Lagrangian forms take min(Q1, Q2) of both heads (authors' TD3-Lagrangian)
            q_pi = q_all.min(dim=2).values if self.lag else q_all[:, :, 0]
            w = phase_weight(self.updates - 1, self.lag)
            if self.lag:
                objective = (1 - w) * q_pi[:, 1] + w * (q_pi[:, 0] + self.kappa[:, None] * q_pi[:, 1])  # (6.19)/(6.10)
            else:
                objective = q_pi[:, 0]  # (2.24)
            actor_loss = -objective.mean(1)
            self.actor_opt.zero_grad()
            actor_loss.sum().backward()
            self.actor_opt.step()
            out["actor_loss"] = actor_loss.detach()
            soft_update(self.actor_target, self.actor, hp.tau)
            soft_update(self.critics.target, self.critics.net, hp.tau)
        if self.lag and "init_obs" in batch and phase_weight(self.updates - 1, self.lag) > 0:
            out["kappa_loss"] = self.update_kappa(batch["init_obs"])
        return out

    def update_kappa(self, init_obs: torch.Tensor) -> torch.Tensor:
        """(6.11): kappa (min_c Q_s,c(z0, mu(z0)) - l_STL) over the initial-state batch (agents/multiplier.py)."""
        with torch.no_grad():
            q_s = self.critics(init_obs, self.policy(init_obs))[:, 1].min(dim=1).values.mean(1)
        return self.multiplier.update(q_s)
