"""ctlrl: the experiments of a 2023 dissertation on deep RL for control, networked control under
random delays and STL tasks, made runnable, stored, plotted and checked."""

__version__ = "0.1.0"
