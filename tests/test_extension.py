"""README's "Adding an experiment, a figure, a claim, a plant", followed as a new user would: a toy
plant, one experiment on it, a figure and a claim, registered through the public registries only
(``ctlrl.envs.register``, ``ctlrl.figures.figure``, ``ctlrl.claims.claim``), then list, run, plot
and verify through the CLI. No module of ctlrl is edited; the registries are restored afterwards.
"""

import json

import gymnasium
import matplotlib.pyplot as plt
import numpy as np
import pytest
from typer.testing import CliRunner

from ctlrl import claims, envs, figures, schema
from ctlrl.cli import app
from ctlrl.envs.base import BatchedEnv
from ctlrl.envs.streams import Stream
from ctlrl.results import feeding
from ctlrl.schema import Field


class ToyIntegrator(BatchedEnv):
    """x_{k+1} = x_k + dt u_k with u in [-1, 1]; reward -(x_k^2 + 0.1 u_k^2); x_0 ~ U[-1, 1]."""

    obs_dim, act_dim = 1, 1
    action_low, action_high = np.array([-1.0]), np.array([1.0])
    params = {"dt": Field("float", 0.1, doc="step length"), "episode_steps": Field("int", 50)}

    def __init__(self, seeds, **params):
        super().__init__(seeds)
        p = self.resolve(params)
        self.dt, self.episode_steps = p["dt"], p["episode_steps"]
        self.x = np.zeros((self.batch, 1))
        self._x0 = Stream(self.seeds, "toy-x0", "uniform", 1, -1.0, 1.0)

    def streams(self):
        return {"x0": self._x0}

    def reset(self, mask=None, x0=None):
        mask = self._mask(mask)
        start = self._x0.draw(mask) if x0 is None else np.broadcast_to(np.asarray(x0, float), self.x.shape)
        self.x[mask] = start[mask]
        self.k[mask] = 0
        return self.x.copy()

    def step(self, action):
        u = self.clip_action(action)
        r = -(self.x[:, 0] ** 2 + 0.1 * u[:, 0] ** 2)
        self.x = self.x + self.dt * u
        self.k += 1
        return self.x.copy(), r, np.zeros(self.batch, bool), self.k >= self.episode_steps, {"x": self.x.copy()}

    def evaluation_metrics(self, info):
        return {"final_abs_x": np.abs(info["x"][:, 0])}


TOY_YAML = """
version: 1
experiments:
  toy-td3:
    description: TD3 on the toy integrator (README's extension walk-through)
    label: TD3 on the toy
    figures: [toy]
    system: {name: toy-integrator, params: {dt: 0.1}}
    agent: {algo: td3, params: {hidden: [32, 32], warmup_steps: 200, batch_size: 32, noise: gaussian,
                                noise_sigma: 0.3}}
    protocol: {steps: 1500, eval_every: 500, eval_episodes: 8, eval_x0: [1.0], checkpoint_every: 500}
    seeds: [0, 1]
"""
ZERO_ACTION_RETURN = -(1 - 0.99**50) / (1 - 0.99)  # x stays at 1: sum_k gamma^k (-1), the do-nothing baseline


@pytest.fixture
def toy():
    """The toy plant, figure and claim, registered for this test only."""
    before = dict(figures.FIGURES), dict(claims.CLAIMS)
    envs.register(
        "toy-integrator", ToyIntegrator, "a toy integrator (tests/test_extension.py)", gym_id="ctlrl/ToyIntegrator-v0"
    )

    @figures.figure("toy", "Learning curve on the toy integrator")
    def _draw(results, profile):
        fig, ax = plt.subplots()
        for exp, by_variant in figures.drawn(results, "toy", profile):
            for runs in by_variant.values():
                for r in runs:
                    ax.plot(*r.curve("return"), label=f"{exp.label} seed {r.seed}")
        ax.legend()
        return fig

    @claims.claim(
        "toy-beats-doing-nothing",
        "toy",
        "TD3 on the toy integrator beats the zero action from x0 = 1",
        "tests/test_extension.py",
        chapter=0,
    )
    def _check(results, profile):
        ((exp, by_variant),) = feeding(results, "toy", profile)
        runs = [r for rs in by_variant.values() for r in rs]
        if not runs:
            raise claims.MissingRuns([exp.name], profile, results.source)
        final = {r.seed: float(r.curve("return")[1][-1]) for r in runs}
        return claims.Measurement(
            (claims.mean("final return", final, ZERO_ACTION_RETURN, ">"),),
            "final return > zero-action return (95% interval over seeds)",
        )

    yield
    del envs.SYSTEMS["toy-integrator"], gymnasium.registry["ctlrl/ToyIntegrator-v0"]
    del schema.DECLARED[("system", "toy-integrator")]
    for registry, entries in zip((figures.FIGURES, claims.CLAIMS), before):  # the registries as they were
        registry.clear()
        registry.update(entries)


@pytest.mark.slow
def test_a_toy_plant_runs_through_list_run_plot_and_verify(toy, tmp_path):
    spec = tmp_path / "experiments.yaml"
    spec.write_text(TOY_YAML)
    base = ["--experiments", str(spec), "--db", str(tmp_path / "r.db")]
    cli = CliRunner()
    listed = cli.invoke(app, base + ["list"])
    assert listed.exit_code == 0 and "toy-td3" in listed.output and "toy-integrator / td3" in listed.output

    ran = cli.invoke(app, base + ["run", "toy-td3", "--profile", "paper", "-q"])
    assert ran.exit_code == 0, ran.output
    again = cli.invoke(app, base + ["run", "toy-td3", "--profile", "paper", "-q"])
    assert "2 skipped" in again.output  # stored by config hash: nothing recomputed

    plotted = cli.invoke(app, base + ["plot", "--fig", "toy", "--profile", "paper", "--out", str(tmp_path / "plots")])
    assert plotted.exit_code == 0, plotted.output
    assert (tmp_path / "plots" / "fig-toy-paper.png").stat().st_size > 0

    verified = cli.invoke(app, base + ["verify", "toy-td3", "--profile", "paper", "--format", "json"])
    doc = json.loads(verified.output)
    (verdict,) = doc["claims"]
    assert verdict["id"] == "toy-beats-doing-nothing" and verdict["experiments"] == ["toy-td3"]
    (test,) = verdict["measurement"]["tests"]
    assert len(test["per_seed"]) == 2 and test["interval"][0] > test["threshold"]
    assert verdict["status"] == "holds" and verified.exit_code == 0, verdict  # the pipeline learns the toy


def test_the_toy_plant_is_a_gymnasium_environment_and_refuses_unknown_params(toy):
    env = envs.lookup("toy-integrator").make([3], ToyIntegrator.resolve({"dt": 0.2}))
    assert env.reset().shape == (1, 1) and env.dt == 0.2
    single = gymnasium.make("ctlrl/ToyIntegrator-v0", dt=0.2)
    obs, _ = single.reset(seed=3)
    np.testing.assert_array_equal(obs, env.x[0].astype(np.float32))  # seed 3 alone draws what the batch drew
    with pytest.raises(ValueError, match=r"ToyIntegrator\.gain: unknown key"):
        gymnasium.make("ctlrl/ToyIntegrator-v0", gain=2.0)
