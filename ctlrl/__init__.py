"""ctlrl: the experiments of a 2023 dissertation on deep RL for control, networked control under
random delays and STL tasks, made runnable, stored, plotted and checked.

Importing ctlrl registers its Gymnasium environments (ctlrl/XiPendulum-v0, ctlrl/NCSPendulum-v0,
ctlrl/NCSLorenz-v0, ctlrl/STLRobot-v0).
"""

import os

__version__ = "0.1.0"

# MKL's conditional numerical reproducibility, strict mode: matrix products give the same bits
# whatever the number of threads (measured: a TD3 smoke run with 1 and 2 torch threads stored
# different losses without it, identical ones with it, at no measurable cost). It must be set
# before MKL initialises, so before torch is first used; every worker process imports ctlrl first.
os.environ.setdefault("MKL_CBWR", "AUTO,STRICT")


from . import envs  # noqa: F401  (registers the systems, and each as a Gymnasium environment)


def load(source, profile=None, experiment=None):
    """Stored results as a pandas DataFrame, one row per number (ctlrl/frames.py; the ``frames`` extra)."""
    from .frames import load as load_frame  # here: `import ctlrl` stays light (no store, no pandas)

    return load_frame(source, profile, experiment)
