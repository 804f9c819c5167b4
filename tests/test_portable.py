"""Portable arithmetic (ctlrl/arithmetic.py): its numbers do not move when the CPU features each numeric
library sees are taken away, while the native numbers do.

One CPU type is at hand, so another is emulated through each library's own dispatch switch: a CPU
without AVX2, FMA or AVX-512 as numpy, torch's ATen, MKL, OpenBLAS, glibc's libm and numba would each
see it. chapter3-lqr exercises numpy, OpenBLAS (the Riccati solve) and libm (the pendulum's sine);
chapter4-pendulum-latest torch (DDPG's networks, MKL products, ATen kernels) and numba (RK4).
"""

import copy
import os
import subprocess
import sys

import pytest
import yaml
from conftest import SHIPPED

from ctlrl import arithmetic, reference, spec
from ctlrl.executors import ProcessExecutor, make_executor
from ctlrl.store import Store

EXPERIMENTS = ["chapter3-lqr", "chapter4-pendulum-latest"]
WEAKER_CPU = {
    "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR",
    "ATEN_CPU_CAPABILITY": "default",
    "MKL_ENABLE_INSTRUCTIONS": "SSE4_2",
    "OPENBLAS_CORETYPE": "Nehalem",
    "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX,-AVX2,-FMA,-SSE4_2",
    "NUMBA_CPU_NAME": "nehalem",
}


def numbers(tmp_path, name: str, mode: str, emulate: dict) -> dict:
    """The smoke numbers of EXPERIMENTS run with ``mode`` arithmetic in processes that see ``emulate``.

    The pendulum runs 100 steps of its smoke 800 with one evaluation episode (DDPG updates from the first
    step): the same kernels in a fraction of the time."""
    data = copy.deepcopy(SHIPPED)
    smoke = data["experiments"]["chapter4-pendulum-latest"].setdefault("profiles", {}).setdefault("smoke", {})
    short = {"steps": 100, "eval_every": 100, "checkpoint_every": 100, "eval_episodes": 1}
    smoke["protocol"] = {**smoke.get("protocol", {}), **short}
    experiments, db = tmp_path / "experiments.yaml", tmp_path / f"{name}.db"
    experiments.write_text(yaml.safe_dump(data))
    subprocess.run(
        [sys.executable, "-m", "ctlrl", "--db", str(db), "--experiments", str(experiments), "run", *EXPERIMENTS,
         "--profile", "smoke", "-q", "--arithmetic", mode],
        env={**os.environ, **emulate},
        check=True,
        capture_output=True,
    )  # fmt: skip
    store = Store(db)
    doc = reference.build(store, spec.load(experiments), "smoke")
    store.close()
    assert {r["experiment"] for r in doc["runs"]} == set(EXPERIMENTS)
    return {(r["experiment"], r["variant"]): (r["summary"], r["curves"], r["evaluations"]) for r in doc["runs"]}


@pytest.mark.expensive
def test_portable_numbers_do_not_move_on_a_weaker_cpu_while_native_ones_do(tmp_path):
    portable = numbers(tmp_path, "portable", "portable", {})
    assert numbers(tmp_path, "portable-weak", "portable", WEAKER_CPU) == portable
    native = numbers(tmp_path, "native", "native", {})
    weak = numbers(tmp_path, "native-weak", "native", WEAKER_CPU)
    moved = {experiment for experiment, variant in native if native[experiment, variant] != weak[experiment, variant]}
    assert moved == set(EXPERIMENTS)  # the emulation is a real change of arithmetic, in numpy and in torch
    assert portable != native  # portable is its own computation (its run ids differ too)


def test_the_environment_lays_the_pins_and_widens_a_glibc_mask():
    env = arithmetic.environment(
        "portable",
        {
            "GLIBC_TUNABLES": "glibc.malloc.check=0:glibc.cpu.hwcaps=-SSE4_2",
            "ATEN_CPU_CAPABILITY": "avx2",
            "PATH": "/bin",
        },
    )
    assert env["ATEN_CPU_CAPABILITY"] == "default" and env["MKL_CBWR"] == "COMPATIBLE,STRICT"
    assert env["PATH"] == "/bin"
    malloc, hwcaps = env["GLIBC_TUNABLES"].split(":")
    assert malloc == "glibc.malloc.check=0"
    assert hwcaps.startswith("glibc.cpu.hwcaps=-SSE4_2,") and "-FMA" in hwcaps and "-AVX2" in hwcaps
    assert arithmetic.environment("native", {"A": "1"}) == {"A": "1"}
    with pytest.raises(ValueError, match="arithmetic 'fast'"):
        arithmetic.environment("fast", {})


def test_a_portable_task_refuses_a_process_started_without_the_pins():
    """This test process loaded torch with the CPU's own kernels: portable work must not run in it."""
    with pytest.raises(arithmetic.PortabilityError, match="ATEN_CPU_CAPABILITY"):
        arithmetic.verify("portable")
    arithmetic.verify("native")
    assert isinstance(make_executor(1, "portable"), ProcessExecutor)  # never inline


def test_applied_restores_the_environment():
    before = dict(os.environ)
    with arithmetic.applied("portable"):
        assert os.environ["NUMBA_CPU_NAME"] == "generic"
    assert dict(os.environ) == before
