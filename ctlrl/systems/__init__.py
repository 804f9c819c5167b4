"""Plants as pure batched functions, and the registry the spec validates system names against."""
from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType

from . import xi_pendulum


@dataclass(frozen=True)
class SystemInfo:
    name: str
    module: ModuleType
    description: str

    @property
    def params(self):
        return self.module.PARAMS

    @property
    def grid_axes(self) -> tuple[str, ...]:
        return getattr(self.module, "GRID_AXES", ())


SYSTEMS: dict[str, SystemInfo] = {
    "xi-pendulum": SystemInfo("xi-pendulum", xi_pendulum, "Chapter 3 pendulum (3.14), parameters xi"),
}
