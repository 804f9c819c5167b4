"""What every command shares: the Typer app and its global options, the consoles, the option enums, the
error handling (exit 2 with one message), and the results a command reads."""

from __future__ import annotations

import os
import sys
from enum import Enum
from pathlib import Path

import typer
import yaml
from rich.console import Console
from rich.markup import escape

from .. import paths
from .. import reference as ref
from ..arithmetic import ARITHMETICS
from ..checking import ARITHMETICS as CHECK_ARITHMETICS
from ..errors import CtlrlError, UsageError
from ..reference import ReferenceResults
from ..results import LIVE, StoreResults
from ..spec import PROFILES, load
from ..store import Store

# ``runner`` (and with it torch) is imported by the commands that run something: ``ctlrl list``,
# ``show``, ``status`` and ``--help`` load no torch (docs/layout.md).

_value_type = typer.core.TyperOption.display_type_rich


def _no_type_for_flags(self, ctx):
    """Typer's help prints a flag's type as '<bool>', as if it took a value: a flag gets no type column."""
    return None if self.is_flag else _value_type(self, ctx)


typer.core.TyperOption.display_type_rich = _no_type_for_flags

app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Run, store, plot and verify the experiments of the dissertation."
)


def _width() -> int | None:
    """$COLUMNS when it is set (a terminal of that width, or a pipe asked to fit one); else the terminal's own
    in a terminal, and 160 in a pipe (rich would wrap tables at 80 columns in pipes and CI)."""
    columns = os.environ.get("COLUMNS", "")
    if columns.isdigit() and int(columns) >= 40:
        return int(columns)
    return None if sys.stdout.isatty() else 160


_WIDTH = _width()
NARROW = 120  # below this many columns a listing keeps only the columns a reader needs to choose
out = Console(width=_WIDTH)
err = Console(stderr=True, width=_WIDTH)


class State:
    experiments: Path | None = None
    db: Path | None = None


state = State()


@app.callback()
def _global(
    experiments: Path | None = typer.Option(
        None, "--experiments", help="experiments file (default: ./experiments.yaml, else the packaged copy)"
    ),
    db: Path | None = typer.Option(None, "--db", help="results database (default: $CTLRL_DB or results/ctlrl.db)"),
):
    state.experiments, state.db = experiments, db


GLOBAL_OPTIONS = ("--db", "--experiments")


def hoist_global_options(argv: list[str]) -> list[str]:
    """``argv`` with the global options moved before the command, so that ``ctlrl run NAME --db X`` means
    ``ctlrl --db X run NAME`` (Typer reads them only before it); ``--db=X`` too. Nothing after ``--``."""
    front, rest, i = [], [], 0
    while i < len(argv):
        a = argv[i]
        if a == "--":
            rest += argv[i:]
            break
        name = a.split("=", 1)[0]
        if name in GLOBAL_OPTIONS and rest:  # after the command: hoist it with its value
            take = 1 if "=" in a else 2
            front += argv[i : i + take]
            i += take
            continue
        rest.append(a)
        i += 1
    return front + rest


def catalog():
    return load(state.experiments)


def open_store(create: bool = True) -> Store:
    return Store(state.db, create=create)


class NoAliases(yaml.SafeDumper):
    """YAML without anchors: a config shown whole, not as '&id001' / '*id001' references."""

    def ignore_aliases(self, data):
        return True


Profile = Enum("Profile", {p: p for p in PROFILES}, type=str)
"""smoke, quick or paper (spec.PROFILES): Typer checks the choice and lists them in --help."""


class Device(str, Enum):
    cpu = "cpu"
    cuda = "cuda"


Arithmetic = Enum("Arithmetic", {a: a for a in ARITHMETICS}, type=str)
"""native or portable (arithmetic.ARITHMETICS): how a run's floats may depend on the CPU."""
CheckArithmetic = Enum("CheckArithmetic", {a: a for a in CHECK_ARITHMETICS}, type=str)
"""auto, native or portable (checking.ARITHMETICS): the check's machine-type policy."""


class ExecutorKind(str, Enum):
    process = "process"
    ray = "ray"


class ExportFormat(str, Enum):
    csv = "csv"
    json = "json"


class ClaimFormat(str, Enum):
    table = "table"
    compact = "compact"
    json = "json"
    markdown = "markdown"


def terminate(signum, frame):
    raise KeyboardInterrupt


def fail(message: str, code: int = 2):
    err.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def guarded(fn):
    """Turn the errors a user can act on into one clear message and exit code 2."""
    import functools

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except CtlrlError as e:
            fail(str(e))
        except OSError as e:  # a path that passed its check and still could not be used (a race, a full disk)
            if e.filename is None:
                raise
            fail(f"{e.filename}: {e.strerror or e}")

    return wrapper


def headless_figures() -> None:
    """Draw without a display (plot and report write files): the Agg backend, chosen before pyplot loads.
    A library user keeps their own backend: importing ctlrl.figures chooses none."""
    import matplotlib

    matplotlib.use("Agg")


def results_of(profile: Profile, from_file: Path | None, live: bool = False):
    """The results to read, and their profile: the database's at ``profile`` (``live``: running and
    interrupted runs too, up to their last stored point), or a reference file's own."""
    profile = profile.value
    if live and from_file is not None:
        raise UsageError("--running reads the database's runs as they train; a reference file holds finished runs")
    if from_file is None:
        return StoreResults(open_store(create=False), catalog(), statuses=LIVE if live else ("finished",)), profile
    paths.readable_reference(from_file, "--from", hint="the committed results are results/reference/quick")
    try:
        results = ReferenceResults(from_file)
        return results, results.data["profile"]
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        raise UsageError(f"--from {from_file}: not a ctlrl reference file ({type(e).__name__}: {e})") from None


def profile_hint(results, profile: str, experiments=None) -> str:
    """Where the results hold runs (of ``experiments``, default any) at other profiles than ``profile``:
    the option that reads them, e.g. after a smoke run read with the default profile; '' when none."""
    others = [
        p
        for p in PROFILES
        if p != profile and (held := results.experiments(p)) and (experiments is None or held & set(experiments))
    ]
    return f"; {results.source} holds runs at {', '.join(others)}: add --profile {others[0]}" if others else ""


def reference_file(path: Path, option: str) -> dict:
    """A reference file read and normalised (reference.load), or exit 2 naming ``option`` and the path."""
    paths.readable_reference(path, option, hint="write one with 'ctlrl export --reference'")
    try:
        return ref.load(path)
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        raise UsageError(f"{option} {path}: not a ctlrl reference file ({type(e).__name__}: {e})") from None
