"""Environment steps per second of the plants, batched against a per-element Python loop."""
from __future__ import annotations

import math

import numpy as np

from ..systems import xi_pendulum as plant
from . import bench, rate, record


def _loop_step(x1: float, x2: float, a: float, xi1: float, xi2: float) -> tuple[float, float]:
    """(3.14) for one system in plain Python: the baseline the batched code is measured against."""
    n1 = x1 + plant.DT * x2
    n2 = x2 + plant.DT * (plant.G * math.sin(x1) - xi1 * x2 + xi2 * a)
    return math.atan2(math.sin(n1), math.cos(n1)), n2


@bench("systems")
def xi_pendulum() -> list:
    out = []
    for k in (1, 10, 450):
        rng = np.random.default_rng(0)
        xi = np.column_stack([rng.uniform(0, 1, k), rng.uniform(5, 50, k)])
        x = np.column_stack([rng.uniform(-3, 3, k), rng.uniform(-3, 3, k)])
        a = rng.uniform(-1, 1, k)

        def batched(steps=50):
            y = x
            for _ in range(steps):
                y = plant.step(y, a, xi)
            return steps * k

        rows = [(float(x[i, 0]), float(x[i, 1]), float(a[i]), float(xi[i, 0]), float(xi[i, 1])) for i in range(k)]

        def loop(steps=50):
            for x1, x2, ai, p1, p2 in rows:
                for _ in range(steps):
                    x1, x2 = _loop_step(x1, x2, ai, p1, p2)
            return steps * k

        out.append(record(f"systems/xi-pendulum/k{k}", rate(batched), "env-steps/s", rate(loop), "python loop"))
    return out
