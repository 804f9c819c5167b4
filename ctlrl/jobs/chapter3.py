"""Chapter 3 jobs that use the NAF networks pre-trained on virtual systems (experiment chapter3-pretrain).

- ``naf-score``: the score (3.15) of each pre-trained greedy policy mu_j* on every grid system (Fig. 3.4).
- ``naf-policy-map``: mu_j*(x) over the state plane (Fig. 3.3).
- ``linear-q``: stage 2, Algorithm 1, online on every grid system at once (Figs 3.6-3.11).
- ``naf-online``: plain NAF learning online on the real system, from scratch or from one
  pre-trained network (Figs 3.12-3.14).
The pre-trained networks arrive as the final checkpoints of the chapter3-pretrain runs.
The learners (torch) are imported inside ``run``: the spec loader imports this module for the schemas.
"""
from __future__ import annotations

import itertools

import numpy as np

from ..envs.streams import Stream
from ..envs.xi_pendulum import XiPendulumEnv
from ..schema import Field, FieldError
from ..systems import xi_pendulum as plant
from . import Diverged, Job
from .lqr_grid import grid_points

PRETRAIN = "chapter3-pretrain"


def _names(value):
    if isinstance(value, list) and value and all(isinstance(v, str) for v in value):
        return value
    raise FieldError(f"expected a non-empty list of {PRETRAIN} variant names such as [v1, v2], got {value!r}")


def load_basis(task, names: list[str], source: str = PRETRAIN):
    """The pre-trained NAF networks as one NAF whose N members are the named virtual systems."""
    import torch

    from ..agents.base import HyperParams
    from ..agents.naf import NAF

    states = [torch.load(task.inputs[f"{source}/{n}/0"], weights_only=True)["job"]["agent"]["net/net"] for n in names]
    weights = [k for k in states[0] if k.endswith("weight")]
    sizes = [states[0][weights[0]].shape[1]] + [states[0][w].shape[2] for w in weights]
    act_dim = 1
    basis = NAF(list(range(len(names))), sizes[0], act_dim, HyperParams(hidden=sizes[1:-1], act_scale=1.0))
    basis.net.load_state_dict({k: torch.cat([s[k] for s in states]) for k in states[0]})
    return basis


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
    return {f"{prefix}good_fraction": float(np.mean(score > plant.GOOD_SCORE)), f"{prefix}worst_score": float(score.min()),
            f"{prefix}median_score": float(np.median(score))}


class _Basis(Job):
    systems = ("xi-pendulum",)
    basis_key = "basis"

    @classmethod
    def requires(cls, config):
        names = config["agent"]["params"][cls.basis_key]
        names = [names] if isinstance(names, str) else names
        return [(PRETRAIN, n, 0) for n in names if n]


class NAFScoreJob(_Basis):
    name = "naf-score"
    deterministic = True
    params = {"basis": Field("names", ["v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8"], check=_names)}
    protocol = {"steps": Field("int", 1000, size=True, doc="K of the score (3.15)")}

    def run(self, task, ctx):
        names = task.config["agent"]["params"]["basis"]
        basis, xi = load_basis(task, names), grid_points(task.config)[1]
        N, G = len(names), len(xi)
        x0 = np.tile(task.config["system"]["params"]["x0"], (N * G, 1))
        policy = greedy_policies(basis, G)  # every policy on every system: one batch of N x G rollouts
        sp = task.config["system"]["params"]
        x, total = plant.rollout_score(policy, np.tile(xi, (N, 1)), x0, task.config["protocol"]["steps"], sp["g"], sp["dt"])
        scores = (total + plant.terminal_reward(policy, x)).reshape(N, G)
        metrics, summary = {}, {}
        for j, name in enumerate(names):
            metrics[f"score_{name}"] = scores[j].tolist()
            summary.update(score_summary(scores[j], f"{name}/"))
        ctx.progress(1, 1)
        (seed,) = task.seeds
        ctx.evaluations(seed, points(xi), metrics)
        return {seed: summary}


class NAFPolicyMapJob(_Basis):
    name = "naf-policy-map"
    deterministic = True
    params = {"basis": Field("names", ["v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8"], check=_names),
              "x2_max": Field("float", 8.0), "resolution": Field("int", 61, size=True)}
    protocol = {}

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
        (seed,) = task.seeds
        ctx.evaluations(seed, {"x1": grid[:, 0].tolist(), "x2": grid[:, 1].tolist()}, metrics)
        return {seed: {f"{n}/mu_at_origin": float(at_origin[j]) for j, n in enumerate(p["basis"])}}


def _noise_params():
    return {
        "noise": Field("str", "decay", choices=("decay", "gated"),
                       doc="decay: (3.17) 0.1 N(0,1) scaled to 0 over 400 steps; gated: 0.1 N(0,1) while ||x|| >= 0.05"),
        "noise_scale": Field("float", 0.1),
        "noise_until": Field("int", 400),
        "gate": Field("float", 0.05),
    }


def exploration(p: dict, k: int, x: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The stage-2 / online exploration noise at step k for states x [G, 2] (Sec. 3.3.1 / 3.3.2)."""
    from ..agents.noise import stage2_scale

    if p["noise"] == "decay":
        return stage2_scale(k, p["noise_scale"], p["noise_until"]) * normal
    return np.where(np.linalg.norm(x, axis=1) >= p["gate"], p["noise_scale"], 0.0) * normal


def _trace(ctx, k: int, x: np.ndarray, a: np.ndarray, extra: dict | None = None) -> None:
    """One curve point per seed: x [S, 2] and a [S] of each seed's first system (the traced one)."""
    values = {"x1": x[:, 0], "x2": x[:, 1], "a": a, "norm": np.linalg.norm(x, axis=1), **(extra or {})}
    ctx.curve(k, values)


class LinearQJob(_Basis):
    """Algorithm 1 online on every system of the grid at once, for every seed at once.

    Seed s owns the exploration noise of its G systems (a stream per (seed, system)); the batch
    is S x G systems, seed-major, so seed s of a batch computes what seed s computes alone.
    """

    name = "linear-q"
    params = {"basis": Field("names", ["v1", "v2", "v3", "v4"], check=_names),
              "alpha": Field("float", 5e-5), "eta": Field("float", 1e-7), "eps_w": Field("float", 1e-9),
              "gamma": Field("float", 0.99), **_noise_params()}
    protocol = {"steps": Field("int", 1000, size=True, doc="K of Algorithm 1"),
                "trace": Field("bool", False, doc="store x, a and w_j at every step (single-system runs)")}

    def run(self, task, ctx):
        from ..agents.stage2 import LinearQ

        cfg, p = task.config, task.config["agent"]["params"]
        sp, steps, seeds = cfg["system"]["params"], cfg["protocol"]["steps"], task.seeds
        basis, xi = load_basis(task, p["basis"]), grid_points(cfg)[1]
        S, G = len(seeds), len(xi)
        streams = [s * 100_003 + g for s in seeds for g in range(G)]  # G < 100_003: one stream per (seed, system)
        ramp = ("xi2", *sp["xi2_ramp"]) if sp["xi2_ramp"] else None
        env = XiPendulumEnv(streams, xi=np.tile(xi, (S, 1)), x0=sp["x0"], episode_steps=steps + 1, xi_ramp=ramp,
                            g=sp["g"], dt=sp["dt"])
        learner = LinearQ(basis, S * G, alpha=p["alpha"], gamma=p["gamma"], eta=p["eta"], eps_w=p["eps_w"])
        noise = Stream(streams, "stage2-noise", "normal", 1)
        obs = env.reset()
        online = np.zeros(S * G)
        for k in range(steps + 1):                       # Algorithm 1: k = 0..K
            x = env.x.copy()
            a = np.clip(learner.greedy(obs)[:, 0] + exploration(p, k, x, noise.draw()[:, 0]), -1, 1)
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
        for i, seed in enumerate(seeds):
            mine = slice(i * G, (i + 1) * G)
            fallbacks = learner.fallbacks[mine]
            ctx.evaluations(seed, points(xi), {
                "score": online[mine].tolist(), "final_policy_score": final[mine].tolist(),
                "final_norm": norm[mine].tolist(), "fallback_solves": fallbacks.astype(float).tolist(),
                **{f"w_{n}": w[mine, j].tolist() for j, n in enumerate(p["basis"])}})
            out[seed] = {**score_summary(online[mine]), **score_summary(final[mine], "final_policy/"),
                         "settled_fraction": float(np.mean(norm[mine] < 0.05)),
                         "fallback_solves": float(fallbacks.sum()),
                         "fallback_systems": float(np.count_nonzero(fallbacks))}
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


class NAFOnlineJob(_Basis):
    """Standard NAF on the real system for K steps (Sec. 3.3.3), from random weights or one pre-trained net."""

    name = "naf-online"
    basis_key = "init_from"

    @classmethod
    def batches_seeds(cls, config):
        """No: a transition is kept only when its action is within [-1, 1] (the authors' code), so the
        seeds' buffers fill at different rates, and the batched Adam steps all members together."""
        return False
    params = {"init_from": Field("str", "", doc="a chapter3-pretrain variant to start from; empty: random"),
              "lr": Field("float", 5e-5), "batch_size": Field("int", 128), "gamma": Field("float", 0.99),
              "tau": Field("float", 0.005), "grad_clip": Field("float", 1.0), "hidden": Field("list[int]", [128] * 4),
              **_noise_params()}
    protocol = {"steps": Field("int", 1000, size=True), "trace": Field("bool", True)}

    def run(self, task, ctx):
        import torch

        from ..agents.base import HyperParams
        from ..agents.naf import NAF
        from ..agents.replay import Replay

        cfg, p = task.config, task.config["agent"]["params"]
        sp, steps, seeds = cfg["system"]["params"], cfg["protocol"]["steps"], task.seeds
        ramp = ("xi2", *sp["xi2_ramp"]) if sp["xi2_ramp"] else None
        env = XiPendulumEnv(seeds, xi=(sp["xi1"], sp["xi2"]), x0=sp["x0"], episode_steps=steps + 1, xi_ramp=ramp,
                            g=sp["g"], dt=sp["dt"])
        hp = HyperParams(hidden=p["hidden"], lr=p["lr"], gamma=p["gamma"], tau=p["tau"], grad_clip=p["grad_clip"])
        agent = NAF(seeds, env.obs_dim, env.act_dim, hp, task.device)
        if p["init_from"]:
            state = load_basis(task, [p["init_from"]]).net.state_dict()
            agent.net.load_state_dict({k: v.repeat(len(seeds), *[1] * (v.dim() - 1)) for k, v in state.items()})
            agent.target.load_state_dict(agent.net.state_dict())
        replay = Replay(seeds, steps + 1, {"obs": 3, "action": 1, "reward": 1, "next_obs": 3, "done": 1}, task.device)
        noise = Stream(seeds, "naf-online-noise", "normal", 1)
        obs, online = env.reset(), np.zeros(len(seeds))
        for k in range(steps + 1):
            x = env.x.copy()
            raw = agent.act(obs, explore=False)[:, 0] + exploration(p, k, x, noise.draw()[:, 0])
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
        return {s: {"score": float(online[i]), "final_norm": float(norm[i])} for i, s in enumerate(seeds)}
