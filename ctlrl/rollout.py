"""``ctlrl rollout RUN``: a stored policy's response from a chosen initial state, as numbers and a figure.

The run's final checkpoint (the one a finished run writes last) is loaded into the learner it was trained
with (jobs/train.py for the project's NAF, DDPG, TD3 and SAC; jobs/peer.py for the SB3 peers), and the
deterministic policy is rolled out by the project's own evaluator (one episode, from ``x0`` or the
system's reset distribution), recording what the environment records: the state and, where it has one,
the input held at the actuator (envs/base.py ``recorded``).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .algorithms import ALGORITHMS
from .algorithms.peer import PeerAlgorithm
from .algorithms.train import TrainAlgorithm
from .errors import CtlrlError
from .schema import FieldError, parse_angle


@dataclass
class Response:
    run_id: str
    label: str  # experiment/variant seed s
    signals: dict[str, np.ndarray]  # {"state": [T + 1, n], ...}
    metrics: dict[str, float]  # the episode's evaluation metrics (return, average reward, ...)


def parse_x0(text: str) -> list[float]:
    """'pi, 0' -> [3.14159..., 0.0] (angles as experiments.yaml reads them)."""

    def value(v: str) -> float:
        try:
            return float(v)
        except ValueError:
            return parse_angle(v)

    try:
        return [value(v.strip()) for v in text.split(",") if v.strip()]
    except FieldError as e:
        raise CtlrlError(f"--x0 {text!r}: {e}") from None


def rollout(store, run_id: str, x0: list[float] | None = None, steps: int = 0, device: str = "cpu") -> Response:
    """The response of finished run ``run_id``'s final policy; ``x0`` empty: drawn from the reset distribution
    (with the run's evaluation seed); ``steps`` 0: the run's evaluation length."""
    import json

    import torch

    from .jobs.peer import PeerTrainer, _Policy  # the run code and torch: not at the CLI's start
    from .jobs.train import evaluator

    row = store.run(run_id)
    if row is None:
        raise CtlrlError(f"no run {run_id!r} in {store.path} (ctlrl status lists the run ids)")
    if row["status"] != "finished":
        raise CtlrlError(f"run {run_id} is {row['status']}: only a finished run's final policy is stored")
    config, seed = json.loads(row["config"]), int(row["seed"])
    algorithm = ALGORITHMS[config["agent"]["algo"]]
    if not issubclass(algorithm, TrainAlgorithm | PeerAlgorithm):
        raise CtlrlError(
            f"run {run_id} is a {algorithm.name!r} run: rollout loads a trained policy (naf, ddpg, td3, sac, sb3-*)"
        )
    ckpt = store.latest_checkpoint(run_id)
    if ckpt is None or not Path(ckpt["path"]).is_file():
        raise CtlrlError(f"run {run_id}: its final checkpoint is not on this machine ({ckpt and ckpt['path']})")
    state = torch.load(ckpt["path"], weights_only=True)["job"]
    protocol = {**config["protocol"], "eval_episodes": 1, "eval_x0": list(x0 or []), "eval_steps": steps}
    if issubclass(algorithm, PeerAlgorithm):
        trainer = PeerTrainer(algorithm, config, seed, device)
        trainer.load(state)
        policy = _Policy(trainer.model)
    else:
        trainer = algorithm.job().build(config, [seed], device)
        trainer.load(state)
        policy = trainer.agent
    try:
        out = evaluator([config["system"]], [seed], protocol, config["agent"]["params"]["gamma"])(policy, record=1)
    except ValueError as e:  # an initial state of the wrong size, from numpy's broadcasting
        raise CtlrlError(f"--x0 {x0}: not a state of {row['experiment']}'s system ({e})") from None
    signals = {k: v[0, 0] for k, v in out.pop("trajectories").items()}
    metrics = {k: float(np.asarray(v)[0]) for k, v in out.items()}
    label = f"{row['experiment']}/{row['variant']} seed {seed}"
    return Response(run_id, label, signals, metrics)


def write(response: Response, out_dir: Path, formats: tuple[str, ...] = ("png",)) -> list[Path]:
    """rollout-RUN.csv (k, state0.., input0..) and its figure, one panel per signal, against the step k."""
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    columns = {f"{name}{j}": v[:, j] for name, v in response.signals.items() for j in range(v.shape[1])}
    steps = len(next(iter(columns.values())))
    path = out_dir / f"rollout-{response.run_id}.csv"
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["k", *columns])
        for k in range(steps):
            w.writerow([k, *(repr(float(c[k])) for c in columns.values())])
    fig, axes = plt.subplots(len(columns), 1, figsize=(7, 1.8 * len(columns)), sharex=True, squeeze=False)
    for ax, (name, values) in zip(axes[:, 0], columns.items()):
        ax.plot(np.arange(steps), values, lw=1)
        ax.set_ylabel(name)
        ax.axhline(0.0, color="0.6", lw=0.5)
    axes[-1, 0].set_xlabel("step k")
    fig.suptitle(
        f"{response.label}: final policy, return {response.metrics.get('return', float('nan')):.4g}", fontsize=9
    )
    fig.tight_layout()
    written = [path]
    for ext in formats:
        written.append(out_dir / f"rollout-{response.run_id}.{ext}")
        fig.savefig(written[-1], dpi=120, bbox_inches="tight")
    plt.close(fig)
    return written
