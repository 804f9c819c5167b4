"""Rendering verdicts: the one-line summary, the compact listing, the Markdown claims and chapter tables."""

from __future__ import annotations

from dataclasses import dataclass, field

from .rule import FAILS, HOLDS, fmt
from .verdicts import CONTROL_FAILS, ERROR, NO_DATA, PARTIAL, STATUSES, UNDECIDED, Verdict, family


def family_line(verdicts: list[Verdict]) -> str:
    """One sentence on the table as a family: what chance alone would decide, and what BH keeps."""
    measured = [v for v in verdicts if v.measurement is not None and v.measurement.tests]
    fam = family(verdicts)
    kept = {st: sum(fam[v.claim.id] == st and v.status == st for v in verdicts) for st in (HOLDS, FAILS)}
    tests = sum(len(v.measurement.tests) for v in measured)
    return (
        f"Read as a family: {len(measured)} measured claims ({tests} tests at 95% each); were none of them "
        f"true, about {0.05 * len(measured):.1f} would still read decided by chance. With the "
        f"Benjamini-Hochberg step-up at a 5% false-discovery rate over all {len(measured)} (the family column), "
        f"{kept[HOLDS]} hold and {kept[FAILS]} do not hold."
    )


@dataclass
class Summary:
    counts: dict[str, int] = field(default_factory=dict)
    controlled: int = 0  # failure claims that hold with a holding control

    @classmethod
    def of(cls, verdicts: list[Verdict]) -> Summary:
        s = cls({st: sum(v.status == st for v in verdicts) for st in STATUSES})
        s.controlled = sum(v.status == HOLDS and v.claim.control is not None for v in verdicts)
        return s

    @property
    def total(self) -> int:
        return sum(self.counts.values())

    @property
    def measured(self) -> int:
        return self.total - self.counts[NO_DATA] - self.counts[ERROR]

    def line(self) -> str:
        rest = ", ".join(f"{n} {st}" for st, n in self.counts.items() if n and st != HOLDS)
        checked = (
            f" ({self.controlled} of them say that something fails, each beside a positive control that works)"
            if self.controlled
            else ""
        )
        return f"{self.counts[HOLDS]} of {self.total} hold{checked}" + (f"; {rest}" if rest else "")

    def exit_code(self, allow_missing: bool = False) -> int:
        """0 every claim holds; 1 one does not hold, its control fails, or a check broke; 3 claims without
        data, measured in part or undecided (0 with allow_missing), and always when nothing
        was measured."""
        if self.measured == 0:
            return 3 if not self.counts[ERROR] else 1
        if self.counts[FAILS] or self.counts[CONTROL_FAILS] or self.counts[ERROR]:
            return 1
        open_ = self.counts[NO_DATA] + self.counts[PARTIAL] + self.counts[UNDECIDED]
        if open_ and not allow_missing:
            return 3
        return 0


def compact(verdicts: list[Verdict]) -> str:
    """One line per claim: its id, status and each test as 'estimate [interval] needs SENSE threshold'."""
    width = max((len(v.claim.id) for v in verdicts), default=0)
    lines = []
    for v in verdicts:
        tests = v.measurement.tests if v.measurement else ()
        shown = tests if len(tests) <= 2 else [next((t for t in tests if t.status != HOLDS), tests[0])]
        parts = []
        for t in shown:
            iv = t.interval
            span = f" [{fmt(iv[0])}, {fmt(iv[1])}]" if iv and t.kind != "exact" else ""
            parts.append(f"{fmt(t.estimate)}{span} needs {t.sense} {fmt(t.threshold)}")
        what = "; ".join(parts) or v.message.split(";")[0]
        if len(tests) > 2:
            what = f"{len(tests)} tests, {sum(t.status == HOLDS for t in tests)} hold; {shown[0].name}: {what}"
        lines.append(f"{v.claim.id:<{width}}  {v.status:<13}  {what}")
    return "\n".join(lines)


def _runs_from(results) -> str:
    """' Runs from: Intel(R) Xeon(R) Processor (405 runs).' for a reference file, '' for a database."""
    names = getattr(results, "machine_names", None)
    return f" Runs from: {names()}." if names and names() else ""


def markdown(verdicts: list[Verdict], profile: str, source: str, results=None) -> str:
    """The claims table as Markdown (docs/claims.md's tables are this output)."""
    fam = family(verdicts)
    rows = [
        f"Claims at `{profile}`, from `{source}`: {Summary.of(verdicts).line()}.{_runs_from(results)} "
        f"{family_line(verdicts)}",
        "",
        "| claim | fig | measured | status | family (BH 5%) |",
        "|---|---|---|---|---|",
    ]
    for v in verdicts:
        text = f"**{v.claim.id}**: {v.claim.text} ({v.claim.source})"
        cells = (text, v.claim.figure, v.measured, v.status, fam[v.claim.id])
        rows.append("| " + " | ".join(x.replace("|", "\\|") for x in cells) + " |")
    return "\n".join(rows) + "\n"


CHAPTER_TITLES = {
    3: "Deep Q-Learning with a Simulator for Stabilization",  # the dissertation's chapter titles
    4: "Application of DRL to NCSs with Uncertain Network Delays",
    5: "DRL for STL Tasks under Uncertain Network Delays",
    6: "DRL under STL Constraints Using Lagrangian Relaxation",
}


def chapter_table(verdicts: list[Verdict], profile: str, source: str, results=None, docs: str = "docs") -> str:
    """README's results table: one row per chapter, the count of each status that occurs, and a link to
    the claims and readings."""
    present = [s for s in STATUSES if any(v.status == s for v in verdicts)]
    rows = [
        f"Claims at `{profile}` (profile settings: [docs/experiments.md]({docs}/experiments.md)), from "
        f"`{source}`: {Summary.of(verdicts).line()}.{_runs_from(results)} {family_line(verdicts)}",
        "",
        "| chapter | claims | " + " | ".join(present) + " | details |",
        "|---|---|" + "---|" * len(present) + "---|",
    ]
    for chapter in sorted({v.claim.chapter for v in verdicts}):
        mine = [v for v in verdicts if v.claim.chapter == chapter]
        counts = " | ".join(str(sum(v.status == s for v in mine)) for s in present)
        title = f"{chapter}: {CHAPTER_TITLES.get(chapter, '')}"
        rows.append(f"| {title} | {len(mine)} | {counts} | [claims and reading]({docs}/claims.md) |")
    return "\n".join(rows) + "\n"


def as_json(verdicts: list[Verdict], profile: str, results) -> dict:
    """``verify --format json``: the profile, source, summary, machine types read and every verdict."""
    summary = Summary.of(verdicts)
    return {
        "profile": profile,
        "source": results.source,
        "summary": summary.counts | {"controlled": summary.controlled},
        "machines": getattr(results, "used", {}),
        "claims": [v.as_dict() for v in verdicts],
    }


COLOURS = {HOLDS: "green", FAILS: "red", UNDECIDED: "yellow", CONTROL_FAILS: "red", ERROR: "magenta"}


def rich_table(verdicts: list[Verdict], profile: str, source: str):
    """``verify``'s terminal table: claim (id, text, source), figure, what was measured, the status coloured."""
    from rich.markup import escape
    from rich.table import Table

    table = Table(title=f"claims ({profile}) from {source}")
    for col in ("claim", "fig", "measured", "status"):
        table.add_column(col, overflow="fold")
    for v in verdicts:
        table.add_row(
            escape(f"{v.claim.id}: {v.claim.text} ({v.claim.source})"),
            v.claim.figure,
            escape(v.measured),
            f"[{COLOURS.get(v.status, 'yellow')}]{v.status}[/]",
        )
    return table
