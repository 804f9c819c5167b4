"""Where a number came from: git commit, package versions, host, machine type."""
from __future__ import annotations

import json
import platform
import socket
import subprocess
from functools import lru_cache
from importlib import metadata
from pathlib import Path

PACKAGES = ("ctlrl", "numpy", "torch", "gymnasium", "sqlite-utils", "matplotlib", "typer", "pyyaml")


@lru_cache(maxsize=1)
def git_commit() -> str:
    """HEAD of the checkout the package runs from (with '+dirty' if it has local changes), or ''."""
    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                              text=True, timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""
    return head + ("+dirty" if dirty else "")


@lru_cache(maxsize=1)
def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = ""
    return out


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def machine_type() -> dict[str, str]:
    """What decides whether two machines give bit-identical floats: CPU, OS, numeric libraries."""
    v = versions()
    return {"machine": platform.machine(), "cpu": cpu_model(), "system": platform.system(),
            "python": v["python"], "numpy": v["numpy"], "torch": v["torch"]}


def run_provenance() -> dict:
    return {"git_commit": git_commit(), "versions": json.dumps(versions(), sort_keys=True),
            "host": socket.gethostname()}
