"""The results database: runs, curves, evaluations, grid points, summaries, checkpoints.

Embedded SQLite (``results/ctlrl.db`` unless ``--db`` or ``CTLRL_DB`` says otherwise), WAL
mode, written through sqlite-utils by the driver process only. Each write is one
``BEGIN IMMEDIATE`` transaction with a busy timeout, so a second driver on the same file waits
instead of failing with "database is locked".
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import sqlite3
import time
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from urllib.parse import quote

import sqlite_utils

from . import algorithms  # noqa: F401  (declares the algorithms' parameters, which work keys read)
from .errors import CtlrlError
from .identity import work_key

SCHEMA_VERSION = 4  # 2: runs.work_key and runs.copied_from (copies of identical computations); 3: runs.threads;
# 4: runs.machine (the machine type that computed it) and runs.driver (who owns a running row); checkpoint
# paths relative to the database's folder
DEFAULT_DB = Path("results") / "ctlrl.db"
STATUSES = ("running", "finished", "failed", "interrupted")


# The tables keyed by a run: columns and primary key (each row's run_id refers to runs.id).
PER_RUN_TABLES = {
    "curves": ({"run_id": str, "step": int, "metric": str, "value": float}, ("run_id", "metric", "step")),
    "evaluations": ({"run_id": str, "point": int, "metric": str, "value": float}, ("run_id", "metric", "point")),
    "grid_points": ({"run_id": str, "point": int, "axis": str, "value": float}, ("run_id", "axis", "point")),
    "summaries": ({"run_id": str, "metric": str, "value": float}, ("run_id", "metric")),
    "checkpoints": (
        {"run_id": str, "step": int, "path": str, "bytes": int, "created_at": float},
        ("run_id", "step"),
    ),
}


class StoreError(CtlrlError):
    """A database that cannot be used as it is (newer schema, not a ctlrl database)."""


def default_db_path() -> Path:
    """The database path: $CTLRL_DB, else results/ctlrl.db."""
    return Path(os.environ.get("CTLRL_DB") or DEFAULT_DB)


def now() -> float:
    """The wall-clock time the store writes (seconds since the epoch)."""
    return time.time()


STALE_ENV = "CTLRL_HEARTBEAT_STALE_S"
HEARTBEAT_EVERY_S = 5.0  # how often a driver marks its running rows alive


def stale_after_s() -> float:
    """A 'running' row whose heartbeat is older than this belongs to a driver that is gone."""
    return float(os.environ.get(STALE_ENV, "120"))


def _boot_id() -> str:
    try:
        return Path("/proc/sys/kernel/random/boot_id").read_text().strip()[:8]
    except OSError:
        return ""


def _start_time(pid: int) -> str | None:
    """A process's start time in clock ticks since boot (/proc/PID/stat field 22): with the pid it names
    one process, so a pid the system reused for another is not taken for the driver. None: no such process."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[19]
    except (OSError, IndexError):
        return None


def driver_id(pid: int | None = None) -> str:
    """'HOST BOOT PID START' of a driver process (this one by default): what runs.driver records."""
    pid = os.getpid() if pid is None else pid
    return f"{socket.gethostname()} {_boot_id()} {pid} {_start_time(pid) or ''}".strip()


def _driver_gone(driver: str | None) -> bool | None:
    """True when ``driver`` ran on this host (same boot) and its process is gone; None when this host cannot
    tell (another host, no /proc): the heartbeat decides then."""
    parts = (driver or "").split()
    if len(parts) != 4 or not Path("/proc").is_dir():
        return None
    host, boot, pid, start = parts
    if host != socket.gethostname() or boot != _boot_id():
        return None
    return _start_time(int(pid)) != start


def alive(row: dict | None) -> bool:
    """Whether ``row`` is running in a driver that is still there: on this host, whether its process exists
    (a driver killed with SIGKILL is seen as gone at once); elsewhere, whether its heartbeat is recent."""
    if row is None or row["status"] != "running":
        return False
    gone = _driver_gone(row.get("driver"))
    if gone is not None:
        return not gone
    return now() - (row["heartbeat_at"] or 0) < stale_after_s()


def progress(row: dict) -> tuple[float, float | None]:
    """A run's wall time so far (its finished segments plus, while running, the current one up to its last
    heartbeat) and, for a running run, an estimate of the seconds left: the protocol's steps still to do at
    the run's average rate so far (steps recomputed after a resume count as time, so it errs long)."""
    wall = (row["wall_s"] or 0.0) + (
        (row["heartbeat_at"] or 0.0) - row["started_at"] if row["status"] == "running" and row["started_at"] else 0.0
    )
    total = json.loads(row["config"] or "{}").get("protocol", {}).get("steps")
    if row["status"] != "running" or not total or not row["steps_done"] or wall <= 0:
        return wall, None
    return wall, max(0.0, total - row["steps_done"]) * wall / row["steps_done"]


def _writable(path: Path) -> bool:
    """Whether this process can open ``path`` for writing (as root too: a read-only mount or an immutable
    file refuses it, where permission bits would not)."""
    try:
        os.close(os.open(path, os.O_RDWR))
    except OSError:
        return False
    return True


class Store:
    """The SQLite results database (sqlite-utils): runs, curves, evaluations, summaries, checkpoints."""

    def __init__(self, path: str | Path | None = None, create: bool = True):
        self.path = Path(path) if path is not None else default_db_path()
        if not create and not self.path.exists():
            raise StoreError(
                f"{self.path}: no results database here (run an experiment first, or point --db / "
                f"CTLRL_DB at one; 'ctlrl plot/verify --from results/reference/quick' reads "
                f"the committed results)"
            )
        if self.path.exists() and not self.path.is_file():
            raise StoreError(
                f"{self.path}: is a {'directory' if self.path.is_dir() else 'special file'}, not a results database"
            )
        # a file this process cannot write (permissions, a read-only mount, chattr +i): a command that
        # writes stops here, naming it; a reader opens it immutable, so SQLite leaves no -wal/-shm beside it
        self.read_only = self.path.exists() and not _writable(self.path)
        if self.read_only and create:
            raise StoreError(
                f"{self.path}: the results database is read-only here (it cannot be opened for writing); "
                "point --db at a writable copy"
            )
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            if self.read_only:  # immutable only without a -wal (whose commits it would not read)
                wal = self.path.with_name(self.path.name + "-wal").exists()
                uri = f"file:{quote(str(self.path.resolve()))}?mode=ro" + ("" if wal else "&immutable=1")
                conn = sqlite3.connect(uri, uri=True, timeout=60.0, isolation_level=None)
            else:
                conn = sqlite3.connect(self.path, timeout=60.0, isolation_level=None)
        except (OSError, sqlite3.OperationalError) as err:
            blocker = next((p for p in self.path.parents if p.exists() and not p.is_dir()), None)
            why = f"{blocker} is a file, not a directory" if blocker else (getattr(err, "strerror", None) or str(err))
            raise StoreError(f"{self.path}: cannot open or create the results database here ({why})") from None
        self.root = self.path.resolve().parent  # checkpoint paths are stored relative to it
        self.db = sqlite_utils.Database(conn)
        try:
            self.db.execute("PRAGMA busy_timeout = 60000")
            if self.read_only:
                self._check_schema()
                return
            if self.db.journal_mode != "wal":
                self.db.enable_wal()
            # WAL with synchronous=NORMAL: a commit is durable against a crash of the process (what a
            # killed run needs), not against power loss; it spares one fsync per message
            self.db.execute("PRAGMA synchronous = NORMAL")
            self._check_schema()
        except sqlite3.OperationalError as err:
            conn.close()
            raise StoreError(f"{self.path}: cannot use the results database ({err}; is its folder writable?)") from None
        except sqlite3.DatabaseError as err:
            conn.close()
            raise StoreError(f"{self.path}: not a usable SQLite database ({err})") from None

    @property
    def checkpoint_dir(self) -> Path:
        """Where the runs' checkpoint files live: beside the database."""
        return self.root / "checkpoints"

    def _relative(self, path: str) -> str:
        """A checkpoint path as stored: relative to the database's folder when inside it (the folder can then
        move, and any working directory reads it), else absolute (an --artifacts directory)."""
        p = Path(path).resolve()
        return str(p.relative_to(self.root)) if p.is_relative_to(self.root) else str(p)

    def _resolved(self, row: dict) -> dict:
        return {**row, "path": str(self.root / row["path"])}  # an absolute stored path stays as it is

    def close(self) -> None:
        """Close the connection."""
        self.db.close()

    # -- schema -------------------------------------------------------------------------
    def _check_schema(self) -> None:
        tables = set(self.db.table_names())
        if "meta" in tables:
            row = self.db.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
            found = int(row[0]) if row else 0
            if found > SCHEMA_VERSION:
                raise StoreError(
                    f"{self.path} has schema version {found}, but this ctlrl reads up to "
                    f"{SCHEMA_VERSION}: upgrade ctlrl, or use another --db"
                )
            if found == SCHEMA_VERSION:
                return
            if found in (1, 2, 3):
                with self.transaction():
                    if found == 1:
                        self._migrate_1_to_2()
                    if found <= 2:
                        self._migrate_2_to_3()
                    self._migrate_3_to_4()
                return
        elif tables:
            raise StoreError(
                f"{self.path} is an SQLite database but not a ctlrl one (tables: {', '.join(sorted(tables))})"
            )
        with self.transaction():
            self._create_tables()

    def _create_tables(self) -> None:
        db = self.db
        db.table("meta").create({"key": str, "value": str}, pk="key", if_not_exists=True)
        db.table("runs").create(
            {
                "id": str,
                "experiment": str,
                "variant": str,
                "profile": str,
                "seed": int,
                "config": str,
                "status": str,
                "error": str,
                "task": str,
                "created_at": float,
                "started_at": float,
                "finished_at": float,
                "heartbeat_at": float,
                "wall_s": float,
                "steps_done": int,
                "git_commit": str,
                "versions": str,
                "host": str,
                "work_key": str,
                "copied_from": str,
                "threads": str,
                "machine": str,
                "driver": str,
            },
            pk="id",
            if_not_exists=True,
        )
        for name, (columns, pk) in PER_RUN_TABLES.items():
            db.table(name).create(columns, pk=pk, foreign_keys=[("run_id", "runs", "id")], if_not_exists=True)
        db.table("runs").create_index(["experiment", "profile", "status"], if_not_exists=True)
        db.table("runs").create_index(["work_key", "status"], if_not_exists=True)
        db.table("meta").upsert({"key": "schema_version", "value": str(SCHEMA_VERSION)}, pk="key")

    def _migrate_1_to_2(self) -> None:
        self.db.execute("ALTER TABLE runs ADD COLUMN work_key TEXT")
        self.db.execute("ALTER TABLE runs ADD COLUMN copied_from TEXT")
        for row in list(self.db.query("SELECT id, config FROM runs")):
            self.db.table("runs").update(row["id"], {"work_key": work_key(json.loads(row["config"]))})
        self.db.table("runs").create_index(["work_key", "status"], if_not_exists=True)

    def _migrate_2_to_3(self) -> None:
        self.db.execute("ALTER TABLE runs ADD COLUMN threads TEXT")

    def _migrate_3_to_4(self) -> None:
        """runs.machine and runs.driver; checkpoint paths, written relative to the working directory of the
        command that made them, rewritten relative to the database's folder (from their 'checkpoints' part)."""
        self.db.execute("ALTER TABLE runs ADD COLUMN machine TEXT")
        self.db.execute("ALTER TABLE runs ADD COLUMN driver TEXT")
        for row in list(self.db.query("SELECT run_id, step, path FROM checkpoints")):
            parts = Path(row["path"]).parts
            if Path(row["path"]).is_absolute() or "checkpoints" not in parts:
                continue
            i = len(parts) - 1 - parts[::-1].index("checkpoints")
            self.db.execute(
                "UPDATE checkpoints SET path = ? WHERE run_id = ? AND step = ?",
                [str(Path(*parts[i:])), row["run_id"], row["step"]],
            )
        self.db.table("meta").upsert({"key": "schema_version", "value": str(SCHEMA_VERSION)}, pk="key")

    @contextmanager
    def transaction(self) -> Iterator[sqlite_utils.Database]:
        """One write transaction, taken with BEGIN IMMEDIATE (never a deferred upgrade)."""
        conn = self.db.conn
        conn.execute("BEGIN IMMEDIATE")
        try:
            yield self.db
        except BaseException:
            conn.execute("ROLLBACK")
            raise
        conn.execute("COMMIT")

    # -- runs ---------------------------------------------------------------------------
    def run(self, run_id: str) -> dict | None:
        """The row of run ``run_id``, or None."""
        rows = list(self.db.query("SELECT * FROM runs WHERE id = ?", [run_id]))
        return rows[0] if rows else None

    def runs(self, experiment: str | None = None, profile: str | None = None, status: str | None = None) -> list[dict]:
        """The rows of the runs that match every filter given."""
        where, args = [], []
        for col, val in (("experiment", experiment), ("profile", profile), ("status", status)):
            if val is not None:
                where.append(f"{col} = ?")
                args.append(val)
        sql = "SELECT * FROM runs" + (" WHERE " + " AND ".join(where) if where else "")
        return list(self.db.query(sql + " ORDER BY experiment, variant, profile, seed", args))

    @staticmethod
    def snapshot(row: dict | None) -> tuple:
        """What a run's row looked like when a plan was made: a claim goes ahead only if it still does."""
        return (None,) if row is None else (row["status"], row.get("driver"), row["started_at"], row["finished_at"])

    def start_run(self, spec, task_id: str, provenance: dict) -> None:
        """Insert or reset the row of a run about to execute (its finished data stays if resuming); the row
        names this process as its driver. Call inside the transaction that checked the claim (runner)."""
        t = now()
        existing = self.run(spec.id)
        row = {
            "id": spec.id,
            "experiment": spec.experiment,
            "variant": spec.variant,
            "profile": spec.profile,
            "seed": spec.seed,
            "config": json.dumps(spec.config, sort_keys=True),
            "status": "running",
            "error": None,
            "task": task_id,
            "started_at": t,
            "heartbeat_at": t,
            "finished_at": None,
            "work_key": spec.work_key,
            "copied_from": None,
            "driver": driver_id(),
            **provenance,
        }
        if existing is None:
            row.update(created_at=t, steps_done=0, wall_s=0.0)
            self.db.table("runs").insert(row)
        else:
            # a segment whose driver died (still 'running') keeps its time up to its last heartbeat
            self.db.table("runs").update(spec.id, {**row, "wall_s": progress(existing)[0]})

    def twin(self, spec, status: str = "finished") -> dict | None:
        """A run other than ``spec`` with the same work key (the same computation) and this status."""
        rows = list(
            self.db.query(
                "SELECT * FROM runs WHERE work_key = ? AND status = ? AND id != ? "
                "AND copied_from IS NULL ORDER BY finished_at, heartbeat_at DESC LIMIT 1",
                [spec.work_key, status, spec.id],
            )
        )
        return rows[0] if rows else None

    def copy_run(self, source_id: str, spec, provenance: dict) -> None:
        """Make ``spec`` a finished run holding the results of ``source_id`` (same work key).

        Curves, evaluations, grid points and summaries are copied; the final checkpoint is
        hard-linked (copied where links are not possible) under the copy's own directory, so that
        rerunning the source with --force does not take it away.
        """
        src = self.run(source_id)
        if src is None:
            raise StoreError(f"{self.path}: no run {source_id} to copy")
        t = now()
        self.delete_results(spec.id)
        row = {
            "id": spec.id,
            "experiment": spec.experiment,
            "variant": spec.variant,
            "profile": spec.profile,
            "seed": spec.seed,
            "config": json.dumps(spec.config, sort_keys=True),
            "status": "finished",
            "error": None,
            "task": src["task"],
            "created_at": t,
            "started_at": None,
            "finished_at": t,
            "heartbeat_at": t,
            "wall_s": 0.0,
            "steps_done": src["steps_done"],
            "work_key": spec.work_key,
            "copied_from": source_id,
            **provenance,
        }
        self.db.table("runs").upsert(row, pk="id")
        for table, cols in (
            ("curves", "step, metric, value"),
            ("evaluations", "point, metric, value"),
            ("grid_points", "point, axis, value"),
            ("summaries", "metric, value"),
        ):
            self.db.execute(
                f"INSERT INTO {table} (run_id, {cols}) SELECT ?, {cols} FROM {table} WHERE run_id = ?",
                [spec.id, source_id],
            )
        self.db.table("runs").update(spec.id, {"machine": src.get("machine")})
        ckpt = self.latest_checkpoint(source_id)
        if ckpt is not None and Path(ckpt["path"]).is_file():
            target = self.checkpoint_dir / "copies" / spec.id / Path(ckpt["path"]).name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.unlink(missing_ok=True)
            try:
                os.link(ckpt["path"], target)
            except OSError:
                shutil.copyfile(ckpt["path"], target)
            self.add_checkpoint(spec.id, ckpt["step"], str(target), ckpt["bytes"])

    def set_status(self, run_ids: Iterable[str], status: str, error: str | None = None) -> None:
        """Set the status (and error) of the runs."""
        assert status in STATUSES
        t = now()
        for rid in run_ids:
            row = self.run(rid)
            if row is None:
                continue
            extra = {"finished_at": t} if status in ("finished", "failed") else {}
            wall = (row["wall_s"] or 0.0) + (t - row["started_at"] if row["started_at"] else 0.0)
            self.db.table("runs").update(
                rid, {"status": status, "error": error, "heartbeat_at": t, "wall_s": wall, "started_at": None, **extra}
            )

    def record_threads(self, run_ids: Iterable[str], used: list[int]) -> None:
        """Provenance: the torch thread counts a run's task used, first used first, and how often it
        switched ('2,1 (5 switches)'; '1' for a fixed count)."""
        text = ",".join(dict.fromkeys(map(str, used))) + (f" ({len(used) - 1} switches)" if len(used) > 1 else "")
        for rid in run_ids:
            self.db.table("runs").update(rid, {"threads": text})

    def heartbeat(self, run_ids: Iterable[str], steps_done: int | None = None) -> None:
        """Mark the runs alive now (and how far they are)."""
        t = now()
        for rid in run_ids:
            values = {"heartbeat_at": t}
            if steps_done is not None:
                values["steps_done"] = steps_done
            self.db.table("runs").update(rid, values)

    def delete_results(self, run_id: str, after_step: int = -1) -> None:
        """Drop what a run produced after ``after_step`` (everything for -1): for resume and --force."""
        self.db.execute("DELETE FROM curves WHERE run_id = ? AND step > ?", [run_id, after_step])
        if after_step < 0:
            for table in ("evaluations", "grid_points", "summaries", "checkpoints"):
                self.db.execute(f"DELETE FROM {table} WHERE run_id = ?", [run_id])
        else:
            self.db.execute("DELETE FROM evaluations WHERE run_id = ?", [run_id])
            self.db.execute("DELETE FROM summaries WHERE run_id = ?", [run_id])
            self.db.execute("DELETE FROM checkpoints WHERE run_id = ? AND step > ?", [run_id, after_step])

    # -- results ------------------------------------------------------------------------
    def add_curve_points(self, rows: list[dict]) -> None:
        """Store curve points {run_id, metric, step, value} (a point written twice keeps the last)."""
        self.db.table("curves").upsert_all(rows, pk=("run_id", "metric", "step"))

    def add_evaluations(self, run_id: str, points: dict[str, list[float]], metrics: dict[str, list[float]]) -> None:
        """Store a run's per-grid-point results: points[axis][p] and metrics[name][p]."""
        self.db.table("grid_points").upsert_all(
            (
                {"run_id": run_id, "point": i, "axis": axis, "value": v}
                for axis, vals in points.items()
                for i, v in enumerate(vals)
            ),
            pk=("run_id", "axis", "point"),
        )
        self.db.table("evaluations").upsert_all(
            (
                {"run_id": run_id, "point": i, "metric": m, "value": v}
                for m, vals in metrics.items()
                for i, v in enumerate(vals)
            ),
            pk=("run_id", "metric", "point"),
        )

    def set_summary(self, run_id: str, summary: dict[str, float]) -> None:
        """Store a run's summary metrics."""
        self.db.table("summaries").upsert_all(
            ({"run_id": run_id, "metric": k, "value": float(v)} for k, v in summary.items()), pk=("run_id", "metric")
        )

    def add_checkpoint(self, run_id: str, step: int, path: str, size: int) -> None:
        """Record a checkpoint file of a run (its path relative to the database's folder)."""
        self.db.table("checkpoints").upsert(
            {"run_id": run_id, "step": step, "path": self._relative(path), "bytes": size, "created_at": now()},
            pk=("run_id", "step"),
        )

    def latest_checkpoint(self, run_id: str) -> dict | None:
        """The run's newest checkpoint row, its path resolved against the database's folder."""
        rows = list(self.db.query("SELECT * FROM checkpoints WHERE run_id = ? ORDER BY step DESC LIMIT 1", [run_id]))
        return self._resolved(rows[0]) if rows else None

    def older_checkpoints(self, run_id: str, keep_step: int) -> list[dict]:
        """The checkpoint rows of a run older than ``keep_step`` (to delete)."""
        return [
            self._resolved(r)
            for r in self.db.query("SELECT * FROM checkpoints WHERE run_id = ? AND step < ?", [run_id, keep_step])
        ]

    def referenced(self, path: str) -> bool:
        """Whether any checkpoint row still points at ``path`` (a file shared by the seeds of a task)."""
        return (
            self.db.execute("SELECT 1 FROM checkpoints WHERE path = ? LIMIT 1", [self._relative(path)]).fetchone()
            is not None
        )

    def drop_checkpoint_rows(self, run_id: str, before_step: int) -> None:
        """Forget a run's checkpoint rows older than ``before_step``."""
        self.db.execute("DELETE FROM checkpoints WHERE run_id = ? AND step < ?", [run_id, before_step])

    def summary(self, run_id: str) -> dict[str, float]:
        """A run's summary metrics."""
        return {
            r["metric"]: r["value"]
            for r in self.db.query("SELECT metric, value FROM summaries WHERE run_id = ?", [run_id])
        }

    def curves(self, run_id: str) -> dict[str, list[tuple[int, float]]]:
        """A run's curves: {metric: [(step, value), ...]} in step order."""
        out: dict[str, list[tuple[int, float]]] = {}
        for r in self.db.query(
            "SELECT metric, step, value FROM curves WHERE run_id = ? ORDER BY metric, step", [run_id]
        ):
            out.setdefault(r["metric"], []).append((r["step"], r["value"]))
        return out

    def evaluations(self, run_id: str) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
        """A run's per-grid-point results: (points[axis], metrics[name])."""
        points: dict[str, list[float]] = {}
        for r in self.db.query("SELECT axis, value FROM grid_points WHERE run_id = ? ORDER BY axis, point", [run_id]):
            points.setdefault(r["axis"], []).append(r["value"])
        metrics: dict[str, list[float]] = {}
        for r in self.db.query(
            "SELECT metric, value FROM evaluations WHERE run_id = ? ORDER BY metric, point", [run_id]
        ):
            metrics.setdefault(r["metric"], []).append(r["value"])
        return points, metrics
