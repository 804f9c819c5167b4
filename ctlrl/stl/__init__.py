"""Signal Temporal Logic (Sec. 5.1): parse text, evaluate robustness and satisfaction, and the RL
pieces of Secs. 5.3-5.4 and 6.4.4 (tau, STL rewards, flags, a batched incremental monitor).

    >>> from ctlrl import stl
    >>> phi = stl.parse("G[0,900] (F[0,99] (3.75 <= x <= 5 & 3.75 <= y <= 5) "
    ...                 "& F[0,99] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))")
    >>> phi.horizon, stl.task(phi).tau
    (999, 100)
"""

from .formula import And, F, Formula, G, Not, Or, Predicate, STLError, Temporal, axis_box
from .parser import STLSyntaxError, parse
from .rl import (
    STLMonitor,
    SubFormula,
    Task,
    flag_values,
    indicator,
    lse_max,
    lse_min,
    normalised_stl_reward,
    stl_reward,
    task,
    task_robustness,
    transform_flags,
    update_flags,
)

__all__ = [
    "And",
    "F",
    "Formula",
    "G",
    "Not",
    "Or",
    "Predicate",
    "STLError",
    "STLMonitor",
    "STLSyntaxError",
    "SubFormula",
    "Task",
    "Temporal",
    "axis_box",
    "flag_values",
    "indicator",
    "lse_max",
    "lse_min",
    "normalised_stl_reward",
    "parse",
    "stl_reward",
    "task",
    "task_robustness",
    "transform_flags",
    "update_flags",
]
