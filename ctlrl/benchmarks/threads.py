"""The thread policy under a shared core: a training task alone and beside a busy process, in one run.

Target (issue 18): beside one busy core a task keeps at least 0.5 of its alone speed. The
policy's record sets the thread count as tasks do (threads.py); the fixed 2-thread record shows
what the policy avoids (OpenMP's barrier waiting for the taken core).
"""

from __future__ import annotations

import subprocess
import sys
import time

from ..threads import ThreadPolicy, cores
from .agents import ctlrl_rate
from .base import bench, record

ALGO, K, BATCH = "td3", 10, 64


def _rate(fixed: int | None) -> tuple[float, int]:
    """Seed-steps/s with the threads the policy picks (or ``fixed``), and that count."""
    n = ThreadPolicy(cores(), fixed).start()
    return ctlrl_rate(ALGO, K, BATCH), n


@bench("threads")
def shared_core() -> list:
    alone, n_alone = _rate(None)
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.5)
        policy, n_busy = _rate(None)
        two = _rate(2)[0] if cores() >= 2 else None
    finally:
        busy.kill()
        busy.wait()
    name = f"threads/{ALGO}-k{K}-b{BATCH}"
    alone_name = f"the same task alone ({n_alone} thread{'s' if n_alone > 1 else ''})"
    out = [
        record(
            f"{name}/beside-busy-core ({n_busy} thread{'s' if n_busy > 1 else ''})",
            policy,
            "seed-steps/s",
            alone,
            alone_name,
        )
    ]
    if two is not None:
        out.append(record(f"{name}/beside-busy-core (2 threads fixed)", two, "seed-steps/s", alone, alone_name))
    return out
