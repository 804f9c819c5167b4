"""``ctlrl check``: rerun experiments into a temporary database and compare them, bit for bit, with the
reference's runs of the same machine type, choosing the arithmetic by the machine-type policy below.

The policy (``auto``): native arithmetic where the reference holds this machine type (twice as fast as
portable, exact either way); where it holds only a machine type stored by CPU name that this machine
matches, a short native probe of one experiment decides, and portable arithmetic where its bits differ
(another CPU of the same name: docs/reproducibility.md); portable where the reference holds neither.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from . import reference as ref
from .errors import UsageError
from .provenance import machine_key, machine_label, run_machine
from .store import Store

ARITHMETICS = ("auto", "native", "portable")


@dataclass
class CheckResult:
    arithmetic: str  # the arithmetic the comparison ran in
    compared: list[str]  # the reference's machine types compared against
    runs: int  # runs rerun and compared
    diffs: list[str]  # 'experiment/variant seed s: what differs', empty when every bit agrees


def named(doc: dict, names: list[str]) -> dict:
    """``doc`` with only the runs and failures of the experiments ``names``."""
    keep = lambda rows: [r for r in rows if r["experiment"] in names]  # noqa: E731
    return {**doc, "runs": keep(doc["runs"]), "failed": keep(doc["failed"])}


def declared(doc: dict, cat, profile: str, names: list[str] | None = None) -> dict:
    """``doc`` with only the runs and failures a rerun of ``names`` (default all) makes at ``profile``, the
    runs they load included: a reference keeps the runs of seeds a profile no longer lists (their run ids
    still stand, reference.merge), which the rerun cannot make and so must not compare."""
    stages = cat.select(names or [e.name for e in cat], profile)
    wanted = {(r.experiment, r.variant, r.seed) for specs in stages for r in specs}
    keep = lambda rows: [r for r in rows if (r["experiment"], r["variant"], r["seed"]) in wanted]  # noqa: E731
    return {**doc, "runs": keep(doc["runs"]), "failed": keep(doc["failed"])}


def rerun(store: Store, cat, names: list[str] | None, profile: str, execution: dict, jobs: int) -> dict:
    """The named experiments (default all) and what they load, run at ``profile`` with ``execution`` into
    ``store`` (runs finished there already are skipped): a reference document of the named ones' runs
    (failures included)."""
    from . import runner

    for specs in cat.select(names or [e.name for e in cat], profile, execution=execution):
        runner.execute(store, runner.plan(store, specs, jobs=jobs), jobs=jobs, show_progress=False)
    fresh = ref.build(store, cat, profile)  # failures are compared like results
    return named(fresh, names) if names else fresh


def arithmetic_for(stored: dict, arithmetic: str, source: str, profile: str) -> tuple[str, str | None]:
    """(the arithmetic to compare in, the name-only machine type this machine matches or None) by the
    policy; a UsageError naming what the reference holds when it holds no run to compare with."""
    name_only = None
    if arithmetic == "auto":
        here = run_machine({})
        if machine_key(here) not in stored["machines"]:
            name_only = ref.name_only_match(stored, here)
        arithmetic = "native" if machine_key(here) in stored["machines"] or name_only else "portable"
    mine = name_only or machine_key(run_machine({"arithmetic": arithmetic}))
    if mine not in stored["machines"]:
        held = ", ".join(f"{k} ({machine_label(m)})" for k, m in stored["machines"].items())
        raise UsageError(
            f"{source} holds no runs of this machine type with {arithmetic} arithmetic ({mine}); "
            f"it holds: {held or 'none'}. Compare with '--arithmetic portable', or add this "
            f"machine's runs: ctlrl run ... --profile {profile} --arithmetic {arithmetic} "
            f"then ctlrl export --reference --profile {profile}"
        )
    return arithmetic, name_only


def check(
    cat,
    stored: dict,
    source: str,
    profile: str,
    names: list[str] | None,
    jobs: int,
    arithmetic: str,
    say: Callable[[str], None],
) -> CheckResult:
    """Rerun ``names`` (default all) at ``profile`` and compare with the reference document ``stored`` (read
    from ``source``); ``say`` reports the policy's decisions as they are made."""
    arithmetic, name_only = arithmetic_for(stored, arithmetic, source, profile)
    stored = declared(stored, cat, profile, names)
    if names:
        for n in names:
            cat[n]  # an unknown experiment: exit 2, naming it
        stored = named(stored, names)
    execution = {"arithmetic": arithmetic}
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(Path(tmp) / "check.db")
        fresh = None
        if name_only:  # the bits stored under a CPU name may be another CPU's: a short native probe decides first
            probe = next(e.name for e in cat if not names or e.name in names)
            probed = ref.as_machine(rerun(store, cat, [probe], profile, execution, jobs), name_only)
            _, diffs = ref.compare(named(stored, [probe]), probed)
            if not diffs:  # the probe's runs are finished in the store: the full rerun skips them
                fresh = ref.as_machine(rerun(store, cat, names, profile, execution, jobs), name_only)
                compared, diffs = ref.compare(stored, fresh)
                if not diffs:
                    say(f"this machine gave every bit of {name_only}, a machine type stored by CPU name only")
            if diffs:  # the same name, another CPU generation: exactness needs the portable arithmetic
                say(
                    f"{len(diffs)} differences against {name_only}, a machine type stored by CPU name only "
                    "(another CPU of the same name gives other bits: docs/reproducibility.md); comparing in "
                    "portable arithmetic instead"
                )
                arithmetic, execution, fresh = "portable", {"arithmetic": "portable"}, None
                store.close()
                store = Store(Path(tmp) / "portable.db")
        if fresh is None:
            fresh = rerun(store, cat, names, profile, execution, jobs)
            compared, diffs = ref.compare(stored, fresh)
        store.close()
    return CheckResult(arithmetic, compared, len(fresh["runs"]), diffs)
