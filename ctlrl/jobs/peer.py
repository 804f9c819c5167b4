"""Peer learners: Stable-Baselines3's DDPG, TD3 and SAC on the experiment's own Gymnasium environment.

A peer is an independent implementation of the same algorithm, run where the project's learner does
not reproduce a claim, so that a verdict can say whether the gap is the project's or the text's.
``sb3-ddpg``, ``sb3-td3`` and ``sb3-sac`` read the same settings as ``ddpg``, ``td3`` and ``sac`` (a peer
variant differs from its experiment in ``agent.algo`` only) and map them onto SB3's (docs/choices.md, "The
peer learners", says which map exactly and which cannot); the environment is ``gymnasium.make`` of the
system's ``gym_id`` (ctlrl/NCSPendulum-v0, ...) with the run's system params; evaluation, the stored
curves, responses and summaries are the project's own (jobs/train.py ``evaluator``), under the same metric
names. SB3 is not batched: every seed is a task of its own (``batches_seeds`` is false).

Checkpoints go through SB3's own ``save`` / ``save_replay_buffer`` (weights, optimisers, counters, the
last observation, the action noise), with what SB3 does not save beside them: the environment (its
random generator and the delay streams) and the torch, numpy, Python and action-space random states,
which SB3's ``load`` reseeds. A resumed run continues exactly (tests/test_peer_learners.py).

Needs the ``peers`` extra: ``pip install -e '.[peers]'``.
"""

from __future__ import annotations

import io
import pickle
import random

import numpy as np
import torch

from .. import envs
from ..agents.loop import record_trajectories
from ..agents.noise import SCHEDULES, GaussianNoise, OUNoise
from ..algorithms.peer import PeerAlgorithm
from ..errors import CtlrlError
from .base import Job
from .train import evaluator

INSTALL = "the peer learners need Stable-Baselines3: pip install -e '.[peers]'"


def _tensor(data: bytes):
    """``data`` as a uint8 tensor: a checkpoint holds tensors only (worker.RunContext.checkpoint)."""
    return torch.frombuffer(bytearray(data), dtype=torch.uint8)


def _pickled(obj):
    import cloudpickle  # SB3's own dependency: with the peers extra only

    return _tensor(cloudpickle.dumps(obj))


def _unpickled(t):
    return pickle.loads(t.numpy().tobytes())


class ScheduledNoise:
    """The project's exploration noise (agents/noise.py: OU or Gaussian, the schedules (4.9)/(4.10)) as
    SB3's ActionNoise. SB3 adds it to the action scaled to [-1, 1], so it is divided by the action bound
    to add the same amount in action units; it draws nothing during the warm-up's random actions (as
    the project's loop), and counts episodes from 1 as the loop does (SB3 calls ``reset`` at an
    episode's end)."""

    def __init__(self, seed: int, act_dim: int, params: dict, act_high: np.ndarray):
        if params["noise"].startswith("ou"):
            self.noise = OUNoise([seed], act_dim, params["noise_theta"], 0.0, params["noise_sigma"])
        else:
            self.noise = GaussianNoise([seed], act_dim, params["noise_sigma"])
        self.kind, self.sigma, self.warmup = params["noise"], params["noise_sigma"], params["warmup_steps"]
        self.scale = 1.0 / np.asarray(act_high, float)
        self.episode, self.calls = 1, 0

    def __call__(self) -> np.ndarray:
        self.calls += 1
        if self.calls <= self.warmup:
            return np.zeros_like(self.scale)
        sigma, weight = SCHEDULES[self.kind](self.episode, self.sigma)
        return (weight * self.noise.sample(sigma)[0] * self.scale).astype(np.float32)

    def reset(self) -> None:
        self.noise.reset()
        self.episode += 1


def _peer_classes():
    """SB3's DDPG, TD3 and SAC with two hooks: a learning rate per optimiser (SB3 has one for all) and
    random warm-up actions for ``peer_warmup`` steps, apart from when updates begin (SB3 ties both to
    ``learning_starts``). Built on first use: SB3 is imported only when a peer runs."""
    import stable_baselines3 as sb3  # the peers extra: imported when a peer runs

    class PerOptimiserRates:
        peer_rates: dict[str, float] = {}
        peer_warmup: int = 0

        def _update_learning_rate(self, optimizers) -> None:
            from stable_baselines3.common.utils import update_learning_rate

            owners = {"actor": self.actor, "critic": self.critic}
            for name, lr in self.peer_rates.items():
                opt = getattr(self, "ent_coef_optimizer", None) if name == "alpha" else owners[name].optimizer
                if opt is not None:
                    update_learning_rate(opt, lr)

        def _sample_action(self, learning_starts, action_noise=None, n_envs=1):
            return super()._sample_action(self.peer_warmup, action_noise, n_envs)

    class PeerDDPG(PerOptimiserRates, sb3.DDPG):
        pass

    class PeerTD3(PerOptimiserRates, sb3.TD3):
        pass

    class PeerSAC(PerOptimiserRates, sb3.SAC):
        pass

    return {"ddpg": PeerDDPG, "td3": PeerTD3, "sac": PeerSAC}


class _Policy:
    """What the project's evaluator calls: act(obs [K, E, n], explore=False) -> [K, E, m], the SB3
    policy's deterministic action in action units; ``alpha`` for SAC, as the project's learner has it."""

    def __init__(self, model):
        self.model = model

    def act(self, obs: np.ndarray, explore: bool = False) -> np.ndarray:
        flat = obs.reshape(-1, obs.shape[-1]).astype(np.float32)
        action, _ = self.model.predict(flat, deterministic=not explore)
        return np.asarray(action, float).reshape(*obs.shape[:-1], -1)

    @property
    def alpha(self):
        log = getattr(self.model, "log_ent_coef", None)
        return None if log is None else torch.exp(log.detach()).reshape(1).double()


class PeerTrainer:
    """One seed of an SB3 learner, trained in chunks that end at evaluations and checkpoints."""

    def __init__(self, algorithm: type[PeerAlgorithm], config: dict, seed: int, device: str = "cpu"):
        try:
            import gymnasium
            from stable_baselines3.common.logger import Logger
            from stable_baselines3.common.vec_env import DummyVecEnv
        except ImportError:
            raise CtlrlError(INSTALL) from None
        self.algorithm, self.config, self.seed, self.device = algorithm, config, seed, device
        self.p, self.proto, self.system = config["agent"]["params"], config["protocol"], config["system"]
        gym_id = envs.lookup(self.system["name"]).gym_id
        self.env = DummyVecEnv([lambda: gymnasium.make(gym_id, **self.system["params"])])
        self.cls = _peer_classes()[algorithm.peer_of.name]
        self.logger = Logger(folder=None, output_formats=[])  # SB3's default writes a /tmp folder per learn
        self.model = None
        self.evaluate = evaluator([self.system], [seed], self.proto, self.p["gamma"])

    def _new_model(self):
        p, env = self.p, self.env
        high = env.action_space.high
        kwargs = dict(
            policy_kwargs={"net_arch": list(p["hidden"])},
            learning_rate=p["critic_lr"],
            buffer_size=min(p["replay_capacity"], self.proto["steps"]),
            learning_starts=max(p["learning_starts"], p["batch_size"]) - 1,  # SB3 updates from step > this
            batch_size=p["batch_size"],
            tau=p["tau"],
            gamma=p["gamma"],
            train_freq=1,
            gradient_steps=p["updates_per_step"],
            seed=self.seed,
            device=self.device,
            verbose=0,
        )
        if p["noise"] != "none":
            kwargs["action_noise"] = ScheduledNoise(self.seed, env.action_space.shape[0], p, high)
        name = self.algorithm.peer_of.name
        if name in ("td3", "sac"):
            kwargs["policy_kwargs"]["n_critics"] = 2 if p["twin"] else 1
        if name == "td3":  # SB3 smooths in actions scaled to [-1, 1]; the project in action units (2.26)
            kwargs |= dict(
                policy_delay=p["policy_delay"],
                target_policy_noise=p["smoothing_sigma"] / float(high[0]),
                target_noise_clip=p["smoothing_clip"] / float(high[0]),
            )
        if name == "sac":
            target = p["target_entropy"] if p["target_entropy"] is not None else -float(env.action_space.shape[0])
            kwargs |= dict(ent_coef=f"auto_{p['alpha0']}", target_entropy=target)
        model = self.cls("MlpPolicy", env, **kwargs)
        model.peer_rates = {"actor": p["actor_lr"], "critic": p["critic_lr"]}
        if name == "sac":
            model.peer_rates["alpha"] = p["alpha_lr"]
        model.peer_warmup = p["warmup_steps"]
        return model

    # -- checkpoints ----------------------------------------------------------------------------------
    def state(self) -> dict:
        weights, replay = io.BytesIO(), io.BytesIO()
        self.model.save(weights)
        self.model.save_replay_buffer(replay)
        return {
            "model": _tensor(weights.getvalue()),
            "replay": _tensor(replay.getvalue()),
            "env": _pickled(self.env.envs),
            "random": _pickled(
                {
                    "numpy": np.random.get_state(),
                    "python": random.getstate(),
                    "action_space": self.model.action_space.np_random.bit_generator.state,
                }
            ),
            "torch_rng": torch.get_rng_state(),
        }

    def load(self, state: dict) -> None:
        self.env.envs = _unpickled(state["env"])
        model = self.cls.load(
            io.BytesIO(state["model"].numpy().tobytes()), env=self.env, device=self.device, force_reset=False
        )
        model.load_replay_buffer(io.BytesIO(state["replay"].numpy().tobytes()))
        rng = _unpickled(state["random"])  # SB3's load reseeds every generator from the run seed: put them back
        np.random.set_state(rng["numpy"])
        random.setstate(rng["python"])
        model.action_space.np_random.bit_generator.state = rng["action_space"]
        torch.set_rng_state(state["torch_rng"])
        self.model = model

    # -- the loop -------------------------------------------------------------------------------------
    def _finite(self) -> bool:
        return all(torch.isfinite(t).all() for t in self.model.policy.state_dict().values())

    def run(self, ctx) -> dict[int, dict[str, float]]:
        proto = self.proto
        if ctx.resume is not None:
            self.load(ctx.resume)
        else:
            self.model = self._new_model()
        self.model.set_logger(self.logger)
        steps, every, ckpt = proto["steps"], proto["eval_every"], proto["checkpoint_every"]
        policy, last = _Policy(self.model), {}
        while self.model.num_timesteps < steps:
            t = self.model.num_timesteps
            stop = min((t // every + 1) * every, (t // ckpt + 1) * ckpt, steps)
            self.model.learn(stop - t, reset_num_timesteps=False, log_interval=None)
            t = self.model.num_timesteps
            if not self._finite():
                ctx.fail_member(0, f"Diverged: a network weight became non-finite by step {t}")
                return {}
            if t % every == 0 or t == steps:
                last = self.evaluate(policy)
                ctx.curve(t, {k: np.asarray(v).tolist() for k, v in last.items()})
                ctx.progress(t, steps, **{k: float(np.nanmean(v)) for k, v in last.items()})
            if t % ckpt == 0 and t < steps:
                ctx.checkpoint(t, self.state())
        if not last:
            last = self.evaluate(policy)
        if proto["record_trajectories"]:
            traj = self.evaluate(policy, record=proto["record_trajectories"])["trajectories"]
            record_trajectories(ctx, traj, failed=set())
        ctx.checkpoint(self.model.num_timesteps, self.state())
        return {0: {k: float(np.asarray(v)[0]) for k, v in last.items()}}


class PeerJob(Job):
    """The run of a ``PeerAlgorithm``: one seed of SB3's learner (``PeerTrainer``)."""

    def run(self, task, ctx):
        (seed,) = task.seeds  # batches_seeds is false: the runner gives a peer one seed per task
        return PeerTrainer(self.algorithm, task.config, seed, task.device).run(ctx)
