"""The classical baseline of Chapter 3: an LQR on (3.14) linearised at the origin, scored over a grid.

The reward (3.2) is the negative LQR cost, so the LQR is the optimal controller of the
linearised plant; saturated to A = [-1, 1] and run from the hanging state (pi, 0) it must also
swing the pendulum up, which a linear law can do only where the input is strong enough.
Design choices (README, "Choices"): undiscounted infinite-horizon LQR; ``design`` is either a
fixed (xi1, xi2), the controller a control engineer with one identified model would deploy on
every real system, or ``matched``, each grid system's own xi (perfect identification).
"""

from __future__ import annotations

import itertools

import numpy as np
import torch

from .. import envs
from ..agents.lqr import lqr_gain
from ..systems import xi_pendulum as plant
from .base import Diverged, Job


def grid_points(config: dict) -> tuple[list[str], np.ndarray]:
    """Cartesian product of the system's grid axes (the first outermost); an axis not swept takes its value."""
    params, grid = config["system"]["params"], config["grid"]
    axes = envs.lookup(config["system"]["name"]).grid_axes
    values = [grid.get(axis, [params[axis]]) for axis in axes]
    return list(axes), np.array(list(itertools.product(*values)), dtype=float)


class LQRGridJob(Job):
    """The run of ``LQRGridAlgorithm``: the gain designed once, every grid system scored in one batch."""

    def run(self, task, ctx):
        cfg = task.config
        sp, proto = cfg["system"]["params"], cfg["protocol"]
        axes, xi = grid_points(cfg)
        design = cfg["agent"]["params"]["design"]
        model = xi if design == "matched" else np.tile(design, (len(xi), 1))
        A, B = plant.linearised(model, sp["g"], sp["dt"])
        K = lqr_gain(A, B, plant.R1, np.array([[plant.R2]]))[:, 0, :]  # a = -K x

        def policy(x):
            return -(K * x).sum(axis=-1)

        if ctx.resume is not None:
            x, score, step = ctx.resume["x"].numpy(), ctx.resume["score"].numpy(), ctx.resume_step
        else:
            x, score, step = np.tile(np.array(sp["x0"], dtype=float), (len(xi), 1)), np.zeros(len(xi)), 0
        n_seeds = len(task.seeds)  # the LQR is deterministic: every seed gets the same numbers
        while step < proto["steps"]:
            chunk = min(proto["checkpoint_every"], proto["steps"] - step)
            with np.errstate(over="ignore", invalid="ignore"):  # divergence is checked just below
                x, partial = plant.rollout_score(policy, xi, x, chunk, sp["g"], sp["dt"])
                settled = float(np.mean(np.linalg.norm(x, axis=1) < 0.05))
            score, step = score + partial, step + chunk
            if not np.all(np.isfinite(x)):
                raise Diverged(f"state became non-finite at step {step}")
            ctx.curve(
                step, {"settled_fraction": [settled] * n_seeds, "mean_partial_score": [float(score.mean())] * n_seeds}
            )
            ctx.checkpoint(step, {"x": torch.from_numpy(x), "score": torch.from_numpy(score)})
            ctx.progress(step, proto["steps"], settled=settled)
        final = score + plant.terminal_reward(policy, x)
        norm = np.linalg.norm(x, axis=1)
        points = {a: xi[:, i].tolist() for i, a in enumerate(axes)}
        summary = {
            "good_fraction": float(np.mean(final > plant.GOOD_SCORE)),
            "worst_score": float(final.min()),
            "best_score": float(final.max()),
            "median_score": float(np.median(final)),
            "settled_fraction": float(np.mean(norm < 0.05)),
            "points": float(len(xi)),
        }
        for member in range(len(task.runs)):
            ctx.evaluations(
                member,
                points,
                {
                    "score": final.tolist(),
                    "final_norm": norm.tolist(),
                    "gain_k1": K[:, 0].tolist(),
                    "gain_k2": K[:, 1].tolist(),
                },
            )
        return {member: dict(summary) for member in range(len(task.runs))}
