"""The run code of Chapter 3's jobs on the NAF networks pre-trained on virtual systems: the stage-1
sources (published, selected), the scores and maps of the basis, stage 2 (Algorithm 1) and plain NAF online.
What each is and reads is declared in algorithms/chapter3.py; the pre-trained networks arrive as the final
checkpoints of their runs. This module is imported by the worker only.
"""

from __future__ import annotations

import hashlib
import itertools
from importlib import resources
from pathlib import Path

import numpy as np
import torch

from ..agents.naf import NAF
from ..agents.noise import stage2_scale
from ..agents.replay import Replay
from ..agents.stage2 import LinearQ
from ..algorithms.chapter3 import stage1_runs
from ..algorithms.train import NAFAlgorithm
from ..envs.streams import Stream
from ..envs.xi_pendulum import XiPendulumEnv
from ..systems import xi_pendulum as plant
from .base import Diverged, Job
from .lqr_grid import grid_points


def load_basis(task, names: list[str]):
    """The stage-1 NAF networks as one NAF whose N members are the named virtual systems."""

    p = task.config["agent"]["params"]
    states = [_member_network(task, "/".join(map(str, key))) for key in stage1_runs(p, names)]
    weights = [k for k in states[0] if k.endswith("weight")]
    sizes = [states[0][weights[0]].shape[1]] + [states[0][w].shape[2] for w in weights]
    act_dim = 1
    basis = NAF(list(range(len(names))), sizes[0], act_dim, NAFAlgorithm.hyperparams(hidden=sizes[1:-1]))
    basis.net.load_state_dict({k: torch.cat([s[k] for s in states]) for k in states[0]})
    return basis


AUTHORS_DIR = Path(str(resources.files("ctlrl") / "data" / "authors_ch3"))


def published_network(file: str, directory: Path = AUTHORS_DIR) -> dict:
    """One of the authors' networks in the project's NAF layout: a BatchedMLP of one member.

    The file's SHA-256 must match SHA256SUMS beside it (the copy is byte-identical to the authors'
    commit); it is read with ``weights_only=True``. Their layout (Control_Policy_Plot/network.py):
    linear1..linear4 (ReLU), then the heads V, mu, L, each Linear(128, 1); the project's NAF reads one
    last layer whose outputs are [V, mu, L] (agents/naf.py: mu = tanh, L's diagonal exponentiated, as
    theirs). Hidden weights are transposed into [1, in, out]; the heads are stacked side by side.
    """

    path = directory / file
    sums = dict(reversed(line.split()) for line in (directory / "SHA256SUMS").read_text().splitlines() if line.strip())
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    if sums.get(file) != digest:
        raise ValueError(
            f"{path}: SHA-256 {digest} does not match SHA256SUMS ({sums.get(file)}); "
            f"restore the authors' file (SOURCE.md)"
        )
    theirs = torch.load(path, weights_only=True)
    layers = [(theirs[f"linear{i}.weight"], theirs[f"linear{i}.bias"]) for i in range(1, 5)]
    layers.append(
        (
            torch.cat([theirs[h + ".weight"] for h in ("V", "mu", "L")]),
            torch.cat([theirs[h + ".bias"] for h in ("V", "mu", "L")]),
        )
    )
    out = {}
    for i, (w, b) in enumerate(layers):
        out[f"layers.{i}.weight"] = w.T.contiguous()[None].float()
        out[f"layers.{i}.bias"] = b[None, None].float()
    return out


def _member_network(task, key: str) -> dict:
    """The trained network of the input run ``key`` ("experiment/variant/seed"): its member's slice of the
    final checkpoint of its task (which holds several members when variants trained as one batch)."""

    found = task.inputs[key]
    state = torch.load(found["path"], weights_only=True)
    member = state["runs"].index(found["run"]) if "runs" in state else state["seeds"].index(int(key.rsplit("/", 1)[1]))
    return {k: v[member : member + 1] for k, v in state["job"]["agent"]["net/net"].items()}


def points(xi: np.ndarray) -> dict[str, list[float]]:
    return {"xi1": xi[:, 0].tolist(), "xi2": xi[:, 1].tolist()}


def greedy_policies(basis, systems: int):
    """All K policies mu_j*(x) of the basis at once as one numpy policy on states x [K * systems, 2],
    block j (rows j*systems .. (j+1)*systems - 1) following mu_j*."""

    def policy(x):
        obs = np.stack([np.sin(x[:, 0]), np.cos(x[:, 0]), x[:, 1]], -1).reshape(basis.K, systems, 3)
        return basis.act(obs, explore=False)[..., 0].reshape(-1)

    return policy


def score_summary(score: np.ndarray, prefix: str = "") -> dict[str, float]:
    return {
        f"{prefix}good_fraction": float(np.mean(score > plant.GOOD_SCORE)),
        f"{prefix}worst_score": float(score.min()),
        f"{prefix}median_score": float(np.median(score)),
    }


class NAFScoreJob(Job):
    """The score (3.15) of every basis policy mu_j* on every grid system, one batch of N x G rollouts."""

    def run(self, task, ctx):
        names = task.config["agent"]["params"]["basis"]
        basis, xi = load_basis(task, names), grid_points(task.config)[1]
        N, G = len(names), len(xi)
        x0 = np.tile(task.config["system"]["params"]["x0"], (N * G, 1))
        policy = greedy_policies(basis, G)  # every policy on every system: one batch of N x G rollouts
        sp = task.config["system"]["params"]
        x, total = plant.rollout_score(
            policy, np.tile(xi, (N, 1)), x0, task.config["protocol"]["steps"], sp["g"], sp["dt"]
        )
        scores = (total + plant.terminal_reward(policy, x)).reshape(N, G)
        metrics, summary = {}, {}
        for j, name in enumerate(names):
            metrics[f"score_{name}"] = scores[j].tolist()
            summary.update(score_summary(scores[j], f"{name}/"))
        ctx.progress(1, 1)
        ctx.evaluations(0, points(xi), metrics)
        return {0: summary}


class NAFPolicyMapJob(Job):
    """mu_j*(x) of every basis network over the state plane, and at the origin."""

    def run(self, task, ctx):
        p = task.config["agent"]["params"]
        basis = load_basis(task, p["basis"])
        x1 = np.linspace(-np.pi, np.pi, p["resolution"])
        x2 = np.linspace(-p["x2_max"], p["x2_max"], p["resolution"])
        grid = np.array(list(itertools.product(x1, x2)))
        obs = np.stack([np.sin(grid[:, 0]), np.cos(grid[:, 0]), grid[:, 1]], -1)
        mu = basis.act(np.repeat(obs[None], basis.K, 0), explore=False)[..., 0]
        at_origin = basis.act(np.repeat(np.array([[[0.0, 1.0, 0.0]]]), basis.K, 0), explore=False)[:, 0, 0]
        metrics = {f"mu_{n}": mu[j].tolist() for j, n in enumerate(p["basis"])}
        ctx.evaluations(0, {"x1": grid[:, 0].tolist(), "x2": grid[:, 1].tolist()}, metrics)
        return {0: {f"{n}/mu_at_origin": float(at_origin[j]) for j, n in enumerate(p["basis"])}}


class PublishedNAFJob(Job):
    """The authors' network, checked, converted and scored (3.15) on its own virtual system."""

    def run(self, task, ctx):

        state = published_network(task.config["agent"]["params"]["file"])
        net = NAF([0], 3, 1, NAFAlgorithm.hyperparams(hidden=[128] * 4))
        net.net.load_state_dict(state)
        sp, steps = task.config["system"]["params"], task.config["protocol"]["steps"]
        policy = greedy_policies(net, 1)
        x, total = plant.rollout_score(
            policy, np.array([[sp["xi1"], sp["xi2"]]]), np.array([sp["x0"]]), steps, sp["g"], sp["dt"]
        )
        score = float((total + plant.terminal_reward(policy, x))[0])
        ctx.curve(steps, {"return": [score]})
        ctx.checkpoint(steps, {"agent": {"net/net": state}})
        ctx.progress(1, 1)
        return {0: {"own_system_score": score, "final_norm": float(np.linalg.norm(x[0]))}}


class SelectedNAFJob(Job):
    """The selection of ``SelectedNAFAlgorithm``: every candidate scored on its own system, the best kept."""

    def run(self, task, ctx):

        p, sp = task.config["agent"]["params"], task.config["system"]["params"]
        (seed,) = task.seeds
        keys = {
            s: f"{p['pretrain']}/{p['pretrained']}/{s}" for s in self.algorithm.candidate_seeds(p["candidates"], seed)
        }
        seeds = [s for s, key in keys.items() if "diverged" not in task.inputs[key]]
        if not seeds:
            raise Diverged(f"every candidate's pre-training diverged ({', '.join(keys.values())})")
        states = [_member_network(task, keys[s]) for s in seeds]
        nets = NAF(list(range(len(seeds))), 3, 1, NAFAlgorithm.hyperparams(hidden=[128] * 4))
        nets.net.load_state_dict({k: torch.cat([st[k] for st in states]) for k in states[0]})
        policy = greedy_policies(nets, 1)  # candidate j on row j, each on the one own system
        K = len(seeds)
        x, total = plant.rollout_score(
            policy,
            np.tile([[sp["xi1"], sp["xi2"]]], (K, 1)),
            np.tile([sp["x0"]], (K, 1)),
            task.config["protocol"]["steps"],
            sp["g"],
            sp["dt"],
        )
        scores = total + plant.terminal_reward(policy, x)
        best = int(np.argmax(scores))
        ctx.curve(task.config["protocol"]["steps"], {"return": [float(scores[best])]})
        ctx.evaluations(0, {"seed": [float(s) for s in seeds]}, {"own_system_score": scores.tolist()})
        ctx.checkpoint(task.config["protocol"]["steps"], {"agent": {"net/net": states[best]}})
        ctx.progress(1, 1)
        summary = {
            "own_system_score": float(scores[best]),
            "chosen_seed": float(seeds[best]),
            "final_norm": float(np.linalg.norm(x[best])),
        }
        if len(seeds) < len(keys):  # only then: the selections stored before this rule keep their rows
            summary["diverged_candidates"] = float(len(keys) - len(seeds))
        return {0: summary}


class Exploration:
    """The stage-2 / online exploration noise (Sec. 3.3.1 / 3.3.2) of B systems, one N(0, 1) stream each.

    A draw is taken every step whatever the kind, so the kinds see the same normals. On stage-1 seed
    k > 0 the streams are the purpose's with k appended: the noise seeds of different stage-1 seeds are
    independent, so a mean over stage-1 seeds averages independent runs. ``gated-hold``
    follows the authors' scripts (Variation_5_50/environment.py: ``noise`` is redrawn only while
    ||x|| >= 0.05 and added as it is below); ``gated`` is the text's reading (no noise below 0.05).
    """

    def __init__(self, p: dict, streams: list[int], purpose: str, stage1_seed: int = 0):
        if stage1_seed:  # noise seed s of another stage-1 seed draws other numbers than s of seed 0
            purpose = f"{purpose}/stage1-seed-{stage1_seed}"
        self.p, self.stream = p, Stream(streams, purpose, "normal", 1)
        self.held = np.zeros(len(streams))

    def __call__(self, k: int, x: np.ndarray) -> np.ndarray:
        """The noise at step k for states x [B, 2]."""

        p, normal = self.p, self.stream.draw()[:, 0]
        if p["noise"] == "decay":
            return stage2_scale(k, p["noise_scale"], p["noise_until"]) * normal
        outside = np.linalg.norm(x, axis=1) >= p["gate"]
        if p["noise"] == "gated":
            return np.where(outside, p["noise_scale"] * normal, 0.0)
        self.held = np.where(outside, p["noise_scale"] * normal, self.held)
        return self.held


def _trace(ctx, k: int, x: np.ndarray, a: np.ndarray, extra: dict | None = None) -> None:
    """One curve point per seed: x [S, 2] and a [S] of each seed's first system (the traced one)."""
    values = {"x1": x[:, 0], "x2": x[:, 1], "a": a, "norm": np.linalg.norm(x, axis=1), **(extra or {})}
    ctx.curve(k, values)


class LinearQJob(Job):
    """Algorithm 1 on S x G systems, seed-major (``LinearQAlgorithm``)."""

    def run(self, task, ctx):

        cfg, p = task.config, task.config["agent"]["params"]
        sp, steps, seeds = cfg["system"]["params"], cfg["protocol"]["steps"], task.seeds
        basis, xi = load_basis(task, p["basis"]), grid_points(cfg)[1]
        S, G = len(seeds), len(xi)
        streams = [s * 100_003 + g for s in seeds for g in range(G)]  # G < 100_003: one stream per (seed, system)
        ramp = ("xi2", *sp["xi2_ramp"]) if sp["xi2_ramp"] else None
        env = XiPendulumEnv(
            streams, xi=np.tile(xi, (S, 1)), x0=sp["x0"], episode_steps=steps + 1, xi_ramp=ramp, g=sp["g"], dt=sp["dt"]
        )
        learner = LinearQ(basis, S * G, alpha=p["alpha"], gamma=p["gamma"], eta=p["eta"], eps_w=p["eps_w"])
        noise = Exploration(p, streams, "stage2-noise", p["stage1_seed"])
        obs = env.reset()
        online = np.zeros(S * G)
        for k in range(steps + 1):  # Algorithm 1: k = 0..K
            x = env.x.copy()
            a = np.clip(learner.greedy(obs)[:, 0] + noise(k, x), -1, 1)
            if cfg["protocol"]["trace"]:
                w = learner.w.numpy()[::G]
                _trace(ctx, k, x[::G], a[::G], {f"w_{n}": w[:, j] for j, n in enumerate(p["basis"])})
            nxt, r, *_ = env.step(a[:, None])
            online += r
            learner.update(obs, a[:, None], r, nxt)
            if not np.all(np.isfinite(learner.w.numpy())):
                raise Diverged(f"stage-2 weights became non-finite at step {k}")
            obs = nxt
            if k % 100 == 0:
                ctx.progress(k, steps)
        final = self._final_score(learner, np.tile(xi, (S, 1)), sp, steps)
        norm = np.linalg.norm(env.x, axis=1)
        w = learner.w.numpy()
        out = {}
        for i in range(S):
            mine = slice(i * G, (i + 1) * G)
            fallbacks = learner.fallbacks[mine]
            ctx.evaluations(
                i,
                points(xi),
                {
                    "score": online[mine].tolist(),
                    "final_policy_score": final[mine].tolist(),
                    "final_norm": norm[mine].tolist(),
                    "fallback_solves": fallbacks.astype(float).tolist(),
                    "kept_steps": learner.kept[mine].astype(float).tolist(),
                    **{f"w_{n}": w[mine, j].tolist() for j, n in enumerate(p["basis"])},
                },
            )
            out[i] = {
                **score_summary(online[mine]),
                **score_summary(final[mine], "final_policy/"),
                "settled_fraction": float(np.mean(norm[mine] < 0.05)),
                "fallback_solves": float(fallbacks.sum()),
                "fallback_systems": float(np.count_nonzero(fallbacks)),
                "kept_steps": float(learner.kept[mine].sum()),
            }
        return out

    @staticmethod
    def _final_score(learner, xi, sp, steps) -> np.ndarray:
        """G of the greedy policy with the final w, rerun from x0 without learning (3.15)."""
        counted = learner.fallbacks.copy()  # the rerun's solves are not learning steps

        def policy(x):
            obs = np.stack([np.sin(x[:, 0]), np.cos(x[:, 0]), x[:, 1]], -1)
            return learner.greedy(obs)[:, 0]

        x, total = plant.rollout_score(policy, xi, np.tile(sp["x0"], (len(xi), 1)), steps, g=sp["g"], dt=sp["dt"])
        learner.fallbacks = counted
        return total + plant.terminal_reward(policy, x)


class NAFOnlineJob(Job):
    """Plain NAF online on the real system, one seed a task (``NAFOnlineAlgorithm``)."""

    def run(self, task, ctx):

        cfg, p = task.config, task.config["agent"]["params"]
        sp, steps, seeds = cfg["system"]["params"], cfg["protocol"]["steps"], task.seeds
        ramp = ("xi2", *sp["xi2_ramp"]) if sp["xi2_ramp"] else None
        env = XiPendulumEnv(
            seeds, xi=(sp["xi1"], sp["xi2"]), x0=sp["x0"], episode_steps=steps + 1, xi_ramp=ramp, g=sp["g"], dt=sp["dt"]
        )
        hp = NAFAlgorithm.hyperparams({k: p[k] for k in ("hidden", "lr", "gamma", "tau", "grad_clip")})
        agent = NAF(seeds, env.obs_dim, env.act_dim, hp, task.device)
        if p["init_from"]:
            state = load_basis(task, [p["init_from"]]).net.state_dict()
            agent.net.load_state_dict({k: v.repeat(len(seeds), *[1] * (v.dim() - 1)) for k, v in state.items()})
            agent.target.load_state_dict(agent.net.state_dict())
        replay = Replay(seeds, steps + 1, {"obs": 3, "action": 1, "reward": 1, "next_obs": 3, "done": 1}, task.device)
        noise = Exploration(p, seeds, "naf-online-noise", p["stage1_seed"])
        obs, online = env.reset(), np.zeros(len(seeds))
        for k in range(steps + 1):
            x = env.x.copy()
            raw = agent.act(obs, explore=False)[:, 0] + noise(k, x)
            if cfg["protocol"]["trace"]:
                _trace(ctx, k, x, np.clip(raw, -1, 1))
            nxt, r, *_ = env.step(raw[:, None])
            online += r
            if np.all(np.abs(raw) <= 1):  # the authors' code keeps only transitions with |a| <= 1 (one seed a task)
                replay.add(obs=obs, action=raw[:, None], reward=r, next_obs=nxt, done=np.zeros(len(seeds)))
            if replay.size >= p["batch_size"]:
                loss = agent.update(replay.sample(p["batch_size"]))["q_loss"]
                if not torch.all(torch.isfinite(loss)):
                    raise Diverged(f"NAF loss became non-finite at step {k}")
            obs = nxt
            if k % 100 == 0:
                ctx.progress(k, steps)
        norm = np.linalg.norm(env.x, axis=1)
        return {i: {"score": float(online[i]), "final_norm": float(norm[i])} for i in range(len(seeds))}
