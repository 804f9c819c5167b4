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
from . import runner
from .errors import UsageError
from .provenance import machine_key, machine_label, run_machine
from .store import Store

ARITHMETICS = ("auto", "native", "portable")


@dataclass
class CheckResult:
    """What a check found: the arithmetic, the machine types compared, the runs and their differences."""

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


def code_path(spec) -> tuple:
    """What selects the code a run goes through: its algorithm, system, MDP form (tau, tau-d, tau-c),
    state construction (latest, extended, output) and whether it trains the Lagrangian form."""
    system = spec.config["system"]
    lagrangian = spec.config["agent"]["params"].get("l_stl") is not None
    return (spec.algo, system["name"], system["params"].get("mdp"), system["params"].get("state"), lagrangian)


def covering(cat, profile: str) -> list[tuple[str, str, int]]:
    """One run (experiment, variant, seed) per code path of the profile's runs (``code_path``): the one
    whose run and inputs take the fewest environment steps (then the first by name), so a rerun of these
    and what they load goes through every algorithm on every system and MDP form it runs on. The sample
    CI checks (.ci/run); ``ctlrl check`` without ``--covering`` reruns everything."""
    best: dict[tuple, tuple] = {}
    for exp in cat:
        for spec in exp.runs(profile):
            runs = [r for stage in cat.select([exp.name], profile, [spec.seed], [spec.variant]) for r in stage]
            steps = sum(max(int(r.config["protocol"].get("steps", 1)), 1) for r in runs)
            candidate = (steps, spec.experiment, spec.variant, spec.seed)
            path = code_path(spec)
            if path not in best or candidate < best[path]:
                best[path] = candidate
    return sorted({(e, v, s) for _, e, v, s in best.values()})


def rerun(
    store: Store,
    cat,
    names: list[str] | None,
    profile: str,
    execution: dict,
    jobs: int,
    runs: list[tuple[str, str, int]] | None = None,
) -> dict:
    """The named experiments (default all; or only ``runs``, (experiment, variant, seed) each) and what they
    load, run at ``profile`` with ``execution`` into ``store`` (runs finished there already are skipped): a
    reference document of the named ones' runs (failures included)."""
    if runs is None:
        stages = cat.select(names or [e.name for e in cat], profile, execution=execution)
    else:
        stages = selected_stages(cat, runs, profile, execution)
    for specs in stages:
        runner.execute(store, runner.plan(store, specs, jobs=jobs), jobs=jobs, show_progress=False)
    fresh = ref.build(store, cat, profile)  # failures are compared like results
    if runs is not None:
        return only(fresh, runs)
    return named(fresh, names) if names else fresh


def selected_stages(cat, runs: list[tuple[str, str, int]], profile: str, execution: dict) -> list[list]:
    """The runs (experiment, variant, seed) and what they load, in the catalog's stages, so that one stage
    runs as one plan (its tasks side by side on ``-j`` workers)."""
    wanted = {
        r.id: r for e, v, s in runs for stage in cat.select([e], profile, [s], [v], execution=execution) for r in stage
    }
    levels = cat.stages(list(dict.fromkeys(r.experiment for r in wanted.values())))
    level = {exp.name: i for i, stage in enumerate(levels) for exp in stage}
    out: list[list] = [[] for _ in levels]
    for r in wanted.values():
        out[level[r.experiment]].append(r)
    return [stage for stage in out if stage]


def only(doc: dict, runs: list[tuple[str, str, int]]) -> dict:
    """``doc`` with only the runs and failures ``runs`` names, (experiment, variant, seed) each."""
    wanted = set(runs)
    keep = lambda rows: [r for r in rows if (r["experiment"], r["variant"], r["seed"]) in wanted]  # noqa: E731
    return {**doc, "runs": keep(doc["runs"]), "failed": keep(doc["failed"])}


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
    sample: bool = False,
) -> CheckResult:
    """Rerun ``names`` (default all; ``sample``: the ``covering`` runs, of ``names`` where given) at
    ``profile`` and compare with the reference document ``stored`` (read from ``source``); ``say`` reports
    the policy's decisions as they are made."""
    arithmetic, name_only = arithmetic_for(stored, arithmetic, source, profile)
    stored = declared(stored, cat, profile, names)
    if names:
        for n in names:
            cat[n]  # an unknown experiment: exit 2, naming it
        stored = named(stored, names)
    runs = [r for r in covering(cat, profile) if not names or r[0] in names] if sample else None
    if runs is not None:
        stored = only(stored, runs)
    execution = {"arithmetic": arithmetic}
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(Path(tmp) / "check.db")
        fresh = None
        if name_only:  # the bits stored under a CPU name may be another CPU's: a short native probe decides first
            probe = runs[0][0] if runs else next(e.name for e in cat if not names or e.name in names)
            probe_runs = runs[:1] if runs else None
            probed = ref.as_machine(rerun(store, cat, [probe], profile, execution, jobs, probe_runs), name_only)
            _, diffs = ref.compare(only(stored, probe_runs) if probe_runs else named(stored, [probe]), probed)
            if not diffs:  # the probe's runs are finished in the store: the full rerun skips them
                fresh = ref.as_machine(rerun(store, cat, names, profile, execution, jobs, runs), name_only)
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
            fresh = rerun(store, cat, names, profile, execution, jobs, runs)
            compared, diffs = ref.compare(stored, fresh)
        store.close()
    return CheckResult(arithmetic, compared, len(fresh["runs"]), diffs)
