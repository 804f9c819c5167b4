"""The algorithms' declarations: the registry the spec validates 'agent.algo' against.

Torch-free: a declaration names its run code by string (``entry_point``, under ``ctlrl.jobs``), which
only the worker imports (algorithms/base.py).
"""

from __future__ import annotations

from .base import Algorithm
from .chapter3 import (
    LinearQAlgorithm,
    NAFOnlineAlgorithm,
    NAFPolicyMapAlgorithm,
    NAFScoreAlgorithm,
    PublishedNAFAlgorithm,
    SelectedNAFAlgorithm,
)
from .lqr import LQRGridAlgorithm
from .peer import PEERS
from .train import LEARNERS

_CHAPTER3 = (
    LQRGridAlgorithm,
    PublishedNAFAlgorithm,
    SelectedNAFAlgorithm,
    NAFScoreAlgorithm,
    NAFPolicyMapAlgorithm,
    LinearQAlgorithm,
    NAFOnlineAlgorithm,
)
ALGORITHMS: dict[str, type[Algorithm]] = {**{a.name: a for a in _CHAPTER3}, **LEARNERS, **PEERS}

__all__ = ["ALGORITHMS", "Algorithm"]
