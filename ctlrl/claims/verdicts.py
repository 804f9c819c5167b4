"""Judging: a claim's check, its measurement, the registry's seeds, controls and the family (see claims/__init__.py)."""

from __future__ import annotations

import re
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from ..errors import CtlrlError, UsageError
from ..results import MissingRuns, Recording, Results
from . import registry
from .rule import FAILS, HOLDS, UNDECIDED, Test, combine, fmt

PARTIAL, NO_DATA, CONTROL_FAILS, ERROR = "partial", "no data", "control fails", "error"
STATUSES = (HOLDS, FAILS, UNDECIDED, PARTIAL, NO_DATA, CONTROL_FAILS, ERROR)
FDR = 0.05  # the family's false-discovery rate (Benjamini-Hochberg)


@dataclass(frozen=True)
class Measurement:
    """What a check measured: its ``tests`` (read by claims/rule.py), the ``comparison`` they make in
    words, ``values`` shown beside them (trade-offs, context: never judged), and ``missing``, the parts
    of the claim without runs (then the verdict is ``partial``)."""

    tests: tuple[Test, ...]
    comparison: str
    values: dict[str, float] = field(default_factory=dict)
    missing: tuple[str, ...] = ()

    @property
    def status(self) -> str:
        return combine([t.status for t in self.tests])

    @property
    def holds(self) -> bool:
        return self.status == HOLDS

    @property
    def seeds(self) -> dict[str, int]:
        return {t.name: len(t.values) + len(t.baseline) for t in self.tests}

    def as_dict(self) -> dict:
        return {
            "status": self.status,
            "p_value": claim_p_value(self.tests, self.status),
            "comparison": self.comparison,
            "tests": [t.as_dict() for t in self.tests],
            "values": dict(self.values),
            "missing": list(self.missing),
        }


def claim_p_value(tests: tuple[Test, ...], status: str) -> float | None:
    """A claim's p-value: Bonferroni over its tests on the smallest failing one where it does not hold;
    else the largest of its tests' (every test must hold: an intersection-union test needs no correction;
    a test with too few seeds counts as 1), so an undecided claim has p >= 0.05. None without tests."""
    if status == FAILS:
        return min(1.0, len(tests) * min(t.p_value for t in tests if t.status == FAILS))
    if not tests:
        return None
    return max(1.0 if t.p_value is None else t.p_value for t in tests)  # undecided: >= 0.05


def _registered(test: Test, n: int, first: int = 0) -> Test:
    """``test`` on exactly its first ``n`` seeds per side from seed ``first`` on (a confirmation declared after
    its pilot seeds were seen reads only the seeds after them: the entry's ``first_seed``); undecidable,
    saying so, while fewer are stored (its values then stay those stored, the pilot's included)."""
    after = lambda seeds: [i for i, s in enumerate(seeds) if not first or s >= first][:n]  # noqa: E731  (units: any)
    side = after(test.seeds)
    base = after(test.baseline_seeds) if test.kind == "difference" else side
    if len(side) < n or len(base) < n:
        which = f" (seeds {first}-{first + n - 1})" if first else ""
        return replace(test, undecidable=f"{min(len(side), len(base))} of the {n} registered seeds stored{which}")
    cut = replace(test, values=tuple(test.values[i] for i in side), seeds=tuple(test.seeds[i] for i in side))
    if test.kind == "difference":
        kept = tuple(test.baseline[i] for i in base), tuple(test.baseline_seeds[i] for i in base)
        cut = replace(cut, baseline=kept[0], baseline_seeds=kept[1])
    return cut


def apply_registry(m: Measurement, entries: dict) -> Measurement:
    """The measurement with each registered test read on exactly its registered seeds."""
    if not entries:
        return m
    tests = tuple(
        _registered(t, entries[t.name]["n"], entries[t.name].get("first_seed", 0)) if t.name in entries else t
        for t in m.tests
    )
    return replace(m, tests=tests)


def undeclared_seeds(
    results: Results, experiments: tuple[str, ...], profile: str, read: set[tuple[str, str]] | None = None
) -> list[str]:
    """'exp/variant: 1 of its 3 declared seeds' for each variant with stored runs (of those ``read``, when
    given: the variants a check read, results.Recording) that lacks some seeds its profile declares (a claim
    read on them is partial: the unpaired or missing seeds would otherwise drop silently)."""
    out = []
    for name in experiments:
        exp = results.catalog.experiments.get(name)
        if exp is None:
            continue
        stored: dict[str, set[int]] = {}
        for r in results.runs(name, profile):
            stored.setdefault(r.variant, set()).add(r.seed)
        for variant, seeds in sorted(stored.items()):
            if variant not in exp.variant_names or (read is not None and (name, variant) not in read):
                continue
            declared = exp.resolve(variant, profile)["seeds"]
            lacking = [s for s in declared if s not in seeds]
            if lacking:
                out.append(f"{name}/{variant}: {len(declared) - len(lacking)} of its {len(declared)} declared seeds")
    return out


def per_seed(runs, values) -> dict[int, float]:
    """{seed: value} for runs and their aligned values (a check's per-seed numbers for a Test)."""
    return {r.seed: float(v) for r, v in zip(runs, values, strict=True)}


@dataclass(frozen=True)
class Claim:
    id: str
    figure: str
    text: str
    source: str  # a dissertation section, or 'beyond the dissertation'
    experiments: tuple[str, ...]  # what it reads (its scope); empty: what its figure draws (experiments.yaml)
    check: Callable[[Results, str], Measurement]
    control: str | None = None  # a claim that something fails: the claim showing the pipeline can succeed
    chapter: int = 0  # from its module, claims/chapterN.py

    def reads(self, catalog) -> tuple[str, ...]:
        """The experiments this claim reads: those named at registration, else those its figure draws."""
        return self.experiments or tuple(exp.name for exp in catalog.feeding(self.figure))


@dataclass
class Verdict:
    claim: Claim
    status: str
    measurement: Measurement | None = None
    message: str = ""  # no data: how to make the runs; error: the exception; control: its status
    experiments: tuple[str, ...] = ()  # what it read (Claim.reads)
    registered: dict = field(default_factory=dict)  # {test name: {n, ...}} of claims/registered.yaml

    @property
    def measured(self) -> str:
        """The table's 'measured' cell, rendered from the measurement."""
        if self.measurement is None:
            return self.message
        m = self.measurement
        n = lambda t: self.registered.get(t.name, {}).get("n")  # noqa: E731
        out = "; ".join(t.describe(n(t)) for t in m.tests) + f" (test: {m.comparison}; 95% intervals over seeds)"
        if m.values:
            out += "; beside it: " + ", ".join(f"{k} {fmt(v)}" for k, v in m.values.items())
        if m.missing:
            out += f"; no runs of {', '.join(m.missing)}"
        if self.message:
            out += f"; {self.message}"
        return out

    def as_dict(self) -> dict:
        return {
            "id": self.claim.id,
            "figure": self.claim.figure,
            "chapter": self.claim.chapter,
            "text": self.claim.text,
            "source": self.claim.source,
            "experiments": list(self.experiments),
            "control": self.claim.control,
            "status": self.status,
            "message": self.message,
            "registered": {k: e["n"] for k, e in self.registered.items()},
            "measurement": self.measurement.as_dict() if self.measurement else None,
        }


CLAIMS: dict[str, Claim] = {}


def claim(
    id: str,
    figure: str,
    text: str,
    source: str,
    experiments: tuple[str, ...] = (),
    control: str | None = None,
    chapter: int | None = None,
):
    """Register a claim; its chapter is its module's (claims/chapterN.py) unless given."""

    def register(fn):
        if id in CLAIMS:
            raise ValueError(f"claim {id!r} registered twice")
        found = re.search(r"chapter(\d+)$", fn.__module__)
        ch = chapter if chapter is not None else int(found.group(1)) if found else 0
        CLAIMS[id] = Claim(id, figure, text, source, tuple(experiments), fn, control, ch)
        return fn

    return register


def in_scope(
    results: Results,
    profile: str,
    chapter: int | None = None,
    figure: str | None = None,
    experiments: list[str] | None = None,
) -> list[Claim]:
    """The claims a verification covers: those of the chapter, the figure or the named experiments;
    with none of these, those reading any experiment that has a run in ``results``."""
    if chapter is None and figure is None and not experiments:
        present = results.experiments(profile)
        return [c for c in CLAIMS.values() if present & set(c.reads(results.catalog))]
    return [
        c
        for c in CLAIMS.values()
        if (chapter is None or c.chapter == chapter)
        and (figure is None or c.figure == figure)
        and (not experiments or set(experiments) & set(c.reads(results.catalog)))
    ]


class NothingInScope(CtlrlError):
    """No claim matches what a verification names (exit 3: nothing was measured, not bad input)."""


def selected(
    results: Results,
    profile: str,
    chapter: int | None = None,
    figure: str | None = None,
    experiments: list[str] | None = None,
    statuses: list[str] | None = None,
) -> list[Verdict]:
    """The verdicts of ``in_scope``'s claims, only those with one of ``statuses`` when given. A chapter, a
    figure or a status no claim has is a UsageError naming the option; an empty scope NothingInScope."""
    chapters = sorted({c.chapter for c in CLAIMS.values()})
    if chapter is not None and chapter not in chapters:
        raise UsageError(f"--chapter {chapter}: no claims of that chapter; chapters with claims: {chapters}")
    if figure is not None and figure not in {c.figure for c in CLAIMS.values()}:
        raise UsageError(f"--fig {figure}: no claim reads that figure (ctlrl list shows each experiment's figures)")
    for s in statuses or []:
        if s not in STATUSES:
            raise UsageError(f"--status {s!r}: expected one of {', '.join(STATUSES)}")
    scope = in_scope(results, profile, chapter, figure, experiments)
    if not scope:
        named = experiments or chapter is not None or figure is not None
        why = (
            "no claim matches the scope given"
            if named
            else f"nothing has run at profile {profile!r} in {results.source}"
        )
        raise NothingInScope(f"no claim in scope: {why}; nothing was verified")
    verdicts = evaluate(results, profile, scope)
    return [v for v in verdicts if v.status in statuses] if statuses else verdicts


def judge(claim_: Claim, results: Results, profile: str, registered: dict | None = None) -> Verdict:
    """The verdict of one claim; ``registered``: the registry's entries of this profile (default: the file's)."""
    reads = claim_.reads(results.catalog)
    entries = (registry.load().get(profile, {}) if registered is None else registered).get(claim_.id, {})
    read: set[tuple[str, str]] = set()
    try:
        m = apply_registry(claim_.check(Recording(results, read), profile), entries)
    except MissingRuns as err:
        return Verdict(
            claim_, NO_DATA, message="run: " + "; ".join(f"ctlrl run {e}" for e in err.experiments), experiments=reads
        )
    except Exception as err:  # a broken check is reported as broken, never as a result
        where = traceback.extract_tb(err.__traceback__)[-1]
        return Verdict(
            claim_,
            ERROR,
            message=f"{type(err).__name__}: {err} ({where.filename.split('/')[-1]}:{where.lineno})",
            experiments=reads,
        )
    if m.missing:
        return Verdict(claim_, PARTIAL, m, experiments=reads, registered=entries)
    failures = getattr(results, "failures", lambda e, p: [])
    failed = [f for e in reads for f in failures(e, profile)]
    if failed:  # a diverged seed that silently drops out would leave the survivors to decide
        names = ", ".join(sorted({f"{f['experiment']}/{f['variant']} seed {f['seed']}" for f in failed}))
        return Verdict(claim_, PARTIAL, m, f"failed runs not counted: {names}", reads, entries)
    short = undeclared_seeds(results, reads, profile, read)
    if short:
        return Verdict(claim_, PARTIAL, m, "read on fewer seeds than declared: " + "; ".join(short), reads, entries)
    return Verdict(claim_, m.status, m, experiments=reads, registered=entries)


def evaluate(results: Results, profile: str, claims: list[Claim] | None = None) -> list[Verdict]:
    """Verdicts of ``claims`` (default: all registered); a failure claim that holds is ``control fails``
    when its positive control does not hold, and ``undecided`` when the control is not decided."""
    claims = list(CLAIMS.values()) if claims is None else claims
    cache: dict[str, Verdict] = {}
    registered = registry.load().get(profile, {})

    def verdict(c: Claim) -> Verdict:
        if c.id not in cache:
            cache[c.id] = judge(c, results, profile, registered)
        return cache[c.id]

    out = []
    for c in claims:
        v = verdict(c)
        if c.control is not None and v.status == HOLDS:
            control = verdict(CLAIMS[c.control])
            if control.status != HOLDS:
                v = Verdict(
                    c,
                    CONTROL_FAILS if control.status in (FAILS, CONTROL_FAILS) else UNDECIDED,
                    v.measurement,
                    f"its positive control {c.control} is '{control.status}'",
                    v.experiments,
                    v.registered,
                )
            else:
                v = Verdict(c, HOLDS, v.measurement, f"positive control {c.control} holds", v.experiments, v.registered)
        out.append(v)
    return out


def family(verdicts: list[Verdict], rate: float = FDR) -> dict[str, str]:
    """The verdicts read as a family: Benjamini-Hochberg's step-up at false-discovery rate ``rate`` over
    every measured claim by its p-value (``claim_p_value``; undecided ones have p >= 0.05). A decided verdict that
    survives keeps its status, one that does not reads ``undecided``; every other status is as it was.

    Why BH, not Holm: the table is read as a list of findings, each of which a reader acts on alone, so
    the rate of wrong findings among those reported is what matters; Holm's family-wise rule guards
    against even one, which for 100 claims would leave almost every learning curve undecided."""
    tested = [
        (claim_p_value(v.measurement.tests, FAILS if v.status == FAILS else HOLDS), v.claim.id)
        for v in verdicts
        if v.measurement is not None and v.measurement.tests
    ]
    ranked = sorted(tested)  # every measured claim is a hypothesis of the family, decided or not
    passed = 0
    for k, (p, _) in enumerate(ranked, start=1):
        if p <= k / len(ranked) * rate:
            passed = k
    keep = {cid for _, cid in ranked[:passed]}
    return {
        v.claim.id: v.status if v.status not in (HOLDS, FAILS) or v.claim.id in keep else UNDECIDED for v in verdicts
    }
