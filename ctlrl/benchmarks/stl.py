"""STL: whole-trajectory robustness and the per-step reward + flags, against RTAMT when installed."""

from __future__ import annotations

import numpy as np

from .. import stl
from .base import bench, rate, record

CH5 = "G[0,900] (F[0,99] (3.75 <= x <= 5 & 3.75 <= y <= 5) & F[0,99] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))"
_R1 = "(x>=3.75) and (x<=5) and (y>=3.75) and (y<=5)"
_R2 = "(x>=3.75) and (x<=5) and (y>=1.25) and (y<=2.5)"
RTAMT_CH5 = f"always[0,900]((eventually[0,99]({_R1})) and (eventually[0,99]({_R2})))"
RTAMT_INNER = f"(eventually[0,99]({_R1})) and (eventually[0,99]({_R2}))"


def _rtamt_spec(text: str, online: bool):
    try:
        import rtamt
    except ImportError:
        return None
    spec = rtamt.StlDiscreteTimeSpecification()
    spec.declare_var("x", "float")
    spec.declare_var("y", "float")
    spec.spec = text
    spec.parse()
    if online:
        spec.pastify()
    return spec


@bench("stl")
def trajectory_robustness() -> list:
    phi = stl.parse(CH5)
    traj = np.random.default_rng(0).uniform(0, 5, (1000, 3))
    ours = phi.robustness(traj)
    spec = _rtamt_spec(RTAMT_CH5, online=False)
    peer = None
    if spec is not None:
        data = {"time": list(range(1000)), "x": traj[:, 0].tolist(), "y": traj[:, 1].tolist()}
        theirs = spec.evaluate(data)[0][1]
        if abs(theirs - ours) > 1e-9:
            raise AssertionError(f"RTAMT and ctlrl disagree on the Chapter 5 robustness: {theirs} vs {ours}")
        peer = rate(lambda: (spec.evaluate(data), 1)[1])
    return [
        record(
            "stl/robustness/ch5/T1000",
            rate(lambda: (phi.robustness(traj), 1)[1]),
            "trajectories/s",
            peer,
            "RTAMT offline",
        )
    ]


@bench("stl")
def step_reward_and_flags() -> list:
    phi = stl.parse(CH5)
    out = []
    for b in (1, 10):
        rng = np.random.default_rng(1)
        states = rng.uniform(0, 5, (256, b, 3))
        mon = stl.STLMonitor(phi, batch=b)
        mon.reset(states[0])
        counter = {"k": 0}

        def ours(n=256):
            for k in range(n):
                mon.step(states[k])
            return n * b

        peer = None
        spec = _rtamt_spec(RTAMT_INNER, online=True) if b == 1 else None
        if spec is not None:

            def theirs(n=64):
                for _ in range(n):
                    k = counter["k"] = counter["k"] + 1
                    spec.update(k, [("x", float(states[k % 256, 0, 0])), ("y", float(states[k % 256, 0, 1]))])
                return n

            peer = rate(theirs)
        out.append(
            record(
                f"stl/step-reward-flags/ch5/b{b}",
                rate(ours),
                "env-steps/s",
                peer,
                "RTAMT online (reward only)" if peer else "",
            )
        )
    return out
