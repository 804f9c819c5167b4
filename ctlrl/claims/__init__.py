"""Each dissertation claim as a check over stored numbers, registered per chapter like figures.

A check reads a ``Results`` view (database or reference file) and returns a ``Measurement``: the
``Test``s it makes (per-seed values of the quantity compared with the claim's threshold, claims/rule.py),
context numbers beside them, and the parts of what the claim names that have no runs. The verdict and
the text of the claims table are rendered from that data, never written by the check.

Every test is read by one rule (claims/rule.py, fixed before the runs that judge it): a 95% interval
over seeds (Student-t for a mean, Welch for a difference of two groups, Wilson for a share of seeds)
entirely on the claimed side of the threshold holds, entirely on the other side does not hold, and
anything else, or fewer than two seeds on a side, is undecided with the seeds that would likely decide.

Statuses: ``holds``; ``does not hold``; ``undecided`` (the interval straddles the threshold, or one seed
on a side); ``partial`` (measured on part of what the claim names: a part without runs, failed runs left
uncounted, or fewer seeds of a variant it reads than the profile declares; never ``holds``); ``no data``;
``control fails`` (a claim that something fails holds only when its positive control, a claim showing
the same pipeline can succeed, holds: when the control does not hold; a control that is undecided,
partial, without data or broken leaves the claim undecided); ``error`` (the check itself broke: a bug,
never a scientific result). The ``out of budget`` status (a setting that overrode whatever the runs
measured) is gone (issue 43): a verdict is read from the data, and what the settings imply is said beside.

Registered seeds (claims/registered.yaml, claims/registry.py): a test the pilot seeds could not decide has its
seed count fixed before its new seeds run; it then reads exactly those seeds (the first n), and is
undecided, saying how many of the n are stored, until all are.

The family (``family``): 95% per test is not 95% for the table. Each decided claim gets a p-value (the
largest of its tests' where it holds: all must; Bonferroni over its tests where one fails), and the
Benjamini-Hochberg step-up at a false-discovery rate of 5% says which decided verdicts survive as a family.
"""

from . import chapter3, chapter4, chapter5, chapter6  # noqa: F401  (registers the claims)
from .render import CHAPTER_TITLES, Summary, as_json, chapter_table, compact, family_line, markdown, rich_table
from .rule import FAILS, HOLDS, UNDECIDED, Test, difference, exact, mean, share
from .verdicts import (
    CLAIMS,
    CONTROL_FAILS,
    ERROR,
    NO_DATA,
    PARTIAL,
    STATUSES,
    Claim,
    Measurement,
    MissingRuns,
    NothingInScope,
    Verdict,
    apply_registry,
    claim,
    claim_p_value,
    evaluate,
    family,
    in_scope,
    judge,
    per_seed,
    registry,
    selected,
    undeclared_seeds,
)

__all__ = [
    "CHAPTER_TITLES",
    "CLAIMS",
    "CONTROL_FAILS",
    "ERROR",
    "FAILS",
    "HOLDS",
    "NO_DATA",
    "PARTIAL",
    "STATUSES",
    "UNDECIDED",
    "Claim",
    "Measurement",
    "MissingRuns",
    "NothingInScope",
    "Summary",
    "Test",
    "Verdict",
    "apply_registry",
    "as_json",
    "chapter_table",
    "claim",
    "claim_p_value",
    "compact",
    "difference",
    "evaluate",
    "exact",
    "family",
    "family_line",
    "in_scope",
    "judge",
    "markdown",
    "mean",
    "per_seed",
    "registry",
    "rich_table",
    "selected",
    "share",
    "undeclared_seeds",
]
