"""The run-code interface: a job runs the tasks of one declared algorithm (algorithms/base.py).

A task is one or more seeds of one variant, run together as a batch. Only the worker imports this package.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

from ..algorithms.base import Algorithm


class Diverged(RuntimeError):
    """A loss or a state became NaN or infinite: the run is stored as failed, not as a result."""


class Job(ABC):
    """The run code of ``algorithm``, whose declaration it reads (schemas, fixed settings, rules)."""

    def __init__(self, algorithm: type[Algorithm]):
        self.algorithm = algorithm

    @abstractmethod
    def run(self, task, ctx) -> dict[int, dict[str, float]]:
        """Run the task; return {member: {summary metric: value}}, a member being the index of a run in
        ``task.runs`` (several runs may share a seed when a task batches variants)."""
