"""Results as a pandas DataFrame: ``ctlrl.load(source)`` for a results database or a reference file/folder.

    import ctlrl
    df = ctlrl.load("results/reference/quick")                 # the committed quick results
    df = ctlrl.load("results/ctlrl.db", profile="smoke")       # your own runs
    curves = df[(df.kind == "curve") & (df.metric == "average_latest_reward")]

One row per number, the columns of ``ctlrl export --format csv`` (reference.LONG_COLUMNS): experiment,
variant, seed, run_id, machine, kind (summary / curve / evaluation), step, point, coords, metric,
value; ``step`` and ``point`` are integers where they apply and missing elsewhere. pandas is the
``frames`` extra (``pip install -e '.[frames]'``), imported only here.
"""

from __future__ import annotations

from pathlib import Path

from . import reference as ref
from .errors import CtlrlError
from .spec import DEFAULT_PROFILE
from .spec import load as load_catalog
from .store import Store

INSTALL = "ctlrl.load needs pandas: pip install -e '.[frames]'"


def load(source: str | Path, profile: str | None = None, experiment: str | None = None):
    """The finished runs of ``source`` (a .db file, a reference .ref.xz file or a reference folder) as a
    long DataFrame; ``profile`` selects a database's runs (default quick) and must match a reference's own."""
    try:
        import pandas as pd
    except ImportError:
        raise CtlrlError(INSTALL) from None
    path = Path(source)
    if path.suffix == ".db":
        if not path.is_file():
            raise CtlrlError(f"{path}: no results database there")
        store = Store(path, create=False)
        data = ref.build(store, load_catalog(), profile or DEFAULT_PROFILE)
        store.close()
    else:
        if not (path.is_file() or ref.folder_files(path)):
            raise CtlrlError(f"{path}: neither a results database (.db) nor a reference file or folder")
        view = ref.ReferenceResults(path)
        if profile is not None and view.data.get("profile") != profile:
            raise CtlrlError(f"{path} holds profile {view.data.get('profile')!r}, not {profile!r}")
        data = {"runs": view.rows}  # the carrier of each run: one machine type's numbers, as figures read
    rows = [r for r in ref.long_rows(data) if experiment is None or r["experiment"] == experiment]
    df = pd.DataFrame(rows, columns=ref.LONG_COLUMNS)
    for col in ("step", "point"):
        df[col] = pd.to_numeric(df[col].replace("", None)).astype("Int64")
    return df
