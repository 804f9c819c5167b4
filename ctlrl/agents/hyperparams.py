"""What an agent reads, as data (torch-free): the hyper-parameters and the tau-CMDP part.

One home for the values: an algorithm's schema (algorithms/train.py) holds every default, and
``TrainAlgorithm.hyperparams`` fills these from it, experiments, benches and tests alike. A field an
algorithm does not declare stays None (its learner does not read it); only the action scale and the
absent Lagrangian part have defaults here.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Lagrangian:
    """The tau-CMDP part of an agent (Sec. 6.4): STL critics, kappa, and the two-phase schedule."""

    l_stl: float
    kappa_lr: float
    kappa0: float
    pretrain_updates: int  # K_pre of Algorithms 5, 7, 8
    handover_updates: int  # > 0: blend the actor objective from pre-training to fine-tuning (Remark of 6.4.3)
    multiplier: str  # gradient ((6.11)/(6.17)) | pid (agents/multiplier.py)
    kappa_kp: float  # PID gains (pid only)
    kappa_ki: float
    kappa_kd: float


@dataclass
class HyperParams:
    """Every hyper-parameter an agent reads; None: not read by this algorithm (not in its schema)."""

    hidden: list[int]
    gamma: float
    tau: float  # soft update rate (2.18)
    actor_lr: float | None = None
    critic_lr: float | None = None
    lr: list[float] | float | None = None  # NAF: one rate, or one per member
    twin: bool | None = None  # double Q (off for Fig. 6.15)
    smoothing_sigma: float | None = None  # TD3 target smoothing (2.26)
    smoothing_clip: float | None = None
    policy_delay: int | None = None
    alpha0: float | None = None  # SAC
    alpha_lr: float | None = None
    target_entropy: float | None = None  # SAC H0; None: -act_dim
    grad_clip: float | None = None  # None: no clipping
    mu_penalty: float | None = None  # NAF: L2 on mu's pre-activation (the project's, beyond the text)
    act_scale: float = 1.0  # tanh x act_scale
    critic_action: str = "action"  # 'scaled': the critics read a / act_scale (SB3's input), else a
    lagrangian: Lagrangian | None = None
