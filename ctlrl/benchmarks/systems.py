"""Environment steps per second of the plants, batched against a per-element Python loop."""

from __future__ import annotations

import math

import numpy as np

from ..systems import continuous, robot
from ..systems import xi_pendulum as plant
from ..systems.action_queue import ActionQueue
from .base import bench, rate, record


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


def _loop_rk4_period(name: str, x: list, u: list, params) -> list:
    """One sampling period (64 RK4 sub-steps, Appendix B) of one environment in plain Python."""
    d = continuous.DELTA
    if name == "pendulum":
        g, kap = params

        def f(s):
            return [s[1], g * math.sin(s[0]) - kap * s[1] + u[0]]
    else:
        p1, p2, p3 = params

        def f(s):
            return [
                p1 * (s[1] - s[0]) + u[0],
                -s[0] * s[2] + p2 * s[0] - s[1] + 2 * u[0],
                s[0] * s[1] - p3 * s[2] + 3 * u[1],
            ]

    for _ in range(continuous.SUBSTEPS):
        k1 = f(x)
        k2 = f([a + 0.5 * d * b for a, b in zip(x, k1)])
        k3 = f([a + 0.5 * d * b for a, b in zip(x, k2)])
        k4 = f([a + d * b for a, b in zip(x, k3)])
        x = [a + d / 6 * (b + 2 * c + 2 * e + h) for a, b, c, e, h in zip(x, k1, k2, k3, k4)]
    return x


@bench("systems")
def chapter4_rk4() -> list:
    out = []
    for plant_ in (continuous.pendulum(), continuous.lorenz()):
        for k in (1, 10, 450):
            rng = np.random.default_rng(0)
            x = plant_.x0_low + (plant_.x0_high - plant_.x0_low) * rng.uniform(size=(k, plant_.n_x))
            u = rng.uniform(-1, 1, (k, plant_.n_u))
            q = ActionQueue(k, plant_.n_u)
            t0 = np.zeros(k, dtype=np.int64)

            def batched(periods=20):
                y, v = x.copy(), u.copy()
                for _ in range(periods):
                    plant_.period(
                        y,
                        v,
                        t0,
                        continuous.SUBSTEPS,
                        continuous.DELTA,
                        plant_.params,
                        q.time,
                        q.action,
                        q.head,
                        q.count,
                    )
                return periods * k

            rows = [(x[i].tolist(), u[i].tolist()) for i in range(min(k, 10))]
            params = tuple(plant_.params)

            def loop(periods=2):
                for xi, ui in rows:
                    for _ in range(periods):
                        xi = _loop_rk4_period(plant_.name, xi, ui, params)
                return periods * len(rows)

            out.append(
                record(f"systems/{plant_.name}-rk4/k{k}", rate(batched), "env-periods/s", rate(loop), "python loop")
            )
    return out


@bench("systems")
def robot_step() -> list:
    out = []
    for k in (1, 10, 450):
        rng = np.random.default_rng(0)
        x, u, w = rng.uniform(0, 5, (k, 3)), rng.uniform(-1, 1, (k, 2)), rng.normal(size=(k, 3))

        def batched(steps=50):
            y = x
            for _ in range(steps):
                y = robot.step(y, u, w)
            return steps * k

        rows = [(list(x[i]), list(u[i]), list(w[i])) for i in range(k)]

        def loop(steps=5):
            for (a, b, th), (v, om), (w0, w1, w2) in rows:
                for _ in range(steps):
                    a, b = a + robot.DT * v * math.cos(th) + 0.01 * w0, b + robot.DT * v * math.sin(th) + 0.01 * w1
                    th = (th + robot.DT * om + 0.01 * w2 + math.pi) % (2 * math.pi) - math.pi
            return steps * k

        out.append(record(f"systems/robot/k{k}", rate(batched), "env-steps/s", rate(loop), "python loop"))
    return out
