"""What every batched agent shares: hyper-parameters, tensors in and out, per-seed losses."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np
import torch


@dataclass
class Lagrangian:
    """The tau-CMDP part of an agent (Sec. 6.4): STL critics, kappa, and the two-phase schedule. No
    defaults here: they live in the algorithms' schema (jobs/train.py ``LAGRANGIAN_PARAMS``)."""

    l_stl: float
    kappa_lr: float
    kappa0: float
    pretrain_updates: int  # K_pre of Algorithms 5, 7, 8
    handover_updates: int  # > 0: blend the actor objective from pre-training to fine-tuning (Remark of 6.4.3)
    multiplier: str  # gradient ((6.11)/(6.17)) | pid (agents/multiplier.py)
    kappa_kp: float  # PID gains (pid only)
    kappa_ki: float
    kappa_kd: float


@dataclass
class HyperParams:
    """Every hyper-parameter an agent reads. An experiment's values, defaults included, come from its
    algorithm's schema (jobs/train.py, one per algorithm: the one home of an experiment's defaults),
    which sets every field it names; the defaults below serve code that builds an agent directly
    (tests, benchmarks, the stage-2 basis)."""

    hidden: list[int] = field(default_factory=lambda: [256, 256])
    actor_lr: float = 3e-4
    critic_lr: float = 3e-4
    lr: list[float] | float = 3e-4  # NAF: one rate, or one per member
    gamma: float = 0.99
    tau: float = 0.005  # soft update rate (2.18)
    twin: bool = True  # double Q (off for Fig. 6.15)
    smoothing_sigma: float = 0.0  # TD3 target smoothing (2.26)
    smoothing_clip: float = 0.5
    policy_delay: int = 1
    act_scale: float = 1.0  # tanh x act_scale
    alpha0: float = 1.0  # SAC
    alpha_lr: float = 3e-4
    target_entropy: float | None = None  # SAC H0 (default -act_dim)
    grad_clip: float | None = None
    mu_penalty: float = 0.0  # NAF: L2 on mu's pre-activation (the project's, beyond the text)
    lagrangian: Lagrangian | None = None


class Agent(ABC):
    """K agents (one per seed or member) updated together; numpy in, numpy out at the boundary.

    A checkpoint holds the modules and optimisers, the tensors named in ``state_tensors``
    (e.g. log alpha, log kappa) and the per-member generators in ``generators``.
    """

    K: int
    act_dim: int
    device: str
    state_tensors: tuple[str, ...] = ()
    generators: list = []

    def tensor(self, x) -> torch.Tensor:
        return torch.as_tensor(np.asarray(x, np.float32), device=self.device)

    @abstractmethod
    def act(self, obs: np.ndarray, explore: bool) -> np.ndarray:
        """obs [K, ..., obs_dim] -> actions [K, ..., act_dim] within the action bounds."""

    @abstractmethod
    def update(self, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """One gradient step per member; returns per-member losses [K]."""

    @abstractmethod
    def modules(self) -> dict:
        """The networks a checkpoint keeps, by name."""

    @abstractmethod
    def optimisers(self) -> dict:
        """The optimisers a checkpoint keeps, by name."""

    def state(self) -> dict:
        out = {f"net/{k}": m.state_dict() for k, m in self.modules().items()}
        out.update({f"opt/{k}": o.state_dict() for k, o in self.optimisers().items()})
        out.update({f"tensor/{k}": getattr(self, k).detach().clone() for k in self.state_tensors})
        out["generators"] = [g.get_state() for g in self.generators]
        out["updates"] = self.updates
        return out

    def load(self, state: dict) -> None:
        for k, m in self.modules().items():
            m.load_state_dict(state[f"net/{k}"])
        for k, o in self.optimisers().items():
            o.load_state_dict(state[f"opt/{k}"])
        with torch.no_grad():
            for k in self.state_tensors:
                getattr(self, k).copy_(state[f"tensor/{k}"])
        for g, s in zip(self.generators, state["generators"]):
            g.set_state(s)
        self.updates = int(state["updates"])


def flat(x: torch.Tensor) -> tuple[torch.Tensor, tuple]:
    """[K, ..., d] -> [K, B, d] and the middle shape, so networks see one batch axis."""
    mid = tuple(x.shape[1:-1])
    return x.reshape(x.shape[0], -1, x.shape[-1]), mid


def per_member_mse(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Mean squared error over every axis but the first: [K]."""
    return (pred - target).pow(2).flatten(1).mean(1)
