"""One training loop for every off-policy agent, K members (seeds, or variants of one shape) at once.

Act (batched over members), step the batched environment, store, update every step, evaluate on
the protocol's schedule with a fixed evaluation set and the deterministic policy, report curves,
and checkpoint at episode boundaries (weights, optimisers, replay, random streams, counters) so
that a resumed run continues exactly. A member whose episode ends before the others' begins its
next one at once (only a step at which every member is at a boundary may checkpoint). A member
whose loss becomes NaN or infinite is reported as failed; the others go on (members share no parameters).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch

from ..envs.streams import Stream
from .noise import SCHEDULES, GaussianNoise, OUNoise
from .replay import Replay


@dataclass
class LoopConfig:
    steps: int
    batch_size: int = 64
    replay_capacity: int = 100_000
    warmup_steps: int = 0  # uniformly random actions before this step
    learning_starts: int = 0
    updates_per_step: int = 1
    eval_every: int = 10_000
    checkpoint_every: int = 10_000
    noise: str = "ou"  # ou | ou-4.9 | ou-4.10 | gaussian | none (SAC explores by itself)
    noise_sigma: float = 0.3
    noise_theta: float = 0.15
    init_states: int = 2000  # tau-CMDP: initial states drawn for the kappa loss (6.11)/(6.17) before training
    record_trajectories: int = 0  # final policy: store this many evaluation trajectories


class Trainer:
    """The loop's state; ``run`` drives it to cfg.steps, reporting through a RunContext."""

    def __init__(
        self,
        agent,
        env,
        cfg: LoopConfig,
        evaluate: Callable,
        seeds: list[int],
        device: str = "cpu",
        initial: Callable[[int], np.ndarray] | None = None,
    ):
        self.agent, self.env, self.cfg, self.evaluate, self.seeds = agent, env, cfg, evaluate, seeds
        self.lagrangian = getattr(agent, "lag", None) is not None
        fields = {"obs": env.obs_dim, "action": env.act_dim, "reward": 1, "next_obs": env.obs_dim, "done": 1}
        if self.lagrangian:
            fields["stl_reward"] = 1
        # a buffer larger than the run never wraps: hold only what the run can fill (same numbers, less memory)
        self.replay = Replay(seeds, min(cfg.replay_capacity, cfg.steps), fields, device, purpose="replay")
        self.init_states = None
        if self.lagrangian:  # (6.11)/(6.17)'s initial states: cfg.init_states draws of p0, then each episode's start
            episodes = cfg.steps // env.episode_steps + 1
            self.init_states = Replay(
                seeds, cfg.init_states + episodes, {"obs": env.obs_dim}, device, purpose="initial-states"
            )
            if initial is not None:
                self.init_states.extend(obs=initial(cfg.init_states))
        if cfg.noise.startswith("ou"):
            self.noise = OUNoise(seeds, env.act_dim, cfg.noise_theta, 0.0, cfg.noise_sigma)
        elif cfg.noise == "gaussian":
            self.noise = GaussianNoise(seeds, env.act_dim, cfg.noise_sigma)
        else:
            self.noise = None
        self.random_actions = Stream(seeds, "warmup-actions", "uniform", env.act_dim)
        self.step, self.episode = 0, 0
        self.failed: set[int] = set()
        self.obs = None
        self._losses: dict[str, list[np.ndarray]] = {}

    # -- checkpoints ------------------------------------------------------------------------------
    def state(self) -> dict:
        return {
            "agent": self.agent.state(),
            "replay": self.replay.state(),
            "init_states": self.init_states.state() if self.init_states else {},
            "env": {k: s.state() for k, s in self.env.streams().items()},
            "noise": self.noise.state() if self.noise else {},
            "random_actions": self.random_actions.state(),
            "losses": {k: torch.from_numpy(np.stack(v)) for k, v in self._losses.items()},
            "step": self.step,
            "episode": self.episode,
            "failed": sorted(self.failed),
        }

    def load(self, state: dict) -> None:
        self.agent.load(state["agent"])
        self.replay.load(state["replay"])
        if self.init_states:
            self.init_states.load(state["init_states"])
        for k, s in self.env.streams().items():
            s.load(state["env"][k])
        if self.noise:
            self.noise.load(state["noise"])
        self.random_actions.load(state["random_actions"])
        self._losses = {k: list(v.numpy()) for k, v in state["losses"].items()}
        self.step, self.episode, self.failed = int(state["step"]), int(state["episode"]), set(state["failed"])

    # -- the loop -----------------------------------------------------------------------------------
    def _begin_episode(self) -> None:
        self.obs = self.env.reset()
        if self.noise:
            self.noise.reset()
        if self.init_states:
            self.init_states.add(obs=self.obs)
        self.episode += 1

    def _restart(self, mask: np.ndarray) -> None:
        """Begin new episodes for the members in ``mask`` only (their episodes ended apart from the
        others', e.g. at |x2| > x2_limit): member i then does exactly what it does alone."""
        if self.init_states:
            raise RuntimeError(
                "a Lagrangian learner's initial-state buffer needs the episodes of a batch to end together"
            )
        self.obs = self.env.reset(mask)
        if self.noise:
            self.noise.reset(mask)

    def _action(self) -> np.ndarray:
        env = self.env
        if self.step < self.cfg.warmup_steps:
            u = self.random_actions.draw()
            return env.action_low + (env.action_high - env.action_low) * u
        a = self.agent.act(self.obs, explore=True)
        if self.noise is not None:
            sigma, weight = SCHEDULES[self.cfg.noise](self.episode, self.cfg.noise_sigma)  # (4.9)/(4.10)
            a = a + weight * self.noise.sample(sigma)
        return np.clip(a, env.action_low, env.action_high)

    def _check(self, losses: dict, ctx) -> None:
        for name, v in losses.items():
            v = v.detach().cpu().numpy().reshape(len(self.seeds), -1)
            self._losses.setdefault(name, []).append(v.mean(1))
            bad = ~np.isfinite(v).all(1)
            for i in np.flatnonzero(bad):
                if i not in self.failed:
                    self.failed.add(int(i))
                    ctx.fail_member(int(i), f"Diverged: {name} became non-finite at step {self.step}")

    def run(self, ctx) -> dict[int, dict[str, float]]:
        """Train to cfg.steps; returns the last evaluation per surviving seed."""
        cfg = self.cfg
        if ctx.resume is not None:
            self.load(ctx.resume)  # checkpoints are taken at episode boundaries only
        every = cfg.checkpoint_every
        next_ckpt = (self.step // every + 1) * every
        last_eval: dict[str, np.ndarray] = {}
        episode_over = True
        while self.step < cfg.steps:
            if episode_over:
                if self.step >= next_ckpt:
                    ctx.checkpoint(self.step, self.state())
                    next_ckpt = (self.step // every + 1) * every
                self._begin_episode()
            a = self._action()
            nxt, reward, terminated, truncated, info = self.env.step(a)
            extra = {"stl_reward": info["stl_reward"]} if self.lagrangian else {}
            self.replay.add(obs=self.obs, action=a, reward=reward, next_obs=nxt, done=terminated.astype(float), **extra)
            self.obs = nxt
            self.step += 1
            done = terminated | truncated
            episode_over = bool(
                done.all()
            )  # every member at a boundary: the next step begins episodes (and may checkpoint)
            if done.any() and not episode_over:
                self._restart(done)
            if self.step >= cfg.learning_starts and self.replay.size >= cfg.batch_size:
                for _ in range(cfg.updates_per_step):
                    batch = self.replay.sample(cfg.batch_size)
                    if self.init_states:
                        batch["init_obs"] = self.init_states.sample(cfg.batch_size)["obs"]
                    self._check(self.agent.update(batch), ctx)
            if self.step % cfg.eval_every == 0 or self.step == cfg.steps:
                last_eval = self.evaluate(self.agent)
                curve = {k: np.asarray(v).tolist() for k, v in last_eval.items()}
                for name, vals in self._losses.items():
                    # each seed's losses contiguous, so its mean is summed in the same order in any batch
                    curve[f"train/{name}"] = np.ascontiguousarray(np.stack(vals).T).mean(1).tolist()
                self._losses = {}
                ctx.curve(self.step, curve)
                ctx.progress(
                    self.step,
                    cfg.steps,
                    **{
                        k: float(np.nanmean(v)) for k, v in last_eval.items() if np.isfinite(np.asarray(v, float)).any()
                    },
                )
            elif self.step % 500 == 0:
                ctx.progress(self.step, cfg.steps)
        if not last_eval:  # resumed from the final checkpoint of a run that died before it was recorded
            last_eval = self.evaluate(self.agent)
        if self.cfg.record_trajectories:
            record_trajectories(
                ctx, self.evaluate(self.agent, record=self.cfg.record_trajectories)["trajectories"], self.failed
            )
        ctx.checkpoint(self.step, self.state())  # the trained networks, for experiments that load them
        return {
            i: {k: float(np.asarray(v)[i]) for k, v in last_eval.items()}
            for i in range(len(self.seeds))
            if i not in self.failed
        }


def record_trajectories(ctx, traj: dict[str, np.ndarray], failed: set[int]) -> None:
    """Trajectories of the final deterministic policy, as evaluations over (episode, t) points (Figs 4.8, 5.11):
    ``traj[name]`` [K, episodes, T + 1, n] is stored as the metrics name0 .. name{n-1}, for each member not in
    ``failed``."""
    n_members, n_ep, n_t, _ = traj["state"].shape
    episode, t = np.meshgrid(np.arange(n_ep), np.arange(n_t), indexing="ij")
    pts = {"episode": episode.ravel().astype(float).tolist(), "t": t.ravel().astype(float).tolist()}
    for i in range(n_members):
        if i not in failed:
            ctx.evaluations(
                i,
                pts,
                {f"{name}{j}": v[i, :, :, j].ravel().tolist() for name, v in traj.items() for j in range(v.shape[3])},
            )
