"""The systems experiments.yaml can name, with their parameter schemas (system.name / system.params)."""
from __future__ import annotations

from dataclasses import dataclass

from .envs import factory
from .systems import xi_pendulum


@dataclass(frozen=True)
class SystemInfo:
    name: str
    description: str
    params: dict
    grid_axes: tuple[str, ...] = ()


def _catalog() -> dict[str, SystemInfo]:

    return {
        "xi-pendulum": SystemInfo("xi-pendulum", "Chapter 3 pendulum (3.14), parameters xi",
                                  {**xi_pendulum.PARAMS, **factory.XI_PARAMS}, xi_pendulum.GRID_AXES),
        "ncs-pendulum": SystemInfo("ncs-pendulum", "Chapter 4 pendulum (4.7) over a network", factory.NCS_PARAMS),
        "ncs-lorenz": SystemInfo("ncs-lorenz", "Chapter 4 Lorenz (4.8) over a network", factory.NCS_PARAMS),
        "stl-robot": SystemInfo("stl-robot", "Chapters 5-6 robot (5.24)/(6.21) under an STL task", factory.ROBOT_PARAMS),
    }


SYSTEMS: dict[str, SystemInfo] = _catalog()
