"""The off-policy learners' declarations: NAF, DDPG, TD3 and SAC (and their Lagrangian forms) on any env system.

What each reads (``params``: exactly what the agent and the loop read, with their defaults; ``fixed``: the
hyper-parameters that define the algorithm), how its runs batch, and the checks across fields. The run code
is jobs/train.py; the learners (torch) are imported when a run is built, not here.
"""

from __future__ import annotations

from .. import envs
from ..agents.hyperparams import HyperParams, Lagrangian
from ..agents.noise import NOISES
from ..identity import work_key
from ..schema import Field, FieldError, resolve_params
from .base import Algorithm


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


CRITIC_ACTIONS = ("action", "scaled")


def _actor_critic(actor_lr, critic_lr, tau) -> dict:
    return {
        "hidden": Field("list[int]", [256, 256], doc="hidden layer sizes"),
        "actor_lr": Field("float", actor_lr),
        "critic_lr": Field("float", critic_lr),
        "gamma": Field("float", 0.99),
        "tau": Field("float", tau, doc="soft target update rate (2.18)"),
        "critic_action": Field(
            "str",
            "action",
            choices=CRITIC_ACTIONS,
            added=True,
            doc="the critic's action input: in action units (the project's), or divided by the action bound "
            "to [-1, 1] (Stable-Baselines3's; issue 45's one-factor variant)",
        ),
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


class TrainAlgorithm(Algorithm):
    """An off-policy learner on an environment system. ``params`` holds exactly what the agent and the
    loop read, with their defaults; ``fixed`` holds the hyper-parameters that define the algorithm."""

    entry_point = "train:TrainJob"
    systems = None  # every registered system
    protocol = PROTOCOL
    agent: str = ""  # the learner, "module:Class" under ctlrl.agents (imported when a run is built)
    fixed: dict = {}

    @classmethod
    def batch_key(cls, config):
        """Variants that differ only in the system's ``member_params`` (xi of the xi-pendulum) train as one
        task: the virtual systems of Chapter 3 that share a learning rate as one batch (v3, v4, v7, v8;
        v2, v5, v6; v1). Otherwise the runs of one variant. Learning rates
        stay in the key: BatchedAdam steps members of different rates with the largest and rescales,
        which rounds otherwise than the member's own rate alone (measured), so they would not be exact."""
        free_system = envs.lookup(config["system"]["name"]).entry.member_params
        if not free_system:
            return super().batch_key(config)
        shared = {
            **config,
            "seed": None,
            "inputs": None,
            "system": {
                **config["system"],
                "params": {k: v for k, v in config["system"]["params"].items() if k not in free_system},
            },
        }
        return "members:" + work_key(shared)

    @classmethod
    def check_config(cls, config):
        """The protocol's sizes are at least 1; the Lagrangian form needs a constrained MDP."""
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
    def hyperparams(cls, params: dict | None = None, act_scale: float = 1.0, **overrides) -> HyperParams:
        """What the learner reads: the schema's defaults, then ``params`` (a resolved config's, or partial
        ones: code building an agent directly gets the experiments' defaults), then ``overrides``; plus the
        algorithm's ``fixed`` settings and, where ``l_stl`` is set, its Lagrangian part."""
        given = {k: v for k, v in {**(params or {}), **overrides}.items() if v is not None}  # None: the default's
        p = resolve_params(cls.params, given, "params")
        known = HyperParams.__dataclass_fields__
        hp = {k: v for k, v in p.items() if k in known and v is not None}
        if isinstance(hp.get("lr"), list):
            hp["lr"] = hp["lr"][0] if len(hp["lr"]) == 1 else hp["lr"]
        lag = Lagrangian(**{k: p[k] for k in LAGRANGIAN_PARAMS}) if p.get("l_stl") is not None else None
        return HyperParams(**hp, **cls.fixed, act_scale=act_scale, lagrangian=lag)

    @classmethod
    def make_config(cls, system: str, system_params: dict, params: dict, protocol: dict) -> dict:
        """A resolved run config from partial parameters, defaults filled from the schemas (for code and benches)."""
        return {
            "system": {"name": system, "params": envs.lookup(system).entry.resolve(system_params)},
            "agent": {"algo": cls.name, "params": resolve_params(cls.params, params, "params")},
            "protocol": resolve_params(cls.protocol, protocol, "protocol"),
            "grid": {},
        }


class NAFAlgorithm(TrainAlgorithm):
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


class DDPGAlgorithm(TrainAlgorithm):
    """DDPG (Algorithm 2): one critic, no target smoothing, the actor updated every step."""

    name = "ddpg"
    agent = "actor_critic:DeterministicActorCritic"
    params = {**_actor_critic(1e-4, 1e-3, 0.001), **LOOP_PARAMS, **LAGRANGIAN_PARAMS}
    fixed = {"twin": False, "smoothing_sigma": 0.0, "policy_delay": 1}


class TD3Algorithm(TrainAlgorithm):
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


class SACAlgorithm(TrainAlgorithm):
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


LEARNERS = {a.name: a for a in (NAFAlgorithm, DDPGAlgorithm, TD3Algorithm, SACAlgorithm)}
