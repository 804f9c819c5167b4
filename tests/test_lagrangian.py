"""The Lagrangian agents of Chapter 6: kappa moves the right way on a problem with a known answer, never
moves in pre-training, and the loop's initial-state buffer holds draws of p0 and every episode's start;
a Lagrangian run's numbers do not depend on -j, the threads or the seeds batched beside it."""

from dataclasses import replace

import numpy as np
import pytest
import torch
from conftest import experiments_file, shrink, store_numbers

from ctlrl.agents.actor_critic import Critics, DeterministicActorCritic
from ctlrl.agents.hyperparams import Lagrangian
from ctlrl.agents.sac import SAC
from ctlrl.algorithms import ALGORITHMS

L_STL = -40.0


def _agent(kind: str, multiplier: str = "gradient", pretrain: int = 0, kappa0: float = 1.0):
    lag = Lagrangian(
        l_stl=L_STL,
        kappa_lr=1e-2,
        kappa0=kappa0,
        pretrain_updates=pretrain,
        handover_updates=0,
        multiplier=multiplier,
        kappa_kp=0.05,
        kappa_ki=1e-3,
        kappa_kd=0.0,
    )
    hp = replace(ALGORITHMS[kind].hyperparams(hidden=[8], actor_lr=1e-3, critic_lr=1e-3), lagrangian=lag)
    cls = SAC if kind == "sac" else DeterministicActorCritic
    return cls([0, 1], 2, 1, hp)


def _fix_stl_critic(agent, value: float) -> None:
    """Every STL-reward critic outputs ``value`` whatever its input: Q_s(z0, a0) = value is the known answer."""
    last = agent.critics.net.layers[-1]
    heads, copies = agent.critics.heads, agent.critics.copies
    with torch.no_grad():
        last.weight.zero_()
        for k in range(agent.K):
            for c in range(copies):
                last.bias[k * heads * copies + 1 * copies + c] = value


@pytest.mark.parametrize("kind", ["ddpg", "td3", "sac"])
@pytest.mark.parametrize("multiplier", ["gradient", "pid"])
def test_kappa_rises_while_the_constraint_is_violated_and_falls_once_it_is_met(kind, multiplier):
    z0 = torch.randn(2, 16, 2)
    agent = _agent(kind, multiplier)
    _fix_stl_critic(agent, L_STL - 20.0)  # Q_s below l_STL: violated
    k0 = agent.kappa.clone()
    for _ in range(20):
        agent.update_kappa(z0)
    risen = agent.kappa.clone()
    assert (risen > k0).all()
    _fix_stl_critic(agent, L_STL + 20.0)  # Q_s above l_STL: met
    for _ in range(400):
        agent.update_kappa(z0)
    assert (agent.kappa < risen).all()
    assert (agent.kappa > 0).all()  # kappa = exp(log kappa) >= 0 (PID: floored at 1e-8)


@pytest.mark.parametrize("kind", ["ddpg", "td3", "sac"])
def test_pre_training_never_updates_kappa(kind):
    agent = _agent(kind, pretrain=30)
    _fix_stl_critic(agent, L_STL - 20.0)
    batch = _batch()
    for _ in range(30):
        out = agent.update(batch)
        assert "kappa_loss" not in out
    assert torch.equal(agent.kappa, torch.ones(2))
    agent.update(batch)  # the first fine-tuning update moves it
    assert not torch.equal(agent.kappa, torch.ones(2))


class _KnownCritics(Critics):
    """Critics with a known answer: Q_r = a, Q_s = -a (head 0 rewards, head 1 STL, as the targets stack them);
    the target critics answer 0. The zero term keeps the critic update's graph."""

    def __call__(self, obs, act, target: bool = False):
        K, B, _ = obs.shape
        if target:
            return torch.zeros(K, self.heads, self.copies, B)
        a = act.sum(-1)
        zero = 0.0 * sum(p.sum() for p in self.net.parameters())
        return torch.stack([a, -a], 1)[:, :, None].expand(K, 2, self.copies, B) + zero


def _batch(seed: int = 0):
    g = torch.Generator().manual_seed(seed)
    return {
        "obs": torch.randn(2, 8, 2, generator=g),
        "action": torch.rand(2, 8, 1, generator=g) * 2 - 1,
        "reward": torch.randn(2, 8, 1, generator=g),
        "stl_reward": torch.randn(2, 8, 1, generator=g),
        "next_obs": torch.randn(2, 8, 2, generator=g),
        "done": torch.zeros(2, 8, 1),
        "init_obs": torch.randn(2, 8, 2, generator=g),
    }


@pytest.mark.parametrize("kind", ["ddpg", "td3", "sac"])
def test_the_two_phase_actor_objective(kind):
    """Pre-training maximises Q_s alone ((6.19)/(6.20)): the action falls (Q_s = -a) whatever Q_r says;
    fine-tuning maximises Q_r + kappa Q_s ((6.10)/(6.16)): with kappa = 0.1 the action rises, with kappa = 10
    it falls. Swapping the reward and STL heads, or dropping kappa, fails one of the three."""
    moves = {}
    for phase, pretrain, kappa0 in (("pre", 100, 0.1), ("fine, small kappa", 0, 0.1), ("fine, large kappa", 0, 10.0)):
        agent = _agent(kind, pretrain=pretrain, kappa0=kappa0)
        agent.critics.__class__ = _KnownCritics
        batch = _batch()
        before = agent.act(batch["obs"].numpy())
        for _ in range(2):  # TD3 updates its actor every second update
            agent.update({k: v for k, v in batch.items() if k != "init_obs"})  # kappa itself held still
        moves[phase] = float((agent.act(batch["obs"].numpy()) - before).mean())
    assert moves["pre"] < 0 and moves["fine, small kappa"] > 0 and moves["fine, large kappa"] < 0, moves


def test_sac_entropy_enters_the_stl_value_only_in_pre_training(monkeypatch):
    """V_s (Sec. 6.4): in pre-training the STL critic's target carries SAC's entropy term (the actor then
    maximises Q_s with entropy, (6.20)); in fine-tuning it is (6.15), s + gamma V_s- without it. The reward
    head's target (6.14) carries it always. Target critics answer 0 here, so the entropy term is all there is."""
    import ctlrl.agents.sac as sac_module

    seen = {}
    real = sac_module.per_member_mse

    def spy(q, target):
        seen["target"] = target[:, :, 0].detach().clone()
        return real(q, target)

    monkeypatch.setattr(sac_module, "per_member_mse", spy)
    for phase, pretrain in (("pre", 100), ("fine", 0)):
        agent = _agent("sac", pretrain=pretrain)
        agent.critics.__class__ = _KnownCritics
        batch = _batch()
        agent.update(batch)
        t = seen["target"]  # [K, heads, B]
        reward_entropy = t[:, 0] - batch["reward"][..., 0]
        stl_entropy = t[:, 1] - batch["stl_reward"][..., 0]
        assert reward_entropy.abs().min() > 0  # -gamma alpha log pi, always
        if phase == "pre":
            assert torch.allclose(stl_entropy, reward_entropy)
        else:
            assert torch.equal(stl_entropy, torch.zeros_like(stl_entropy))


@pytest.mark.slow
def test_the_initial_state_buffer_holds_draws_of_p0_and_each_episode_start():
    from ctlrl.algorithms.train import SACAlgorithm
    from ctlrl.jobs.train import initial_observations

    formula = "G[0,20] (F[0,4] (3.5 <= x <= 4.5 & 3.5 <= y <= 4.5))"
    system = {
        "formula": formula,
        "mdp": "tau-c",
        "episode_steps": 30,
        "x0_low": [0.5, 0.5, -1.5],
        "x0_high": [2.5, 2.5, 1.5],
    }
    cfg = SACAlgorithm.make_config(
        "stl-robot",
        system,
        {"hidden": [8], "batch_size": 8, "l_stl": -40.0},
        {"steps": 60, "eval_every": 60, "eval_episodes": 1, "checkpoint_every": 60},
    )
    trainer = SACAlgorithm.job().build(cfg, [0, 1])
    buf = trainer.init_states
    assert buf.size == 2000 and buf.capacity == 2000 + 60 // 30 + 1
    drawn = initial_observations([cfg["system"]] * 2, [0, 1], 2000)
    assert np.array_equal(buf.storage[:, :2000].numpy(), drawn.astype(np.float32))
    assert not np.array_equal(drawn[0], drawn[1])  # each member draws its own
    x = drawn[..., 0] + 2.5  # the network sees x - 2.5 (Sec. 5.5)
    assert (x >= 0.5).all() and (x <= 2.5).all()

    class Ctx:
        resume = None

        def __getattr__(self, name):
            return lambda *a, **k: None

    trainer.run(Ctx())
    assert buf.size == 2002  # + the start of each of the two episodes


# -- the Chapter 6 claims on synthetic curves ---------------------------------------------------------------


class Curves:
    """A Results view over hand-made curves: {(experiment, variant): [ {metric: values per evaluation} per seed ]}."""

    source = "synthetic"

    def __init__(self, runs):
        from ctlrl import spec

        self.catalog, self.data = spec.load(), runs

    def experiments(self, profile):
        return {e for e, _ in self.data}

    def runs(self, experiment, profile):
        from ctlrl.results import RunResult

        out = []
        for (e, v), seeds in self.data.items():
            if e == experiment:
                for i, metrics in enumerate(seeds):
                    curves = {
                        m: [(10_000 * (k + 1), float(x)) for k, x in enumerate(vals)] for m, vals in metrics.items()
                    }
                    out.append(RunResult(e, v, profile, i, f"{e}/{v}/{i}", {}, curves, {}, {}, {}))
        return out


def _seed(stl, n=30, **extra):
    stl = np.asarray(stl, float)
    return {
        "stl_return": stl,
        "return": extra.get("ret", np.linspace(-5, -2, n)),
        "success_rate": (stl > -40) * 1.0,
        "kappa": extra.get("kappa", np.ones(n)),
        "violation_share": (stl <= -40) * 1.0,
        "return_satisfying": np.where(stl > -40, -3.0, np.nan),
    }


@pytest.mark.slow
def test_case2_sooner_is_judged_per_seed():
    from ctlrl.claims import CLAIMS

    early, late, later, never = (np.r_[np.full(k, -90.0), np.full(30 - k, -30.0)] for k in (5, 20, 22, 30))
    check = CLAIMS["6.6-case2-sooner"].check
    holds = Curves(
        {
            ("chapter6-phi1", "case1"): [_seed(late), _seed(never), _seed(later)],
            ("chapter6-phi1", "case2"): [_seed(early), _seed(early), _seed(early)],
        }
    )
    m = check(holds, "quick")
    (t,) = m.tests
    # paired per seed; never reaching is censored at the last step + one interval (310000), not inf
    assert t.values == (150000.0, 250000.0, 170000.0) and m.status == "holds"
    assert m.values["Case 1 never reaches (seeds)"] == 1
    assert m.values["Case 1 violating"] == pytest.approx(1 / 3) and m.values["Case 2 violating"] == 0.0
    assert m.values["Case 2 reward if satisfied"] == -3.0
    fails = Curves(
        {
            ("chapter6-phi1", "case1"): [_seed(early), _seed(early), _seed(early)],
            ("chapter6-phi1", "case2"): [_seed(late), _seed(later), _seed(never)],
        }
    )
    assert check(fails, "quick").status == "does not hold"
    one = Curves({("chapter6-phi1", "case1"): [_seed(late)], ("chapter6-phi1", "case2"): [_seed(early)]})
    assert check(one, "quick").status == "undecided"  # one seed a side decides nothing
    nobody = Curves({("chapter6-phi1", v): [_seed(never), _seed(never)] for v in ("case1", "case2")})
    assert check(nobody, "quick").tests[0].undecidable  # neither reaches: nothing to compare


def test_ddpg_below_needs_its_control_and_reads_the_final_evaluations():
    from ctlrl.claims import CLAIMS

    # read by the typical seed (issue 43): 4 seeds on one side are the fewest that decide; 3 cannot
    three = Curves({("chapter6-ddpg", "case2"): [_seed(np.full(30, v)) for v in (-70.0, -72.0, -69.0)]})
    assert CLAIMS["6.14-ddpg-below"].check(three, "quick").status == "undecided"
    below = Curves({("chapter6-ddpg", "case2"): [_seed(np.full(30, v)) for v in (-70.0, -72.0, -69.0, -98.0)]})
    assert CLAIMS["6.14-ddpg-below"].check(below, "quick").holds
    assert CLAIMS["6.14-ddpg-below"].control == "6.14-td3-sac-above"
    tail = [_seed(np.r_[np.full(25, -70.0), np.full(5, v)]) for v in (-30.0, -31.0, -29.0, -35.0)]
    assert (
        CLAIMS["6.14-ddpg-below"].check(Curves({("chapter6-ddpg", "case2"): tail}), "quick").status == "does not hold"
    )


def test_the_trade_off_panels_average_the_seeds_that_have_a_value_and_keep_shares_in_range():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ctlrl.figures.curves import shaded
    from ctlrl.results import mean_interval

    runs = Curves(
        {
            ("chapter6-phi1", "case2"): [
                _seed(np.r_[np.full(10, -90.0), np.full(20, -30.0)]),
                _seed(np.r_[np.full(20, -90.0), np.full(10, -30.0)]),
            ]
        }
    ).runs("chapter6-phi1", "quick")
    _, m, _, n = mean_interval(runs, "return_satisfying", skip_nan=True)
    assert np.isnan(m[:10]).all() and (m[10:] == -3.0).all()  # one seed satisfies from step 11 on: its value
    assert (n[:10] == 0).all() and (n[10:20] == 1).all() and (n[20:] == 2).all()
    assert np.isnan(mean_interval(runs, "return_satisfying")[1][10:20]).all()  # the plain mean would leave a gap there
    three = Curves(
        {("chapter6-phi1", "case2"): [_seed(np.full(30, -90.0)), _seed(np.full(30, -90.0)), _seed(np.full(30, -30.0))]}
    ).runs("chapter6-phi1", "quick")
    fig, ax = plt.subplots()
    for bounds in (None, (0.0, 1.0)):
        shaded(ax, three, "violation_share", "case2", bounds=bounds)  # 2/3 +- 0.47: above 1 unclipped
    unclipped, clipped = (c.get_paths()[0].vertices[:, 1] for c in ax.collections)
    assert unclipped.max() > 1.1 and clipped.max() == 1.0 and clipped.min() >= 0.0
    plt.close(fig)


@pytest.mark.expensive
@pytest.mark.parametrize(
    ("experiment", "variant"),
    [("chapter6-pid", "case2")],
    ids=["sac-lagrangian-pid-pretrained"],
)
def test_the_lagrangian_learners_fix_their_numbers_whatever_j_threads_and_seeds(experiment, variant, tmp_path):
    """kappa, the initial-state buffer, the PID state and the two-phase switch (a quarter of the smoke length: 62
    pre-training updates, 500 steps, updates from step 375): seeds 0-1 as one batch in this process with
    two torch threads store what each seed computes alone in a worker process. (The job-level test above
    covers TD3's and DDPG's paths; the Lagrangian heads are one code path for the three learners,
    agents/actor_critic.py.)"""
    one, two = tmp_path / "j1", tmp_path / "j2"
    for workdir in (one, two):
        workdir.mkdir()
        shrink(experiments_file(workdir), experiment, variant, 4)
    together = store_numbers(one, experiment, variant, "--seeds", "0-1", "-j", "1", "--threads", "2")
    apart = store_numbers(two, experiment, variant, "--seeds", "0-1", "-j", "2", "--threads", "1")
    assert together.keys() == apart.keys() and len(together) == 2
    for run_id in together:
        assert together[run_id] == apart[run_id], f"{experiment}/{variant} run {run_id} differs"
    (s0, *first), (s1, *second) = together.values()
    assert s0 != s1 and first != second
    kappa = [curves["kappa"]["value"] for _, _, curves, _ in together.values()]
    assert all(len(set(k)) > 1 for k in kappa)  # kappa moved: the fine-tuning phase was reached
