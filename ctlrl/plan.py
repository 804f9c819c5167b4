"""``ctlrl plan``: the runs that decide the most registered claims per core-hour, within a budget.

What is missing at a profile is of two kinds: runs experiments.yaml declares that the results lack, and
seeds a registered test (claims/registered.yaml) needs beyond those stored, for the variants it reads.
Which variants a claim reads is recorded while its check runs (``reads``), not declared by hand.

Each missing (experiment, variant) becomes one task, its seeds batched as one process. Its cost in
core-hours is from a rate: the median wall time per step of the database's finished runs of that
experiment when there are any (a task's, scaled by seeds / 3), else steps x seeds over the agents
bench's seed-steps per second for its learner with that many seeds batched (results/bench: 2 x 256
networks at the bench's largest mini-batch, interpolated in log k between the measured seed counts; a
Stable-Baselines3 peer, one process per seed, at the SB3 rate the same bench rows measure beside it),
else unknown (ranked last). The bench times the update loop on its own machine; whole runs measured from
0.4 to 3 times its estimate (docs/experiments.md), so a bench estimate is an order of magnitude.

A task's worth is the claims it helps decide, each claim split over the tasks it needs; the plan takes
tasks by worth per core-hour until the budget is spent.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .claims import CLAIMS, FAILS, HOLDS, evaluate, registry
from .results import Recording
from .runner import seconds_per_step

BENCH_DIR = Path("results") / "bench"


@dataclass
class Task:
    experiment: str
    variant: str
    seeds: list[int]
    steps: int
    algo: str
    core_hours: float | None
    rate_from: str
    claims: list[str] = field(default_factory=list)
    worth: float = 0.0
    claim_hours: dict[str, float | None] = field(default_factory=dict)  # each claim's own seeds of the task

    @property
    def command(self) -> str:
        seeds = ",".join(map(str, self.seeds))
        return f"ctlrl run {self.experiment} --variant {self.variant} --seeds {seeds}"

    def as_dict(self) -> dict:
        return {**asdict(self), "command": self.command}


def reads(claim, results, profile: str) -> set[tuple[str, str]]:
    """The (experiment, variant) pairs whose numbers ``claim``'s check reads in ``results``."""
    seen: set = set()
    try:
        claim.check(Recording(results, seen), profile)
    except Exception:
        pass
    return seen


def bench_rates(directory: Path = BENCH_DIR) -> dict[str, dict[tuple[int, int], float]]:
    """{learner: {(seeds batched k, mini-batch b): seed-steps/s}} from the newest agents bench file
    (results/bench); its rows' SB3 baselines as the learners ``sb3-<algo>`` at k = 1 (SB3 is not batched)."""
    files = sorted(directory.glob("*-agents.jsonl"))
    out: dict[str, dict[tuple[int, int], float]] = {}
    if not files:
        return out
    for line in files[-1].read_text().splitlines():
        row = json.loads(line)
        parts = row["name"].split("/")  # agents/<learner>/k<K>/b<batch>
        if row.get("unit") != "seed-steps/s" or len(parts) < 4 or not parts[2].startswith("k"):
            continue
        k, b = int(parts[2][1:]), int(parts[3][1:])
        out.setdefault(parts[1], {})[(k, b)] = float(row["value"])
        if str(row.get("baseline_name", "")).startswith("SB3 ") and row.get("baseline"):
            out.setdefault(f"sb3-{parts[1]}", {})[(1, b)] = float(row["baseline"])
    return out


def _bench_rate(rates: dict[str, dict[tuple[int, int], float]], algo: str, k: int) -> float | None:
    """Seed-steps/s of ``algo`` with ``k`` seeds batched at the bench's largest mini-batch, interpolated in
    log k between the measured seed counts and held at the ends; None where the bench has no such learner
    (a stage-2 or scoring job)."""
    if algo not in rates:
        return None
    b = max(bb for _, bb in rates[algo])
    at = {kk: r for (kk, bb), r in rates[algo].items() if bb == b}
    ks = sorted(at)
    if algo.startswith("sb3-") or k <= ks[0]:  # a peer runs one process per seed: its rate does not grow with k
        return at[ks[0]]
    if k >= ks[-1]:
        return at[ks[-1]]
    lo = max(x for x in ks if x <= k)
    hi = min(x for x in ks if x >= k)
    if lo == hi:
        return at[lo]
    w = (math.log(k) - math.log(lo)) / (math.log(hi) - math.log(lo))
    return math.exp((1 - w) * math.log(at[lo]) + w * math.log(at[hi]))


def _needed(catalog, results, profile: str, registered: dict, verdicts) -> dict[tuple[str, str], dict]:
    """{(experiment, variant): {"seeds": set, "claims": {claim id: the seeds of it that claim needs}}} of what
    is missing: declared runs not stored, registered seeds beyond those stored, and the runs these load
    that are not stored either. A declared run helps a measured claim only if its check read that variant
    (a claim on one variant of an experiment is not charged another's runs); a claim without data, by the
    experiments it names."""
    need: dict[tuple[str, str], dict] = {}

    def add(e, v, seeds, claims):
        slot = need.setdefault((e, v), {"seeds": set(), "claims": {}})
        slot["seeds"] |= set(seeds)
        for c in claims:
            slot["claims"].setdefault(c, set()).update(seeds)

    open_claims = {v.claim.id: v for v in verdicts if v.status not in (HOLDS, FAILS)}
    stored: dict[tuple[str, str], set[int]] = {}
    for exp in catalog:
        for r in results.runs(exp.name, profile):
            stored.setdefault((r.experiment, r.variant), set()).add(r.seed)
        for row in getattr(results, "failures", lambda e, p: [])(exp.name, profile):  # a divergence is a result:
            stored.setdefault((row["experiment"], row["variant"]), set()).add(row["seed"])  # rerun, it diverges again
    read: dict[str, set[tuple[str, str]] | None] = {}

    def helped(c: str, e: str, v: str) -> bool:  # a measured claim by the variants its check read, else by name
        if c not in read:
            measured = open_claims[c].measurement is not None
            read[c] = reads(open_claims[c].claim, results, profile) if measured else None
        pairs = read[c]
        return (e, v) in pairs if pairs is not None else e in CLAIMS[c].reads(catalog)

    for exp in catalog:  # declared but not stored
        for v in exp.variant_names:
            lacking = [s for s in exp.resolve(v, profile)["seeds"] if s not in stored.get((exp.name, v), set())]
            if lacking:
                add(exp.name, v, lacking, [])
                for c in (c for c in open_claims if helped(c, exp.name, v)):
                    first = min((e.get("first_seed", 0) for e in registered.get(c, {}).values()), default=0)
                    if mine := [s for s in lacking if s >= first]:  # a confirmation never reads its pilot's seeds
                        add(exp.name, v, mine, [c])
    for cid, entries in registered.items():  # registered seeds beyond those stored
        for e, v, seeds in _registered_gap(open_claims.get(cid), entries, results, profile, stored):
            add(e, v, seeds, [cid])
    for (e, v), slot in list(need.items()):  # what the missing runs load that is not stored either
        found: set[tuple[str, str, int]] = set()
        for spec in catalog[e].runs(profile, sorted(slot["seeds"]), [v]):
            _missing_inputs(catalog, profile, spec, stored, found)
        for e2, v2, s2 in found:  # an input run serves the claims of the seeds that load it (all, here)
            add(e2, v2, [s2], list(slot["claims"]))
    return need


def _missing_inputs(catalog, profile: str, spec, stored: dict, found: set) -> None:
    """Add to ``found`` every input run of ``spec`` (and of its inputs) that ``stored`` lacks."""
    for e, v, s in spec.algorithm.requires(spec.config):
        if (e, v, s) in found or s in stored.get((e, v), set()):
            continue
        found.add((e, v, s))
        _missing_inputs(catalog, profile, catalog[e].runs(profile, [s], [v])[0], stored, found)


def _registered_gap(verdict, entries: dict, results, profile: str, stored: dict) -> list[tuple[str, str, list[int]]]:
    """The seeds a registered claim's tests need beyond those stored, for the variants its check reads (tests
    whose units are run seeds; Chapter 3's stage-1 seeds are variants, declared in experiments.yaml). A claim
    without data reads nothing yet: its registered count goes to the experiments it names that have a single
    variant (a peer's), and to no other, since which variant it would read is not known before a run."""
    if verdict is None:
        return []
    if verdict.measurement is None:
        wanted = registered_seeds(entries.values())
        exps = [results.catalog[e] for e in verdict.claim.reads(results.catalog) if e in results.catalog.experiments]
        read = {(x.name, x.variant_names[0]) for x in exps if len(x.variant_names) == 1}
    else:
        seeded = {t.name for t in verdict.measurement.tests if all(isinstance(s, int) for s in t.seeds)}
        wanted = registered_seeds(e for name, e in entries.items() if name in seeded)
        read = reads(verdict.claim, results, profile) if wanted else set()
    out = []
    for e, var in sorted(read):
        lacking = sorted(wanted - stored.get((e, var), set()))
        if lacking:
            out.append((e, var, lacking))
    return out


def registered_seeds(entries) -> set[int]:
    """The run seeds registry entries are read on: n of them from each entry's ``first_seed`` (default 0)."""
    out: set[int] = set()
    for e in entries:
        first = e.get("first_seed", 0)
        out |= set(range(first, first + e["n"]))
    return out


def plan(catalog, results, profile: str, budget: float = math.inf, store=None, rates: dict | None = None) -> list[Task]:
    """The tasks to run, best worth per core-hour first, until ``budget`` core-hours are spent (a task that
    does not fit is skipped for a cheaper one after it)."""
    verdicts = evaluate(results, profile)
    registered = registry.load().get(profile, {})
    rates = bench_rates() if rates is None else rates
    need = _needed(catalog, results, profile, registered, verdicts)
    share: dict[str, int] = {}
    for slot in need.values():
        for c in slot["claims"]:
            share[c] = share.get(c, 0) + 1
    tasks = []
    for (e, v), slot in sorted(need.items()):
        cfg = catalog[e].resolve(v, profile)
        seeds = sorted(slot["seeds"])
        steps = int(cfg["protocol"].get("steps") or 1)
        algo = cfg["agent"]["algo"]
        per_step = seconds_per_step(store, e, profile) if store is not None else None
        hours, source = _task_hours(rates, algo, steps, len(seeds), per_step)
        own = {c: _task_hours(rates, algo, steps, len(s), per_step)[0] for c, s in slot["claims"].items()}
        worth = sum(1 / share[c] for c in slot["claims"])
        tasks.append(Task(e, v, seeds, steps, algo, hours, source, sorted(slot["claims"]), worth, own))
    tasks.sort(key=lambda t: (t.core_hours is None, -(t.worth / t.core_hours) if t.core_hours else 0, t.experiment))
    chosen, spent = [], 0.0
    for t in tasks:
        if t.core_hours is not None and spent + t.core_hours <= budget and t.worth > 0:
            chosen.append(t)
            spent += t.core_hours
    return chosen


def _task_hours(rates, algo: str, steps: int, k: int, per_step: float | None) -> tuple[float | None, str]:
    """Core-hours of ``k`` seeds of ``steps`` steps batched as one task, and where the rate came from."""
    if per_step:  # a stored run's wall per step is its task's (3 seeds batched, mostly): scaled by seeds / 3
        return per_step * steps * max(1.0, k / 3) / 3600, "stored wall time"
    rate = _bench_rate(rates, algo, k)
    if not rate:
        return None, "no rate"
    return steps * k / rate / 3600, f"bench {algo} k={k}"


def budgets(tasks_all: list[Task]) -> dict[str, float]:
    """Per claim: the core-hours of its own seeds of every task it needs (a claim registered at 3 seeds is
    not charged the 8 seeds another claim asks of the same task), the budget that would run its
    registered seeds (inf where a task has no rate)."""
    out: dict[str, float] = {}
    for t in tasks_all:
        for c in t.claims:
            hours = t.claim_hours.get(c, t.core_hours)
            out[c] = out.get(c, 0.0) + (hours if hours is not None else math.inf)
    return out


def table(tasks: list[Task], budget: float, profile: str) -> str:
    """The schedule as a plain-text table, one task a line, then the total."""
    lines = [f"plan at {profile}, budget {budget:g} core-hours: {len(tasks)} tasks", ""]
    lines.append(f"{'core-h':>7}  {'claims':>6}  task (seeds batched)  [rate from]  claims it helps decide")
    for t in tasks:
        hours = f"{t.core_hours:7.2f}" if t.core_hours is not None else "      ?"
        lines.append(f"{hours}  {t.worth:6.2f}  {t.command}  [{t.rate_from}]  {', '.join(t.claims)}")
    total = sum(t.core_hours or 0 for t in tasks)
    lines += ["", f"total {total:.2f} core-hours; add --profile {profile} to each command, or run them with --run"]
    return "\n".join(lines)
