"""Batched agents: per-seed independence, Adam, NAF and stage-2 greedy actions, learning, resume."""

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
import torch

from ctlrl import runner, spec
from ctlrl.agents.actor_critic import DeterministicActorCritic
from ctlrl.agents.hyperparams import Lagrangian
from ctlrl.agents.naf import NAF
from ctlrl.agents.nets import make_mlp
from ctlrl.agents.optim import BatchedAdam
from ctlrl.agents.sac import SAC
from ctlrl.agents.stage2 import LinearQ
from ctlrl.algorithms import ALGORITHMS
from ctlrl.algorithms.train import DDPGAlgorithm, NAFAlgorithm, SACAlgorithm, TD3Algorithm
from ctlrl.store import Store


@pytest.mark.slow
def test_adam_on_stacked_parameters_equals_k_separate_adams():
    torch.manual_seed(0)
    stacked = torch.nn.Parameter(torch.randn(3, 4, 5))
    singles = [torch.nn.Parameter(stacked.detach()[i].clone()) for i in range(3)]
    lrs = [1e-3, 5e-4, 1e-4]
    ours = BatchedAdam([stacked], lrs)
    theirs = [torch.optim.Adam([p], lr=lr) for p, lr in zip(singles, lrs)]
    for _ in range(50):
        g = torch.randn(3, 4, 5)
        stacked.grad = g.clone()
        ours.step()
        for i, (p, opt) in enumerate(zip(singles, theirs)):
            p.grad = g[i].clone()
            opt.step()
    for i in range(3):
        torch.testing.assert_close(stacked.detach()[i], singles[i].detach(), rtol=1e-6, atol=1e-7)


@pytest.mark.slow
def test_adam_direct_step_is_bit_identical_to_torch_adam_step():
    """BatchedAdam calls torch's kernels directly after the first step (agents/optim.py): the fused
    group (per-member sizes a multiple of 64) and the foreach rest (an output bias, a log alpha) give
    the bits torch.optim.Adam.step gives, step by step, through a state_dict round trip as well."""
    torch.manual_seed(0)
    shapes = [(3, 8, 64), (3, 1, 64), (3, 1, 2), (3,)]
    ours = [torch.nn.Parameter(torch.randn(*s)) for s in shapes]
    theirs = [torch.nn.Parameter(p.detach().clone()) for p in ours]
    opt = BatchedAdam(ours, 3e-4)
    aligned = [p for p in theirs if (p.numel() // 3) % 64 == 0]
    rest = [p for p in theirs if (p.numel() // 3) % 64 != 0]
    reference = [torch.optim.Adam(aligned, lr=3e-4, fused=True), torch.optim.Adam(rest, lr=3e-4, foreach=True)]
    for step in range(60):
        if step == 30:
            state = opt.state_dict()
            opt = BatchedAdam(ours, 3e-4)
            opt.load_state_dict(state)
        for p, q in zip(ours, theirs):
            g = torch.randn(p.shape) * 10.0 ** int(torch.randint(-4, 3, ()))
            p.grad, q.grad = g.clone(), g.clone()
        opt.step()
        for r in reference:
            r.step()
        for p, q in zip(ours, theirs):
            assert torch.equal(p.detach().view(torch.int32), q.detach().view(torch.int32)), (step, p.shape)


def test_members_are_initialised_independently_of_the_batch():
    a = make_mlp([0, 1, 2], "actor", [4, 8, 2])
    b = make_mlp([1], "actor", [4, 8, 2])
    for pa, pb in zip(a.parameters(), b.parameters()):
        torch.testing.assert_close(pa.detach()[1], pb.detach()[0])


@pytest.mark.slow
@pytest.mark.parametrize("job", [TD3Algorithm, SACAlgorithm])
def test_seed_in_a_batch_of_three_matches_the_seed_alone(job):
    """200 updates of seed 1 trained with seeds 0 and 2 beside it, and alone: the same to 1e-5."""
    config = job.make_config(
        "xi-pendulum",
        {"xi1": 0.95, "xi2": 30.0, "episode_steps": 200},
        {"hidden": [32, 32], "batch_size": 32},
        {"steps": 231, "eval_every": 10**6, "eval_episodes": 1, "checkpoint_every": 10**6},
    )
    trained = {}
    for seeds in ([0, 1, 2], [1]):
        trainer = job.job().build(config, seeds)

        class Ctx:
            resume = None

            def curve(self, *a):
                pass

            def progress(self, *a, **k):
                pass

            def checkpoint(self, *a):
                pass

            def fail_member(self, *a):
                raise AssertionError(a)

        trainer.run(Ctx())
        assert trainer.agent.updates == 200
        trained[len(seeds)] = trainer.agent
    for big, small in zip(trained[3].actor.parameters(), trained[1].actor.parameters()):
        torch.testing.assert_close(big.detach()[1], small.detach()[0], rtol=1e-5, atol=1e-5)


def test_naf_greedy_action_maximises_its_q():
    hp = NAFAlgorithm.hyperparams(hidden=[16, 16], act_scale=2.0)
    naf = NAF([0, 1], obs_dim=3, act_dim=2, hp=hp)
    x = torch.randn(2, 5, 3)
    _, mu, P = naf.heads(x)
    assert torch.all(torch.linalg.eigvalsh(P) > 0)
    grid = torch.linspace(-2, 2, 81)
    a = torch.stack(torch.meshgrid(grid, grid, indexing="ij"), -1).reshape(-1, 2)  # [G, 2]
    q = naf.q(x[:, :, None, :].expand(2, 5, len(a), 3).reshape(2, -1, 3), a.repeat(2, 5, 1).reshape(2, -1, 2))
    best = a[q.reshape(2, 5, -1).argmax(-1)]
    q_mu = naf.q(x, mu)
    assert torch.all(q_mu >= q.reshape(2, 5, -1).max(-1).values - 1e-5)
    assert torch.allclose(best, mu.clamp(-2, 2), atol=0.06)


def test_stage2_keeps_w_on_the_simplex_and_acts_greedily():
    basis = NAF([3, 4, 5], obs_dim=3, act_dim=1, hp=NAFAlgorithm.hyperparams(hidden=[16, 16]))
    learner = LinearQ(basis, systems=6, alpha=0.5)  # a large rate forces the step halving
    rng = np.random.default_rng(0)
    for _ in range(30):
        obs, nxt = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
        a = learner.greedy(obs)
        learner.update(obs, a, rng.normal(size=6) * 50, nxt)
        w = learner.w.numpy()
        assert np.all(w > 0) and np.allclose(w.sum(1), 1.0)
    obs = rng.normal(size=(6, 3))
    a = learner.greedy(obs)
    grid = np.linspace(-1.5, 1.5, 3001)
    q = np.stack([(learner.w.numpy() * learner.q_values(obs, np.full((6, 1), g))).sum(1) for g in grid], 1)
    np.testing.assert_allclose(a[:, 0], grid[q.argmax(1)], atol=2e-3)


def test_a_lagrangian_agent_has_a_reward_and_an_stl_critic_head():
    """(6.7)/(6.8): two heads; the direction of kappa and pre-training are tested in tests/test_lagrangian.py."""
    lag = Lagrangian(-1.0, 1e-5, 1.0, 0, 0, "gradient", 0.05, 5e-6, 0.0)
    ddpg = DeterministicActorCritic([0], 5, 2, replace(ALGORITHMS["ddpg"].hyperparams(hidden=[16]), lagrangian=lag))
    sac = SAC([0, 1], obs_dim=5, act_dim=2, hp=replace(ALGORITHMS["sac"].hyperparams(hidden=[16]), lagrangian=lag))
    assert (ddpg.critics.heads, ddpg.critics.copies) == (2, 1) and (sac.critics.heads, sac.critics.copies) == (2, 2)


LEARN = """
version: 1
experiments:
  learn-ALGO:
    system: {name: xi-pendulum, params: {xi1: 0.95, xi2: 30.0, episode_steps: 200}}
    agent: {algo: ALGO, params: PARAMS}
    protocol: {steps: 3000, eval_every: 1000, eval_episodes: 1, checkpoint_every: 600, eval_x0: [pi, 0],
               eval_steps: 1000}
    seeds: 1
"""
PARAMS = {
    "sac": "{hidden: [64, 64], warmup_steps: 500}",
    "td3": "{hidden: [64, 64], warmup_steps: 500}",
    "ddpg": "{hidden: [64, 64], warmup_steps: 500, actor_lr: 1e-3, critic_lr: 1e-3, tau: 0.005}",
    "naf": "{hidden: [64, 64], warmup_steps: 500, lr: 1e-3}",
}


def learn_spec(tmp_path, algo, steps=3000):
    path = tmp_path / f"{algo}.yaml"
    path.write_text(
        LEARN.replace("ALGO", algo).replace("PARAMS", PARAMS[algo]).replace("steps: 3000", f"steps: {steps}")
    )
    return spec.load(path)


@pytest.mark.expensive
@pytest.mark.parametrize("algo", ["naf", "ddpg", "td3", "sac"])
def test_each_algorithm_learns_the_chapter3_pendulum(tmp_path, algo):
    """Score (3.15) from (pi, 0) over 1000 steps: about -9900 hanging; learning must reach > -2000 within 3000
    steps (measured here: best of the evaluations at 1000-3000 steps -413 NAF, -764 DDPG, -630 TD3, -135 SAC)."""
    cat = learn_spec(tmp_path, algo)
    store = Store(tmp_path / "r.db")
    out = runner.execute(store, runner.plan(store, cat[f"learn-{algo}"].runs("paper")), show_progress=False)
    assert len(out.finished) == 1
    scores = [v for _, v in store.curves(out.finished[0])["total_reward"]]
    assert max(scores) > -2000, scores


@pytest.mark.expensive
def test_resume_gives_bit_identical_curves(tmp_path, monkeypatch):
    cat = learn_spec(tmp_path, "td3", steps=2000)
    runs = cat["learn-td3"].runs("paper")
    clean = Store(tmp_path / "clean.db")
    runner.execute(clean, runner.plan(clean, runs), show_progress=False)
    store = Store(tmp_path / "r.db")
    monkeypatch.setenv("CTLRL_FAULT", "exit@2")  # dies right after the checkpoint at step 1200
    out = runner.execute(store, runner.plan(store, runs, jobs=2), jobs=2, show_progress=False)
    assert out.interrupted and store.latest_checkpoint(runs[0].id)["step"] == 1200
    monkeypatch.delenv("CTLRL_FAULT")
    again = runner.plan(store, runs)
    assert list(again.resumed.values()) == [1200]
    assert runner.execute(store, again, show_progress=False).finished == [runs[0].id]
    assert store.curves(runs[0].id) == clean.curves(runs[0].id)
    assert store.summary(runs[0].id) == clean.summary(runs[0].id)


def test_all_basis_policies_rolled_out_as_one_batch_equal_one_at_a_time():
    from ctlrl.jobs.chapter3 import greedy_policies
    from ctlrl.systems import xi_pendulum as plant

    basis = NAF([0, 1, 2], obs_dim=3, act_dim=1, hp=NAFAlgorithm.hyperparams(hidden=[16, 16]))
    xi = np.array([[0.1, 5.5], [0.5, 20.0], [0.9, 49.5], [0.3, 7.5]])
    x0 = np.tile([np.pi, 0.0], (3 * len(xi), 1))
    x, total = plant.rollout_score(greedy_policies(basis, len(xi)), np.tile(xi, (3, 1)), x0, 50)
    for j in range(3):

        def one(x, j=j):
            obs = np.stack([np.sin(x[:, 0]), np.cos(x[:, 0]), x[:, 1]], -1)[None]
            return basis.act(np.repeat(obs, 3, 0), explore=False)[j, :, 0]

        xj, tj = plant.rollout_score(one, xi, np.tile([np.pi, 0.0], (len(xi), 1)), 50)
        np.testing.assert_array_equal(total[j * len(xi) : (j + 1) * len(xi)], tj)
        np.testing.assert_array_equal(x[j * len(xi) : (j + 1) * len(xi)], xj)


def test_stage2_reusing_the_heads_of_x_prime_changes_nothing():
    basis = NAF([3, 4], obs_dim=3, act_dim=1, hp=NAFAlgorithm.hyperparams(hidden=[16, 16]))
    cached, fresh = LinearQ(basis, systems=5, alpha=0.05), LinearQ(basis, systems=5, alpha=0.05)
    rng = np.random.default_rng(1)
    obs = rng.normal(size=(5, 3))
    for _ in range(20):
        nxt, r = rng.normal(size=(5, 3)), rng.normal(size=5) * 10
        a = cached.greedy(obs)
        cached.update(obs, a, r, nxt)
        fresh._cached = None  # recompute the heads at every call
        b = fresh.greedy(obs)
        fresh._cached = None
        fresh.update(obs, b, r, nxt)
        np.testing.assert_array_equal(a, b)
        obs = nxt
    assert torch.equal(cached.w, fresh.w) and not torch.equal(cached.w, torch.full_like(cached.w, 0.5))


def test_a_stage2_step_that_is_not_finite_keeps_the_weights_and_is_counted(monkeypatch):
    basis = NAF([3, 4], obs_dim=3, act_dim=1, hp=NAFAlgorithm.hyperparams(hidden=[16, 16]))
    learner = LinearQ(basis, systems=3, alpha=0.05)
    rng = np.random.default_rng(2)
    obs, nxt = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
    q = learner.q_values(obs, learner.greedy(obs))
    q[1, 0] = np.inf  # a basis Q that overflowed on system 1 only
    monkeypatch.setattr(learner, "q_values", lambda o, a: q)
    before = learner.w.clone()
    learner.update(obs, learner.greedy(obs), np.array([-1.0, -1.0, -1.0]), nxt)
    assert torch.isfinite(learner.w).all()
    assert torch.equal(learner.w[1], before[1]) and not torch.equal(learner.w[0], before[0])
    assert learner.kept.tolist() == [0, 1, 0]


def test_gated_hold_noise_keeps_its_last_sample_inside_the_gate_and_gated_is_zero_there():
    from ctlrl.jobs.chapter3 import Exploration

    p = {"noise_scale": 0.1, "noise_until": 400, "gate": 0.05}
    hold, gated = (
        Exploration({**p, "noise": "gated-hold"}, [0, 1], "t"),
        Exploration({**p, "noise": "gated"}, [0, 1], "t"),
    )
    far, near = np.array([[1.0, 0.0], [1.0, 0.0]]), np.array([[0.01, 0.0], [1.0, 0.0]])
    first_hold, first_gated = hold(0, far), gated(0, far)
    np.testing.assert_array_equal(first_hold, first_gated)  # the same normals outside the gate
    second_hold, second_gated = hold(1, near), gated(1, near)
    assert second_hold[0] == first_hold[0] and second_gated[0] == 0.0  # inside: held vs none
    assert second_hold[1] == second_gated[1] != first_hold[1]  # outside: a fresh draw for both


def test_chapter4_noise_schedules_follow_4_9_and_4_10():
    from ctlrl.agents.noise import lorenz_schedule, pendulum_schedule

    assert pendulum_schedule(1, 0.3) == (0.3, 1.0) and pendulum_schedule(400, 0.3) == (0.3, 1.0)
    assert pendulum_schedule(800, 0.3) == (0.3, 0.5)
    assert lorenz_schedule(49, 0.3) == (0.5, 2.0) and lorenz_schedule(50, 0.3) == (0.3, 2.0)
    assert lorenz_schedule(400, 0.3) == (0.3, 2.0) and lorenz_schedule(1600, 0.3) == (0.3, 0.5)


def test_the_loop_weights_the_generated_noise_by_the_episode_schedule():
    """With no updates the policy is fixed and the noise draws are the same, so the explored action is
    mu + w(ep) eps: equal to plain OU up to episode 400, then (400 / ep) times its deviation (4.9)."""

    def explored(noise):
        cfg = DDPGAlgorithm.make_config(
            "xi-pendulum",
            {"episode_steps": 1},
            {
                "hidden": [8],
                "batch_size": 8,
                "replay_capacity": 1000,
                "learning_starts": 10_000,
                "noise": noise,
                "noise_sigma": 0.01,
            },
            {"steps": 420, "eval_every": 420, "eval_episodes": 1, "checkpoint_every": 420},
        )
        trainer = DDPGAlgorithm.job().build(cfg, [0])

        class Ctx:
            resume = None

            def __getattr__(self, name):
                return lambda *a, **k: None

        trainer.run(Ctx())
        a, b = trainer.replay.fields["action"]
        return trainer.replay.storage[0, :420, a:b].double().numpy()[:, 0], trainer

    plain, trainer = explored("ou")
    scheduled, _ = explored("ou-4.9")
    o, p = trainer.replay.fields["obs"]
    mu = trainer.agent.act(trainer.replay.storage[None, 0, :420, o:p].numpy(), explore=False)[0, :, 0]
    assert np.array_equal(plain[:400], scheduled[:400])
    episodes = np.arange(401, 421)
    assert np.allclose(scheduled[400:] - mu[400:], 400.0 / episodes * (plain[400:] - mu[400:]), atol=1e-6)
    assert not np.allclose(scheduled[400:], plain[400:])


def _naf_preactivation(mu_penalty: float, checkpoints=(250, 1000)) -> list[float]:
    """Median |mu pre-activation| of a small NAF fitted to a reward whose best action, 2, lies beyond the bound 1."""
    agent = NAF([0], 3, 1, NAFAlgorithm.hyperparams(hidden=[16, 16], lr=1e-2, mu_penalty=mu_penalty))
    g = torch.Generator().manual_seed(0)
    probe, out = torch.randn(1, 256, 3, generator=g), []
    for i in range(1, max(checkpoints) + 1):
        obs, a = torch.randn(1, 64, 3, generator=g), torch.rand(1, 64, 1, generator=g) * 2 - 1
        agent.update(
            {"obs": obs, "action": a, "next_obs": obs, "reward": -((a - 2) ** 2), "done": torch.ones(1, 64, 1)}
        )
        if i in checkpoints:
            with torch.no_grad():
                out.append(float(agent.net(probe)[..., 1].abs().median()))
    return out


@pytest.mark.slow
def test_naf_mu_penalty_stops_the_preactivation_running_away_at_the_bound():
    free_early, free_late = _naf_preactivation(0.0)
    held_early, held_late = _naf_preactivation(0.01)
    assert free_late > free_early + 0.5  # the text's loss: it keeps growing (mu -> 1, tanh' -> 0)
    assert abs(held_late - held_early) < 0.2  # with the penalty it settles
    assert held_late < free_late - 0.5


@pytest.mark.slow
@pytest.mark.parametrize("learner", ["ddpg", "sac-lagrangian"])
def test_the_flop_account_counts_the_products_torch_counts(learner):
    """ctlrl bench's FLOP account (benchmarks/agents.py) reads each product's shapes from the profiler;
    torch's own FlopCounterMode, which counts the same products forward and backward, must agree."""
    from torch.profiler import profile
    from torch.utils.flop_counter import FlopCounterMode

    from ctlrl.benchmarks.agents import LEARNERS, PRODUCTS, _agent_and_batch, _product_flops

    agent, batch, _ = _agent_and_batch(*LEARNERS[learner][:2], 2)
    agent.update(batch)
    with FlopCounterMode(display=False) as counter:
        agent.update(batch)
    with profile(record_shapes=True) as prof:
        agent.update(batch)
    ours = sum(
        _product_flops(e.key, e.input_shapes) * e.count
        for e in prof.key_averages(group_by_input_shape=True)
        if e.key in PRODUCTS
    )
    assert ours == counter.get_total_flops() and ours > 1e6


def test_the_time_split_accounts_for_the_whole_profiled_update():
    """The FLOP account's split (benchmarks/agents.py _time_split): every part found (products, Adam's
    and the target updates' kernels, other kernels, framework) in a SAC update. Which part is largest is
    a measurement of the machine, not asserted here (at K = 2 the small kernels can outweigh the products)."""
    from ctlrl.benchmarks.agents import LEARNERS, SPLIT, _agent_and_batch, _time_split

    agent, batch, _ = _agent_and_batch(*LEARNERS["sac"][:2], 2)
    agent.update(batch)
    split = _time_split(agent, batch, cycle=1, cycles=2)
    assert tuple(split) == SPLIT and all(v > 0 for v in split.values())


@pytest.mark.slow
def test_an_optimiser_never_imports_torch_compiler_stack():
    """torch.optim imports torch._dynamo (about 2.5 s) on its first step and state_dict; BatchedAdam avoids both."""
    script = (
        "import sys, torch\n"
        "from ctlrl.agents.optim import BatchedAdam\n"
        "w, b = torch.nn.Parameter(torch.randn(2, 64, 64)), torch.nn.Parameter(torch.randn(2, 1, 3))\n"
        "opt = BatchedAdam([w, b], [1e-3, 2e-3])\n"
        "for _ in range(2):\n"
        "    (w.sum() + b.sum()).backward(); opt.step(); opt.zero_grad()\n"
        "opt.load_state_dict(opt.state_dict())\n"
        "print('torch._dynamo' in sys.modules)\n"
    )
    assert (
        subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout == "False\n"
    )


def test_a_scaled_critic_reads_the_action_divided_by_its_bound():
    """critic_action 'scaled' (SB3's input): the critic of Q(s, a) is the same network's Q(s, a / u_max)
    in action units; the default reads a itself."""
    hp = DDPGAlgorithm.hyperparams({"hidden": [8]}, 2.0)
    native, scaled = (
        DeterministicActorCritic([0, 1], 3, 1, replace(hp, critic_action=c)) for c in ("action", "scaled")
    )
    obs, act = torch.randn(2, 5, 3), 4 * torch.rand(2, 5, 1) - 2  # actions in [-2, 2]
    assert torch.equal(scaled.critics(obs, act), native.critics(obs, act / 2))
    assert not torch.equal(scaled.critics(obs, act), native.critics(obs, act))
