"""experiments.yaml's environment-backed systems: their parameters and how to build them."""
from __future__ import annotations

import math

from ..schema import Field, FieldError
from .ncs import STATES, NCSEnv
from .stl_robot import CH5_FORMULA, MDPS, STLRobotEnv
from .xi_pendulum import XiPendulumEnv


def _d_ca(value):
    if value == "random" or (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
        return value
    raise FieldError(f"expected a non-negative integer or 'random' (Sec. 5.6), got {value!r}")


def _formula(value):
    """An STL formula over the robot's signals, parsed at load: a typo is exit 2 with its column."""
    from .. import stl
    from .stl_robot import SIGNALS

    if not isinstance(value, str):
        raise FieldError(f"expected an STL formula as a string, got {value!r}")
    try:
        stl.parse(value, signals=SIGNALS)
    except stl.STLSyntaxError as err:
        raise FieldError(f"not a valid STL formula: {err}") from None
    return value


NCS_PARAMS = {
    "state": Field("str", "extended", choices=STATES, doc="latest | extended (4.5) | output (4.6)"),
    "tau": Field("int", 10, doc="past actions in the extended state"),
    "s": Field("int", 0, doc="past outputs of the output-based state (4.6)"),
    "delays": Field("bool", True, doc="Appendix C random delays; false: the no-delay baseline"),
    "episode_steps": Field("int", 400, doc="t in [0, 25] at Delta = 2^-4"),
}
ROBOT_PARAMS = {
    "formula": Field("str", CH5_FORMULA, check=_formula, doc="the STL task Phi, over signals x, y, theta"),
    "mdp": Field("str", "tau-d", choices=MDPS),
    "preprocess": Field("bool", True, doc="flags instead of the window (Algorithm 3 / 6)"),
    "beta": Field("float", 100.0),
    "d_sc": Field("int", 3),
    "d_ca": Field("d_ca", 4, check=_d_ca),
    "d": Field("int", 10, doc="past actions in the tau-d-MDP state"),
    "x0_low": Field("list[angle]", [0.0, 0.0, -math.pi / 2], length=3),
    "x0_high": Field("list[angle]", [2.5, 2.5, math.pi / 2], length=3),
    "stl_reward": Field("str", "exp", choices=("exp", "normalised")),
    "episode_steps": Field("int", 0, doc="0: T = Te + tau - 1 of the formula"),
}
XI_PARAMS = {
    "episode_steps": Field("int", 1000),
    "xi2_ramp": Field("list[float]", [], doc="[start, end, until_k]: xi2 moves linearly (Figs 3.10/3.11)"),
    "x2_limit": Field("float", 0.0, doc="> 0: a training episode also ends when |x2| exceeds it"),
}


def episodes_end_together(system: dict) -> bool:
    """Whether a batch of this system's environments always ends its episodes at the same step: not when
    the xi-pendulum also ends an episode at |x2| > x2_limit (each seed then needs its own task)."""
    return not (system["name"] == "xi-pendulum" and system["params"]["x2_limit"] > 0)


def make_env(system: dict, seeds: list[int]):
    name, p = system["name"], system["params"]
    if name == "xi-pendulum":
        ramp = ("xi2", *p["xi2_ramp"]) if p["xi2_ramp"] else None
        return XiPendulumEnv(seeds, xi=(p["xi1"], p["xi2"]), x0=p["x0"], episode_steps=p["episode_steps"], xi_ramp=ramp,
                             x2_limit=p["x2_limit"], g=p["g"], dt=p["dt"])
    if name in ("ncs-pendulum", "ncs-lorenz"):
        return NCSEnv(seeds, plant=name[4:], state=p["state"], tau=p["tau"], s=p["s"], delays=p["delays"],
                      episode_steps=p["episode_steps"])
    if name == "stl-robot":
        return STLRobotEnv(seeds, formula=p["formula"], mdp=p["mdp"], preprocess=p["preprocess"], beta=p["beta"],
                           d_sc=p["d_sc"], d_ca=p["d_ca"], d=p["d"], x0_low=p["x0_low"], x0_high=p["x0_high"],
                           stl_reward=p["stl_reward"], episode_steps=p["episode_steps"] or None)
    raise KeyError(name)
