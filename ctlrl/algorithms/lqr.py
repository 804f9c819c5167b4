"""The classical baseline of Chapter 3, declared: an LQR on (3.14) linearised at the origin, scored over a
grid (run code: jobs/lqr_grid.py)."""

from __future__ import annotations

from ..schema import Field, FieldError
from .base import Algorithm


def _design(value):
    if value == "matched":
        return value
    if (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    ):
        return [float(v) for v in value]
    raise FieldError(f"expected 'matched' or a model [xi1, xi2] to design on, got {value!r}")


class LQRGridAlgorithm(Algorithm):
    """The LQR of (3.14) linearised at the origin, designed on ``design``, scored (3.15) over the grid."""

    name = "lqr"
    entry_point = "lqr_grid:LQRGridJob"
    version = 1
    deterministic = True
    systems = ("xi-pendulum",)
    params = {
        "design": Field(
            "design", [0.5, 27.5], check=_design, doc="'matched' or [xi1, xi2] of the model the gain is designed on"
        )
    }
    protocol = {
        "steps": Field("int", 1000, size=True, doc="K of the score (3.15): rewards k = 0..K"),
        "checkpoint_every": Field("int", 100, size=True, doc="steps between checkpoints and curve points"),
    }

    @classmethod
    def check_config(cls, config):
        """The score's length and the checkpoint interval are at least 1."""
        for key in ("steps", "checkpoint_every"):
            if config["protocol"][key] < 1:
                raise FieldError(f"must be at least 1, got {config['protocol'][key]}", f"protocol.{key}")
