"""Generated blocks of README.md and docs/: text between ``<!-- NAME -->`` and ``<!-- /NAME -->`` markers."""

from __future__ import annotations

import re
from pathlib import Path

from . import claims as cl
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
