"""Off-policy training runs: NAF, DDPG, TD3 and SAC (and their Lagrangian forms) on any env system.

The seeds of a task train as one batch (agents/loop.py). Evaluation follows the text: every
``eval_every`` steps the deterministic policy runs ``eval_episodes`` episodes from initial
states drawn once from p0 with ``eval_seed`` (or from the fixed ``eval_x0``), in one batched
environment of K x episodes; it reports the discounted return, the average reward, and where
the environment declares more, the metrics it reports (envs/base.py: the success rate of an STL
task, the discounted STL-reward sum of a tau-CMDP). The trainer names no environment.

The learners (torch) are imported when a run is built, not here: the spec loader reads these
classes for their schemas only.
"""

from __future__ import annotations

import importlib

import numpy as np

from .. import envs
from ..agents.noise import NOISES
from ..identity import work_key
from ..schema import Field, FieldError
from .base import Job


def _rates(value):
    if isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0:
        return [float(value)]
    if (
        isinstance(value, list)
        and value
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0 for v in value)
    ):
        return [float(v) for v in value]
    raise FieldError(f"expected a positive learning rate or a list of them (one per seed), got {value!r}")


LOOP_PARAMS = {  # what the training loop reads, for every algorithm (agents/loop.py LoopConfig)
    "batch_size": Field("int", 64),
    "replay_capacity": Field("int", 100_000, size=True),
    "warmup_steps": Field("int", 0, size=True, doc="uniformly random actions first"),
    "learning_starts": Field("int", 0, size=True),
    "updates_per_step": Field("int", 1),
    "noise": Field(
        "str", "ou", choices=NOISES, doc="ou | ou-4.9 | ou-4.10 (OU with the Chapter 4 schedules) | gaussian | none"
    ),
    "noise_sigma": Field("float", 0.3),
    "noise_theta": Field("float", 0.15, doc="OU only"),
}
LAGRANGIAN_PARAMS = {  # the tau-CMDP form (Sec. 6.4), read when l_stl is set
    "l_stl": Field("float", None, doc="tau-CMDP threshold: set to train the Lagrangian form"),
    "kappa_lr": Field("float", 1e-5),
    "kappa0": Field("float", 1.0),
    "pretrain_updates": Field("int", 0, size=True, doc="K_pre: updates on the STL reward only"),
    "handover_updates": Field("int", 0, size=True, doc="updates over which the objective moves smoothly"),
    "multiplier": Field(
        "str",
        "gradient",
        choices=("gradient", "pid"),
        added=True,
        doc="kappa's update: gradient (6.11)/(6.17), or PID (Stooke et al. 2020; agents/multiplier.py)",
    ),
    "kappa_kp": Field("float", 0.05, added=True, doc="PID: proportional gain on l_STL - Q_s"),
    "kappa_ki": Field("float", 5e-6, added=True, doc="PID: integral gain (per update)"),
    "kappa_kd": Field("float", 0.0, added=True, doc="PID: gain on the rise of the violation"),
}


def _actor_critic(actor_lr, critic_lr, tau) -> dict:
    return {
        "hidden": Field("list[int]", [256, 256], doc="hidden layer sizes"),
        "actor_lr": Field("float", actor_lr),
        "critic_lr": Field("float", critic_lr),
        "gamma": Field("float", 0.99),
        "tau": Field("float", tau, doc="soft target update rate (2.18)"),
    }


PROTOCOL = {
    "steps": Field("int", required=True, size=True, doc="environment steps per seed"),
    "eval_every": Field("int", 10_000, size=True),
    "eval_episodes": Field("int", 100, size=True),
    "eval_seed": Field("int", 2023),
    "eval_x0": Field("list[angle]", [], doc="fixed initial state for evaluation (Ch. 3/4); empty: draw from p0"),
    "checkpoint_every": Field("int", 10_000, size=True),
    "eval_steps": Field("int", 0, doc="episode length of evaluation; 0: the training episode length"),
    "record_trajectories": Field(
        "int", 0, size=True, doc="store this many trajectories of the final policy (Fig. 5.11)"
    ),
}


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
        import torch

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
    import hashlib

    def seed(s: int, j: int) -> int:
        return int.from_bytes(hashlib.sha256(f"{s}/initial-states/{j}".encode()).digest()[:4], "little")

    env = envs.make([sys for sys in systems for _ in range(n)], [seed(s, j) for s in seeds for j in range(n)])
    return env.reset().reshape(len(seeds), n, -1)


class TrainJob(Job):
    """An off-policy learner on an environment system. ``params`` holds exactly what the agent and the
    loop read, with their defaults; ``fixed`` holds the hyper-parameters that define the algorithm."""

    systems = None  # every registered system
    protocol = PROTOCOL
    agent: str = ""  # the learner, "module:Class" under ctlrl.agents (imported when a run is built)
    fixed: dict = {}

    @classmethod
    def agent_class(cls) -> type:
        module, _, name = cls.agent.partition(":")
        return getattr(importlib.import_module(f"ctlrl.agents.{module}"), name)

    member_params: tuple[str, ...] = ()  # agent params that may differ between the members of one task

    @classmethod
    def batch_key(cls, config):
        """Variants that differ only in the system's ``member_params`` (xi of the xi-pendulum) and the
        algorithm's train as one task: the virtual systems of Chapter 3 that share a learning rate as
        one batch (v3, v4, v7, v8; v2, v5, v6; v1). Otherwise the runs of one variant. Learning rates
        stay in the key: BatchedAdam steps members of different rates with the largest and rescales,
        which rounds otherwise than the member's own rate alone (measured), so they would not be exact."""
        free_system = envs.lookup(config["system"]["name"]).entry.member_params
        p = config["agent"]["params"]
        if not free_system or any(isinstance(p[k], list) and len(p[k]) != 1 for k in cls.member_params):
            return super().batch_key(config)
        shared = {
            **config,
            "seed": None,
            "inputs": None,
            "system": {
                **config["system"],
                "params": {k: v for k, v in config["system"]["params"].items() if k not in free_system},
            },
            "agent": {**config["agent"], "params": {k: v for k, v in p.items() if k not in cls.member_params}},
        }
        return "members:" + work_key(shared)

    @classmethod
    def check_config(cls, config):
        p, proto = config["agent"]["params"], config["protocol"]
        for key in ("steps", "eval_every", "checkpoint_every", "eval_episodes"):
            if proto[key] < 1:
                raise FieldError(f"must be at least 1, got {proto[key]}", f"protocol.{key}")
        system = config["system"]
        if p.get("l_stl") is not None and not envs.lookup(system["name"]).entry.constrained(system["params"]):
            raise FieldError(
                f"the Lagrangian form needs a constrained MDP (a second reward, Sec. 6.4); system "
                f"{system['name']!r} with these params is not one",
                "agent.params.l_stl",
            )

    @classmethod
    def make_config(cls, system: str, system_params: dict, params: dict, protocol: dict) -> dict:
        """A resolved run config from partial parameters, defaults filled from the schemas (for code and benches)."""
        from ..schema import resolve_params

        return {
            "system": {"name": system, "params": envs.lookup(system).entry.resolve(system_params)},
            "agent": {"algo": cls.name, "params": resolve_params(cls.params, params, "params")},
            "protocol": resolve_params(cls.protocol, protocol, "protocol"),
            "grid": {},
        }

    @classmethod
    def hyperparams(cls, params: dict, act_scale: float):
        from ..agents.base import HyperParams, Lagrangian

        known = HyperParams.__dataclass_fields__
        hp = {k: v for k, v in params.items() if k in known and v is not None}
        if isinstance(hp.get("lr"), list):
            hp["lr"] = hp["lr"][0] if len(hp["lr"]) == 1 else hp["lr"]
        lag = None
        if params.get("l_stl") is not None:
            lag = Lagrangian(**{k: params[k] for k in LAGRANGIAN_PARAMS})
        return HyperParams(**hp, **cls.fixed, act_scale=act_scale, lagrangian=lag)

    def build(self, config: dict, seeds: list[int], device: str = "cpu", members: list[dict] | None = None):
        """The trainer of K = len(seeds) members; ``members[i]`` is member i's config when they differ
        (a batch of variants, ``batch_key``), else every member runs ``config``."""
        from ..agents.loop import LoopConfig, Trainer

        members = members or [config] * len(seeds)
        p = {**config["agent"]["params"]}
        for k in self.member_params:
            if any(m["agent"]["params"][k] != p[k] for m in members):  # a batch of variants: one value each
                p[k] = [v for m in members for v in m["agent"]["params"][k]]
        systems = [m["system"] for m in members]
        env = envs.make(systems, seeds)
        hp = self.hyperparams(p, float(env.action_high[0]))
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


class NAFJob(TrainJob):
    """NAF (2.19)-(2.22): one network with the heads V, mu and L."""

    name = "naf"
    agent = "naf:NAF"
    params = {
        "hidden": Field("list[int]", [128, 128, 128, 128], doc="hidden layer sizes"),
        "lr": Field("rates", 1e-4, check=_rates, doc="one rate, or one per seed"),
        "gamma": Field("float", 0.99),
        "tau": Field("float", 0.005, doc="soft target update rate (2.18)"),
        "grad_clip": Field("float", None, doc="per-member gradient norm clip; none: no clipping"),
        "mu_penalty": Field(
            "float",
            0.0,
            added=True,
            doc="L2 weight on mu's pre-activation (the project's, beyond the text); 0: the text's loss",
        ),
        **LOOP_PARAMS,
    }


class DDPGJob(TrainJob):
    """DDPG (Algorithm 2): one critic, no target smoothing, the actor updated every step."""

    name = "ddpg"
    agent = "actor_critic:DeterministicActorCritic"
    params = {**_actor_critic(1e-4, 1e-3, 0.001), **LOOP_PARAMS, **LAGRANGIAN_PARAMS}
    fixed = {"twin": False, "smoothing_sigma": 0.0, "policy_delay": 1}


class TD3Job(TrainJob):
    """TD3 (2.24)-(2.27): double Q (``twin: false`` for Fig. 6.15), target smoothing, delayed actor."""

    name = "td3"
    agent = "actor_critic:DeterministicActorCritic"
    params = {
        **_actor_critic(3e-4, 3e-4, 0.01),
        "twin": Field("bool", True, doc="double Q"),
        "smoothing_sigma": Field("float", 0.2, doc="target smoothing (2.26)"),
        "smoothing_clip": Field("float", 0.5),
        "policy_delay": Field("int", 2),
        **LOOP_PARAMS,
        **LAGRANGIAN_PARAMS,
    }


class SACJob(TrainJob):
    """SAC (2.28)-(2.31) with the temperature learned towards H0; explores by itself (noise 'none')."""

    name = "sac"
    agent = "sac:SAC"
    params = {
        **_actor_critic(3e-4, 3e-4, 0.01),
        "twin": Field("bool", True, doc="double Q"),
        "alpha0": Field("float", 1.0),
        "alpha_lr": Field("float", 3e-4),
        "target_entropy": Field("float", None, doc="H0; none: minus the action dimension"),
        **LOOP_PARAMS,
        "noise": Field("str", "none", choices=NOISES),
        **LAGRANGIAN_PARAMS,
    }


ALGORITHM_JOBS = {job.name: job for job in (NAFJob, DDPGJob, TD3Job, SACJob)}
