"""Path arguments checked before anything is read or written: each failure names the option and the path.

The CLI calls these on ``--db``, ``--experiments``, ``--from``, ``--reference``, ``--out`` and
``--artifacts``; a missing, unreadable, unwritable or wrong-kind path is a UsageError (exit 2), raised
before the command has created or written anything.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .errors import UsageError


def _blocker(path: Path) -> Path | None:
    """The nearest existing ancestor of ``path`` that is not a directory (a file in the way), if any."""
    for p in [path, *path.parents]:
        if p.exists():
            return None if p.is_dir() else p
    return None


def _nearest_existing(path: Path) -> Path:
    for p in [path, *path.parents]:
        if p.exists():
            return p
    return Path(".")


def readable_file(path: Path, option: str, hint: str = "") -> None:
    """``path`` is an existing regular file this process can read."""
    if not path.exists():
        raise UsageError(f"{option} {path}: no such file{'; ' + hint if hint else ''}")
    if not path.is_file():
        raise UsageError(f"{option} {path}: is a {'directory' if path.is_dir() else 'special file'}, not a file")
    if not os.access(path, os.R_OK):
        raise UsageError(f"{option} {path}: not readable (permission denied)")


def readable_reference(path: Path, option: str, hint: str = "") -> None:
    """``path`` is a readable reference: a file, or a folder holding at least one ``.ref.xz`` file."""
    if path.is_dir():
        if not os.access(path, os.R_OK | os.X_OK):
            raise UsageError(f"{option} {path}: not readable (permission denied)")
        if not any(path.glob("*.ref.xz")):
            raise UsageError(f"{option} {path}: a folder with no .ref.xz files{'; ' + hint if hint else ''}")
        return
    readable_file(path, option, hint)


def writable_file(path: Path, option: str) -> None:
    """``path`` can be written as a file: not a directory, and its folder exists or can be made, writable."""
    if path.exists() and not path.is_file():
        raise UsageError(f"{option} {path}: is a {'directory' if path.is_dir() else 'special file'}, not a file")
    if path.exists() and not os.access(path, os.W_OK):
        raise UsageError(f"{option} {path}: not writable (permission denied)")
    writable_dir(path.parent, option, of=path)


def writable_dir(path: Path, option: str, of: Path | None = None) -> None:
    """``path`` is, or can be made, a directory this process can write into."""
    shown = of if of is not None else path
    blocker = _blocker(path)
    if blocker is not None:
        raise UsageError(f"{option} {shown}: {blocker} is a file, not a directory")
    existing = _nearest_existing(path)
    if not os.access(existing, os.W_OK | os.X_OK) or not _can_create_in(existing):
        raise UsageError(f"{option} {shown}: {existing} is not writable")


def _can_create_in(directory: Path) -> bool:
    """Whether a file can be made in ``directory`` (a probe made and removed at once: permission bits do not
    tell for root, nor on a read-only file system or /proc)."""
    try:
        fd, name = tempfile.mkstemp(dir=directory, prefix=".ctlrl-probe-")
    except OSError:
        return False
    os.close(fd)
    os.unlink(name)
    return True
