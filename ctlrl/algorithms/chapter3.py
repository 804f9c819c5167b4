"""Chapter 3's algorithms, declared: the stage-1 sources, the scores and maps of the basis, stage 2 and
plain NAF online (run code: jobs/chapter3.py).

- ``naf-published``: stage 1 from the authors' published networks (ctlrl/data/authors_ch3/SOURCE.md).
- ``naf-select``: stage 1 as the best of several pre-training seeds per virtual system, scored on its own system.
- ``naf-score``: the score (3.15) of each pre-trained greedy policy mu_j* on every grid system (Fig. 3.4).
- ``naf-policy-map``: mu_j*(x) over the state plane (Fig. 3.3).
- ``linear-q``: stage 2, Algorithm 1, online on every grid system at once (Figs 3.6-3.11).
- ``naf-online``: plain NAF learning online on the real system, from scratch or from one
  pre-trained network (Figs 3.12-3.14).
The pre-trained networks arrive as the final checkpoints of the chapter3-pretrain runs.
"""

from __future__ import annotations

from ..schema import Field, FieldError
from .base import Algorithm

STAGE1 = {
    "reproduced": "chapter3-pretrain",
    "authors": "chapter3-authors",
    "selected": "chapter3-pretrain-selected",
    "spread": "chapter3-pretrain-spread-selected",
}
"""Where the basis networks come from: the project's own NAF pre-training, the authors' published
networks, the project's pre-training with the best of several seeds per virtual system kept, or the same
selection over the project's revised pre-training (L2 on mu's pre-activation, spread starts)."""
PRETRAIN = STAGE1["reproduced"]
TRAINED = ("reproduced", "selected", "spread")  # the sources a training seed moves: each has stage-1 seeds


def _names(value):
    if isinstance(value, list) and value and all(isinstance(v, str) for v in value):
        return value
    raise FieldError(f"expected a non-empty list of stage-1 variant names such as [v1, v2], got {value!r}")


def _stage1_params() -> dict:
    """Which stage-1 networks a Chapter 3 job loads: the source and its stage-1 seed."""
    stage1 = Field(
        "str",
        "reproduced",
        choices=tuple(STAGE1),
        doc=f"the basis networks: {STAGE1['reproduced']} (the project's pre-training), "
        f"{STAGE1['authors']} (the authors' published networks), {STAGE1['selected']} "
        f"(the project's pre-training, best of several seeds per virtual system) or {STAGE1['spread']} "
        f"(the same selection over chapter3-pretrain-l2-spread)",
    )
    seed = Field(
        "int",
        0,
        added=True,
        doc="which stage-1 seed the basis comes from: the seed of the chapter3-pretrain run (reproduced), or of "
        "the selection run (selected, spread: its seed-th disjoint set of candidates, SelectedNAFAlgorithm); "
        "the authors' networks have one (0)",
    )
    return {"stage1": stage1, "stage1_seed": seed}


def _every_basis() -> dict:
    """The params of a job on all 8 pre-trained networks (the basis of Table 3.1) of a stage-1 source."""
    return {"basis": Field("names", ["v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8"], check=_names), **_stage1_params()}


def _check_stage1_seed(config: dict) -> None:
    p = config["agent"]["params"]
    if p["stage1_seed"] < 0:
        raise FieldError(f"expected a seed >= 0, got {p['stage1_seed']}", "agent.params.stage1_seed")
    if p["stage1_seed"] and p["stage1"] not in TRAINED:
        raise FieldError(
            f"the {p['stage1']} stage 1 has one seed (0), got {p['stage1_seed']}", "agent.params.stage1_seed"
        )


def stage1_runs(p: dict, names: list[str]) -> list[tuple[str, str, int]]:
    """The stage-1 runs (experiment, variant, seed) whose networks form the basis ``names``."""
    return [(STAGE1[p["stage1"]], n, p["stage1_seed"]) for n in names]


AUTHORS_FILES = tuple(f"weight_{j}.pth" for j in range(1, 9))  # weight_j is theta_Qj of Table 3.1 (SOURCE.md)


NOISES = ("decay", "gated", "gated-hold")


def _noise_params():
    return {
        "noise": Field(
            "str",
            "decay",
            choices=NOISES,
            doc="decay: (3.17) 0.1 N(0,1) scaled to 0 over 400 steps; gated: 0.1 N(0,1) while ||x|| >= 0.05, "
            "0 below (the text); gated-hold: below 0.05 the last sample is kept (the authors' code)",
        ),
        "noise_scale": Field("float", 0.1),
        "noise_until": Field("int", 400),
        "gate": Field("float", 0.05),
    }


class BasisAlgorithm(Algorithm):
    """A job on the stage-1 NAF networks named by ``basis_key``: loads them, runs on the xi-pendulum."""

    systems = ("xi-pendulum",)
    basis_key = "basis"

    @classmethod
    def requires(cls, config):
        """The stage-1 runs of the basis's names (the networks it loads)."""
        p = config["agent"]["params"]
        names = [p[cls.basis_key]] if isinstance(p[cls.basis_key], str) else p[cls.basis_key]
        return stage1_runs(p, [n for n in names if n])

    @classmethod
    def check_config(cls, config):
        """The stage-1 seed is >= 0, and 0 for a source that has one seed."""
        _check_stage1_seed(config)


class NAFScoreAlgorithm(BasisAlgorithm):
    """The score (3.15) of each basis policy mu_j* on every grid system (Fig. 3.4)."""

    name = "naf-score"
    entry_point = "chapter3:NAFScoreJob"
    deterministic = True
    params = {
        **_every_basis(),
    }
    protocol = {"steps": Field("int", 1000, size=True, doc="K of the score (3.15)")}


class NAFPolicyMapAlgorithm(BasisAlgorithm):
    """mu_j*(x) of each basis network over the state plane (Fig. 3.3)."""

    name = "naf-policy-map"
    entry_point = "chapter3:NAFPolicyMapJob"
    deterministic = True
    params = {
        **_every_basis(),
        "x2_max": Field("float", 8.0),
        "resolution": Field("int", 61, size=True),
    }
    protocol = {}


class PublishedNAFAlgorithm(Algorithm):
    """Stage 1 from the authors' published networks: one network per variant, checked, converted and
    scored (3.15) on its own virtual system from x0; its checkpoint is what the stage-2 jobs load."""

    name = "naf-published"
    entry_point = "chapter3:PublishedNAFJob"
    deterministic = True
    systems = ("xi-pendulum",)
    params = {"file": Field("str", required=True, choices=AUTHORS_FILES, doc="weight_j.pth is theta_Qj")}
    protocol = {"steps": Field("int", 1000, size=True, doc="K of the score (3.15) on its own system")}


class SelectedNAFAlgorithm(Algorithm):
    """Stage 1 with selection: of the pre-training runs of one virtual system (experiment ``pretrain``, seeds
    ``candidates``),
    the network whose greedy policy scores best (3.15) on that system from x0 is kept (the first on a
    tie); its checkpoint is what the stage-2 jobs load. Every candidate's score and the chosen seed are
    stored. The text gives 2e4-4e4 interactions per system (Sec. 3.3) and no selection rule; this is
    the project's, an explicit setting (README: choices).

    The run's seed s names an independent selection: the candidates shifted by s times their count
    (seed 0: 0, 1, 2; seed 1: 3, 4, 5; seed 2: 6, 7, 8), so the selections of different seeds share no
    pre-training run (``candidate_seeds``). Nothing random happens in the job itself.

    A candidate whose pre-training diverged (a NaN loss: its run stored failed, jobs.Diverged) has no
    network to select: it is left out of the competition and counted in ``diverged_candidates``, the
    rule unchanged for the others (the project's choice; the text has no selection rule). A selection
    all of whose candidates diverged fails the same way."""

    name = "naf-select"
    entry_point = "chapter3:SelectedNAFJob"
    takes_diverged_inputs = True
    systems = ("xi-pendulum",)
    params = {
        "pretrained": Field("str", required=True, doc="the variant (virtual system) of `pretrain` whose seeds compete"),
        "candidates": Field(
            "list[int]", [0, 1, 2], size=True, doc="the seeds of `pretrain` that compete (a size: smoke may run fewer)"
        ),
        "pretrain": Field(
            "str",
            PRETRAIN,
            added=True,
            doc="the stage-1 training experiment whose runs compete (NAF networks of its layout)",
        ),
    }
    protocol = {"steps": Field("int", 1000, size=True, doc="K of the score (3.15) on its own system")}

    @staticmethod
    def candidate_seeds(candidates: list[int], seed: int) -> list[int]:
        """The pre-training seeds that compete in selection ``seed``: disjoint for different seeds."""
        return [int(c) + seed * len(candidates) for c in candidates]

    @classmethod
    def requires(cls, config):
        """The candidates of this seed's selection: runs of ``pretrain``'s variant ``pretrained``."""
        p = config["agent"]["params"]
        # the catalog's name check resolves a variant without a seed: any seed names the same experiments
        seeds = cls.candidate_seeds(p["candidates"], config.get("seed", 0))
        return [(p["pretrain"], p["pretrained"], s) for s in seeds]

    @classmethod
    def batches_seeds(cls, config):
        """No: each seed loads its own candidates (a task of one seed; the job is a few rollouts)."""
        return False


class LinearQAlgorithm(BasisAlgorithm):
    """Algorithm 1 online on every system of the grid at once, for every seed at once.

    Seed s owns the exploration noise of its G systems (a stream per (seed, system)); the batch
    is S x G systems, seed-major, so seed s of a batch computes what seed s computes alone.
    """

    name = "linear-q"
    entry_point = "chapter3:LinearQJob"
    params = {
        "basis": Field("names", ["v1", "v2", "v3", "v4"], check=_names),
        "alpha": Field("float", 5e-5),
        "eta": Field("float", 1e-7),
        "eps_w": Field("float", 1e-9),
        "gamma": Field("float", 0.99),
        **_stage1_params(),
        **_noise_params(),
    }
    protocol = {
        "steps": Field("int", 1000, size=True, doc="K of Algorithm 1"),
        "trace": Field("bool", False, doc="store x, a and w_j at every step (single-system runs)"),
    }


class NAFOnlineAlgorithm(BasisAlgorithm):
    """Standard NAF on the real system for K steps (Sec. 3.3.3), from random weights or one pre-trained net."""

    name = "naf-online"
    entry_point = "chapter3:NAFOnlineJob"
    basis_key = "init_from"

    @classmethod
    def batches_seeds(cls, config):
        """No: a transition is kept only when its action is within [-1, 1] (the authors' code), so the
        seeds' buffers fill at different rates, and the batched Adam steps all members together."""
        return False

    params = {
        "init_from": Field("str", "", doc="a chapter3-pretrain variant to start from; empty: random"),
        "lr": Field("float", 5e-5),
        "batch_size": Field("int", 128),
        "gamma": Field("float", 0.99),
        "tau": Field("float", 0.005),
        "grad_clip": Field("float", 1.0),
        "hidden": Field("list[int]", [128] * 4),
        **_stage1_params(),
        **_noise_params(),
    }
    protocol = {"steps": Field("int", 1000, size=True), "trace": Field("bool", True)}
