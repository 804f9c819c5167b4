"""Chapter 3 claims (and the LQR baseline's): pre-trained policies, stage 2 on Xi_plot, time responses.

Every claim that reads basis networks is checked once per stage-1 source: on the project's own
pre-training (id as is; variants ``reproduced``, ``case1``, ...), on the authors' published networks
(id + ``/authors``; variants ``authors``, ``case1-authors``, ...) and on the project's pre-training
with the best of 3 seeds per system kept (id + ``/selected``; ``selected``, ``case1-selected``, ...),
and on the same selection over the project's revised pre-training, L2 on mu's pre-activation and spread
starts (id + ``/spread``; ``spread``, ``case1-spread``, ...), see experiments.yaml.

Under the interval rule (claims/rule.py) a quantity is read over the seeds of its runs: stage 2 on
Xi_plot and the responses run noise seeds 0-2 (experiments.yaml; the figures draw seed 0), the project's
pre-training one seed per source, which is ``undecided`` whatever its value: one run cannot tell the
method from its seed. Numbers no training seed moves are ``exact`` tests, read as they are: the LQR
baseline, and the authors' published networks evaluated on the grid (3.3, 3.4 ``/authors``). The noise-
seed claims (3.10, 3.11) are shares of seeds with a Wilson interval.
"""

from __future__ import annotations

import functools

import numpy as np

from ..results import MissingRuns, Results, by_variant, require, variant_systems
from ..systems.xi_pendulum import GOOD_SCORE
from . import Measurement, claim
from .rule import SHARE_RANGE, exact, mean, share

GOOD = f"> {GOOD_SCORE:.0f}"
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
    runs = require(results, experiment, profile)
    if variant is not None:
        runs = by_variant(runs).get(variant)
        if not runs:
            raise MissingRuns([experiment], profile, results.source)
    return runs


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


def _test(name: str, run, value: float, threshold: float, sense: str, fixed: bool = False):
    """A test of one run's number: ``exact`` when no training seed moves it (``fixed``), else a one-seed
    mean (undecided by the rule)."""
    return exact(name, value, threshold, sense) if fixed else mean(name, {run.seed: value}, threshold, sense)


def _seeds(name: str, runs, value, threshold: float, sense: str):
    """A test of ``value(run)`` over every seed of a stage-2 experiment (its noise seeds)."""
    return mean(name, {r.seed: value(r) for r in runs}, threshold, sense)


def _fraction_seeds(name: str, runs, where, threshold: float, sense: str):
    """``_seeds`` of the share of good systems (``_good``, among those ``where`` selects): its interval cut
    to [0, 1] where the threshold lies inside."""
    values = {r.seed: _good(r, where=where)[0] for r in runs}
    return mean(name, values, threshold, sense, bounds=SHARE_RANGE if 0 < threshold < 1 else None)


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
    run = _one(results, "chapter3-policy-maps", profile, _v(stage1))
    mu0 = {k.split("/")[0]: v for k, v in run.summary.items() if k.endswith("mu_at_origin")}
    worst = max(mu0, key=lambda k: abs(mu0[k]))
    test = _test(f"max |mu_j*(0)| ({worst})", run, abs(mu0[worst]), 0.1, "<", fixed=stage1 == "authors")
    return Measurement((test,), "max |mu_j*(0)| < 0.1")


@stage1_claim(
    "3.4-near-own-system",
    "3.4",
    "Each pre-trained policy mu_j* does well (G > -2000) on the grid system nearest its own xi(j), and not everywhere",
    "Sec. 3.3, Fig. 3.4",
    ("chapter3-grid",),
)
def _c34a(results, profile, stage1):
    run = _one(results, "chapter3-grid", profile, _v(stage1))
    xi1, xi2, tests = run.axis("xi1"), run.axis("xi2"), []
    stage1_algo = {"reproduced": "naf", "authors": "naf-published", "selected": "naf-select", "spread": "naf-select"}[
        stage1
    ]
    for name, p in variant_systems(results, "3.4", profile, stage1_algo).items():  # each basis's own xi
        a, b = p["xi1"], p["xi2"]
        s = run.evaluation(f"score_{name}")
        near = np.argmin((xi1 - a) ** 2 + ((xi2 - b) / 45) ** 2)
        frac = float(np.mean(s > GOOD_SCORE))
        fixed = stage1 == "authors"
        tests += [
            _test(f"{name} G near", run, float(s[near]), GOOD_SCORE, ">", fixed),
            _test(f"{name} good", run, frac, 1.0, "<", fixed),
        ]
    return Measurement(tuple(tests), f"every G near {GOOD} and every good fraction < 1")


@stage1_claim(
    "3.4-large-xi2",
    "3.4",
    "mu_3* .. mu_8* do well where xi2 > 35 (at least 90% of those systems)",
    "Sec. 3.3.1, Fig. 3.4",
    ("chapter3-grid",),
)
def _c34b(results, profile, stage1):
    run = _one(results, "chapter3-grid", profile, _v(stage1))
    fr = {
        f"{n} good where xi2 > 35": _good(run, f"score_{n}", lambda a, b: b > 35)[0]
        for n in ("v3", "v4", "v5", "v6", "v7", "v8")
    }
    tests = tuple(_test(k, run, v, 0.9, ">=", fixed=stage1 == "authors") for k, v in fr.items())
    return Measurement(tests, "every value >= 0.9")


# -- stage 2 on Xi_plot ----------------------------------------------------------------------------
def _fractions(results, profile, stage1: str, cases: dict[str, str], threshold: float, sense: str):
    runs, missing = _some(results, profile, {n: (e, _v(stage1)) for n, e in cases.items()})
    tests = tuple(_fraction_seeds(f"{n} good fraction", rs, None, threshold, sense) for n, rs in runs.items())
    return tests, missing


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
    runs = _all(results, "chapter3-case2", profile, _v(stage1))
    tests = (
        _fraction_seeds("good where xi2 < 10", runs, lambda a, b: b < 10, 0.2, "<="),
        _fraction_seeds("good where xi2 >= 10", runs, lambda a, b: b >= 10, 0.9, ">="),
    )
    return Measurement(tests, "xi2 < 10: <= 0.2; xi2 >= 10: >= 0.9")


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
    runs = _all(results, "chapter3-response", profile, _v(stage1, "case1"))
    return Measurement((_seeds("||x|| at the end", runs, _end, SETTLED, "<"),), "< 0.05")


@stage1_claim(
    "3.8-case2-does-not",
    "3.8",
    "Case 2 does not stabilise xi = (0.95, 5.5) (||x_1000|| >= 0.05)",
    "Fig. 3.8",
    ("chapter3-response",),
    control="3.7-case1-stabilises",
)
def _c38(results, profile, stage1):
    runs = _all(results, "chapter3-response", profile, _v(stage1, "case2"))
    return Measurement((_seeds("||x|| at the end", runs, _end, SETTLED, ">="),), ">= 0.05")


@stage1_claim(
    "3.9-q12-fails-large-xi2",
    "3.9",
    "{Q1, Q2} fails where xi2 > 35 (at most 20% good there)",
    "Fig. 3.9a",
    ("chapter3-set-q12",),
    control="3.9-q124-everywhere",
)
def _c39a(results, profile, stage1):
    runs = _all(results, "chapter3-set-q12", profile, _v(stage1))
    test = _fraction_seeds("good where xi2 > 35", runs, lambda a, b: b > 35, 0.2, "<=")
    return Measurement((test,), "<= 0.2")


@stage1_claim(
    "3.9-q124-everywhere",
    "3.9",
    "{Q1, Q2, Q4} does well on every system of Xi_plot",
    "Fig. 3.9b",
    ("chapter3-set-q124",),
)
def _c39b(results, profile, stage1):
    runs = _all(results, "chapter3-set-q124", profile, _v(stage1))
    return Measurement((_fraction_seeds("good fraction", runs, None, 1.0, ">="),), "== 1")


@stage1_claim(
    "3.9-all8-except-one",
    "3.9",
    "All 8 basis functions do well everywhere except at (0.95, 5.5)",
    "Fig. 3.9c",
    ("chapter3-set-all8",),
)
def _c39c(results, profile, stage1):
    runs = _all(results, "chapter3-set-all8", profile, _v(stage1))

    def fails(run, here: bool) -> int:
        bad = run.evaluation("score") <= GOOD_SCORE
        at = np.isclose(run.axis("xi1"), 0.95) & np.isclose(run.axis("xi2"), 5.5)
        return int(bad[at if here else ~at].sum())

    tests = (
        _seeds("fails at (0.95, 5.5)", runs, lambda r: fails(r, True), 1, ">="),
        _seeds("fails elsewhere", runs, lambda r: fails(r, False), 0, "<="),
    )
    return Measurement(tests, "fails at (0.95, 5.5) == 1 and elsewhere == 0")


# -- time-varying systems and plain NAF ------------------------------------------------------------
def _share(name: str, runs, passes):
    """The share of the runs (noise seeds) for which ``passes(steps, norms)`` holds, at least SHARE (Wilson)."""
    return share(name, {r.seed: bool(passes(*r.curve("norm"))) for r in runs}, SHARE, ">=")


@stage1_claim(
    "3.10-adapts-rising",
    "3.10",
    f"With xi2 rising 5 -> 50, stage 2 ends stabilised (||x_1000|| < 0.05) on at least {SHARE:.0%} of the noise seeds",
    "Sec. 3.3.2, Fig. 3.10",
    ("chapter3-varying",),
)
def _c310(results, profile, stage1):
    runs = _all(results, "chapter3-varying", profile, _v(stage1, "rising"))
    test = _share("share of seeds ending below 0.05", runs, lambda k, norm: norm[-1] < SETTLED)
    return Measurement((test,), f">= {SHARE}")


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
    runs = _all(results, "chapter3-varying", profile, _v(stage1, "falling"))
    return Measurement((_share("share of seeds leaving and returning", runs, _leaves_and_returns),), f">= {SHARE}")


@claim(
    "3.12-plain-naf-fails",
    "3.12",
    "Plain NAF without pre-training does not stabilise (0.95, 5.5) within 1000 steps (||x_1000|| >= 0.05)",
    "Sec. 3.3.3, Fig. 3.12",
    ("chapter3-plain-naf",),
    control="3.4-near-own-system",
)
def _c312(results, profile):
    run = _one(results, "chapter3-plain-naf", profile, "scratch")
    return Measurement((_test("||x|| at the end", run, _end(run), SETTLED, ">="),), ">= 0.05")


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
    runs, missing = _some(results, profile, {v: ("chapter3-plain-naf", _v(stage1, v)) for v in ("rising", "falling")})
    tests = tuple(_seeds(f"{v}: ||x|| at the end", rs, _end, SETTLED, ">=") for v, rs in runs.items())
    return Measurement(tests, "every value >= 0.05", missing=missing)
