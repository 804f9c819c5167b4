"""The ``ctlrl`` command line: list, show, run, status, export, plot, verify, register, plan, check, report,
bench.

Exit codes: 0 success; 1 a claim with data does not hold / a regression check differs / a run
failed; 2 bad input (experiments file, unknown figure, missing runs, unusable database); 3 ``verify``
found claims without data, measured in part or undecided (0 with --allow-missing); 130 interrupted
(Ctrl-C; the interrupted runs resume with the same command).
"""

# the commands register on the app in the order --help lists them
from . import experiments  # noqa: F401

# isort: split
from . import running  # noqa: F401

# isort: split
from . import reading  # noqa: F401

# isort: split
from . import checks, pages  # noqa: F401
from .common import app, hoist_global_options


def main():
    import sys

    app(args=hoist_global_options(sys.argv[1:]))
