"""Seed counts fixed before the runs that judge them (issue 43): ``claims/registered.yaml``.

A test that its pilot seeds (those stored when it is registered) cannot decide, or whose design cannot
reach both verdicts with them, is registered with ``n``, the seeds per side it will be read on:

- at least its design minimum (rule.Test.design_min: 2 for a mean with room on both sides, 4 where a side
  sits at an end of the range and so can only be met without spread, 8 for a share >= 2/3, 16 for 0.8);
- at least the smallest n with an 80% chance of deciding at the pilot's mean and spread
  (rule.Test.seeds_to_decide), where the pilot has a spread;
- at least PILOT_MIN (4) where the pilot has one seed: no spread to plan from (Chapter 3's trained sources,
  read on 4 stage-1 seeds by design);
- at most CAP; a test whose power n is above it is registered at CAP and says so (``capped``): at the
  pilot's effect it will likely stay undecided, and the registry says so before the runs, not after.

A test declared after its pilot seeds were seen (a confirmation) carries ``first_seed``: it is read on the
n seeds from that seed on, never on the seeds it was declared after (``ctlrl plan`` asks for those).

An entry is written once and never changed: ``ctlrl register`` adds entries for tests that have none and
leaves every existing one as it is, so a seed count cannot follow the data. The verdict then reads exactly
the first n seeds (claims.apply_registry) and is undecided, saying how many are stored, until all are.
"""

from __future__ import annotations

import datetime
import math
from pathlib import Path

import yaml

from .rule import UNDECIDED

REGISTRY = Path(__file__).with_name("registered.yaml")
CAP = 20  # the most seeds per side a claim is registered for
PILOT_MIN = 4  # a one-seed pilot has no spread to plan from: the fewest seeds a verdict of no spread rests on
HEADER = (
    "# Seed counts fixed before the runs that judge them (claims/registry.py). Written by\n"
    "# `ctlrl register`; an entry is never changed once committed. n: seeds per side the test is read on.\n"
)


def load(path: Path = REGISTRY) -> dict:
    """{profile: {claim id: {test name: entry}}} (empty when the file does not exist)."""
    if not path.is_file():
        return {}
    return (yaml.safe_load(path.read_text()) or {}).get("profiles", {}) or {}


def entry(test, pilot_source: str, date: str) -> dict | None:
    """The registry entry a pilot test needs, or None when its pilot decides it with a design that can
    reach both verdicts at its seed count."""
    have = min(len(test.values), len(test.baseline)) if test.kind == "difference" else len(test.values)
    design = test.design_min
    if test.kind == "exact" or (test.status != UNDECIDED and design is not None and design <= have):
        return None
    power = None
    if test.status == UNDECIDED and not test.too_few:
        power = test.seeds_to_decide or math.inf  # None: not even MAX_SEEDS would decide at this effect
    n = max(design or math.inf, power or 0, PILOT_MIN if test.too_few else 2)
    out = {
        "n": int(min(n, CAP)),
        "design_min": design,
        "pilot": {
            "seeds": have,
            "estimate": round(float(test.estimate), 6),
            "status": test.status,
            "source": pilot_source,
            "date": date,
        },
    }
    if test.status == UNDECIDED and not test.too_few:
        out["leaning"] = test.leaning
        out["power_n"] = power if math.isfinite(power) else None
    if n > CAP:
        why = f"{n} seeds would decide" if math.isfinite(n) else "no seed count up to 1000 would decide"
        out["capped"] = f"{why} at the pilot's mean and spread; registered at the cap {CAP}"
    if test.too_few:
        out["pilot"]["note"] = "one seed: no spread, n is the design's"
    return out


def propose(verdicts, profile: str, pilot_source: str, existing: dict, date: str | None = None) -> dict:
    """The registry of ``profile`` with entries added for the verdicts' tests that need one; existing
    entries are kept as they are."""
    date = date or datetime.date.today().isoformat()
    mine = {cid: dict(tests) for cid, tests in (existing.get(profile) or {}).items()}
    for v in verdicts:
        if v.measurement is None:
            continue
        for t in v.measurement.tests:
            if t.name in mine.get(v.claim.id, {}):
                continue
            e = entry(t, pilot_source, date)
            if e is not None:
                mine.setdefault(v.claim.id, {})[t.name] = e
    return {**existing, profile: dict(sorted(mine.items()))}


def write(profiles: dict, path: Path = REGISTRY) -> None:
    body = yaml.safe_dump({"profiles": profiles}, sort_keys=True, width=110)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(HEADER + body)
    tmp.replace(path)
