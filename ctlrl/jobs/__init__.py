"""What each algorithm does with a run: the run code behind the declarations of ``ctlrl.algorithms``.

A job turns a task (one or more seeds of one variant, run together as a batch) into curves,
per-grid-point evaluations, checkpoints and a summary per seed, reported through a
``RunContext``; it never touches the database. It is reached through its declaration's
``entry_point`` (``Algorithm.job``) and imported by the worker only, with torch.
"""

from __future__ import annotations

from .base import Diverged, Job

__all__ = ["Diverged", "Job"]
