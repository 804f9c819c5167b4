"""Chapter 4: a continuous-time plant controlled over a network with random delays, batched.

State choices (Sec. 4.2): ``latest`` (x_k only), ``extended`` (4.5) z_k = [x_k, a_{k-1}..a_{k-tau}]
and ``output`` (4.6) z_k = [y_k..y_{k-s}, a_{k-1}..a_{k-(tau+s)}] (``output_encoding`` and
``output_actions`` give the text's other readings of it: docs/choices.md). One step is one sampling
period Delta = 2^-4: 64 RK4 sub-steps of 2^-10 during which the held input switches exactly at
the sub-step where a delayed action arrives (4.3); u = 0 until the first action arrives.
"""

from __future__ import annotations

import numpy as np

from ..schema import Field
from ..systems.action_queue import ActionQueue
from ..systems.delays import Chapter4Delays
from . import rewards
from .base import BatchedEnv
from .history import History
from .streams import Stream

STATES = ("latest", "extended", "output")
OUTPUT_ENCODINGS = ("raw", "trig")  # the readings of how y enters the output-based state (docs/choices.md)
OUTPUT_ACTIONS = ("tau+s", "s")


PLANTS = ("pendulum", "lorenz")


class NCSEnv(BatchedEnv):
    """``plant`` (pendulum (4.7) or lorenz (4.8)) over the network; ``params`` select the state (4.5)/(4.6).
    Observation: the plant's encoding of the sensed state (or the outputs) then the past actions, newest
    first; reward (4.11)-(4.19) by state kind; truncated after ``episode_steps``; never terminated."""

    params = {
        "state": Field("str", "extended", choices=STATES, doc="latest | extended (4.5) | output (4.6)"),
        "tau": Field("int", 10, doc="past actions in the extended state"),
        "s": Field("int", 0, doc="past outputs of the output-based state (4.6)"),
        "output_encoding": Field(
            "str",
            "raw",
            choices=OUTPUT_ENCODINGS,
            added=True,
            doc="output state, how y enters it: raw (as sensed: the pendulum's angle wrapped into [-pi, pi), "
            "which jumps by 2 pi at the bottom) or trig (sin y, cos y, as Sec. 4.3.1 encodes x1; pendulum only); "
            "the reward (4.17) reads y itself either way",
        ),
        "output_actions": Field(
            "str",
            "tau+s",
            choices=OUTPUT_ACTIONS,
            added=True,
            doc="output state, its past actions: tau+s (a_{k-1}..a_{k-(tau+s)}, (4.6)) or s (the count the text's "
            "prose also gives); the reward (4.17) sums the same window",
        ),
        "delays": Field("bool", True, doc="Appendix C random delays; false: the no-delay baseline"),
        "episode_steps": Field("int", 400, doc="t in [0, 25] at Delta = 2^-4"),
    }

    def __init__(self, seeds, plant: str, **params):
        from ..systems import continuous  # here: its numba kernels cost 0.4 s to import (spec loading needs none)

        super().__init__(seeds)
        if plant not in PLANTS:
            raise ValueError(f"plant must be one of {PLANTS}, got {plant!r}")
        cfg = self.resolve(params)
        state, tau, s = cfg["state"], cfg["tau"], cfg["s"]
        self.plant = getattr(continuous, plant)()
        self._substeps, self._delta = continuous.SUBSTEPS, continuous.DELTA
        self.state_kind, self.tau, self.s, self.episode_steps = state, tau, s, cfg["episode_steps"]
        p, K = self.plant, self.batch
        self.act_dim = p.n_u
        self.action_low, self.action_high = -p.u_max * np.ones(p.n_u), p.u_max * np.ones(p.n_u)
        if cfg["output_encoding"] == "trig" and plant != "pendulum":
            raise ValueError(f"output_encoding 'trig' encodes the pendulum's angle output; {plant}'s are not angles")
        self.trig_outputs = state == "output" and cfg["output_encoding"] == "trig"
        output_past = tau + s if cfg["output_actions"] == "tau+s" else s
        n_past = {"latest": 0, "extended": tau, "output": output_past}[state]
        self.actions = History(K, n_past, p.n_u)
        self.outputs = History(K, s + 1 if state == "output" else 0, p.output(np.zeros((1, p.n_x))).shape[1])
        enc_dim = p.encode(np.zeros((1, p.n_x))).shape[1]
        per_output = self.outputs.items.shape[2] * (2 if self.trig_outputs else 1)
        self.obs_dim = (self.outputs.length * per_output if state == "output" else enc_dim) + n_past * p.n_u
        self.delays = Chapter4Delays(K, enabled=cfg["delays"])
        self.queue = ActionQueue(K, p.n_u)
        self.x = np.zeros((K, p.n_x))
        self.u = np.zeros((K, p.n_u))
        self._x0 = Stream(self.seeds, "ch4-x0", "uniform", p.n_x)
        self._eps = Stream(self.seeds, "ch4-delay", "integers", 2, self.delays.low, self.delays.high)

    # Attributes added after checkpoints were written, with the value each earlier checkpoint had: a peer's
    # checkpoint pickles its environment (jobs/peer.py), and one from before `output_encoding` (raw then)
    # stopped its resume with "no attribute 'trig_outputs'". Such a checkpoint now resumes as it was.
    ADDED_SINCE_CHECKPOINTS = {"trig_outputs": False}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update({**self.ADDED_SINCE_CHECKPOINTS, **state})

    def streams(self) -> dict:
        return {"x0": self._x0, "delay": self._eps}

    # -- observations ---------------------------------------------------------------------------
    @property
    def observed(self) -> np.ndarray:
        """x(k Delta) as the sensor reports it (pendulum angle wrapped into [-pi, pi))."""
        return self.plant.observe(self.x)

    def observation(self) -> np.ndarray:
        if self.state_kind == "output":
            y = self.outputs.flat()
            if self.trig_outputs:  # [sin y_k, cos y_k, sin y_{k-1}, ...]
                y = np.stack([np.sin(y), np.cos(y)], axis=-1).reshape(len(y), -1)
            return np.concatenate([y, self.actions.flat()], axis=1)
        return np.concatenate([self.plant.encode(self.observed), self.actions.flat()], axis=1)

    # -- dynamics -------------------------------------------------------------------------------
    def reset(self, mask=None, x0=None) -> np.ndarray:
        mask = self._mask(mask)
        p = self.plant
        draw = p.x0_low + (p.x0_high - p.x0_low) * self._x0.draw(mask)
        start = draw if x0 is None else np.broadcast_to(np.asarray(x0, float), self.x.shape)
        self.x[mask] = start[mask]
        self.u[mask] = 0.0
        self.queue.reset(mask)
        self.k[mask] = 0
        self.actions.fill(0.0, mask)
        if self.outputs.length:
            self.outputs.fill(p.output(self.observed), mask)
        return self.observation()

    def step(self, action):
        a = self.clip_action(action)
        x_before, past, out_before = self.observed, self.actions.items.copy(), self.outputs.items.copy()
        arrival = self.delays.arrival(self.k, self._eps.draw())
        self.queue.push(arrival, a)
        q = self.queue
        self.plant.period(
            self.x,
            self.u,
            self.k * self._substeps,
            self._substeps,
            self._delta,
            self.plant.params,
            q.time,
            q.action,
            q.head,
            q.count,
        )
        self.actions.push(a)
        x_after = self.observed
        if self.outputs.length:
            self.outputs.push(self.plant.output(x_after))
        reward = self._reward(x_before, past, out_before, a, x_after)
        self.k += 1
        truncated = self.k >= self.episode_steps
        terminated = np.zeros(self.batch, bool)
        info = {"x": x_after, "u": self.u.copy(), "latest_reward": self._latest_reward(x_before, a, x_after)}
        return self.observation(), reward, terminated, truncated, info

    def recorded(self) -> dict[str, np.ndarray]:
        """The sensed state (angle wrapped) and the input held at the actuator (Figs 4.8, 4.11, 4.14, 4.16)."""
        return {"state": self.observed, "input": self.u.copy()}

    def averaged_metrics(self) -> dict[str, str]:
        """The latest-state reward (4.11)/(4.13) of the same rollout, whatever the state kind or tau:
        the one scale on which Figs 4.6-4.16 compare (4.12)/(4.15)/(4.17) depend on tau and s)."""
        return {"latest_reward": "average_latest_reward"}

    def _latest_reward(self, x, a, x_next) -> np.ndarray:
        if self.plant.name == "pendulum":
            return rewards.pendulum_latest(x, a)  # (4.11)
        return rewards.lorenz_latest(self.plant.encode(x), a, self.plant.encode(x_next))  # (4.13)

    def _reward(self, x, past, outputs, a, x_next) -> np.ndarray:
        """The reward of the state kind. Lorenz rewards weigh x_k = [x1, x2, 0.1 x3] as the text defines
        x_k (Sec. 4.3.1), the same scale as the output (4.18) of (4.19) (README: reading the text)."""
        kind, plant = self.state_kind, self.plant.name
        if plant == "lorenz":
            x, x_next = self.plant.encode(x), self.plant.encode(x_next)
        if plant == "pendulum":
            if kind == "latest":
                return rewards.pendulum_latest(x, a)  # (4.11)
            if kind == "extended":
                return rewards.pendulum_extended(x, past, a)  # (4.12)/(4.15)
            return rewards.pendulum_output(outputs, past, a)  # (4.17)
        if kind == "latest":
            return rewards.lorenz_latest(x, a, x_next)  # (4.13)
        if kind == "extended":
            return rewards.lorenz_extended(x, past, a, x_next)  # (4.14)
        return rewards.lorenz_output(outputs, past, a, self.outputs.items)  # (4.19)
