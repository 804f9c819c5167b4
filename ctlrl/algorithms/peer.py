"""The peer learners, declared: Stable-Baselines3's DDPG, TD3 and SAC, each reading the settings of the
project's learner it is the peer of (run code and the mapping onto SB3: jobs/peer.py)."""

from __future__ import annotations

from ..schema import FieldError
from .base import Algorithm
from .train import PROTOCOL, DDPGAlgorithm, SACAlgorithm, TD3Algorithm, TrainAlgorithm


def _peer_params(learner: type[TrainAlgorithm]) -> dict:
    """The settings of ``learner`` less ``critic_action``: SB3's critics always read the action scaled to
    [-1, 1], so a peer has no such setting (an experiment giving one is refused, naming the key)."""
    return {k: f for k, f in learner.params.items() if k != "critic_action"}


class PeerAlgorithm(Algorithm):
    """An SB3 learner reading the settings of the project's ``peer_of`` (the same schema, so a peer variant
    changes ``agent.algo`` only); settings SB3 cannot express are refused at load, naming the key."""

    entry_point = "peer:PeerJob"
    systems = None
    protocol = PROTOCOL
    peer_of: type[TrainAlgorithm] = DDPGAlgorithm
    version = 1

    @classmethod
    def batches_seeds(cls, config):
        """No: SB3 trains one environment and one network per process."""
        return False  # SB3 trains one environment and one network per process

    @classmethod
    def check_config(cls, config):
        """The checks of ``peer_of``, and no Lagrangian form (SB3 has none)."""
        cls.peer_of.check_config(config)
        p = config["agent"]["params"]
        if p.get("l_stl") is not None:
            raise FieldError("SB3 has no Lagrangian (tau-CMDP) form; a peer cannot run it", "agent.params.l_stl")


class SB3DDPGAlgorithm(PeerAlgorithm):
    """SB3's DDPG (TD3 with one critic, no smoothing, no delay): the peer of ``ddpg``."""

    name, peer_of, params = "sb3-ddpg", DDPGAlgorithm, _peer_params(DDPGAlgorithm)


class SB3TD3Algorithm(PeerAlgorithm):
    """SB3's TD3: the peer of ``td3``."""

    name, peer_of, params = "sb3-td3", TD3Algorithm, _peer_params(TD3Algorithm)


class SB3SACAlgorithm(PeerAlgorithm):
    """SB3's SAC with the temperature learned towards H0: the peer of ``sac``."""

    name, peer_of, params = "sb3-sac", SACAlgorithm, _peer_params(SACAlgorithm)


PEERS = {a.name: a for a in (SB3DDPGAlgorithm, SB3TD3Algorithm, SB3SACAlgorithm)}
