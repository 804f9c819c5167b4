"""Chapter 4 claims: networked control under random delays (Figs 4.6-4.16), from stored learning curves.

Every comparison is on one scale: the average latest-state reward (4.11) (pendulum) or (4.13) (Lorenz,
on x_k = [x1, x2, 0.1 x3]) of the evaluation rollout from [pi, 0] / [9, -9, 18] (``average_latest_reward``),
whatever the state kind or tau, because (4.12)/(4.15)/(4.17) add terms that grow with tau and s. A run's
final value is its mean over the last ``LAST`` evaluations (episodes); the per-seed final values are read by
the interval rule of claims/rule.py. "Ends clearly below" is a Welch interval of the difference above 0
(before the rule it was "by more than the two standard deviations together", a stand-in for it).

The thresholds were set before any quick or paper run, from rollouts of fixed controllers through the
same environments (no learning), with no delays unless said: the pendulum left hanging (u = 0) scores
-9.87; an energy-pumping swing-up with a PD catch (|u| <= 2) -2.63, and the same controller under the
random delays -9.29 (it never catches the pendulum); the uncontrolled Lorenz system -28.25.
"""

from __future__ import annotations

import numpy as np

from ..results import MissingRuns, feeding, last_means, require, variant_runs
from .rule import difference, mean, share
from .verdicts import Measurement, claim, per_seed

LAST = 50  # episodes at the end of a run that make its final value
METRIC = "average_latest_reward"
LEARNS = {
    "pendulum": -4.0,  # swings up and holds within ~ a third of the episode (hand swing-up: -2.63)
    "lorenz": -10.0,
}  # about a third of the uncontrolled system's -28.25 or better
MARGIN = {"pendulum": 1.0, "lorenz": 3.0}  # "reaches the level of": at most this much below it
SETTLE_S = 5.0  # the time response is judged over its last 5 s
SETTLED = {
    "pendulum": 0.1,  # max ||[x1, x2]|| (angle wrapped) over the last 5 s
    "lorenz": 0.5,
}  # max distance from its own mean over the last 5 s (an equilibrium, unknown)
SHARE = 2 / 3  # a time-response claim holds when at least this share of the seeds settle
DELTA = 2.0**-4  # sampling period: the recorded trajectories are one point per period
# The same claims at 2000 episodes (id suffix /2000ep): the episode count is the project's reading of a lost
# axis (docs/choices.md); these show what the choice does, against the same thresholds.
EP2000, SEC2000 = "/2000ep", "beyond the dissertation: 2000 episodes, Fig. "  # id suffix, source


def _plant(runs) -> str:
    return "lorenz" if runs[0].system.get("name") == "ncs-lorenz" else "pendulum"


def final(runs) -> dict[int, float]:
    """Per seed: the run's mean ``METRIC`` over its last LAST evaluations."""
    return per_seed(runs, last_means(runs, METRIC, LAST))


def _learns_test(name: str, runs):
    return mean(f"{name} final", final(runs), LEARNS[_plant(runs)], ">=")


def _learns(name: str, runs) -> Measurement:
    return Measurement((_learns_test(name, runs),), f"final >= {LEARNS[_plant(runs)]}")


def _below(low_name: str, low, high_name: str, high):
    """The test that group ``low`` ends below ``high``: high - low > 0 (Welch)."""
    return difference(f"{high_name} - {low_name}", final(high), final(low), 0.0, ">")


# -- Figs 4.6 and 4.9: the latest state only, no delays vs random delays ----------------------------------


def _no_delay_learns(experiment):
    def check(results, profile):
        (runs,) = variant_runs(results, profile, experiment, "no-delay")
        return _learns("no delays", runs)

    return check


def _delays_fail(experiment):
    def check(results, profile):
        nd, d = variant_runs(results, profile, experiment, "no-delay", "delays")
        return Measurement((_below("delays", d, "no delays", nd),), "no delays - delays > 0")

    return check


for _fig, _exp, _plant_name, _sec in (
    ("4.6", "chapter4-pendulum-latest", "pendulum", "Sec. 4.3.1, Fig. 4.6"),
    ("4.9", "chapter4-lorenz-latest", "Lorenz", "Sec. 4.3.1, Fig. 4.9"),
):
    claim(
        f"{_fig}-no-delay-learns",
        _fig,
        f"{_plant_name}, latest state only, no delays: the policy learns (final average reward (4.11)/(4.13) "
        f"at least {LEARNS[_plant_name.lower()]})",
        _sec,
        experiments=(_exp,),
    )(_no_delay_learns(_exp))
    claim(
        f"{_fig}-delays-fail",
        _fig,
        f"{_plant_name}, latest state only, random delays: it ends clearly below the no-delay policy (the "
        f"difference's interval above 0)",
        _sec,
        experiments=(_exp,),
        control=f"{_fig}-no-delay-learns",
    )(_delays_fail(_exp))


# -- Figs 4.7 and 4.10: the extended state under delays reaches the no-delay level ----------------------


def _extended_reaches(extended, latest):
    def check(results, profile):
        ext = results.runs(extended, profile)
        if not ext:
            raise MissingRuns([extended], profile, results.source)
        (nd,) = variant_runs(results, profile, latest, "no-delay")
        plant = _plant(ext)
        test = difference("extended - latest no delays", final(ext), final(nd), -MARGIN[plant], ">=")
        return Measurement((test,), f"extended - no delays >= -{MARGIN[plant]}")

    return check


for _fig, _suffix, _ext, _lat, _name, _sec in (
    ("4.7", "", "chapter4-pendulum-extended", "chapter4-pendulum-latest", "Pendulum", "Sec. 4.3.1, Fig. 4.7"),
    ("4.10", "", "chapter4-lorenz-extended", "chapter4-lorenz-latest", "Lorenz", "Sec. 4.3.1, Fig. 4.10"),
    ("4.7", EP2000, "chapter4-pendulum-extended-2000ep", "chapter4-pendulum-latest", "Pendulum", SEC2000 + "4.7"),
):
    claim(
        f"{_fig}-extended-learns{_suffix}",
        _fig,
        f"{_name} under random delays with the extended state (tau = 10) reaches the no-delay latest-state level "
        f"(at most {MARGIN[_name.lower()]} below it, on (4.11)/(4.13))",
        _sec,
        experiments=(_ext, _lat),
    )(_extended_reaches(_ext, _lat))


# -- Figs 4.8, 4.11, 4.14, 4.16: the time response of the learned policy ends at an equilibrium -----------


def settle_distance(run) -> float:
    """Over the last SETTLE_S of the stored response: the pendulum's max ||[x1, x2]|| (angle wrapped), or the
    Lorenz state's max distance from its own mean there (the equilibrium it settles at is not known)."""
    n = len([k for k in run.metrics if k.startswith("state")])
    if not n:
        raise ValueError(f"{run.experiment}/{run.variant} seed {run.seed} has no stored time response")
    episode = run.axis("episode")
    x = np.stack([run.evaluation(f"state{j}") for j in range(n)], -1)[episode == 0]
    tail = x[-round(SETTLE_S / DELTA) :]
    if run.system.get("name") == "ncs-lorenz":
        return float(np.linalg.norm(tail - tail.mean(0), axis=1).max())
    return float(np.linalg.norm(tail, axis=1).max())


def _settles(experiment, variant):
    def check(results, profile):
        runs = [r for r in results.runs(experiment, profile) if variant is None or r.variant == variant]
        if not runs:
            raise MissingRuns([experiment], profile, results.source)
        plant = _plant(runs)
        d = {r.seed: settle_distance(r) for r in runs}
        test = share("share of seeds settled", {s: v <= SETTLED[plant] for s, v in d.items()}, SHARE, ">=")
        return Measurement(
            (test,),
            f"share of seeds with distance <= {SETTLED[plant]} over the last {SETTLE_S:g} s >= {SHARE:.2f}",
            {f"seed {s} distance": v for s, v in d.items()},
        )

    return check


for _fig, _suffix, _exp, _var, _what in (
    ("4.8", "", "chapter4-pendulum-extended", None, "pendulum, extended state: ends at [0, 0]"),
    ("4.11", "", "chapter4-lorenz-extended", None, "Lorenz, extended state: settles at an equilibrium"),
    ("4.14", "", "chapter4-pendulum-output", "s2", "pendulum, output-based s = 2: ends at [0, 0]"),
    ("4.16", "", "chapter4-lorenz-output", "s3", "Lorenz, output-based s = 3: settles at an equilibrium"),
    ("4.8", EP2000, "chapter4-pendulum-extended-2000ep", None, "pendulum, extended state, 2000 episodes"),
    ("4.14", EP2000, "chapter4-pendulum-output-2000ep", "s2", "pendulum, output-based s = 2, 2000 episodes"),
):
    claim(
        f"{_fig}-response-settles{_suffix}",
        _fig,
        f"The time response of the learned policy ({_what}): over the last {SETTLE_S:g} s the "
        f"{'state norm' if 'pendulum' in _what else 'distance from its mean'} stays below "
        f"{SETTLED['pendulum' if 'pendulum' in _what else 'lorenz']} for at least two thirds of the seeds",
        f"Sec. 4.3, Fig. {_fig}",
        experiments=(_exp,),
    )(_settles(_exp, _var))


# -- Fig. 4.12: the number of past actions -----------------------------------------------------------------


def _tau_runs(results, profile, experiment):
    return dict(
        zip(
            ("4", "6", "8", "10", "16"),
            variant_runs(results, profile, experiment, "tau4", "tau6", "tau8", "tau10", "tau16"),
        )
    )


@claim(
    "4.12-long-tau-learns",
    "4.12",
    f"With tau = 8 and tau = 16 past actions the pendulum learns as well as "
    f"with tau = 10 (each at most {MARGIN['pendulum']} below it on (4.11)), and tau = 10 learns "
    f"(at least {LEARNS['pendulum']})",
    "Sec. 4.3.2, Fig. 4.12",
    experiments=("chapter4-pendulum-tau",),
)
def _c412_long(results, profile):
    runs = _tau_runs(results, profile, "chapter4-pendulum-tau")
    m = MARGIN["pendulum"]
    tests = (_learns_test("tau 10", runs["10"]),) + tuple(
        difference(f"tau {t} - tau 10", final(runs[t]), final(runs["10"]), -m, ">=") for t in ("8", "16")
    )
    return Measurement(tests, f"tau 10 >= {LEARNS['pendulum']} and tau 8, 16 - tau 10 >= -{m}")


@claim(
    "4.12-short-tau-fails",
    "4.12",
    "With tau = 4 and tau = 6 past actions (fewer than the delays' mean "
    "8 Delta) the pendulum ends clearly below each of tau = 8, 10 and 16 (each difference's interval above 0)",
    "Sec. 4.3.2, Fig. 4.12",
    experiments=("chapter4-pendulum-tau",),
    control="4.12-long-tau-learns",
)
def _c412_short(results, profile):
    runs = _tau_runs(results, profile, "chapter4-pendulum-tau")
    tests = tuple(
        _below(f"tau {low}", runs[low], f"tau {high}", runs[high]) for low in ("4", "6") for high in ("8", "10", "16")
    )
    return Measurement(tests, "for tau_s in {4, 6}, tau_l in {8, 10, 16}: tau_l - tau_s > 0")


# -- Figs 4.13 and 4.15: output-based states ----------------------------------------------------------------


def _output_learns(experiment, good):
    def check(results, profile):
        (runs,) = variant_runs(results, profile, experiment, good)
        return _learns(f"s = {good[1:]}", runs)

    return check


def _output_s0_fails(experiment, good):
    def check(results, profile):
        bad, g = variant_runs(results, profile, experiment, "s0", good)
        return Measurement((_below("s = 0", bad, f"s = {good[1:]}", g),), f"s = {good[1:]} - s = 0 > 0")

    return check


for _fig, _suffix, _exp, _good, _name in (
    ("4.13", "", "chapter4-pendulum-output", "s2", "Pendulum, y = x1"),
    ("4.15", "", "chapter4-lorenz-output", "s3", "Lorenz, y = [x1, 0.1 x3]"),
    ("4.13", EP2000, "chapter4-pendulum-output-2000ep", "s2", "Pendulum, y = x1, 2000 episodes"),
):
    _plant_key = "lorenz" if "Lorenz" in _name else "pendulum"
    claim(
        f"{_fig}-s{_good[1:]}-learns{_suffix}",
        _fig,
        f"{_name}, output-based state under random delays with s = {_good[1:]} past outputs: the policy learns "
        f"(final (4.11)/(4.13) at least {LEARNS[_plant_key]})",
        f"Sec. 4.3.3, Fig. {_fig}",
        experiments=(_exp,),
    )(_output_learns(_exp, _good))
    claim(
        f"{_fig}-s0-fails{_suffix}",
        _fig,
        f"{_name}, output-based state with s = 0 (no past outputs): it ends clearly below s = {_good[1:]}",
        f"Sec. 4.3.3, Fig. {_fig}",
        experiments=(_exp,),
        control=f"{_fig}-s{_good[1:]}-learns{_suffix}",
    )(_output_s0_fails(_exp, _good))


# -- The text's other readings of the output-based state (issue 45: where neither learner reaches 4.13) ---------

READINGS = "beyond the dissertation: a reading of Sec. 4.3.3 the text leaves open (docs/choices.md), Fig. "


def _reading_learns(variant):
    def check(results, profile):
        (runs,) = variant_runs(results, profile, "chapter4-pendulum-output-readings", variant)
        return _learns("s = 2", runs)

    return check


for _var, _what in (
    ("s2-trig", "y entered as (sin y, cos y) instead of the wrapped angle"),
    ("s2-s-actions", "s = 2 past actions instead of tau + s"),
):
    claim(
        f"4.13-s2-learns/{_var}",
        "4.13",
        f"Pendulum, output-based state under random delays with s = 2 and {_what}: the policy learns "
        f"(final (4.11) at least {LEARNS['pendulum']})",
        READINGS + "4.13",
        experiments=("chapter4-pendulum-output-readings",),
    )(_reading_learns(_var))


# -- Beyond the dissertation: the tau study with TD3 and SAC ----------------------------------------------


@claim(
    "4.12-algorithms",
    "4.12-algorithms",
    f"The extended state, not DDPG, carries the result: with each of "
    f"DDPG, TD3 and SAC, tau = 10 learns (at least {LEARNS['pendulum']} on (4.11)) and tau = 4 ends clearly "
    f"below tau = 10",
    "beyond the dissertation (Remark of Sec. 4.2.3)",
)
def _c412_algorithms(results, profile):
    tests, missing = [], []
    for exp, runs in feeding(results, "4.12-algorithms", profile):
        label = exp.label or exp.name
        if "tau4" not in runs or "tau10" not in runs:
            missing.append(label)
            continue
        tests += [
            _learns_test(f"{label} tau 10", runs["tau10"]),
            _below(f"{label} tau 4", runs["tau4"], f"{label} tau 10", runs["tau10"]),
        ]
    if not tests:
        raise MissingRuns([exp.name for exp in results.catalog.feeding("4.12-algorithms")], profile, results.source)
    return Measurement(
        tuple(tests), f"per algorithm: tau 10 >= {LEARNS['pendulum']} and tau 10 - tau 4 > 0", missing=tuple(missing)
    )


# -- Peers (jobs/peer.py): Stable-Baselines3's DDPG on the same tasks (issue 45) --------------------------
# Where a claim does not hold, the same check on the peer's runs says whether an independent learner
# reproduces the text (id suffix /sb3; the no-delay level 4.7 compares with stays the project's own
# latest-state run), and a parity test says whether the project's learner ends below the peer's: the
# project's final latest-state reward minus the peer's at least -MARGIN (the margin of "reaches the level
# of", 4.7). Holding: the project does as well as SB3 there, so a gap to the text is not the project's;
# not holding: the project's learner is clearly worse, so the gap is (at least partly) ours. Fixed on
# 2026-12-23 before any peer run.
PEER = "beyond the dissertation: a peer learner (SB3 DDPG, jobs/peer.py), Fig. "


EXTENDED_TAU10 = "the extended state (tau = 10)"
PEER_PAIRS = (  # (figure of the curve, of the response, the project's experiment, the peer's, variant, what)
    ("4.7", "4.8", "chapter4-pendulum-extended", "chapter4-pendulum-extended-sb3", None, EXTENDED_TAU10),
    ("4.13", "4.14", "chapter4-pendulum-output", "chapter4-pendulum-output-sb3", "s2", "the output-based state, s = 2"),
)


def _pair_runs(results, profile: str, *sides: tuple[str, str | None]) -> list[list]:
    """The runs of each (experiment, variant or None for all) side; MissingRuns naming those without any."""
    runs = [[r for r in results.runs(e, profile) if v is None or r.variant == v] for e, v in sides]
    if not all(runs):
        raise MissingRuns([e for (e, _), rs in zip(sides, runs, strict=True) if not rs], profile, results.source)
    return runs


def _parity(own: str, peer: str, variant: str | None, own_variant: str | None = None, name: str = "project DDPG"):
    """project - SB3 >= -MARGIN on the final reward; ``own_variant`` (default ``variant``) picks the
    project's side, ``variant`` the peer's."""

    def check(results, profile):
        ours, theirs = _pair_runs(results, profile, (own, own_variant or variant), (peer, variant))
        m = MARGIN[_plant(ours)]
        test = difference(f"{name} - SB3 DDPG final", final(ours), final(theirs), -m, ">=")
        return Measurement((test,), f"{name} - SB3 >= -{m} on the final latest-state reward (4.11)")

    return check


# The balance the two learners end in (issue 45): on the extended state SB3's two first policies held the
# pendulum upright where the project's three fell over again. A parity test on the quantity behind 4.8 /
# 4.14, the largest state norm over the last SETTLE_S: project - SB3 at most the settle line (the project's
# policies end, on average, no farther from rest than that beyond SB3's). Declared on 2026-12-24 after the
# pilot seeds 0-2 were seen, so it is read as a confirmation on seeds 3-7 only (the registry's first_seed),
# the seeds the 4.8 / 4.14 shares (registered at 8) run anyway.
def _balance_parity(own: str, peer: str, variant: str | None):
    def check(results, profile):
        ours, theirs = _pair_runs(results, profile, (own, variant), (peer, variant))
        line = SETTLED[_plant(ours)]
        ends = lambda runs: {r.seed: settle_distance(r) for r in runs}  # noqa: E731
        test = difference(f"project - SB3 distance over the last {SETTLE_S:g} s", ends(ours), ends(theirs), line, "<=")
        return Measurement((test,), f"project - SB3 <= {line} on the largest state norm over the last {SETTLE_S:g} s")

    return check


for _fig, _response, _own, _peer, _var, _what in PEER_PAIRS:
    claim(
        f"{_fig}-peer-parity",
        f"{_fig}-peer",
        f"Pendulum under random delays with {_what}: the project's DDPG ends no more than "
        f"{MARGIN['pendulum']} below Stable-Baselines3's DDPG on the same task and settings (final (4.11))",
        PEER + f"{_fig}-peer",
        experiments=(_own, _peer),
    )(_parity(_own, _peer, _var))
    claim(
        f"{_response}-peer-balance",
        f"{_response}-peer",
        f"Pendulum under random delays with {_what}: the project's DDPG policy ends as near the upright rest as "
        f"Stable-Baselines3's DDPG on the same task (largest state norm over the last {SETTLE_S:g} s of the "
        f"response from [pi, 0], project minus SB3, at most {SETTLED['pendulum']}; read on seeds 3-7, declared "
        f"after seeds 0-2 were seen)",
        PEER + f"{_response}-peer",
        experiments=(_own, _peer),
    )(_balance_parity(_own, _peer, _var))


claim(
    "4.7-extended-learns/sb3",
    "4.7-peer",
    "4.7 with Stable-Baselines3's DDPG: under random delays the extended state (tau = 10) reaches the project's "
    f"no-delay latest-state level (at most {MARGIN['pendulum']} below it, on (4.11))",
    PEER + "4.7-peer",
    experiments=("chapter4-pendulum-extended-sb3", "chapter4-pendulum-latest"),
)(_extended_reaches("chapter4-pendulum-extended-sb3", "chapter4-pendulum-latest"))
claim(
    "4.13-s2-learns/sb3",
    "4.13-peer",
    "4.13 with Stable-Baselines3's DDPG: the output-based state with s = 2 learns (final (4.11) at least "
    f"{LEARNS['pendulum']})",
    PEER + "4.13-peer",
    experiments=("chapter4-pendulum-output-sb3",),
)(_output_learns("chapter4-pendulum-output-sb3", "s2"))


# -- One factor of the project's DDPG at a time (issue 45): chapter4-pendulum-extended-factors ---------------
# Where SB3's DDPG learns the extended state faster on the same settings, each factor the two learners do not
# share is a variant of the project's DDPG, read with the learn line of 4.12 and the parity margin of 4.7:
# the factor explains the gap if the variant learns and ends within the margin of SB3 where the project's
# default does not. Declared on 2026-12-24, with the seed counts (claims/registered.yaml), before any run.
FACTORS = "beyond the dissertation: one factor of the project's DDPG changed (issue 45), Fig. "


def _tau10_learns(experiment: str, variant: str | None, name: str):
    """4.12-algorithms' first test (tau = 10 learns) on another learner's runs (of ``variant``, else all)."""

    def check(results, profile):
        if variant is None:
            return _learns(name, require(results, experiment, profile))
        (runs,) = variant_runs(results, profile, experiment, variant)
        return _learns(name, runs)

    return check


for _id, _who, _kind, _exp, _var, _name in (  # both declared 2026-12-24, before any run of their experiment ended
    ("sb3", "with Stable-Baselines3's DDPG", PEER, "chapter4-pendulum-extended-sb3", None, "SB3 tau 10"),
    (
        "critic-scaled",
        "with the project's DDPG reading the action in [-1, 1] as SB3's critic does",
        FACTORS,
        "chapter4-pendulum-extended-factors",
        "critic-scaled",
        "critic-scaled tau 10",
    ),
):
    claim(
        f"4.12-tau10-learns/{_id}",
        "4.7-peer",
        f"4.12-algorithms' first test {_who}: on the extended state with tau = 10 the pendulum learns (final "
        f"(4.11) at least {LEARNS['pendulum']})",
        _kind + "4.7-peer",
        experiments=(_exp,),
    )(_tau10_learns(_exp, _var, _name))


claim(
    "4.7-peer-parity/critic-scaled",
    "4.7-peer",
    "4.7-peer-parity with the project's DDPG reading the action in [-1, 1] as SB3's critic does: it ends no "
    f"more than {MARGIN['pendulum']} below Stable-Baselines3's DDPG on the extended state (final (4.11))",
    FACTORS + "4.7-peer",
    experiments=("chapter4-pendulum-extended-factors", "chapter4-pendulum-extended-sb3"),
)(
    _parity(
        "chapter4-pendulum-extended-factors",
        "chapter4-pendulum-extended-sb3",
        None,
        "critic-scaled",
        "critic-scaled DDPG",
    )
)

for _fig, _exp, _var, _what in (
    ("4.8", "chapter4-pendulum-extended-sb3", None, "extended state"),
    ("4.14", "chapter4-pendulum-output-sb3", "s2", "output-based s = 2"),
):
    claim(
        f"{_fig}-response-settles/sb3",
        f"{_fig}-peer",
        f"{_fig} with Stable-Baselines3's DDPG ({_what}): over the last {SETTLE_S:g} s the state norm stays below "
        f"{SETTLED['pendulum']} for at least two thirds of the seeds",
        PEER + f"{_fig}-peer",
        experiments=(_exp,),
    )(_settles(_exp, _var))
