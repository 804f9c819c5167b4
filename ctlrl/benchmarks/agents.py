"""Training throughput of the batched agents (seed-steps per second, one update per step, 2 x 256
networks) against Stable-Baselines3's SAC/TD3/DDPG on the same environment, in the same run."""

from __future__ import annotations

import time

import numpy as np

from ..jobs.train import ALGORITHM_JOBS
from . import bench, rate, record

ALGOS = ("ddpg", "td3", "sac", "naf")
STEPS = 200  # timed steps per repetition (best of REPEATS, as for every ctlrl bench)
REPEATS = 3


class _Quiet:
    resume = None

    def curve(self, *a):
        pass

    def progress(self, *a, **k):
        pass

    def checkpoint(self, *a):
        pass

    def fail_member(self, *a):
        pass


def _trainer(algo: str, k: int, batch: int, device: str = "cpu"):
    """A K-seed trainer on the Chapter 3 pendulum, its buffer filled and warmed up."""
    job = ALGORITHM_JOBS[algo]
    config = job.make_config(
        "xi-pendulum",
        {"xi1": 0.95, "xi2": 30.0},
        {"hidden": [256, 256], "batch_size": batch, "replay_capacity": 10_000},
        {"steps": batch + 50, "eval_every": 10**9, "eval_episodes": 1, "checkpoint_every": 10**9},
    )
    trainer = job().build(config, list(range(k)), device)
    trainer.evaluate = lambda agent: {}
    trainer.run(_Quiet())
    return trainer


def _advance(trainer, steps: int) -> float:
    """Train ``steps`` more steps; returns the seconds it took."""
    trainer.cfg.steps = trainer.step + steps
    t0 = time.perf_counter()
    trainer.run(_Quiet())
    return time.perf_counter() - t0


def ctlrl_rate(algo: str, k: int, batch: int, device: str = "cpu") -> float:
    trainer = _trainer(algo, k, batch, device)
    return max(k * STEPS / _advance(trainer, STEPS) for _ in range(REPEATS))


def sb3_rate(algo: str, batch: int) -> float | None:
    try:
        import gymnasium as gym
        import stable_baselines3 as sb3
        from stable_baselines3.common.logger import Logger
    except ImportError:
        return None
    if algo not in ("ddpg", "td3", "sac"):
        return None
    env = gym.make("ctlrl/XiPendulum-v0")
    cls = {"ddpg": sb3.DDPG, "td3": sb3.TD3, "sac": sb3.SAC}[algo]
    model = cls(
        "MlpPolicy",
        env,
        policy_kwargs={"net_arch": [256, 256]},
        batch_size=batch,
        learning_starts=batch,
        train_freq=1,
        gradient_steps=1,
        buffer_size=10_000,
        verbose=0,
        device="cpu",
        seed=0,
    )
    model.set_logger(Logger(folder=None, output_formats=[]))  # SB3's default makes a /tmp/SB3-<time> folder per learn
    model.learn(total_timesteps=batch + 50)
    best = 0.0
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        model.learn(total_timesteps=STEPS, reset_num_timesteps=False)
        best = max(best, STEPS / (time.perf_counter() - t0))
    return best


@bench("agents")
def training_throughput() -> list:
    out = []
    for batch in (64, 256):
        peers = {algo: sb3_rate(algo, batch) for algo in ALGOS}
        for algo in ALGOS:
            for k in (1, 10):
                peer = peers[algo]
                out.append(
                    record(
                        f"agents/{algo}/k{k}/b{batch}",
                        ctlrl_rate(algo, k, batch),
                        "seed-steps/s",
                        peer,
                        f"SB3 {algo.upper()}" if peer else "",
                    )
                )
    return out


@bench("agents")
def stage2_grid() -> list:
    """Algorithm 1 on the 450 systems of Xi_plot as one batch vs the same learners one after another."""
    from ..agents.base import HyperParams
    from ..agents.naf import NAF
    from ..agents.stage2 import LinearQ

    basis = NAF([0, 1, 2, 3], 3, 1, HyperParams(hidden=[128] * 4))
    rng = np.random.default_rng(0)

    def steps(G: int, n: int = 20):
        learner = LinearQ(basis, G)
        obs, r = rng.normal(size=(G, 3)), rng.normal(size=G)

        def go():
            for _ in range(n):
                a = learner.greedy(obs)
                learner.update(obs, a, r, obs)
            return n * G

        return go

    batched = rate(steps(450))
    one = steps(1)
    sequential = rate(lambda: sum(one() for _ in range(5)))  # the 450 learners one after another, per system-step
    return [record("agents/stage2/g450", batched, "system-steps/s", sequential, "one system at a time")]


@bench("agents-profile")
def sac_update_profile(top: int = 10) -> list:
    """Where a SAC training step goes at K = 10, batch 64, 2 x 256 (torch's profiler, self CPU time
    per op): each record is one op's microseconds per step, against the whole profiled step."""
    from torch.profiler import profile

    trainer = _trainer("sac", 10, 64)
    _advance(trainer, STEPS)
    with profile() as prof:
        _advance(trainer, 100)
    ops = sorted(prof.key_averages(), key=lambda e: e.self_cpu_time_total, reverse=True)
    whole = sum(e.self_cpu_time_total for e in ops) / 100
    return [
        record(f"agents-profile/sac/k10/b64/{e.key}", e.self_cpu_time_total / 100, "us/step", whole, "the whole step")
        for e in ops[:top]
    ]
