"""Chapter 3 claims (and the LQR baseline's): pre-trained policies, stage 2 on Xi_plot, time responses.

Every claim that reads basis networks is checked once per stage-1 source: on the project's own
pre-training (id as is; variants ``reproduced``, ``case1``, ...), on the authors' published networks
(id + ``/authors``; variants ``authors``, ``case1-authors``, ...) and on the project's pre-training
with the best of 3 seeds per system kept (id + ``/selected``; ``selected``, ``case1-selected``, ...),
and on the same selection over the project's revised pre-training, L2 on mu's pre-activation and spread
starts (id + ``/spread``; ``spread``, ``case1-spread``, ...), see experiments.yaml.

How stage-1 and noise seeds combine (issue 44, fixed before the runs that judge it). A trained source
(the project's pre-training, ``/selected``, ``/spread``) is read over its 4 independent stage-1 seeds
(variants ``reproduced``, ``reproduced-s1`` .. ``-s3``; a selection's seed k competes its own pre-training
seeds 3k .. 3k + 2): the unit is the stage-1 seed, and a unit's value is the mean over its noise seeds
(which are drawn independently for each stage-1 seed, jobs/chapter3.py), so noise seeds never pose as
independent stage-1 seeds. The authors' networks are one stage 1: their noise seeds are the units.
Numbers no seed moves are ``exact`` tests, read as they are: the LQR baseline, and the authors' published
networks evaluated on the grid (3.3, 3.4 ``/authors``). Figs 3.10/3.11 are shares of seeds meeting a
condition: for the authors' networks a share of 16 noise seeds (Wilson), for a trained source the mean
over its stage-1 seeds of each one's share of its noise seeds (a t interval cut to [0, 1]).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..results import MissingRuns, Results, by_variant, require, variant_runs, variant_systems
from ..systems.xi_pendulum import GOOD_SCORE
from .rule import SHARE_RANGE, exact, mean, share
from .verdicts import Measurement, claim

GOOD = f"> {GOOD_SCORE:.0f}"
TRAINED = ("reproduced", "selected", "spread")  # the sources a training seed moves (algorithms/chapter3.py)
SETTLED = 0.05  # ||x|| below which the state is at x* (Figs 3.7-3.14)
SHARE = 0.8  # Figs 3.10/3.11 show one run; the claims ask this share of the noise seeds (fixed before the runs)
SOURCES = {
    "reproduced": "the project's pre-training",
    "authors": "the authors' published networks",
    "selected": "the project's pre-training, best of 3 seeds per system",
    "spread": "the project's pre-training with L2 on mu and spread starts, best of 3 seeds per system",
}


def _v(stage1: str, base: str | None = None) -> str:
    """The variant of a stage-1 source: ``reproduced`` / ``authors`` / ``selected`` / ``spread``, or
    ``case1`` / ``case1-authors`` / ``case1-selected`` / ``case1-spread``."""
    if base is None:
        return stage1
    return base if stage1 == "reproduced" else f"{base}-{stage1}"


def stage1_claim(
    id: str, figure: str, text: str, source: str, experiments: tuple[str, ...], control: str | None = None
):
    """Register ``fn(results, profile, stage1)`` as one claim per stage-1 source; the control of
    each is the control's claim on the same source."""

    def register(fn):
        for stage1, what in SOURCES.items():
            suffix = "" if stage1 == "reproduced" else "/" + stage1
            claim(
                id + suffix,
                figure,
                f"{text} [stage 1: {what}]",
                source,
                experiments,
                control=None if control is None else control + suffix,
                chapter=3,
            )(functools.partial(fn, stage1=stage1))
        return fn

    return register


def _all(results: Results, experiment: str, profile: str, variant: str | None = None):
    """The runs (seeds) of an experiment or of one of its variants; MissingRuns if absent."""
    return (
        require(results, experiment, profile)
        if variant is None
        else variant_runs(results, profile, experiment, variant)[0]
    )


class Units(dict):
    """{unit: its runs}, and ``missing``: the stage-1 seeds' variants declared without runs (the claim is
    then partial: measured on part of its stage-1 seeds)."""

    missing: tuple[str, ...] = ()


def _units(results: Results, experiment: str, profile: str, stage1: str, base: str | None = None) -> Units:
    """The runs a source's claim reads, by unit: for a trained source {"stage-1 seed k": its runs} over the
    variants ``_v(stage1, base)`` and ``..-s1``, ``-s2``, ... (those the profile runs); for the authors'
    networks {noise seed: [run]}. MissingRuns when the source's first variant has none."""
    first = _v(stage1, base)
    runs = _all(results, experiment, profile, first)
    if stage1 not in TRAINED:
        return Units({r.seed: [r] for r in runs})
    exp, grouped = results.catalog[experiment], by_variant(require(results, experiment, profile))
    out, missing, k = Units({"stage-1 seed 0": runs}), [], 1
    while f"{first}-s{k}" in exp.variant_names:
        name = f"{first}-s{k}"
        if grouped.get(name):
            out[f"stage-1 seed {k}"] = grouped[name]
        elif exp.resolve(name, profile)["seeds"]:  # declared at this profile (none at smoke)
            missing.append(f"{experiment}/{name}")
        k += 1
    out.missing = tuple(missing)
    return out


def _over_units(units: dict, value) -> dict:
    """Per unit: the mean of ``value(run)`` over its runs (its noise seeds)."""
    return {u: float(np.mean([value(r) for r in runs])) for u, runs in units.items()}


def _one(results: Results, experiment: str, profile: str, variant: str | None = None):
    """The (single-seed) run of an experiment or of one of its variants; MissingRuns if absent."""
    return _all(results, experiment, profile, variant)[0]


def _some(results: Results, profile: str, parts: dict[str, tuple[str, str | None]]):
    """The runs (every seed) of the parts that exist and the names of those that do not; MissingRuns if none
    exists."""
    found, missing = {}, []
    for name, (experiment, variant) in parts.items():
        try:
            found[name] = _all(results, experiment, profile, variant)
        except MissingRuns:
            missing.append(name)
    if not found:
        raise MissingRuns(sorted({e for e, _ in parts.values()}), profile, results.source)
    return found, tuple(missing)


def _good(run, metric="score", where=None) -> tuple[float, int]:
    """Share of the grid systems with G > -2000 (of those ``where`` selects), and how many were counted."""
    s = run.evaluation(metric)
    mask = np.ones(len(s), bool) if where is None else where(run.axis("xi1"), run.axis("xi2"))
    return (float(np.mean(s[mask] > GOOD_SCORE)) if mask.any() else float("nan")), int(mask.sum())


def _end(run) -> float:
    """||x|| at the last step of a traced run."""
    return float(run.values("norm")[-1])


def _seeds(name: str, units: dict, value, threshold: float, sense: str, within=None):
    """A test of ``value(run)`` over a source's units (``_units``: stage-1 seeds, or noise seeds); ``within``:
    the quantity's range (rule.mean)."""
    return mean(name, _over_units(units, value), threshold, sense, within=within)


def _fraction_seeds(name: str, units: dict, where, threshold: float, sense: str):
    """``_seeds`` of the share of good systems (``_good``, among those ``where`` selects), a quantity in
    [0, 1]: its interval cut to the range where the threshold lies inside, an edge where it is an end."""
    return _seeds(name, units, lambda r: _good(r, where=where)[0], threshold, sense, within=SHARE_RANGE)


# -- the classical baseline (beyond the dissertation) ------------------------------------------------
@claim(
    "lqr-identification-error",
    "lqr",
    "Identification error degrades a model-based design: an LQR designed on one nominal model does "
    "well (G > -2000) on fewer Xi_plot systems than an LQR matched to each system",
    "Sec. 3.1 premise, tested on the classical baseline",
    ("chapter3-lqr",),
)
def _lqr_identification_error(results, profile):
    runs, missing = _some(
        results, profile, {"nominal": ("chapter3-lqr", "nominal"), "matched": ("chapter3-lqr", "matched")}
    )
    values = {f"{n} good fraction": r[0].summary["good_fraction"] for n, r in runs.items()}
    tests = (
        ()
        if missing
        else (
            exact(
                "matched - nominal good fraction",
                values["matched good fraction"] - values["nominal good fraction"],
                0.0,
                ">",
            ),
        )
    )
    return Measurement(tests, "nominal < matched (the LQR is exact: no seed)", values, missing=missing)


@claim(
    "lqr-not-everywhere",
    "lqr",
    "No saturated linear controller does well on all of Xi_plot from (pi, 0): even the matched LQR "
    "fails, and only where xi2 < 10, which is what the learned controllers of Chapter 3 must do better",
    "beyond the dissertation",
    ("chapter3-lqr",),
)
def _lqr_not_everywhere(results, profile):
    matched = _one(results, "chapter3-lqr", profile, "matched")
    s, xi2 = matched.evaluation("score"), matched.axis("xi2")
    bad = s <= GOOD_SCORE
    worst_bad_xi2 = float(xi2[bad].max()) if bad.any() else float("nan")
    return Measurement(
        (exact("systems failed", int(bad.sum()), 0, ">"), exact("largest xi2 failed", worst_bad_xi2, 10.0, "<")),
        "systems failed > 0 and largest xi2 failed < 10 (exact: no seed)",
        {"of": len(s)},
    )


# -- stage 1: the pre-trained networks -------------------------------------------------------------
@stage1_claim(
    "3.3-actions-near-zero",
    "3.3",
    "All 8 pre-trained policies give actions near 0 at the target x* = 0 (|mu_j*(0)| < 0.1)",
    "Sec. 3.3",
    ("chapter3-policy-maps",),
)
def _c33(results, profile, stage1):
    units = _units(results, "chapter3-policy-maps", profile, stage1)

    def worst(run) -> float:
        return max(abs(v) for k, v in run.summary.items() if k.endswith("mu_at_origin"))

    if stage1 not in TRAINED:
        (run,) = units[0]
        return Measurement(
            (exact("max_j |mu_j*(0)|", worst(run), 0.1, "<"),), "max |mu_j*(0)| < 0.1", missing=units.missing
        )
    return Measurement((_seeds("max_j |mu_j*(0)|", units, worst, 0.1, "<"),), "max |mu_j*(0)| < 0.1, per stage-1 seed")


def _source_test(name: str, units: dict, stage1: str, value, threshold: float, sense: str, within=None):
    """One number per run: ``exact`` for the authors' networks on the grid (no seed moves it), else a mean
    over the stage-1 seeds."""
    if stage1 not in TRAINED:
        (run,) = next(iter(units.values()))
        return exact(name, value(run), threshold, sense)
    return _seeds(name, units, value, threshold, sense, within)


@stage1_claim(
    "3.4-near-own-system",
    "3.4",
    "Each pre-trained policy mu_j* does well (G > -2000) on the grid system nearest its own xi(j), and not everywhere",
    "Sec. 3.3, Fig. 3.4",
    ("chapter3-grid",),
)
def _c34a(results, profile, stage1):
    units = _units(results, "chapter3-grid", profile, stage1)
    stage1_algo = {"reproduced": "naf", "authors": "naf-published", "selected": "naf-select", "spread": "naf-select"}[
        stage1
    ]
    tests = []
    for name, p in variant_systems(results, "3.4", profile, stage1_algo).items():  # each basis's own xi

        def near(run, name=name, a=p["xi1"], b=p["xi2"]) -> float:
            xi1, xi2 = run.axis("xi1"), run.axis("xi2")
            return float(run.evaluation(f"score_{name}")[np.argmin((xi1 - a) ** 2 + ((xi2 - b) / 45) ** 2)])

        def frac(run, name=name) -> float:
            return float(np.mean(run.evaluation(f"score_{name}") > GOOD_SCORE))

        tests += [
            _source_test(f"{name} G near", units, stage1, near, GOOD_SCORE, ">"),
            _source_test(f"{name} good", units, stage1, frac, 1.0, "<", SHARE_RANGE),
        ]
    return Measurement(tuple(tests), f"every G near {GOOD} and every good fraction < 1", missing=units.missing)


@stage1_claim(
    "3.4-large-xi2",
    "3.4",
    "mu_3* .. mu_8* do well where xi2 > 35 (at least 90% of those systems)",
    "Sec. 3.3.1, Fig. 3.4",
    ("chapter3-grid",),
)
def _c34b(results, profile, stage1):
    units = _units(results, "chapter3-grid", profile, stage1)
    tests = tuple(
        _source_test(
            f"{n} good where xi2 > 35",
            units,
            stage1,
            lambda r, n=n: _good(r, f"score_{n}", lambda a, b: b > 35)[0],
            0.9,
            ">=",
            SHARE_RANGE,
        )
        for n in ("v3", "v4", "v5", "v6", "v7", "v8")
    )
    return Measurement(tests, "every value >= 0.9", missing=units.missing)


# -- stage 2 on Xi_plot ----------------------------------------------------------------------------
def _fractions(results, profile, stage1: str, cases: dict[str, str], threshold: float, sense: str):
    found, missing = {}, []
    for n, e in cases.items():
        try:
            found[n] = _units(results, e, profile, stage1)
            missing.extend(found[n].missing)
        except MissingRuns:
            missing.append(n)
    if not found:
        raise MissingRuns(sorted(cases.values()), profile, results.source)
    tests = tuple(_fraction_seeds(f"{n} good fraction", us, None, threshold, sense) for n, us in found.items())
    return tests, tuple(missing)


@stage1_claim(
    "3.6-cases-1-5-everywhere",
    "3.6",
    "Cases 1 and 5 do well on every system of Xi_plot",
    "Sec. 3.3.1, Fig. 3.6",
    ("chapter3-case1", "chapter3-case5"),
)
def _c36a(results, profile, stage1):
    tests, missing = _fractions(
        results, profile, stage1, {"case 1": "chapter3-case1", "case 5": "chapter3-case5"}, 1.0, ">="
    )
    return Measurement(tests, "every good fraction == 1", missing=missing)


@stage1_claim(
    "3.6-case2-small-xi2",
    "3.6",
    "Case 2 ({Q5..Q8}) fails where xi2 < 10 (at most 20% good there) and does well elsewhere (at least 90%)",
    "Sec. 3.3.1, Fig. 3.6",
    ("chapter3-case2",),
)
def _c36b(results, profile, stage1):
    units = _units(results, "chapter3-case2", profile, stage1)
    tests = (
        _fraction_seeds("good where xi2 < 10", units, lambda a, b: b < 10, 0.2, "<="),
        _fraction_seeds("good where xi2 >= 10", units, lambda a, b: b >= 10, 0.9, ">="),
    )
    return Measurement(tests, "xi2 < 10: <= 0.2; xi2 >= 10: >= 0.9", missing=units.missing)


@stage1_claim(
    "3.6-cases-3-4-fail-somewhere",
    "3.6",
    "Cases 3 and 4 fail on some systems (good fraction < 1)",
    "Sec. 3.3.1, Fig. 3.6",
    ("chapter3-case3", "chapter3-case4"),
    control="3.6-cases-1-5-everywhere",
)
def _c36c(results, profile, stage1):
    tests, missing = _fractions(
        results, profile, stage1, {"case 3": "chapter3-case3", "case 4": "chapter3-case4"}, 1.0, "<"
    )
    return Measurement(tests, "every good fraction < 1", missing=missing)


@stage1_claim(
    "3.7-case1-stabilises",
    "3.7",
    "Case 1 stabilises xi = (0.95, 5.5) at x* (||x_1000|| < 0.05)",
    "Fig. 3.7",
    ("chapter3-response",),
)
def _c37(results, profile, stage1):
    units = _units(results, "chapter3-response", profile, stage1, "case1")
    return Measurement((_seeds("||x|| at the end", units, _end, SETTLED, "<"),), "< 0.05", missing=units.missing)


@stage1_claim(
    "3.8-case2-does-not",
    "3.8",
    "Case 2 does not stabilise xi = (0.95, 5.5) (||x_1000|| >= 0.05)",
    "Fig. 3.8",
    ("chapter3-response",),
    control="3.7-case1-stabilises",
)
def _c38(results, profile, stage1):
    units = _units(results, "chapter3-response", profile, stage1, "case2")
    return Measurement((_seeds("||x|| at the end", units, _end, SETTLED, ">="),), ">= 0.05", missing=units.missing)


@stage1_claim(
    "3.9-q12-fails-large-xi2",
    "3.9",
    "{Q1, Q2} fails where xi2 > 35 (at most 20% good there)",
    "Fig. 3.9a",
    ("chapter3-set-q12",),
    control="3.9-q124-everywhere",
)
def _c39a(results, profile, stage1):
    units = _units(results, "chapter3-set-q12", profile, stage1)
    test = _fraction_seeds("good where xi2 > 35", units, lambda a, b: b > 35, 0.2, "<=")
    return Measurement((test,), "<= 0.2", missing=units.missing)


@stage1_claim(
    "3.9-q124-everywhere",
    "3.9",
    "{Q1, Q2, Q4} does well on every system of Xi_plot",
    "Fig. 3.9b",
    ("chapter3-set-q124",),
)
def _c39b(results, profile, stage1):
    units = _units(results, "chapter3-set-q124", profile, stage1)
    return Measurement((_fraction_seeds("good fraction", units, None, 1.0, ">="),), "== 1", missing=units.missing)


@stage1_claim(
    "3.9-all8-except-one",
    "3.9",
    "All 8 basis functions do well everywhere except at (0.95, 5.5)",
    "Fig. 3.9c",
    ("chapter3-set-all8",),
)
def _c39c(results, profile, stage1):
    units = _units(results, "chapter3-set-all8", profile, stage1)

    def fails(run, here: bool) -> int:
        bad = run.evaluation("score") <= GOOD_SCORE
        at = np.isclose(run.axis("xi1"), 0.95) & np.isclose(run.axis("xi2"), 5.5)
        return int(bad[at if here else ~at].sum())

    tests = (
        _seeds("fails at (0.95, 5.5)", units, lambda r: fails(r, True), 1, ">=", within=(0, 1)),
        _seeds("fails elsewhere", units, lambda r: fails(r, False), 0, "<=", within=(0, math.inf)),
    )
    return Measurement(tests, "fails at (0.95, 5.5) == 1 and elsewhere == 0", missing=units.missing)


# -- time-varying systems and plain NAF ------------------------------------------------------------
def _share(name: str, units: dict, stage1: str, passes):
    """The share of runs for which ``passes(steps, norms)`` holds, at least SHARE: of the authors' noise
    seeds (Wilson), or per stage-1 seed of its noise seeds, their mean over the stage-1 seeds (t, cut to [0, 1])."""
    ok = lambda r: float(bool(passes(*r.curve("norm"))))  # noqa: E731
    if stage1 not in TRAINED:
        return share(name, {u: bool(ok(r)) for u, (r,) in units.items()}, SHARE, ">=")
    return mean(name, _over_units(units, ok), SHARE, ">=", bounds=SHARE_RANGE)


def _grows_then_learns(k, norm) -> bool:
    """Fig. 3.10's text: ||x|| grows above 0.05 after k = 200 (the noise switches back on) and stage 2 then
    learns w: at or above 0.05 somewhere at k >= 200, below it at the end (changed 2026-12-23, issue 43:
    the check read only the end, and passed runs that never left 0.05, max 0.041 over 10 seeds)."""
    after = norm[k >= 200]
    if not len(after):
        raise ValueError("the 'norm' curve has no step at k >= 200")
    return after.max() >= SETTLED and norm[-1] < SETTLED


@stage1_claim(
    "3.10-adapts-rising",
    "3.10",
    f"With xi2 rising 5 -> 50, ||x|| grows above 0.05 after k = 200 and stage 2 learns w back to the target "
    f"(||x_1000|| < 0.05), on at least {SHARE:.0%} of the seeds",
    "Sec. 3.3.2, Fig. 3.10",
    ("chapter3-varying",),
)
def _c310(results, profile, stage1):
    units = _units(results, "chapter3-varying", profile, stage1, "rising")
    test = _share("share of seeds leaving after k = 200 and ending below 0.05", units, stage1, _grows_then_learns)
    return Measurement((test,), f">= {SHARE}", missing=units.missing)


def _leaves_and_returns(k, norm) -> bool:
    mid = norm[(k >= 200) & (k <= 700)]
    if not len(mid):
        raise ValueError("the 'norm' curve has no step in [200, 700]")
    return mid.max() >= SETTLED and norm[-1] < SETTLED


@stage1_claim(
    "3.11-leaves-and-returns",
    "3.11",
    f"With xi2 falling 50 -> 5, ||x|| exceeds 0.05 between k = 200 and "
    f"700, then returns below it, on at least {SHARE:.0%} of the noise seeds",
    "Sec. 3.3.2, Fig. 3.11",
    ("chapter3-varying",),
)
def _c311(results, profile, stage1):
    units = _units(results, "chapter3-varying", profile, stage1, "falling")
    return Measurement(
        (_share("share of seeds leaving and returning", units, stage1, _leaves_and_returns),),
        f">= {SHARE}",
        missing=units.missing,
    )


@claim(
    "3.12-plain-naf-fails",
    "3.12",
    "Plain NAF without pre-training does not stabilise (0.95, 5.5) within 1000 steps (||x_1000|| >= 0.05)",
    "Sec. 3.3.3, Fig. 3.12",
    ("chapter3-plain-naf",),
    control="3.4-near-own-system",
)
def _c312(results, profile):
    runs = _all(results, "chapter3-plain-naf", profile, "scratch")  # no stage 1: its seeds are the units
    return Measurement((_seeds("||x|| at the end", {r.seed: [r] for r in runs}, _end, SETTLED, ">="),), ">= 0.05")


@stage1_claim(
    "3.13-3.14-plain-naf-does-not-adapt",
    "3.13",
    "Plain NAF started from theta_Q2 (xi2 rising) and "
    "from theta_Q4 (xi2 falling) does not adapt: not stabilised at k = 1000",
    "Sec. 3.3.3, Figs 3.13/3.14",
    ("chapter3-plain-naf",),
    control="3.4-near-own-system",
)
def _c313(results, profile, stage1):
    found, missing = {}, []
    for v in ("rising", "falling"):
        try:
            found[v] = _units(results, "chapter3-plain-naf", profile, stage1, v)
            missing.extend(found[v].missing)
        except MissingRuns:
            missing.append(v)
    if not found:
        raise MissingRuns(["chapter3-plain-naf"], profile, results.source)
    tests = tuple(_seeds(f"{v}: ||x|| at the end", us, _end, SETTLED, ">=") for v, us in found.items())
    return Measurement(tests, "every value >= 0.05", missing=tuple(missing))
