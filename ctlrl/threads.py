"""How many threads a task's torch ops use: the cores other processes leave free, re-checked as it runs.

Measured here (2 cores; issue 18): a batched SAC update (K = 10, 2 x 256, batch 64) takes 15.5 ms
with 2 threads alone but 160.9 ms with 2 threads beside one busy core, because OpenMP's barrier
waits at every parallel region for the thread whose core is taken; with 1 thread it takes 27.5 ms
alone and 30.4 ms beside the busy core. So a task uses as many threads as there are cores that
other processes leave free (read from /proc/stat over the last interval, its own CPU time taken
out), at most its share of the cores (cores / concurrent tasks), at least one; it measures again
every ``RECHECK_S`` seconds between updates (``torch.set_num_threads`` may change at any time).
``--threads N`` fixes the count. The numbers a task computes do not depend on its thread count
(MKL strict mode, see ctlrl/__init__.py; tests/test_job_seeds.py runs every job with 1 and 2).
"""

from __future__ import annotations

import os
import time

RECHECK_S = 5.0
HEADROOM = 0.3  # a core counts as free when other processes use less than 0.7 of it


def _cpu_ticks() -> tuple[int, int]:
    """(busy, total) clock ticks of all cores since boot, from /proc/stat."""
    with open("/proc/stat") as f:
        fields = [int(v) for v in f.readline().split()[1:]]
    user, nice, system, idle, iowait, irq, softirq, steal = (fields + [0] * 8)[:8]
    busy = user + nice + system + irq + softirq + steal
    return busy, busy + idle + iowait


def _own_ticks() -> int:
    """This process's user + system clock ticks (all its threads), from /proc/self/stat."""
    with open("/proc/self/stat") as f:
        fields = f.read().rpartition(")")[2].split()
    return int(fields[11]) + int(fields[12])


def cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


class ThreadPolicy:
    """The thread count of one task: fixed, or the free cores (at most ``limit``), re-measured."""

    def __init__(self, limit: int, fixed: int | None = None, clock=time.monotonic):
        self.limit, self.fixed, self.clock = max(1, limit), fixed, clock
        self.used: list[int] = []  # every count the task ran with, in order
        self._last = None  # (time, busy, total, own) of the last measurement
        self._readable = os.path.exists("/proc/stat") and os.path.exists("/proc/self/stat")

    def _sample(self):
        busy, total = _cpu_ticks()
        return self.clock(), busy, total, _own_ticks()

    def free_cores(self, before, after) -> float:
        """Cores not used by other processes between two samples."""
        _, b0, t0, o0 = before
        _, b1, t1, o1 = after
        if t1 <= t0:
            return float(cores())
        others = max(0.0, (b1 - b0) - (o1 - o0)) / (t1 - t0) * cores()
        return cores() - others

    def choose(self, free: float) -> int:
        return max(1, min(self.limit, int(free + HEADROOM)))

    def start(self, settle_s: float = 0.2) -> int:
        """The count to start with: the free cores over ``settle_s`` seconds (or the fixed count)."""
        if self.fixed or not self._readable:
            return self._set(self.fixed or self.limit)
        before = self._sample()
        time.sleep(settle_s)
        self._last = self._sample()
        return self._set(self.choose(self.free_cores(before, self._last)))

    def adjust(self) -> int | None:
        """Re-measure if RECHECK_S has passed; returns the new count when it changed."""
        if self.fixed or self._last is None or self.clock() - self._last[0] < RECHECK_S:
            return None
        now = self._sample()
        n = self.choose(self.free_cores(self._last, now))
        self._last = now
        if n == self.used[-1]:
            return None
        return self._set(n)

    def _set(self, n: int) -> int:
        import torch

        torch.set_num_threads(n)
        self.used.append(n)
        return n
