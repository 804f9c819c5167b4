"""What an algorithm declares: its name, parameter and protocol schemas, systems and dependencies.

A declaration is data the spec loader reads; it imports no learner and no run code, so experiments load
without torch and the spec never imports ``ctlrl.jobs``. Its run code is named by ``entry_point``
("module:Class" under ``ctlrl.jobs``, as Gymnasium names an environment by string) and imported by the
worker alone (``job``).
"""

from __future__ import annotations

import importlib

from ..schema import Schema, declare


class Algorithm:
    """Base class of an algorithm's declaration. Subclasses set the class attributes."""

    name: str = ""
    entry_point: str = ""  # "module:Class" of its run code under ctlrl.jobs (a jobs.base.Job)
    version: int = 3  # bump when a change moves the numbers: it is part of the config hash
    deterministic: bool = False  # no randomness at all: takes exactly one seed (the spec refuses more)
    systems: tuple[str, ...] | None = ()  # the systems it runs on; None: every registered one (envs/registry.py)
    params: Schema = {}
    protocol: Schema = {}
    # an input run that diverged (stored failed with "Diverged: ...") is handed to the job as
    # {"run": id, "diverged": message} instead of refusing the task: an algorithm that ranks its inputs can
    # count a diverged one as the outcome it is (SelectedNAFAlgorithm: a candidate that cannot be selected)
    takes_diverged_inputs: bool = False

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.name:  # a runnable algorithm: its params schema is what the run id strips added defaults by
            declare("agent", cls.name, cls.params)

    @classmethod
    def job(cls):
        """An instance of the run code (imports it, and with it torch where the job needs it)."""
        module, _, name = cls.entry_point.partition(":")
        return getattr(importlib.import_module(f"ctlrl.jobs.{module}"), name)(cls)

    @classmethod
    def requires(cls, config: dict) -> list[tuple[str, str, int]]:
        """Finished runs (experiment, variant, seed) whose final checkpoint this run loads."""
        return []

    @classmethod
    def batches_seeds(cls, config: dict) -> bool:
        """Whether the seeds of one variant may run as one batch. An algorithm that says yes guarantees that
        seed s of a batch computes exactly what seed s computes alone (tests/test_job_seeds.py)."""
        return True

    @classmethod
    def batch_key(cls, config: dict) -> str:
        """Runs of one experiment with equal keys may run as one task (their seeds batched as members):
        by default the runs of one variant. An algorithm that batches variants (TrainAlgorithm) guarantees
        that each member computes exactly what it computes alone."""
        return config["variant"]

    @classmethod
    def check_config(cls, config: dict) -> None:
        """Cross-field checks on a resolved config; raise schema.FieldError(message, path)."""
