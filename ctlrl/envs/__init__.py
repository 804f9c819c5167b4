"""MDP constructions over the plants, batched: Ch. 3 xi-pendulum, Ch. 4 networked control
(latest state, extended state (4.5), output-based (4.6)), Ch. 5/6 STL robot (tau-MDP,
tau-d-MDP, tau-CMDP); each also as a Gymnasium environment (envs/gym.py).

The systems experiments.yaml names are registered here, once (envs/registry.py).
"""

from .ncs import NCSEnv
from .registry import SYSTEMS, System, lookup, make, register
from .stl_robot import STLRobotEnv
from .xi_pendulum import XiPendulumEnv

register("xi-pendulum", XiPendulumEnv, "Chapter 3 pendulum (3.14), parameters xi", gym_id="ctlrl/XiPendulum-v0")
register(
    "ncs-pendulum",
    NCSEnv,
    "Chapter 4 pendulum (4.7) over a network",
    {"plant": "pendulum"},
    gym_id="ctlrl/NCSPendulum-v0",
)
register(
    "ncs-lorenz", NCSEnv, "Chapter 4 Lorenz (4.8) over a network", {"plant": "lorenz"}, gym_id="ctlrl/NCSLorenz-v0"
)
register("stl-robot", STLRobotEnv, "Chapters 5-6 robot (5.24)/(6.21) under an STL task", gym_id="ctlrl/STLRobot-v0")

__all__ = ["SYSTEMS", "NCSEnv", "STLRobotEnv", "System", "XiPendulumEnv", "lookup", "make", "register"]
