"""The batched environment interface every ctlrl agent trains on.

K environments step together: ``reset(mask)`` restarts the masked ones and returns all
observations [K, obs_dim]; ``step(actions [K, act_dim])`` returns (obs, reward, terminated,
truncated, info) with arrays over K. Environment i draws its randomness from streams seeded by
``seeds[i]`` alone, so it behaves the same in any batch.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from ..schema import Schema, resolve_params


class BatchedEnv(ABC):
    """What a run needs from an environment, declared on the class: ``params`` (experiments.yaml's
    ``system.params``, with their defaults: the one home of each default), ``grid_axes`` (the parameters
    a grid may sweep as one batch), ``from_params`` (the constructor from those parameters), and the
    evaluation protocol: ``evaluation_metrics``, ``discounted_metrics`` and ``averaged_metrics``. The
    trainer and the spec loader name no environment (envs/registry.py)."""

    obs_dim: int
    act_dim: int
    action_low: np.ndarray
    action_high: np.ndarray
    episode_steps: int
    params: Schema = {}
    grid_axes: tuple[str, ...] = ()

    def __init__(self, seeds):
        self.seeds = [int(s) for s in seeds]
        self.batch = len(self.seeds)
        self.k = np.zeros(self.batch, dtype=np.int64)

    @classmethod
    def resolve(cls, params: dict) -> dict:
        """``params`` checked against the schema, defaults filled; an unknown or ill-typed key raises
        schema.FieldError naming it (as Gymnasium's ``make`` does with a bad kwarg)."""
        return resolve_params(cls.params, params, cls.__name__)

    @classmethod
    def from_params(cls, seeds, **params) -> BatchedEnv:
        """The batch of environments of one resolved ``system.params`` (the default: keyword for keyword)."""
        return cls(seeds, **params)

    member_params: tuple[str, ...] = ()  # params that may differ between the members of one batch

    @classmethod
    def from_members(cls, seeds, members: list[dict]) -> BatchedEnv:
        """One environment per seed, member i at resolved params ``members[i]``, which may differ only in
        ``member_params`` (a batch of variants, e.g. the 8 virtual systems of Chapter 3)."""
        if any(m != members[0] for m in members):
            raise ValueError(f"{cls.__name__} cannot batch members whose params differ")
        return cls.from_params(seeds, **members[0])

    @classmethod
    def constrained(cls, params: dict) -> bool:
        """Whether these parameters make a constrained MDP (a second reward ``info['stl_reward']``, Sec. 6.4),
        which the Lagrangian learners need."""
        return False

    def evaluation_metrics(self, info: dict) -> dict[str, np.ndarray]:
        """Metrics [batch] read from the last step's ``info`` of an evaluation episode, beside the returns."""
        return {}

    def discounted_metrics(self) -> dict[str, str]:
        """``{info key: metric}``: per-step ``info`` values whose discounted sum an evaluation reports."""
        return {}

    def averaged_metrics(self) -> dict[str, str]:
        """``{info key: metric}``: per-step ``info`` values whose average over the episode an evaluation reports."""
        return {}

    def recorded(self) -> dict[str, np.ndarray]:
        """What a stored trajectory keeps at each step (``record_trajectories``): {name: [batch, n]}."""
        return {"state": self.x}

    def _mask(self, mask) -> np.ndarray:
        return np.ones(self.batch, bool) if mask is None else np.asarray(mask, bool)

    def streams(self) -> dict:
        """The random streams whose state a checkpoint must keep (at an episode boundary)."""
        return {}

    def clip_action(self, a: np.ndarray) -> np.ndarray:
        a = np.asarray(a, dtype=float).reshape(self.batch, self.act_dim)
        return np.clip(a, self.action_low, self.action_high)

    @abstractmethod
    def reset(self, mask=None, x0=None) -> np.ndarray:
        """Restart the masked environments (all when None), from x0 if given; observations [K, obs_dim]."""

    @abstractmethod
    def step(self, action):
        """(obs, reward, terminated, truncated, info) for actions [K, act_dim]."""
