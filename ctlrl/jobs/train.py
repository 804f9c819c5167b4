"""Off-policy training runs: NAF, DDPG, TD3 and SAC (and their Lagrangian forms) on any env system.

The seeds of a task train as one batch (agents/loop.py). Evaluation follows the text: every
``eval_every`` steps the deterministic policy runs ``eval_episodes`` episodes from initial
states drawn once from p0 with ``eval_seed`` (or from the fixed ``eval_x0``), in one batched
environment of K x episodes; it reports the discounted return, the average reward, and where
the environment declares more, the metrics it reports (envs/base.py: the success rate of an STL
task, the discounted STL-reward sum of a tau-CMDP). The trainer names no environment.
What each learner reads is declared in algorithms/train.py.
"""

from __future__ import annotations

import hashlib
import importlib

import numpy as np
import torch

from .. import envs
from ..agents.loop import LoopConfig, Trainer
from ..algorithms.train import LOOP_PARAMS
from .base import Job


def evaluator(systems: list[dict], seeds: list[int], protocol: dict, gamma: float):
    """A function agent -> {metric: [K]} running the fixed evaluation set with the deterministic policy;
    ``systems[i]`` is member i's resolved system block. On a constrained task (a tau-CMDP) it also reports
    the share of the evaluation trajectories that violate the formula and the mean discounted reward of
    those that satisfy it (NaN when none does)."""
    K, E = len(seeds), protocol["eval_episodes"]
    eval_seeds = [protocol["eval_seed"] * 1000 + e for _ in seeds for e in range(E)]
    x0 = protocol["eval_x0"] or None
    if protocol["eval_steps"]:
        systems = [{**s, "params": {**s["params"], "episode_steps": protocol["eval_steps"]}} for s in systems]
    system = [s for s in systems for _ in range(E)]  # member i's E evaluation episodes on its own system

    def evaluate(agent, record: int = 0) -> dict[str, np.ndarray]:
        """The metrics [K]; with ``record`` > 0 also 'trajectories' {name: [K, record, T + 1, n]} of the first
        episodes (envs/base.py ``recorded``: the state, and where the environment has one, the held input)."""
        env = envs.make(system, eval_seeds)
        obs = env.reset(x0=None if x0 is None else np.array(x0, float))
        ret, total = np.zeros(K * E), np.zeros(K * E)
        extra = {metric: np.zeros(K * E) for metric in env.discounted_metrics().values()}
        disc, info = 1.0, {}
        keep = min(record, E)
        averaged = {metric: np.zeros(K * E) for metric in env.averaged_metrics().values()}
        traj = [{k: v.reshape(K, E, -1)[:, :keep].copy() for k, v in env.recorded().items()}] if keep else []
        for _ in range(env.episode_steps):
            a = agent.act(obs.reshape(K, E, -1), explore=False).reshape(K * E, -1)
            obs, r, _, _, info = env.step(a)
            if keep:
                traj.append({k: v.reshape(K, E, -1)[:, :keep].copy() for k, v in env.recorded().items()})
            ret += disc * r
            total += r
            for key, metric in env.discounted_metrics().items():
                extra[metric] += disc * info[key]
            for key, metric in env.averaged_metrics().items():
                averaged[metric] += info[key]
            disc *= gamma
        per_episode = {
            "return": ret,
            "total_reward": total,
            "average_reward": total / env.episode_steps,
            **extra,
            **{m: v / env.episode_steps for m, v in averaged.items()},
            **env.evaluation_metrics(info),
        }
        out = {name: np.asarray(v, float).reshape(K, E).mean(1) for name, v in per_episode.items()}
        if env.discounted_metrics() and "success_rate" in per_episode:  # a constrained task (Sec. 6.4): the trade-off
            met = np.asarray(per_episode["success_rate"]).reshape(K, E) > 0.5
            ret = per_episode["return"].reshape(K, E)
            out["violation_share"] = 1.0 - met.mean(1)
            out["return_satisfying"] = np.where(met.any(1), (ret * met).sum(1) / np.maximum(met.sum(1), 1), np.nan)
        if keep:  # {"state": [K, record, T + 1, n], ...}: what the environment records per step
            out["trajectories"] = {k: np.stack([t[k] for t in traj], axis=2) for k in traj[0]}
        for name in ("kappa", "alpha"):
            if getattr(agent, "lag", None) is not None or name == "alpha":
                value = getattr(agent, name, None)
                if isinstance(value, torch.Tensor):
                    out[name] = value.cpu().numpy().astype(float)
        return out

    return evaluate


def initial_observations(systems: list[dict], seeds: list[int], n: int) -> np.ndarray:
    """n observations of each member's reset distribution p0 [K, n, obs_dim], drawn from environments seeded
    from the member's seed alone (sha256 of seed and index): the kappa loss's initial states (Sec. 6.4)."""

    def seed(s: int, j: int) -> int:
        return int.from_bytes(hashlib.sha256(f"{s}/initial-states/{j}".encode()).digest()[:4], "little")

    env = envs.make([sys for sys in systems for _ in range(n)], [seed(s, j) for s in seeds for j in range(n)])
    return env.reset().reshape(len(seeds), n, -1)


class TrainJob(Job):
    """The run of a ``TrainAlgorithm``: its learner trained on the batch of its members' environments."""

    def agent_class(self) -> type:
        module, _, name = self.algorithm.agent.partition(":")
        return getattr(importlib.import_module(f"ctlrl.agents.{module}"), name)

    def build(self, config: dict, seeds: list[int], device: str = "cpu", members: list[dict] | None = None):
        """The trainer of K = len(seeds) members; ``members[i]`` is member i's config when they differ
        (a batch of variants, ``batch_key``), else every member runs ``config``."""
        members = members or [config] * len(seeds)
        p = config["agent"]["params"]  # equal for every member: batch_key keeps the algorithm's params in the key
        systems = [m["system"] for m in members]
        env = envs.make(systems, seeds)
        hp = self.algorithm.hyperparams(p, float(env.action_high[0]))
        agent = self.agent_class()(seeds, env.obs_dim, env.act_dim, hp, device)
        loop = LoopConfig(
            steps=config["protocol"]["steps"],
            eval_every=config["protocol"]["eval_every"],
            checkpoint_every=config["protocol"]["checkpoint_every"],
            record_trajectories=config["protocol"]["record_trajectories"],
            **{k: p[k] for k in LOOP_PARAMS},
        )
        return Trainer(
            agent,
            env,
            loop,
            evaluator(systems, seeds, config["protocol"], hp.gamma),
            seeds,
            device,
            initial=lambda n: initial_observations(systems, seeds, n),
        )

    def run(self, task, ctx):
        return self.build(task.config, task.seeds, task.device, [r.config for r in task.runs]).run(ctx)
