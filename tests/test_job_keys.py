"""The Chapter 3 jobs' keys change the computation too (test_schema_keys.py covers the training algorithms,
the systems and the shared protocol): each key of each job's params and protocol is changed in its
first shipped experiment at a quarter of its smoke length (conftest.shrink), and the stored numbers must move."""

import copy
import json
import shutil

import pytest
import yaml
from conftest import shrink, smoke_run, stored_runs

from ctlrl import spec
from ctlrl.algorithms import ALGORITHMS

# (job, block, key) -> (context: other keys of the same block, new value)
CHANGES = {
    ("linear-q", "agent", "basis"): ({}, ["v1", "v2"]),
    ("linear-q", "agent", "alpha"): ({}, 1e-3),
    ("linear-q", "agent", "eta"): ({}, 1e-3),
    ("linear-q", "agent", "eps_w"): ({}, 0.1),
    ("linear-q", "agent", "gamma"): ({}, 0.9),
    ("linear-q", "agent", "noise"): ({}, "gated"),
    ("linear-q", "agent", "noise_scale"): ({}, 0.3),
    ("linear-q", "agent", "noise_until"): ({}, 100),
    ("linear-q", "agent", "gate"): ({"noise": "gated"}, 5.0),
    ("linear-q", "protocol", "steps"): ({}, 500),
    ("linear-q", "protocol", "trace"): ({}, True),
    ("naf-online", "agent", "init_from"): ({}, "v1"),
    ("naf-online", "agent", "lr"): ({}, 1e-3),
    ("naf-online", "agent", "batch_size"): ({}, 32),
    ("naf-online", "agent", "gamma"): ({}, 0.9),
    ("naf-online", "agent", "tau"): ({}, 0.05),
    ("naf-online", "agent", "grad_clip"): ({}, 0.01),
    ("naf-online", "agent", "hidden"): ({}, [32, 32]),
    ("naf-online", "agent", "noise"): ({}, "gated"),
    ("naf-online", "agent", "noise_scale"): ({}, 0.3),
    ("naf-online", "agent", "noise_until"): ({}, 100),
    ("naf-online", "agent", "gate"): ({"noise": "gated"}, 5.0),
    ("naf-online", "protocol", "steps"): ({}, 500),
    ("naf-online", "protocol", "trace"): ({}, False),
    ("naf-score", "agent", "basis"): ({}, ["v1", "v2"]),
    ("naf-score", "protocol", "steps"): ({}, 500),
    ("naf-policy-map", "agent", "basis"): ({}, ["v1", "v2"]),
    ("naf-policy-map", "agent", "x2_max"): ({}, 4.0),
    ("naf-policy-map", "agent", "resolution"): ({}, 7),
    ("lqr", "agent", "design"): ({}, [0.3, 20.0]),
    ("lqr", "protocol", "steps"): ({}, 500),
    ("lqr", "protocol", "checkpoint_every"): ({}, 50),
    ("linear-q", "agent", "stage1"): ({}, "authors"),
    ("naf-online", "agent", "stage1"): ({"init_from": "v1"}, "authors"),
    ("naf-score", "agent", "stage1"): ({}, "authors"),
    ("naf-policy-map", "agent", "stage1"): ({}, "authors"),
    ("linear-q", "agent", "stage1_seed"): ({}, 1),
    ("naf-online", "agent", "stage1_seed"): ({"init_from": "v1"}, 1),
    ("naf-score", "agent", "stage1_seed"): ({}, 1),
    ("naf-policy-map", "agent", "stage1_seed"): ({}, 1),
}
JOBS = ("linear-q", "naf-online", "naf-score", "naf-policy-map", "lqr")
KEYS = [
    (job, block, key)
    for job in JOBS
    for block, schema in (("agent", ALGORITHMS[job].params), ("protocol", ALGORITHMS[job].protocol))
    for key in sorted(schema)
]
EXPERIMENT = {
    "linear-q": ("chapter3-case1", "reproduced"),
    "naf-online": ("chapter3-plain-naf", "scratch"),
    "naf-score": ("chapter3-grid", "reproduced"),
    "naf-policy-map": ("chapter3-policy-maps", "reproduced"),
    "lqr": ("chapter3-lqr", "nominal"),
}


_DONE: dict = {}  # resolved config -> numbers: an identical base is run once


def _shrunk(pretrained, tmp_path, experiment, variant) -> tuple[dict, dict]:
    """The shipped experiments with EXPERIMENT/VARIANT at a quarter of its smoke length, and that run's
    resolved config."""
    short = tmp_path / "short.yaml"
    shutil.copy(pretrained / "experiments.yaml", short)
    shrink(short, experiment, variant, 4)
    resolved = next(e for e in spec.load(short) if e.name == experiment).resolve(variant, "smoke")
    return yaml.safe_load(short.read_text()), resolved


def _numbers(shrunk, pretrained, tmp_path, name, experiment, variant, edit):
    data = copy.deepcopy(shrunk)
    body = data["experiments"][experiment] = copy.deepcopy(data["experiments"][experiment])  # YAML merges share
    edit(body)
    text = yaml.safe_dump(data)
    draft = tmp_path / f"{name}.yaml"
    draft.write_text(text)
    run = next(e for e in spec.load(draft) if e.name == experiment).resolve(variant, "smoke")
    done = json.dumps(run, sort_keys=True)
    if done in _DONE:
        return _DONE[done]
    workdir = tmp_path / name
    shutil.copytree(pretrained, workdir)
    (workdir / "experiments.yaml").write_text(text)
    smoke_run(workdir, experiment, "--variant", variant, "--no-deps")
    out = [(r["summary"], r["curves"], r["evaluations"]) for r in stored_runs(workdir, experiment)]
    _DONE[done] = out
    return out


@pytest.mark.expensive
@pytest.mark.parametrize("job,block,key", KEYS)
def test_every_chapter3_job_key_changes_what_is_stored(job, block, key, pretrained, tmp_path):
    assert (job, block, key) in CHANGES, f"{job}: no change for {block}.{key} in tests/test_job_keys.py; add one"
    context, value = CHANGES[(job, block, key)]
    experiment, variant = EXPERIMENT[job]
    shrunk, resolved = _shrunk(pretrained, tmp_path, experiment, variant)
    effective = resolved["agent"]["params"] if block == "agent" else resolved["protocol"]

    def section(body):
        if block == "agent":
            body["agent"] = copy.deepcopy(body["agent"])
            return body["agent"].setdefault("params", {})
        body["protocol"] = copy.deepcopy(body.get("protocol") or {})
        return body["protocol"]

    def overrides(body):
        """The same block in the variants, their profiles and the profiles (conftest.shrink writes the
        variant's smoke profile), which must not override what the test sets."""
        variants = list((body.get("variants") or {}).values())
        nested = [p for v in variants for p in (v.get("profiles") or {}).values()]
        for v in [*variants, *nested, *(body.get("profiles") or {}).values()]:
            part = v.get(block, {}) or {}
            yield part.get("params", {}) if block == "agent" else part

    def base(body):
        """The run as shipped (shrunk), with KEY's effective value moved into the block the change edits."""
        body["variants"] = copy.deepcopy(body.get("variants"))
        body["profiles"] = copy.deepcopy(body.get("profiles"))
        if body["variants"]:  # only the variant run: another (the authors' networks, a stage-1 seed's) may
            body["variants"] = {variant: body["variants"][variant]}  # refuse the edited key (stage1_seed)
        if key in effective:
            section(body)[key] = effective[key]
        section(body).update(context)
        for part in overrides(body):
            for k in (key, *context):
                part.pop(k, None)

    def changed(body):
        base(body)
        section(body)[key] = value

    before = _numbers(shrunk, pretrained, tmp_path, "before", experiment, variant, base)
    after = _numbers(shrunk, pretrained, tmp_path, "after", experiment, variant, changed)
    assert before and before != after, f"{job}: changing {block}.{key} to {value!r} changed nothing"
