"""How a run's floats may depend on the CPU, and the portable arithmetic that makes them not.

A run's numbers are bit-identical on one machine type (CPU model, OS, numeric libraries) whatever
the threads, ``-j`` or the seeds batched beside it (``native``, the default). Across CPUs they are
not: each numeric library picks its code path from the CPU's instruction sets, and a wider vector
or a fused multiply-add rounds differently (measured: an Intel Xeon (AVX-512) and an AMD EPYC
(AVX2) store smoke numbers about 1e-4 apart relative after a few thousand updates, the LQR's
score -13026.18 against -13026.24).

``portable`` pins every dispatch found to the floor of x86-64-v2, the level the numpy wheel itself
requires, through the environment of the worker processes (set before any of them loads a library):

=====================  =======================================  ==========================================
library                what dispatches on the CPU               pin
=====================  =======================================  ==========================================
torch (ATen)           vectorised kernels (AVX2 / AVX-512):     ``ATEN_CPU_CAPABILITY=default``
                       vector width, reduction order, Sleef
                       math, the AVX2 normal sampler
MKL (torch's BLAS)     GEMM kernel per ISA and per vendor       ``MKL_CBWR=COMPATIBLE,STRICT`` (SSE2; the one
                                                                branch MKL keeps equal on non-Intel CPUs)
oneDNN (torch)         JIT kernels per ISA                      ``ONEDNN_MAX_CPU_ISA=SSE41``
numpy                  SIMD loops (X86_V3, X86_V4, AVX512_*)    ``NPY_DISABLE_CPU_FEATURES`` = all of them
OpenBLAS (numpy)       GEMM / LAPACK kernels per core type      ``OPENBLAS_CORETYPE=Nehalem``
glibc libm             FMA / AVX2 variants of exp, sin, pow...  ``GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,...``
numba                  LLVM code for the host CPU               ``NUMBA_CPU_NAME=generic``
threads                reduction splits                         one thread per library
=====================  =======================================  ==========================================

The price is speed: MKL's SSE2 branch multiplies at about a fifth of the AVX2 rate, so a portable
run is about twice as slow. It is what ``ctlrl check`` uses by default; ordinary runs stay native.
A portable run is a different computation from the native one: ``execution.arithmetic`` enters its
run id (spec.Experiment.runs). What it guarantees, and what it cannot, is in docs/choices.md.
"""

from __future__ import annotations

import os
import platform
from collections.abc import Iterator
from contextlib import contextmanager

ARITHMETICS = ("native", "portable")

# numpy's dispatch targets above the x86-64-v2 baseline (numpy >= 2.4 names, then the older ones:
# numpy ignores a name it does not dispatch, and cannot disable its baseline)
_NUMPY_DISPATCH = (
    "X86_V3 X86_V4 AVX512_ICL AVX512_SPR AVX AVX2 F16C FMA3 AVX512F AVX512CD AVX512_KNL "
    "AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL"
)
_GLIBC_MASKED = ("-AVX", "-AVX2", "-FMA", "-FMA4", "-AVX512F", "-AVX512VL", "-AVX512DQ", "-AVX512BW")

PINS = {
    "ATEN_CPU_CAPABILITY": "default",
    "MKL_CBWR": "COMPATIBLE,STRICT",
    "ONEDNN_MAX_CPU_ISA": "SSE41",
    "DNNL_MAX_CPU_ISA": "SSE41",
    "NPY_DISABLE_CPU_FEATURES": _NUMPY_DISPATCH,
    "OPENBLAS_CORETYPE": "Nehalem",
    "NUMBA_CPU_NAME": "generic",
    "NUMBA_CPU_FEATURES": "",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "NUMBA_NUM_THREADS": "1",
}


class PortabilityError(RuntimeError):
    """A task asked for portable arithmetic in a process that does not have it."""


def environment(arithmetic: str, base: dict[str, str] | None = None) -> dict[str, str]:
    """The environment for worker processes of ``arithmetic``: ``base`` (default os.environ) with the
    pins laid over it; glibc tunables the base already sets are kept, and a hwcaps mask it sets is
    widened by the pins' (a CPU with even fewer features keeps them off)."""
    env = dict(os.environ if base is None else base)
    if arithmetic == "native":
        return env
    if arithmetic != "portable":
        raise ValueError(f"arithmetic {arithmetic!r}: expected one of {', '.join(ARITHMETICS)}")
    env.update(PINS)
    hwcaps = "glibc.cpu.hwcaps="
    tunables = [t for t in env.get("GLIBC_TUNABLES", "").split(":") if t]
    masked = [m for t in tunables if t.startswith(hwcaps) for m in t[len(hwcaps) :].split(",") if m]
    rest = [t for t in tunables if not t.startswith(hwcaps)]
    env["GLIBC_TUNABLES"] = ":".join(rest + [hwcaps + ",".join(dict.fromkeys(masked + list(_GLIBC_MASKED)))])
    return env


@contextmanager
def applied(arithmetic: str) -> Iterator[None]:
    """os.environ set for ``arithmetic`` while the block runs (processes spawned in it inherit it)."""
    if arithmetic == "native":
        yield
        return
    saved = dict(os.environ)
    os.environ.clear()
    os.environ.update(environment(arithmetic, saved))
    try:
        yield
    finally:
        os.environ.clear()
        os.environ.update(saved)


def verify(arithmetic: str) -> None:
    """In a worker, before it computes: the process really has ``arithmetic`` (the pins were in its
    environment when it started and torch took them). Raises PortabilityError naming what is off."""
    if arithmetic != "portable":
        return
    import torch

    off = [f"{k}={os.environ.get(k)!r} (wants {v!r})" for k, v in PINS.items() if os.environ.get(k) != v]
    if torch.backends.cpu.get_cpu_capability() != "DEFAULT":
        off.append(f"torch runs {torch.backends.cpu.get_cpu_capability()} kernels (wants DEFAULT)")
    if off:
        raise PortabilityError(
            "portable arithmetic asked for in a process started without it: "
            + "; ".join(off)
            + " (portable tasks run in spawned worker processes; see ctlrl/arithmetic.py)"
        )


def libc() -> str:
    name, version = platform.libc_ver()
    return f"{name} {version}".strip()
