"""MDP constructions over the plants, batched: Ch. 3 xi-pendulum, Ch. 4 networked control
(latest state, extended state (4.5), output-based (4.6)), Ch. 5/6 STL robot (tau-MDP,
tau-d-MDP, tau-CMDP); each also as a Gymnasium environment (envs/gym.py)."""
from .ncs import NCSEnv
from .stl_robot import STLRobotEnv
from .xi_pendulum import XiPendulumEnv

__all__ = ["NCSEnv", "STLRobotEnv", "XiPendulumEnv"]
