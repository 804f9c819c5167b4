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

from .arithmetic import libc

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


# The CPU features the numeric libraries choose their kernels by (ATen's AVX2 / AVX-512 kernels, MKL's
# code paths, numpy's SIMD dispatch, OpenBLAS's core type, glibc's libm variants; arithmetic.py), x86-64
# then aarch64 names as /proc/cpuinfo spells them.
DISPATCH_FLAGS = frozenset(
    "sse4_1 sse4_2 avx avx2 fma f16c avx512f avx512cd avx512bw avx512dq avx512vl avx512ifma avx512vbmi "
    "avx512vbmi2 avx512_vnni avx512_bitalg avx512_vpopcntdq avx512_bf16 avx512_fp16 avx512_vp2intersect "
    "avx_vnni amx_tile amx_bf16 amx_int8 amx_fp16 asimd asimddp sve sve2 bf16 i8mm".split()
)


def cpu_identity(cpuinfo: str | None = None) -> dict[str, str]:
    """The CPU's vendor, family and model numbers and the dispatch-relevant features it offers, from
    /proc/cpuinfo (``cpuinfo``: its text, for tests). The model name alone does not decide the
    arithmetic: two 2-core machines both named "AMD EPYC" (an AVX2-only one and a family-26 one with
    AVX-512) stored different chapter3-case1 smoke numbers (26 of them), and the family-26 one with its
    AVX-512 switched off in every library gave the other's bits exactly (issue 30)."""
    if cpuinfo is None:
        try:
            cpuinfo = Path("/proc/cpuinfo").read_text()
        except OSError:
            return {}
    fields: dict[str, str] = {}
    for line in cpuinfo.split("\n\n", 1)[0].splitlines():  # the first processor's block
        key, _, value = line.partition(":")
        fields.setdefault(key.strip(), value.strip())
    flags = set((fields.get("flags") or fields.get("Features") or "").split())
    ident = {
        "cpu_vendor": fields.get("vendor_id") or fields.get("CPU implementer", ""),
        "cpu_family": fields.get("cpu family") or fields.get("CPU architecture", ""),
        "cpu_model_number": fields.get("model") or fields.get("CPU part", ""),
        "cpu_features": " ".join(sorted(flags & DISPATCH_FLAGS)),
    }
    return {k: v for k, v in ident.items() if v}


IDENTITY_FIELDS = ("cpu_vendor", "cpu_family", "cpu_model_number", "cpu_features")


def name_only(machine: dict) -> dict:
    """A native machine type as it was stored before the CPU identity was part of it (the name only)."""
    return {k: v for k, v in machine.items() if k not in IDENTITY_FIELDS}


def machine_label(machine: dict) -> str:
    """A machine type for people: 'AMD EPYC (family 26 model 2, AVX-512)', the CPU's name alone for a type
    stored before its identity was, or its arithmetic ('portable')."""
    name = machine.get("cpu") or machine.get("arithmetic") or "unknown"
    if "cpu_family" not in machine:
        return name
    features = machine.get("cpu_features", "").split()
    widest = next((label for flag, label in (("avx512f", "AVX-512"), ("avx2", "AVX2")) if flag in features), None)
    ident = f"family {machine['cpu_family']} model {machine.get('cpu_model_number', '?')}"
    return f"{name} ({ident}{', ' + widest if widest else ''})"


def machine_type(arithmetic: str = "native") -> dict[str, str]:
    """What decides whether two machines give bit-identical floats: CPU (its identity and dispatch
    features, ``cpu_identity``), OS, numeric libraries.

    Under portable arithmetic (arithmetic.py) the CPU no longer decides, the C library's
    version (its libm) still does. A machine type stored before the CPU identity was part of it (only
    the model name) never equals a machine type of today: its runs stay readable, not comparable."""
    v = versions()
    common = {
        "machine": platform.machine(),
        "system": platform.system(),
        "python": v["python"],
        "numpy": v["numpy"],
        "torch": v["torch"],
    }
    if arithmetic == "native":
        return {**common, "cpu": cpu_model(), **cpu_identity()}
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
