"""Validation of experiments.yaml: each error class names the file, the YAML path and what was expected."""

import copy

import pytest

from ctlrl import spec
from ctlrl.spec import SpecError


def error_of(experiments, data=None, text=None) -> SpecError:
    path = experiments(data, text)
    with pytest.raises(SpecError) as info:
        spec.load(path)
    assert str(path) in str(info.value)
    return info.value


def test_shipped_file_loads_and_every_variant_resolves():
    cat = spec.load()
    exp = cat["chapter3-lqr"]
    assert exp.variant_names == ["nominal", "matched"]
    cfg = exp.resolve("matched", "quick")
    assert cfg["agent"]["params"]["design"] == "matched"
    assert len(cfg["grid"]["xi1"]) * len(cfg["grid"]["xi2"]) == 450
    assert cfg["grid"]["xi1"][0] == 0.05 and cfg["grid"]["xi2"][-1] == 49.5


def test_unknown_top_level_key(experiments, shipped):
    shipped["experimentz"] = {}
    e = error_of(experiments, shipped)
    assert e.path == "experimentz" and "unknown key" in e.message


def test_unknown_experiment_key_names_path_and_line(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["sedes"] = [0]
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.sedes"
    assert "expected one of" in e.message and "seeds" in e.message
    assert e.line is not None


def test_wrong_type(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["protocol"]["steps"] = "many"
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.protocol.steps"
    assert "expected an integer" in e.message


def test_unknown_system(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["system"]["name"] = "pendulm"
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.system.name"
    assert "unknown system 'pendulm'" in e.message and "xi-pendulum" in e.message


def test_unknown_algorithm(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["agent"]["algo"] = "lqg"
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.agent.algo"
    assert "unknown algorithm 'lqg'" in e.message


def test_unknown_parameter_in_a_variant_points_at_the_variant(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["variants"]["matched"]["agent"]["params"]["desing"] = "matched"
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.variants.matched.agent.params.desing"
    assert "unknown key" in e.message and "design" in e.message


def test_bad_parameter_value(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["variants"]["matched"]["agent"]["params"]["design"] = "perfect"
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.variants.matched.agent.params.design"
    assert "'matched'" in e.message


def test_profile_that_changes_the_method(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["profiles"]["quick"] = {"agent": {"params": {"design": "matched"}}}
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.profiles.quick.agent.params.design"
    assert "only sizes" in e.message and "would change the method" in e.message


@pytest.mark.slow
def test_a_variant_profile_applies_after_the_experiments_and_changes_sizes_only(experiments, shipped):
    cat = spec.load()
    resolve = cat["chapter6-phi1"].resolve
    assert resolve("case2", "quick")["agent"]["params"]["pretrain_updates"] == 140000  # K_pre halved with the steps
    assert resolve("case2", "paper")["agent"]["params"]["pretrain_updates"] == 290000
    assert resolve("case1", "quick")["agent"]["params"]["pretrain_updates"] == 0
    assert resolve("case2", "quick")["protocol"]["steps"] == 300000  # the experiment's profile too
    exp = shipped["experiments"]["chapter6-phi1"] = copy.deepcopy(shipped["experiments"]["chapter6-phi1"])
    exp["variants"]["case2"]["profiles"] = {"quick": {"agent": {"params": {"actor_lr": 1e-3}}}}
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter6-phi1.variants.case2.profiles.quick.agent.params.actor_lr"
    assert "would change the method" in e.message


def test_profile_may_change_sizes(experiments, shipped):
    shipped["experiments"]["chapter3-case1"] = copy.deepcopy(
        shipped["experiments"]["chapter3-case1"]
    )  # YAML merges share
    shipped["experiments"]["chapter3-case1"]["profiles"]["quick"] = {
        "protocol": {"steps": 10},
        "seeds": 2,
        "grid": {"xi1": {"num": 2}},
    }
    cfg = spec.load(experiments(shipped))["chapter3-case1"].resolve("default", "quick")
    assert cfg["protocol"]["steps"] == 10 and cfg["seeds"] == [0, 1] and len(cfg["grid"]["xi1"]) == 2


def test_a_deterministic_job_takes_one_seed(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["seeds"] = [0, 1]
    try:
        spec.load(experiments(shipped))
    except spec.SpecError as err:
        assert "chapter3-lqr" in str(err) and "seeds" in str(err) and "deterministic" in str(err)
    else:
        raise AssertionError("two seeds of a deterministic job were accepted")


def test_unknown_profile(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["profiles"]["fast"] = {}
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.profiles.fast" and "smoke, quick, paper" in e.message


def test_grid_axis_the_system_cannot_sweep(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["grid"]["mass"] = [1.0]
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.grid.mass" and "xi1, xi2" in e.message


def test_bad_seeds(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["seeds"] = [0, "one"]
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.seeds" and "integer seeds" in e.message


def test_yaml_syntax_error_has_a_line(experiments):
    e = error_of(experiments, text="version: 1\nexperiments:\n  a: [1, 2\n")
    assert "not valid YAML" in e.message and e.line is not None


def test_variant_may_not_override_description(experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["variants"]["matched"]["description"] = "x"
    e = error_of(experiments, shipped)
    assert e.path == "experiments.chapter3-lqr.variants.matched.description"


def test_angles_parse_without_eval():
    import math

    from ctlrl.schema import FieldError, parse_angle

    assert parse_angle("pi") == math.pi and parse_angle("-pi/2") == -math.pi / 2 and parse_angle("2*pi") == 2 * math.pi
    with pytest.raises(FieldError):
        parse_angle("__import__('os')")


@pytest.mark.slow
def test_config_hash_changes_with_config_not_with_description(experiments, shipped):
    a = spec.load(experiments(shipped))["chapter3-lqr"].runs("quick")
    shipped["experiments"]["chapter3-lqr"]["description"] = "changed words"
    b = spec.load(experiments(shipped))["chapter3-lqr"].runs("quick")
    shipped["experiments"]["chapter3-lqr"]["protocol"]["steps"] = 999
    c = spec.load(experiments(shipped))["chapter3-lqr"].runs("quick")
    assert [r.id for r in a] == [r.id for r in b]
    assert not set(r.id for r in a) & set(r.id for r in c)


def test_seed_text():
    assert spec.parse_seeds("0-3,7") == [0, 1, 2, 3, 7]
    assert spec.parse_seeds(3) == [0, 1, 2]


@pytest.mark.slow
def test_loading_specs_and_the_cli_imports_no_torch_numba_or_matplotlib():
    """Specs are data: `ctlrl list`, `show`, `status` and `--help` must not pay for the learners (issue 13)."""
    import subprocess
    import sys

    code = (
        "import sys, ctlrl.cli, ctlrl.spec; ctlrl.spec.load(); "
        "print(sorted(m for m in ('torch', 'numba', 'matplotlib') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_a_catalog_validates_against_the_registries_it_is_given(tmp_path):
    """Catalog/load take their registries as arguments: a test adds an algorithm without touching a global."""
    from ctlrl.algorithms import ALGORITHMS, Algorithm
    from ctlrl.schema import Field

    class Toy(Algorithm):
        params = {"gain": Field("float", 1.0)}
        protocol = {"steps": Field("int", 10, size=True)}
        systems = None
        entry_point = "nowhere:Nothing"

    Toy.name = "toy-algorithm"  # set after the class: a named subclass would declare itself globally
    path = tmp_path / "experiments.yaml"
    path.write_text(
        "version: 1\nexperiments:\n  toy:\n    description: a toy\n    figures: []\n    seeds: [0]\n"
        "    system: {name: xi-pendulum}\n    agent: {algo: toy-algorithm, params: {gain: 2.0}}\n"
        "    protocol: {steps: 5}\n"
    )
    cat = spec.load(path, algorithms={**ALGORITHMS, "toy-algorithm": Toy})
    assert cat["toy"].resolve("default", "smoke")["agent"]["params"] == {"gain": 2.0}
    assert "toy-algorithm" not in ALGORITHMS
    with pytest.raises(spec.SpecError, match="unknown algorithm 'toy-algorithm'"):
        spec.load(path)
