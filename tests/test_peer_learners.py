"""The peer learners (jobs/peer.py): SB3's DDPG, TD3 and SAC from experiments.yaml, stored as the project's
learners store, resumed exactly, with the experiment's settings mapped where SB3 can take them and refused
where it cannot. Their -j and seed invariance is tests/test_job_seeds.py's (every registered job)."""

import numpy as np
import pytest
from conftest import experiments_file, shrink

from ctlrl import runner, spec
from ctlrl.algorithms import ALGORITHMS
from ctlrl.jobs.peer import PeerTrainer, ScheduledNoise
from ctlrl.store import Store

pytest.importorskip("stable_baselines3")

PEERS = {  # peer experiment/variant: the project's experiment/variant it mirrors
    ("chapter4-pendulum-extended-sb3", "default"): ("chapter4-pendulum-extended", "default"),
    ("chapter5-sac-sb3", "taud-mdp"): ("chapter5-sac", "taud-mdp"),
}


def _file(tmp_path, factor: int):
    """The shipped experiments with the peers' (and their experiments') smoke length divided by ``factor``."""
    path = experiments_file(tmp_path)
    for peer, own in PEERS.items():
        shrink(path, *peer, factor)
        shrink(path, *own, factor)
    return path


def _runs(path, experiment, variant, seeds=(0,)):
    return spec.load(path)[experiment].runs("smoke", list(seeds), [variant])


def _numbers(store: Store, run_id: str):
    return store.summary(run_id), store.curves(run_id), store.evaluations(run_id)


@pytest.mark.expensive
@pytest.mark.parametrize("peer", sorted(PEERS))
def test_a_peer_stores_what_the_projects_learner_stores(tmp_path, peer):
    """The same curve metrics and the same recorded response, under the same names, as its experiment."""
    path = _file(tmp_path, 4)
    (own_exp, own_variant) = PEERS[peer]
    store = Store(tmp_path / "r.db")
    runs = _runs(path, *peer) + _runs(path, own_exp, own_variant)
    out = runner.execute(store, runner.plan(store, runs), show_progress=False)
    assert sorted(out.finished) == sorted(r.id for r in runs)
    peer_run, own_run = runs
    peer_curves, own_curves = store.curves(peer_run.id), store.curves(own_run.id)
    assert set(peer_curves) == {m for m in own_curves if not m.startswith("train/")}
    (peer_points, peer_eval), (own_points, own_eval) = (store.evaluations(r.id) for r in runs)
    assert set(peer_points) == set(own_points) and set(peer_eval) == set(own_eval)
    assert peer_points == own_points  # the response over the same (episode, t) points
    assert set(store.summary(peer_run.id)) == set(store.summary(own_run.id))
    assert any(peer_curves[m] != own_curves[m] for m in peer_curves)  # another learner: other numbers


@pytest.mark.expensive
@pytest.mark.parametrize("peer", sorted(PEERS))
def test_a_resumed_peer_continues_exactly(tmp_path, monkeypatch, peer):
    """Killed right after its first checkpoint and run again: the numbers of one uninterrupted run."""
    path = _file(tmp_path, 4)
    (run,) = _runs(path, *peer)
    clean = Store(tmp_path / "clean.db")
    runner.execute(clean, runner.plan(clean, [run]), show_progress=False)
    store = Store(tmp_path / "r.db")
    monkeypatch.setenv("CTLRL_FAULT", "exit@1")
    out = runner.execute(store, runner.plan(store, [run], jobs=2), jobs=2, show_progress=False)
    step = store.latest_checkpoint(run.id)["step"]
    assert out.interrupted and 0 < step < run.config["protocol"]["steps"]
    monkeypatch.delenv("CTLRL_FAULT")
    again = runner.plan(store, [run])
    assert list(again.resumed.values()) == [step]
    assert runner.execute(store, again, show_progress=False).finished == [run.id]
    assert _numbers(store, run.id) == _numbers(clean, run.id)


@pytest.mark.expensive
def test_a_peer_computes_the_same_whatever_its_thread_count(tmp_path):
    path = _file(tmp_path, 4)
    (run,) = _runs(path, "chapter5-sac-sb3", "taud-mdp")
    numbers = []
    for threads in (1, 2):
        store = Store(tmp_path / f"t{threads}.db")
        runner.execute(store, runner.plan(store, [run], threads=threads), show_progress=False)
        numbers.append(_numbers(store, run.id))
    assert numbers[0] == numbers[1]


def test_the_lagrangian_form_is_refused_for_a_peer_naming_its_key(cli, experiments, shipped):
    """SB3 has no tau-CMDP learner: Chapter 6's SAC-Lagrangian as sb3-sac exits 2 naming agent.params.l_stl."""
    shipped["experiments"]["chapter6-phi1"]["agent"]["algo"] = "sb3-sac"
    result = cli("run", "chapter6-phi1", "--profile", "smoke", "--dry-run", experiments=experiments(shipped))
    assert result.exit_code == 2, result.output
    assert "agent.params.l_stl" in result.output and "peer" in result.output, result.output


def test_a_peer_has_no_critic_action_setting_and_refuses_one_naming_it(cli, experiments, shipped):
    """SB3's critic always reads the action scaled to [-1, 1]: critic_action (the project's one-factor
    variant of that input) given to a peer exits 2 naming agent.params.critic_action."""
    exp = shipped["experiments"]["chapter4-pendulum-extended-sb3"]
    exp["agent"] = {"algo": "sb3-ddpg", "params": {**exp["agent"]["params"], "critic_action": "scaled"}}
    exp["profiles"]["smoke"]["seeds"] = 1
    result = cli(
        "run", "chapter4-pendulum-extended-sb3", "--profile", "smoke", "--dry-run", experiments=experiments(shipped)
    )
    assert result.exit_code == 2 and "critic_action" in result.output, result.output


def test_the_peers_noise_is_the_projects_schedule_in_scaled_actions():
    """(4.9): sigma and weight by episode; SB3 adds noise to actions scaled to [-1, 1], so the peer's noise
    is the project's OU draw divided by the action bound; nothing is drawn during the random warm-up."""
    from ctlrl.agents.noise import SCHEDULES, OUNoise

    params = {"noise": "ou-4.9", "noise_theta": 0.15, "noise_sigma": 0.3, "warmup_steps": 3}
    peer, own = ScheduledNoise(7, 1, params, np.array([2.0])), OUNoise([7], 1, 0.15, 0.0, 0.3)
    for _ in range(3):
        assert np.all(peer() == 0.0)
    for episode in (1, 2, 3):
        for _ in range(5):
            sigma, weight = SCHEDULES["ou-4.9"](episode, 0.3)
            np.testing.assert_allclose(peer(), (weight * own.sample(sigma)[0] / 2.0).astype(np.float32))
        peer.reset()
        own.reset()


@pytest.mark.expensive
def test_each_network_learns_at_its_own_rate(tmp_path):
    """SB3 has one learning rate; the peer sets the experiment's per network (actor, critic, temperature)."""
    path = _file(tmp_path, 4)
    (run,) = _runs(path, "chapter5-sac-sb3", "taud-mdp")
    p = {**run.config["agent"]["params"], "actor_lr": 1e-4, "critic_lr": 2e-4, "alpha_lr": 3e-4}
    trainer = PeerTrainer(ALGORITHMS["sb3-sac"], {**run.config, "agent": {"algo": "sb3-sac", "params": p}}, 0)
    model = trainer._new_model()
    model.learn(p["warmup_steps"] + 5)  # SB3 sets the rates at each update
    optimisers = (model.actor.optimizer, model.critic.optimizer, model.ent_coef_optimizer)
    assert [opt.param_groups[0]["lr"] for opt in optimisers] == [1e-4, 2e-4, 3e-4]
