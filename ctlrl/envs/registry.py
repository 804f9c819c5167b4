"""The systems experiments.yaml can name: register once, make with params (as Gymnasium's registry).

    register("ncs-pendulum", NCSEnv, "Chapter 4 pendulum (4.7) over a network", kwargs={"plant": "pendulum"},
             gym_id="ctlrl/NCSPendulum-v0")

A system is an environment class (its parameter schema, constructor and evaluation protocol are
declared on the class, envs/base.py) with fixed constructor ``kwargs``; ``make`` builds a batch from
a resolved ``system`` block. A new plant is one class and one ``register`` call.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field

import gymnasium

from ..schema import Schema, declare
from .base import BatchedEnv


@dataclass(frozen=True)
class System:
    name: str
    entry: type[BatchedEnv]
    description: str
    kwargs: dict = field(default_factory=dict)
    gym_id: str | None = None

    @property
    def params(self) -> Schema:
        return self.entry.params

    @property
    def grid_axes(self) -> tuple[str, ...]:
        return self.entry.grid_axes

    def make(self, seeds, params: dict) -> BatchedEnv:
        """K = len(seeds) environments of this system at resolved ``params``."""
        return self.entry.from_params(seeds, **self.kwargs, **params)


SYSTEMS: dict[str, System] = {}


def register(
    name: str, entry: type[BatchedEnv], description: str, kwargs: dict | None = None, gym_id: str | None = None
) -> System:
    if name in SYSTEMS:
        raise ValueError(f"system {name!r} is registered already")
    SYSTEMS[name] = system = System(name, entry, description, dict(kwargs or {}), gym_id)
    declare("system", name, entry.params)
    if gym_id and gym_id not in gymnasium.registry:  # by string, as Gymnasium's own: the class is imported at make
        gymnasium.register(id=gym_id, entry_point="ctlrl.envs.gym:GymEnv", kwargs={"system": name})
    return system


def lookup(name: str) -> System:
    if name not in SYSTEMS:
        close = difflib.get_close_matches(name, SYSTEMS, n=3)
        hint = f"; did you mean: {', '.join(close)}?" if close else ""
        raise KeyError(f"no system {name!r}{hint} (known: {', '.join(sorted(SYSTEMS))})")
    return SYSTEMS[name]


def make(system: dict | list[dict], seeds) -> BatchedEnv:
    """The environments of a resolved ``{name, params}`` block, one per seed; or of one block per seed
    (members of one system whose params differ in the entry's ``member_params`` only)."""
    if isinstance(system, dict):
        return lookup(system["name"]).make(seeds, system["params"])
    entry = lookup(system[0]["name"])
    return entry.entry.from_members(seeds, [{**entry.kwargs, **s["params"]} for s in system])
