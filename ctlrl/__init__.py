"""ctlrl: the experiments of a 2023 dissertation on deep RL for control, networked control under
random delays and STL tasks, made runnable, stored, plotted and checked.

Importing ctlrl registers its Gymnasium environments (ctlrl/XiPendulum-v0, ctlrl/NCSPendulum-v0,
ctlrl/NCSLorenz-v0, ctlrl/STLRobot-v0).
"""

__version__ = "0.1.0"


def _register_envs() -> None:
    from .envs.gym import register

    register()


_register_envs()
