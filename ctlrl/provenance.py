"""Where a number came from: git commit, package versions, host, machine type."""

from __future__ import annotations

import json
import platform
import re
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
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
        ).stdout.strip()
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


def machine_type(arithmetic: str = "native") -> dict[str, str]:
    """What decides whether two machines give bit-identical floats: CPU, OS, numeric libraries.

    Under portable arithmetic (arithmetic.py) the CPU model no longer decides, the C library's
    version (its libm) still does."""
    v = versions()
    common = {
        "machine": platform.machine(),
        "system": platform.system(),
        "python": v["python"],
        "numpy": v["numpy"],
        "torch": v["torch"],
    }
    if arithmetic == "native":
        return {**common, "cpu": cpu_model()}
    from .arithmetic import libc

    return {**common, "arithmetic": arithmetic, "libc": libc()}


def machine_key(machine: dict) -> str:
    """A short stable name for a machine type: its arithmetic or CPU, and a hash of the whole."""
    import hashlib

    digest = hashlib.sha256(json.dumps(machine, sort_keys=True).encode()).hexdigest()[:8]
    head = re.sub(r"\((R|TM)\)|CPU|Processor|@.*", "", machine.get("arithmetic") or machine.get("cpu") or "unknown")
    return "-".join(head.lower().split()[:3] + [digest])


def run_machine(execution: dict) -> dict[str, str]:
    """The machine type of a run computed with ``execution`` (RunSpec.execution): its arithmetic's, and the
    accelerator's name where it ran on one."""
    machine = machine_type(execution.get("arithmetic", "native"))
    device = execution.get("device", "cpu")
    if device != "cpu":
        import torch

        machine["device"] = torch.cuda.get_device_name(device) if device.startswith("cuda") else device
    return machine


def run_provenance(execution: dict | None = None) -> dict:
    """The provenance columns of a run's row: commit, versions, host, and the machine type (JSON)."""
    return {
        "git_commit": git_commit(),
        "versions": json.dumps(versions(), sort_keys=True),
        "host": socket.gethostname(),
        "machine": json.dumps(run_machine(execution or {}), sort_keys=True),
    }
