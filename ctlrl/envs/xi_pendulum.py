"""Chapter 3: the pendulum (3.14) with parameters xi per environment, optionally varying in time.

The 450 systems of Xi_plot are one batch. ``xi_ramp`` = (axis, start, end, until_k) moves one
parameter linearly from start to end over steps 0..until_k and holds it (Figs 3.10/3.11).
``x0_spread`` = [a, b] starts each episode at x1 ~ U(-a, a), x2 ~ U(-b, b) from element i's own
stream (the project's, for stage-1 studies; the text starts at (pi, 0)).
"""

from __future__ import annotations

import math

import numpy as np

from ..schema import Field, FieldError
from ..schema import _check_type as check_type
from ..systems import xi_pendulum as plant
from .base import BatchedEnv
from .streams import Stream


def _spread(value):
    value = check_type("list[angle]", value)
    if len(value) in (0, 2) and all(v >= 0 for v in value):
        return value
    raise FieldError(f"expected [] or two non-negative numbers [a, b] (x1 ~ U(-a, a), x2 ~ U(-b, b)), got {value!r}")


class XiPendulumEnv(BatchedEnv):
    """Observation [sin x1, cos x1, x2] (the authors' NAF input); action a in [-1, 1]; reward (3.2) on
    (x_k, a_k); truncated after ``episode_steps`` (or at |x2| > ``x2_limit``); never terminated."""

    act_dim = 1
    obs_dim = 3
    action_low, action_high = np.array([-1.0]), np.array([1.0])
    params = {
        "xi1": Field("float", 0.95, doc="damping xi1 in (3.14)"),
        "xi2": Field("float", 5.5, doc="input gain xi2 in (3.14)"),
        "x0": Field("list[angle]", [math.pi, 0.0], length=2, doc="initial state, (pi, 0) in the text"),
        "g": Field("float", plant.G),
        "dt": Field("float", plant.DT, doc="sampling period d = 2^-4"),
        "episode_steps": Field("int", 1000),
        "xi2_ramp": Field("list[float]", [], doc="[start, end, until_k]: xi2 moves linearly (Figs 3.10/3.11)"),
        "x2_limit": Field("float", 0.0, doc="> 0: a training episode also ends when |x2| exceeds it"),
        "x0_spread": Field(
            "list[angle]",
            [],
            check=_spread,
            added=True,
            doc="[a, b]: episodes start at x1 ~ U(-a, a), x2 ~ U(-b, b) (the project's; "
            "empty: at x0); an explicit x0 (evaluation) overrides it",
        ),
    }
    grid_axes = ("xi1", "xi2")

    def __init__(
        self,
        seeds,
        xi,
        x0=(math.pi, 0.0),
        episode_steps: int = 1000,
        xi_ramp=None,
        x2_limit: float = 0.0,
        g: float = plant.G,
        dt: float = plant.DT,
        x0_spread=(),
    ):
        super().__init__(seeds)
        self.spread = np.asarray(x0_spread, float)
        self._x0 = Stream(self.seeds, "xi-pendulum-x0", "uniform", 2, -1.0, 1.0) if len(self.spread) else None
        self.g, self.dt = g, dt
        self.x2_limit = x2_limit  # > 0: an episode also ends when |x2| exceeds it (a spinning pendulum)
        self.xi0 = np.broadcast_to(np.asarray(xi, float), (self.batch, 2)).copy()
        self.x0, self.episode_steps, self.ramp = np.asarray(x0, float), episode_steps, xi_ramp
        self.x = np.zeros((self.batch, 2))

    @classmethod
    def from_params(cls, seeds, xi1, xi2, xi2_ramp, **params):
        return cls(seeds, xi=(xi1, xi2), xi_ramp=("xi2", *xi2_ramp) if xi2_ramp else None, **params)

    member_params = ("xi1", "xi2")

    @classmethod
    def from_members(cls, seeds, members):
        rest = [{k: v for k, v in m.items() if k not in cls.member_params} for m in members]
        if any(r != rest[0] for r in rest):
            raise ValueError("XiPendulumEnv batches members that differ in xi1 and xi2 only")
        env = cls.from_params(seeds, **members[0])
        env.xi0 = np.array([[m["xi1"], m["xi2"]] for m in members], float)
        return env

    def xi(self) -> np.ndarray:
        """xi of every environment at its current step k."""
        if self.ramp is None:
            return self.xi0
        axis, start, end, until = self.ramp
        xi = self.xi0.copy()
        xi[:, {"xi1": 0, "xi2": 1}[axis]] = start + (end - start) * np.minimum(self.k, until) / until
        return xi

    def observation(self) -> np.ndarray:
        """[sin x1, cos x1, x2]: the NAF input of the authors' code."""
        return np.stack([np.sin(self.x[:, 0]), np.cos(self.x[:, 0]), self.x[:, 1]], -1)

    def streams(self) -> dict:
        return {"x0": self._x0} if self._x0 is not None else {}

    def reset(self, mask=None, x0=None) -> np.ndarray:
        mask = self._mask(mask)
        if x0 is not None:
            self.x[mask] = np.broadcast_to(np.asarray(x0, float), self.x.shape)[mask]
        elif self._x0 is not None:
            self.x[mask] = (self.spread * self._x0.draw(mask))[mask]
        else:
            self.x[mask] = self.x0
        self.k[mask] = 0
        return self.observation()

    def step(self, action):
        a = self.clip_action(action)[:, 0]
        r = plant.reward(self.x, a)  # (3.2) on (x_k, a_k)
        self.x = plant.step(self.x, a, self.xi(), self.g, self.dt)  # (3.14)
        self.k += 1
        truncated = self.k >= self.episode_steps
        if self.x2_limit > 0:
            truncated = truncated | (np.abs(self.x[:, 1]) > self.x2_limit)
        return self.observation(), r, np.zeros(self.batch, bool), truncated, {"x": self.x.copy()}
