"""Training throughput of the batched agents (seed-steps per second, one update per step, 2 x 256
networks) against Stable-Baselines3's SAC/TD3/DDPG on the same environment, in the same run."""

from __future__ import annotations

import math
import time

import numpy as np

from .. import spec
from ..agents.naf import NAF
from ..agents.stage2 import LinearQ
from ..algorithms import ALGORITHMS
from .base import bench, rate, record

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
    algorithm = ALGORITHMS[algo]
    config = algorithm.make_config(
        "xi-pendulum",
        {"xi1": 0.95, "xi2": 30.0},
        {"hidden": [256, 256], "batch_size": batch, "replay_capacity": 10_000},
        {"steps": batch + 50, "eval_every": 10**9, "eval_episodes": 1, "checkpoint_every": 10**9},
    )
    trainer = algorithm.job().build(config, list(range(k)), device)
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
    basis = NAF([0, 1, 2, 3], 3, 1, ALGORITHMS["naf"].hyperparams(hidden=[128] * 4))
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


# -- the FLOP account (issue 32): how close one batched update is to the machine's product rate ---------

LEARNERS = {  # learner: (experiment, variant, seeds) at the sizes its experiments train with
    "naf": ("chapter3-pretrain", "v1", 3),
    "ddpg": ("chapter4-pendulum-latest", "delays", 3),
    "td3": ("chapter5-td3", "taud-mdp", 3),
    "sac": ("chapter5-sac", "taud-mdp", 3),
    "sac-k10": ("chapter5-sac", "taud-mdp", 10),
    "ddpg-lagrangian": ("chapter6-ddpg", "case2", 3),
    "td3-lagrangian": ("chapter6-td3", "case2", 3),
    "sac-lagrangian": ("chapter6-phi1", "case2", 3),
}
PRODUCTS = {"aten::mm", "aten::addmm", "aten::bmm", "aten::baddbmm"}


def _agent_and_batch(experiment: str, variant: str, k: int):
    """The experiment's agent (K members, its quick config) past any pre-training phase, and a batch of
    its shapes drawn at random (the FLOPs and the time of an update do not depend on the values)."""
    import torch

    cfg = spec.load()[experiment].resolve(variant, "quick")
    job = ALGORITHMS[cfg["agent"]["algo"]].job()
    trainer = job.build(cfg, list(range(k)))
    agent, env, b = trainer.agent, trainer.env, cfg["agent"]["params"]["batch_size"]
    lag = getattr(agent, "lag", None)
    if lag is not None:
        agent.updates = lag.pretrain_updates + lag.handover_updates  # fine-tuning: the full objective
    g = torch.Generator().manual_seed(0)
    obs = lambda: torch.randn(k, b, env.obs_dim, generator=g)  # noqa: E731
    batch = {
        "obs": obs(),
        "action": torch.rand(k, b, env.act_dim, generator=g) * 2 - 1,
        "reward": torch.randn(k, b, 1, generator=g),
        "next_obs": obs(),
        "done": torch.zeros(k, b, 1),
    }
    if lag is not None:
        batch |= {"stl_reward": torch.randn(k, b, 1, generator=g), "init_obs": obs()}
    return agent, batch, cfg


def _product_flops(name: str, shapes: list) -> int:
    """2 m k n (per batch member) of one matrix product from the profiler's input shapes."""
    if name in ("aten::mm", "aten::addmm"):
        (m, k), (_, n) = (shapes[0], shapes[1]) if name == "aten::mm" else (shapes[1], shapes[2])
        return 2 * m * k * n
    a, b = (shapes[0], shapes[1]) if name == "aten::bmm" else (shapes[1], shapes[2])
    return 2 * a[0] * a[1] * a[2] * b[2]


def _replay(name: str, shapes: list, reps: int) -> float:
    """Seconds for ``reps`` calls of one product at these shapes on fresh contiguous tensors."""
    import torch

    t = {s: torch.randn(*s) for s in map(tuple, shapes) if s}
    args = [t[tuple(s)] if s else None for s in shapes]
    call = {
        "aten::mm": lambda: torch.mm(args[0], args[1]),
        "aten::addmm": lambda: torch.addmm(args[0], args[1], args[2]),
        "aten::bmm": lambda: torch.bmm(args[0], args[1]),
        "aten::baddbmm": lambda: torch.baddbmm(args[0], args[1], args[2]),
    }[name]
    call()
    t0 = time.perf_counter()
    for _ in range(reps):
        call()
    return time.perf_counter() - t0


def flop_account(learner: str, reps: int = 30) -> dict:
    """One batched update of ``learner``: its matrix-product FLOPs, its time, the time of the same products
    alone at the same shapes on this machine (the limit), and the share of the update's time that limit is."""
    import torch
    from torch.profiler import profile, record_function

    experiment, variant, k = LEARNERS[learner]
    agent, batch, _ = _agent_and_batch(experiment, variant, k)
    for _ in range(5):  # warm-up; TD3's actor runs every policy_delay updates: the account spans a cycle
        agent.update(batch)
    cycle = getattr(agent.hp, "policy_delay", 1) or 1
    with profile(record_shapes=True) as prof, record_function("update"):
        for _ in range(cycle):
            agent.update(batch)
    products = [e for e in prof.key_averages(group_by_input_shape=True) if e.key in PRODUCTS]
    flops = sum(_product_flops(e.key, e.input_shapes) * e.count for e in products) / cycle
    split = _time_split(agent, batch, cycle)
    best = math.inf
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        for _ in range(reps):
            agent.update(batch)
        best = min(best, (time.perf_counter() - t0) / reps)
    limit = sum(min(_replay(e.key, e.input_shapes, reps) for _ in range(REPEATS)) / reps * e.count for e in products)
    limit /= cycle
    return {
        "learner": learner,
        "experiment": f"{experiment}/{variant}",
        "K": k,
        "mflop_per_update": flops / 1e6,
        "update_ms": best * 1e3,
        "products_ms": limit * 1e3,
        "achieved_gflops": flops / best / 1e9,
        "product_gflops": flops / limit / 1e9,
        "products_share": limit / best,
        "split_ms": split,
        "threads": torch.get_num_threads(),
    }


SPLIT = ("products", "optimisers", "other kernels", "framework")
_OPTIMISER_OPS = ("aten::_fused_adam_", "aten::_foreach_")  # Adam's kernels and the foreach target updates


def _part(event) -> str:
    """The part a kernel's self time belongs to: that of the outermost aten op it runs inside (a
    baddbmm's bias copy is the product's; a foreach lerp's per-tensor lerps are the target update's)."""
    top = event
    while event.cpu_parent is not None:
        event = event.cpu_parent
        if event.name.startswith("aten::"):
            top = event
    if top.name in PRODUCTS:
        return "products"
    return "optimisers" if top.name.startswith(_OPTIMISER_OPS) else "other kernels"


def _time_split(agent, batch, cycle: int, cycles: int = 10) -> dict[str, float]:
    """Where one update's time goes under torch's profiler (ms per update, self time per op): the
    matrix products as they run inside the update, the optimisers' and target updates' element-wise
    kernels, every other kernel, and the framework (Python, autograd engine, dispatch: the profiled
    wall less every kernel's self time). The profiler adds to the framework part."""
    from torch.profiler import profile, record_function

    with profile() as prof:
        for _ in range(cycles):
            with record_function("update-cycle"):
                for _ in range(cycle):
                    agent.update(batch)
    n = cycles * cycle
    split = dict.fromkeys(SPLIT, 0.0)
    for e in prof.events():
        if e.name == "update-cycle":
            split["framework"] += e.cpu_time_total / n / 1e3
        elif e.name.startswith("aten::"):
            part = _part(e)
            split[part] += e.self_cpu_time_total / n / 1e3
            split["framework"] -= e.self_cpu_time_total / n / 1e3
    split["framework"] = max(0.0, split["framework"])
    return split


@bench("agents-flops")
def flop_accounts() -> list:
    """Per learner: MFLOP of matrix products per update, the update's GFLOP/s against the same products'
    GFLOP/s alone on this machine (ratio: the share of the update's time that is products at that rate)."""
    out = []
    for learner in LEARNERS:
        a = flop_account(learner)
        tag = f"agents-flops/{learner}/k{a['K']}"
        out.append(record(f"{tag}/flop", a["mflop_per_update"], "MFLOP/update", None, ""))
        out.append(record(f"{tag}/update", 1e3 / a["update_ms"], "updates/s", None, ""))
        out.append(record(f"{tag}/rate", a["achieved_gflops"], "GFLOP/s", a["product_gflops"], "its products alone"))
        profiled = sum(a["split_ms"].values())
        for part in SPLIT:
            name = f"{tag}/split/{part.replace(' ', '-')}"
            out.append(record(name, a["split_ms"][part], "ms/update", profiled, "the profiled update"))
    return out
