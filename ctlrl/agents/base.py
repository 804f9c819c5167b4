"""What every batched agent shares: tensors in and out, per-seed losses (its settings: agents/hyperparams.py)."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
import torch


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
