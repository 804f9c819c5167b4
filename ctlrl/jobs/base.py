"""The job interface: what each algorithm declares (name, schemas, systems, dependencies) and runs.

A job class is data the spec loader reads and imports no learner at module level, so specs load without
torch; ``run`` imports what it needs. A task is one or more seeds of one variant, run together as a batch.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

from ..schema import Schema, declare


class Diverged(RuntimeError):
    """A loss or a state became NaN or infinite: the run is stored as failed, not as a result."""


class Job(ABC):
    """Base class of a runnable algorithm. Subclasses set the class attributes and ``run``."""

    name: str = ""
    version: int = 3  # bump when a change moves the numbers: it is part of the config hash
    deterministic: bool = False  # no randomness at all: takes exactly one seed (the spec refuses more)
    systems: tuple[str, ...] | None = ()  # the systems it runs on; None: every registered one (envs/registry.py)
    params: Schema = {}
    protocol: Schema = {}
    # an input run that diverged (stored failed with "Diverged: ...") is handed to ``run`` as
    # {"run": id, "diverged": message} instead of refusing the task: a job that ranks its inputs can
    # count a diverged one as the outcome it is (SelectedNAFJob: a candidate that cannot be selected)
    takes_diverged_inputs: bool = False

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.name:  # a runnable algorithm: its params schema is what the run id strips added defaults by
            declare("agent", cls.name, cls.params)

    @classmethod
    def requires(cls, config: dict) -> list[tuple[str, str, int]]:
        """Finished runs (experiment, variant, seed) whose final checkpoint this run loads."""
        return []

    @classmethod
    def batches_seeds(cls, config: dict) -> bool:
        """Whether the seeds of one variant may run as one batch. A job that says yes guarantees that
        seed s of a batch computes exactly what seed s computes alone (tests/test_job_seeds.py)."""
        return True

    @classmethod
    def batch_key(cls, config: dict) -> str:
        """Runs of one experiment with equal keys may run as one task (their seeds batched as members):
        by default the runs of one variant. A job that batches variants (TrainJob) guarantees that each
        member computes exactly what it computes alone."""
        return config["variant"]

    @classmethod  # noqa: B027  (a hook with no default checks, not an abstract method)
    def check_config(cls, config: dict) -> None:
        """Cross-field checks on a resolved config; raise schema.FieldError(message, path)."""

    @abstractmethod
    def run(self, task, ctx) -> dict[int, dict[str, float]]:
        """Run the task; return {member: {summary metric: value}}, a member being the index of a run in
        ``task.runs`` (several runs may share a seed when a task batches variants)."""
