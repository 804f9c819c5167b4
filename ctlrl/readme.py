"""Generated blocks of README.md and docs/: text between ``<!-- NAME -->`` and ``<!-- /NAME -->`` markers, and
the value blocks of the hand-written readings (``fill_values``)."""

from __future__ import annotations

import re
from pathlib import Path

from . import claims as cl
from .claims.rule import fmt
from .errors import UsageError


def block(text: str, name: str) -> str | None:
    m = re.search(rf"<!-- {re.escape(name)} -->\n(.*?)<!-- /{re.escape(name)} -->", text, re.S)
    return None if m is None else m.group(1)


def replace_block(path: Path, name: str, content: str) -> None:
    """Replace the block ``name`` of the file with ``content`` (the markers stay); it must exist."""
    text = path.read_text()
    if block(text, name) is None:
        raise UsageError(f"{path}: no block '<!-- {name} -->' ... '<!-- /{name} -->' to replace")
    new = re.sub(
        rf"(<!-- {re.escape(name)} -->\n).*?(<!-- /{re.escape(name)} -->)",
        lambda m: m.group(1) + content + m.group(2),
        text,
        flags=re.S,
    )
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(new)
    tmp.replace(path)


def claims_block(profile: str, from_file: Path | None, kind: str = "claims") -> str:
    """The name of the block holding the claims table (``kind`` 'claims', docs/claims.md) or the per-chapter
    table ('chapters', README.md) of a reference file (or of the database)."""
    return f"{kind}:{from_file.as_posix()}" if from_file is not None else f"{kind}:database:{profile}"


def write_claim_blocks(into: Path, verdicts, profile: str, from_file: Path | None, results) -> list[str]:
    """Replace ``into``'s blocks of this source (the claims table, the per-chapter table) with the verdicts'
    tables, links relative to ``into``; the names of the blocks written (a UsageError when it has none)."""
    import os

    tables = {
        claims_block(profile, from_file): cl.markdown(verdicts, profile, results.source, results),
        claims_block(profile, from_file, "chapters"): cl.chapter_table(
            verdicts, profile, results.source, results, os.path.relpath("docs", into.parent)
        ),
    }
    found = [name for name in tables if block(into.read_text(), name) is not None]
    if not found:
        raise UsageError(f"--into {into}: no block '<!-- {' -->' or '<!-- '.join(tables)} -->' to replace")
    for name in found:
        replace_block(into, name, tables[name])
    return found


VALUE = re.compile(
    r"<!-- value:(?P<claim>[^\s#>:]+)(?:#(?P<test>\d+))?(?::(?P<what>estimate|seeds|status))? -->"
    r"(?P<old>.*?)<!-- /value -->",
    re.S,
)
"""A number of a hand-written reading that the stored runs give: ``<!-- value:CLAIM[#TEST][:WHAT] -->...
<!-- /value -->``, WHAT ``estimate`` (default: the estimate with its 95% interval, as the tables print it),
``seeds`` (the per-seed values) or ``status`` (the verdict); TEST the claim's test, in order (default 0)."""


def value_text(verdict, test: int = 0, what: str = "estimate") -> str:
    """What a value block of ``verdict`` holds (``VALUE``)."""
    if what == "status":
        return verdict.status
    if verdict.measurement is None or test >= len(verdict.measurement.tests):
        raise UsageError(f"claim {verdict.claim.id} has no test {test} ({verdict.status}: {verdict.message})")
    t = verdict.measurement.tests[test]
    if what == "seeds":
        return ", ".join(fmt(v) for v in t.values)
    iv = t.interval
    return fmt(t.estimate) + (f" [{fmt(iv[0])}, {fmt(iv[1])}]" if iv and t.kind != "exact" else "")


def fill_values(text: str, verdicts: dict, where: str) -> str:
    """``text`` with every value block holding what ``verdicts`` ({claim id: Verdict}) give now; a UsageError
    naming ``where`` and the claim when a block names a claim without a verdict."""

    def fill(m: re.Match) -> str:
        if m["claim"] not in verdicts:
            raise UsageError(f"{where}: a value block names claim {m['claim']!r}, which has no verdict here")
        value = value_text(verdicts[m["claim"]], int(m["test"] or 0), m["what"] or "estimate")
        return m.group(0).replace(f"-->{m['old']}<!--", f"-->{value}<!--", 1)

    return VALUE.sub(fill, text)
