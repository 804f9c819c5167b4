"""What each algorithm does with a run: the registry the spec validates 'agent.algo' against.

A job class is data the spec loader reads (name, schemas, systems, dependencies) and imports no
learner at module level, so specs load without torch; ``run`` imports what it needs.

A job turns a task (one or more seeds of one variant, run together as a batch) into curves,
per-grid-point evaluations, checkpoints and a summary per seed, reported through a
``RunContext``; it never touches the database.
"""

from __future__ import annotations

from .base import Diverged, Job
from .chapter3 import LinearQJob, NAFOnlineJob, NAFPolicyMapJob, NAFScoreJob, PublishedNAFJob, SelectedNAFJob
from .lqr_grid import LQRGridJob
from .peer import PEER_JOBS
from .train import ALGORITHM_JOBS

_CHAPTER3 = (LQRGridJob, PublishedNAFJob, SelectedNAFJob, NAFScoreJob, NAFPolicyMapJob, LinearQJob, NAFOnlineJob)
ALGORITHMS: dict[str, type[Job]] = {**{job.name: job for job in _CHAPTER3}, **ALGORITHM_JOBS, **PEER_JOBS}

__all__ = ["ALGORITHMS", "Diverged", "Job"]
