"""The covering sample CI checks (checking.covering): every code path of the profile's runs, fewer runs."""

from ctlrl import spec
from ctlrl.checking import code_path, covering


def test_the_covering_sample_goes_through_every_code_path_of_the_profile():
    cat = spec.load()
    sample = covering(cat, "smoke")
    every = {code_path(r) for e in cat for r in e.runs("smoke")}
    chosen = {(r.experiment, r.variant, r.seed): r for e in cat for r in e.runs("smoke")}
    assert {code_path(chosen[key]) for key in sample} == every
    assert len(sample) == len(every)  # one run per path
    loaded = {r.id for e, v, s in sample for stage in cat.select([e], "smoke", [s], [v]) for r in stage}
    assert len(loaded) < sum(len(e.runs("smoke")) for e in cat) / 3  # what makes it CI's check: a third or less


def test_a_code_path_tells_the_mdp_forms_and_the_lagrangian_apart():
    cat = spec.load()
    paths = {
        code_path(r) for e in ("chapter5-sac", "chapter5-random-delay", "chapter6-phi1") for r in cat[e].runs("smoke")
    }
    assert {p[2] for p in paths} == {"tau", "tau-d", "tau-c"}
    assert {p[4] for p in paths} == {False, True}
