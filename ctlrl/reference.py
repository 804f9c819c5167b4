"""Stored metrics committed to the repository, and the regression check against them.

``results/reference/<profile>/`` holds, for every finished run of that profile, its summary, curves and
per-grid-point evaluations: one file per experiment (``<experiment>.ref.xz``), so an export rewrites only
the files of the experiments whose runs changed (issue 44; a whole-profile file, ``<profile>.ref.xz``, is
read and written as before where named). Each run names the machine type that computed it
(``machines`` maps the keys to CPU, arithmetic and library versions): one file holds the numbers of
several machine types, and the check compares a run only with the run of its own machine type, bit
for bit.

Kept small (issue 31), losslessly: the file is an xz stream of a JSON header (the document with each
list of numbers replaced by its place in a blob) and the blob, every float64 and int64 as its exact
bits, byte-shuffled so xz finds the shared exponents (``pack``). And one run per experiment, variant and
seed carries its arrays, the one readers take (the portable arithmetic's where there is one, else the
main machine type's); the same run of any other machine type keeps its summary values and a SHA-256
digest of each array (``digests``), which the bit-for-bit check compares just as well, naming the array
that differs. ``.json`` files (format 1 or 2, plain JSON) are read as well and written where named.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import lzma
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .errors import UsageError
from .provenance import machine_key, machine_label, name_only
from .results import RunResult, StoreResults, default_catalog

if TYPE_CHECKING:
    from .spec import Catalog

REFERENCE_DIR = Path("results") / "reference"
SUFFIX = ".ref.xz"
FORMAT = 2  # 1: one machine type per file ("machine"); 2: several ("machines"; each run names its own)
MAGIC = b"ctlrl-reference-pack-1\n"
NONE_BITS = 0x7FF80000DEADBEEF  # a NaN payload that stands for JSON's null (a NaN through SQLite) in the blob
ARRAYS = ("curves", "evaluations")  # the parts of a run a digest-only run keeps as digests
# Curves an experiment's later seeds keep (the first seed keeps all); the others stay as digests, which the
# check compares, where no figure or claim reads them: Figs 3.10/3.11 draw the first seed's curves and every
# seed's ||x||, their claims read ||x|| (tests/test_reference.py draws and judges both forms alike).
SEED_CURVES = {"chapter3-varying": ("norm",)}


def reference_path(profile: str) -> Path:
    """The committed reference of ``profile``: a folder of one packed file per experiment."""
    return REFERENCE_DIR / profile


def is_folder(path: Path) -> bool:
    """Whether ``path`` names a reference folder (an existing directory, or a name without a file suffix)."""
    path = Path(path)
    return path.is_dir() or not (path.name.endswith(SUFFIX) or path.suffix in (".json", ".xz"))


def _numbers(x) -> str | None:
    """'i8' / 'f8' for a list of numbers (ints; or floats, ints and None), else None."""
    if not isinstance(x, list) or not x or any(isinstance(v, bool) for v in x):
        return None
    if all(isinstance(v, int) for v in x):
        return "i8"
    if all(isinstance(v, (int, float)) or v is None for v in x):
        return "f8"
    return None


def _bits(values: list, kind: str) -> np.ndarray:
    if kind == "i8":
        return np.asarray(values, dtype=np.int64)
    out = np.asarray([math.nan if v is None else v for v in values], dtype=np.float64).view(np.uint64)
    out[[i for i, v in enumerate(values) if v is None]] = NONE_BITS
    return out


def _unbits(a: np.ndarray, kind: str) -> list:
    if kind == "i8":
        return a.astype(np.int64).tolist()
    none = a == NONE_BITS
    values = a.view(np.float64).tolist()
    for i in np.flatnonzero(none):
        values[i] = None
    return values


def _shuffle(a: np.ndarray) -> bytes:
    return np.frombuffer(a.tobytes(), dtype=np.uint8).reshape(-1, 8).T.tobytes()


def _unshuffle(raw: bytes, dtype) -> np.ndarray:
    return np.frombuffer(raw, dtype=np.uint8).reshape(8, -1).T.copy().view(dtype).ravel()


def pack(data: dict) -> bytes:
    """The document as an xz stream: MAGIC, the header's length, the header JSON and the shuffled blobs.
    Canonical: dicts are walked in key order, so the bytes depend on the document alone, not on the order
    its keys were made in (a run read back from a file and the same run fresh from a database pack alike;
    before, an export rewrote every experiment whose file had been written from a database)."""
    blobs: dict[str, list[np.ndarray]] = {"i8": [], "f8": []}
    sizes = {"i8": 0, "f8": 0}

    def walk(x):
        kind = _numbers(x)
        if kind:
            blobs[kind].append(_bits(x, kind))
            at = sizes[kind]
            sizes[kind] += len(x)
            return {"$": [kind, at, len(x)]}
        if isinstance(x, dict):
            return {k: walk(x[k]) for k in sorted(x)}
        if isinstance(x, list):
            return [walk(v) for v in x]
        return x

    header = json.dumps({"doc": walk(data), "sizes": sizes}, sort_keys=True, separators=(",", ":")).encode()
    body = b"".join(_shuffle(np.concatenate(blobs[k])) if blobs[k] else b"" for k in ("i8", "f8"))
    return lzma.compress(MAGIC + len(header).to_bytes(8, "little") + header + body, preset=6)


def unpack(raw: bytes) -> dict:
    """The document of a packed reference file's bytes (``pack``'s inverse)."""
    raw = lzma.decompress(raw)
    if not raw.startswith(MAGIC):
        raise ValueError("an xz stream, but not a packed ctlrl reference")
    at = len(MAGIC)
    n = int.from_bytes(raw[at : at + 8], "little")
    head = json.loads(raw[at + 8 : at + 8 + n])
    start, arrays = at + 8 + n, {}
    for kind, dtype in (("i8", np.int64), ("f8", np.uint64)):
        size = head["sizes"][kind] * 8
        arrays[kind] = _unshuffle(raw[start : start + size], dtype)
        start += size

    def walk(x):
        if isinstance(x, dict):
            if set(x) == {"$"}:
                kind, offset, length = x["$"]
                return _unbits(arrays[kind][offset : offset + length], kind)
            return {k: walk(v) for k, v in x.items()}
        if isinstance(x, list):
            return [walk(v) for v in x]
        return x

    return walk(head["doc"])


def digests(run: dict) -> dict[str, str]:
    """SHA-256 of each array of a run's curves and evaluations, by its path ('curves.kappa.value'), over the
    exact bits ``pack`` stores; a digest-only run carries these in place of the arrays."""
    if "digests" in run:
        return dict(run["digests"])
    out = dict(run.get("array_digests", {}))

    def walk(prefix, x):
        kind = _numbers(x)
        if kind:
            out[prefix] = f"{kind}:{len(x)}:" + hashlib.sha256(_bits(x, kind).tobytes()).hexdigest()
        elif isinstance(x, dict):
            for k in sorted(x):
                walk(f"{prefix}.{k}", x[k])
        elif isinstance(x, list) and not x:
            out[prefix] = "empty"

    for part in ARRAYS:
        walk(part, run.get(part, {}))
    return out


def carrier_rank(r: dict, main: str) -> tuple:
    """Which run of one experiment, variant and seed carries the arrays: portable, then the main machine."""
    execution = r.get("execution") or {}
    return (execution.get("arithmetic") != "portable", "device" in execution, r["machine"] != main, r["machine"])


def main_machine(data: dict) -> str | None:
    """The machine type with the most native CPU runs in the file (ties: the key's order)."""
    native = [r["machine"] for r in data["runs"] if not r.get("execution")]
    return min(set(native), key=lambda k: (-native.count(k), k)) if native else None


def _later_seed_curves(r: dict, keep: tuple[str, ...]) -> dict:
    """Run ``r`` with only the curves ``keep``; the others' digests under ``array_digests``."""
    dropped = {m: c for m, c in r["curves"].items() if m not in keep}
    return {
        **r,
        "curves": {m: c for m, c in r["curves"].items() if m in keep},
        "array_digests": {**r.get("array_digests", {}), **digests({"curves": dropped})},
    }


def thinned(data: dict) -> dict:
    """The document with one run per experiment, variant and seed keeping its arrays (``carrier_rank``)
    and the others digest-only (their summaries kept); of the experiments in SEED_CURVES, the later seeds'
    carriers keep the curves named there."""
    main = main_machine(data) or ""
    best: dict[tuple, dict] = {}
    for r in data["runs"]:
        at = (r["experiment"], r["variant"], r["seed"])
        if "digests" not in r and (at not in best or carrier_rank(r, main) < carrier_rank(best[at], main)):
            best[at] = r
    first: dict[tuple, int] = {}
    for e, v, seed in best:
        first[(e, v)] = min(seed, first.get((e, v), seed))
    keep = {id(r) for r in best.values()}
    runs = []
    for r in data["runs"]:
        if "digests" in r:
            runs.append(r)
        elif id(r) not in keep:
            runs.append({**{k: v for k, v in r.items() if k not in (*ARRAYS, "array_digests")}, "digests": digests(r)})
        elif r["experiment"] in SEED_CURVES and r["seed"] != first[(r["experiment"], r["variant"])]:
            runs.append(_later_seed_curves(r, SEED_CURVES[r["experiment"]]))
        else:
            runs.append(r)
    return {**data, "runs": runs}


def _key(r: dict) -> tuple:
    """A run's place in a reference: experiment, variant, seed and the machine type that computed it."""
    return r["experiment"], r["variant"], r["seed"], r["machine"]


def normalised(data: dict) -> dict:
    """A reference document in the current format (a format-1 file: all its runs on its one machine)."""
    if "machines" in data:
        return data
    machine = data.get("machine") or {}
    key = machine_key(machine)
    runs, failed = data.get("runs", []), data.get("failed", [])
    return {
        "format": FORMAT,
        "profile": data["profile"],
        "machines": {key: machine} if runs or failed else {},
        "runs": [{**r, "machine": key} for r in runs],
        "failed": [{**r, "machine": key} for r in failed],
    }


def _load_file(path: Path) -> dict:
    raw = Path(path).read_bytes()
    if raw.startswith(b"\xfd7zXZ\x00"):
        try:
            return normalised(unpack(raw))
        except (lzma.LZMAError, EOFError) as e:
            raise ValueError(f"{path}: a damaged xz stream ({e})") from None
    try:
        return normalised(json.loads(raw))
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: neither a packed reference nor JSON ({e})") from None


def folder_files(path: Path) -> list[Path]:
    """The per-experiment files of a reference folder, in name order."""
    return sorted(Path(path).glob(f"*{SUFFIX}"))


def combined(docs: list[dict], source: Path | str = "") -> dict:
    """One reference document of several (the files of a folder): every run and failure, the machines of all."""
    if not docs:
        raise ValueError(f"{source}: no {SUFFIX} files")
    profiles = {d["profile"] for d in docs}
    if len(profiles) != 1:
        raise ValueError(f"{source}: files of several profiles ({', '.join(sorted(profiles))})")
    machines: dict[str, dict] = {}
    for d in docs:
        machines.update(d["machines"])
    return {
        "format": FORMAT,
        "profile": profiles.pop(),
        "machines": machines,
        "runs": sorted((r for d in docs for r in d["runs"]), key=_key),
        "failed": sorted((r for d in docs for r in d["failed"]), key=_key),
    }


def load(path: Path) -> dict:
    """A reference in the current format: a folder of per-experiment files, or one file, packed
    (``.ref.xz``) or plain JSON. ValueError (naming the file) for a damaged or foreign one."""
    path = Path(path)
    if path.is_dir():
        return combined([_load_file(f) for f in folder_files(path)], path)
    return _load_file(path)


def build(store, catalog, profile: str) -> dict:
    """The database's current runs of ``profile``, every execution (native, portable, cuda), each run
    with the machine type that computed it."""
    machines: dict[str, dict] = {}
    runs, failed = [], []
    for execution in StoreResults(store, catalog).executions(profile):
        results = StoreResults(store, catalog, execution)
        extra = {"execution": execution} if execution else {}
        for exp in catalog:
            for r in results.runs(exp.name, profile):
                runs.append(
                    {
                        "experiment": r.experiment,
                        "variant": r.variant,
                        "seed": r.seed,
                        "run_id": r.run_id,
                        "machine": r.machine,
                        **extra,
                        "summary": r.summary,
                        "curves": {
                            m: {"step": [s for s, _ in rows], "value": [v for _, v in rows]}
                            for m, rows in sorted(r.curves.items())
                        },
                        "evaluations": {"points": r.points, "metrics": r.metrics},
                        "system": r.system,
                    }
                )
            for row in results.failures(exp.name, profile):
                machine = results.machine(row)
                machines[machine_key(machine)] = machine
                failed.append(
                    {
                        "experiment": row["experiment"],
                        "variant": row["variant"],
                        "seed": row["seed"],
                        "machine": machine_key(machine),
                        **extra,
                        "error": (row["error"] or "").splitlines()[0],
                    }
                )
        machines.update(results.machines)
    runs.sort(key=_key)
    failed.sort(key=_key)
    used = {r["machine"] for r in runs} | {r["machine"] for r in failed}
    return {
        "format": FORMAT,
        "profile": profile,
        "machines": {k: v for k, v in machines.items() if k in used},
        "runs": runs,
        "failed": failed,
    }


def _current_id(catalog, profile: str, run: dict) -> str | None:
    """The run id experiments.yaml gives this run's experiment, variant, seed and execution now (None: gone)."""
    exp = catalog.experiments.get(run["experiment"])
    if exp is None or run["variant"] not in exp.variant_names:
        return None
    return exp.runs(profile, [run["seed"]], [run["variant"]], run.get("execution"))[0].id


def merge(fresh: dict, existing: dict, catalog, profile: str) -> tuple[dict, dict[str, int]]:
    """``fresh`` (built from the database) with the runs of ``existing`` (the reference file) that the
    database lacks: a run of the file is replaced only by the database's run of the same experiment,
    variant, seed and machine type, so an export on one machine type never drops another's numbers. A run
    of the file is kept where its run id is still the one experiments.yaml gives (the same config and
    code version), dropped where it is stale. Failures are kept like runs."""
    existing = normalised(existing)
    counts = {"database": len(fresh["runs"]), "kept": 0, "dropped": 0}
    if existing.get("profile") != profile:
        counts["dropped"] = len(existing.get("runs", []))
        return fresh, counts
    have = {_key(r) for r in fresh["runs"]} | {_key(r) for r in fresh["failed"]}
    runs, failed = list(fresh["runs"]), list(fresh["failed"])
    for r in existing["runs"]:
        if _key(r) in have:
            continue
        if _current_id(catalog, profile, r) == r["run_id"]:
            runs.append(r)
            counts["kept"] += 1
        else:
            counts["dropped"] += 1
    for r in existing["failed"]:
        if _key(r) not in have and _current_id(catalog, profile, r) is not None:
            failed.append(r)
    runs.sort(key=_key)
    failed.sort(key=_key)
    machines = {**existing["machines"], **fresh["machines"]}
    used = {r["machine"] for r in runs} | {r["machine"] for r in failed}
    return {
        **fresh,
        "machines": {k: v for k, v in machines.items() if k in used},
        "runs": runs,
        "failed": failed,
    }, counts


def name_only_match(data: dict, machine: dict) -> str | None:
    """The key of ``data``'s machine type stored before the CPU identity was recorded (no ``cpu_family``)
    whose every field equals native ``machine``'s: the same CPU name and software, perhaps another CPU
    generation (provenance.cpu_identity), so a comparison with it may fail for a correct program."""
    legacy = machine_key(name_only(machine))
    held = normalised(data)["machines"].get(legacy)
    return legacy if held is not None and "cpu_family" not in held else None


def as_machine(data: dict, key: str) -> dict:
    """``data`` with every run and failure labelled machine type ``key``."""
    return {
        **data,
        "runs": [{**r, "machine": key} for r in data["runs"]],
        "failed": [{**r, "machine": key} for r in data["failed"]],
    }


def of_machine(data: dict, key: str) -> dict:
    """The part of a reference computed on machine type ``key``."""
    data = normalised(data)
    return {
        **data,
        "machines": {k: v for k, v in data["machines"].items() if k == key},
        "runs": [r for r in data["runs"] if r["machine"] == key],
        "failed": [r for r in data["failed"] if r["machine"] == key],
    }


def _dumps(obj, depth: int = 0) -> str:
    """Sorted, indented JSON with each list of numbers on one line (one line per metric in a diff)."""
    pad, inner = " " * depth, " " * (depth + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        items = [f"{inner}{json.dumps(k)}: {_dumps(v, depth + 1)}" for k, v in sorted(obj.items())]
        return "{\n" + ",\n".join(items) + f"\n{pad}}}"
    if isinstance(obj, list) and obj and not all(isinstance(v, (int, float)) for v in obj):
        return "[\n" + ",\n".join(f"{inner}{_dumps(v, depth + 1)}" for v in obj) + f"\n{pad}]"
    return json.dumps(obj)


def _write_bytes(raw: bytes, path: Path, same=None) -> bool:
    """Write ``raw`` to ``path`` through a temporary file unless the file holds those bytes already (or,
    given ``same``, bytes that ``same`` finds equal to them)."""
    if path.is_file() and (path.read_bytes() == raw or (same is not None and same(path.read_bytes(), raw))):
        return False
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(raw)
    tmp.replace(path)
    return True


def _same_document(old: bytes, new: bytes) -> bool:
    """Whether two packed files hold one document: a file packed before ``pack`` was canonical holds the
    same numbers in another order, and is left as it is rather than rewritten into git's history."""
    try:
        return pack(unpack(old)) == new
    except (ValueError, lzma.LZMAError):
        return False


def per_experiment(data: dict) -> dict[str, dict]:
    """The document split by experiment, each part with only the machine types its runs name."""
    names = sorted({r["experiment"] for r in data["runs"]} | {r["experiment"] for r in data["failed"]})
    out = {}
    for name in names:
        runs = [r for r in data["runs"] if r["experiment"] == name]
        failed = [r for r in data["failed"] if r["experiment"] == name]
        used = {r["machine"] for r in runs} | {r["machine"] for r in failed}
        out[name] = {
            **data,
            "machines": {k: v for k, v in data["machines"].items() if k in used},
            "runs": runs,
            "failed": failed,
        }
    return out


def write(data: dict, path: Path) -> list[Path]:
    """Write a reference and return the files (re)written. A folder (``is_folder``): one packed file per
    experiment, each thinned on its own, rewritten only where its bytes change, and the files of experiments
    the document no longer has removed. A file: packed where ``path`` ends in .xz, else sorted, indented
    JSON. One run per experiment, variant and seed keeps its arrays either way (``thinned``)."""
    path = Path(path)
    if is_folder(path):
        path.mkdir(parents=True, exist_ok=True)
        parts = per_experiment(data)
        written = [
            path / f"{n}{SUFFIX}"
            for n, part in parts.items()
            if _write_bytes(pack(thinned(part)), path / f"{n}{SUFFIX}", _same_document)
        ]
        for stale in folder_files(path):
            if stale.name[: -len(SUFFIX)] not in parts:
                stale.unlink()
                written.append(stale)
        return written
    path.parent.mkdir(parents=True, exist_ok=True)
    data = thinned(data)
    raw = pack(data) if path.name.endswith(".xz") else (_dumps(data) + "\n").encode()
    _write_bytes(raw, path)
    return [path]


def _num(x) -> float:
    """A stored value; None is a NaN that went through SQLite or JSON (e.g. the reward of the satisfying
    trajectories when none satisfies the formula)."""
    return math.nan if x is None else float(x)


def _same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


def _walk(prefix: str, ref, new, out: list[str]) -> None:
    if isinstance(ref, dict) and isinstance(new, dict):
        for k in sorted(set(ref) | set(new)):
            at = f"{prefix}.{k}" if prefix else k
            if k not in new:
                out.append(f"{at}: in the reference, not produced now")
            elif k not in ref:
                out.append(f"{at}: produced now, not in the reference")
            else:
                _walk(at, ref[k], new[k], out)
    elif isinstance(ref, list) and isinstance(new, list):
        if len(ref) != len(new):
            out.append(f"{prefix}: {len(ref)} values in the reference, {len(new)} now")
            return
        bad = [i for i, (a, b) in enumerate(zip(ref, new)) if not _same(_num(a), _num(b))]
        if bad:
            i = bad[0]
            out.append(f"{prefix}: {len(bad)} of {len(ref)} values differ, first [{i}]: {ref[i]!r} -> {new[i]!r}")
    elif isinstance(ref, (int, float, type(None))) and isinstance(new, (int, float, type(None))):
        if not _same(_num(ref), _num(new)):
            out.append(f"{prefix}: {ref!r} -> {new!r}")
    elif ref != new:
        out.append(f"{prefix}: {ref!r} -> {new!r}")


def _numbers_of(r: dict, as_digests: bool) -> dict:
    """What the check compares of a run: its summary and arrays, or its summary and the arrays' digests."""
    if as_digests:
        return {"summary": r["summary"], "digests": digests(r)}
    return {p: r[p] for p in ("summary", *ARRAYS)}


def compare(ref: dict, new: dict) -> tuple[list[str], list[str]]:
    """(machine types compared, differences): ``new``'s runs against ``ref``'s runs of the same machine
    type, bit for bit. A machine type of ``new`` that ``ref`` does not hold is not compared (numbers from
    another CPU or arithmetic are not the same computation); the caller says so."""
    ref, new = normalised(ref), normalised(new)
    compared = sorted(
        k for k in {r["machine"] for r in new["runs"]} | {r["machine"] for r in new["failed"]} if k in ref["machines"]
    )
    key = lambda r: f"{r['experiment']}/{r['variant']}/seed{r['seed']}"  # noqa: E731
    diffs: list[str] = []
    for machine in compared:
        a, b = of_machine(ref, machine), of_machine(new, machine)
        held, made = {key(r): r for r in a["runs"]}, {key(r): r for r in b["runs"]}
        by_digest = {k for k, r in held.items() if "digests" in r or "array_digests" in r}  # by digest
        _walk(
            "",
            {k: _numbers_of(r, k in by_digest) for k, r in held.items()},
            {k: _numbers_of(r, k in by_digest) for k, r in made.items()},
            diffs,
        )
        ref_failed = {key(r): r["error"] for r in a["failed"]}
        new_failed = {key(r): r["error"] for r in b["failed"]}
        for k in sorted(set(ref_failed) | set(new_failed)):  # a divergence is a result too, when it is the same one
            if ref_failed.get(k) != new_failed.get(k):
                diffs.append(
                    f"{k}: failed {ref_failed.get(k, '(not failed)')!r} in the reference, "
                    f"{new_failed.get(k, '(not failed)')!r} now"
                )
    return compared, diffs


def spread(data: dict, a: str, b: str) -> dict[str, list[float]]:
    """Per run held by both machine types ``a`` and ``b``: the relative difference |x - y| / max(|x|, |y|) of
    each summary value (the numbers claims read; 0.0: the same bits; a NaN or infinity on one side only: 1)."""
    data = normalised(data)
    runs = {m: {_label(r): r for r in of_machine(data, m)["runs"]} for m in (a, b)}
    out = {}
    for name in sorted(set(runs[a]) & set(runs[b])):
        xa, xb = runs[a][name]["summary"], runs[b][name]["summary"]
        diffs = []
        for k in sorted(set(xa) & set(xb)):
            x, y = _num(xa[k]), _num(xb[k])
            if _same(x, y):
                diffs.append(0.0)
            elif not (math.isfinite(x) and math.isfinite(y)):
                diffs.append(1.0)
            else:
                diffs.append(abs(x - y) / max(abs(x), abs(y)))
        out[name] = diffs
    return out


def _label(r: dict) -> str:
    return f"{r['experiment']}/{r['variant']}/seed{r['seed']}"


def spread_table(data: dict, a: str, b: str) -> str:
    """Markdown: per experiment, how far machine types ``a`` and ``b`` stand apart on the summary values of the
    runs both hold (reference.spread): how many are the same bits, the median and the 90th percentile of the
    relative differences."""
    data = normalised(data)
    per_run = spread(data, a, b)
    by_exp: dict[str, list[float]] = {}
    for name, diffs in per_run.items():
        by_exp.setdefault(name.split("/")[0], []).extend(diffs)
    every = sorted(d for diffs in per_run.values() for d in diffs)
    label = lambda k: machine_label(data["machines"][k])  # noqa: E731
    lines = [
        f"{label(a)} (`{a}`) against {label(b)} (`{b}`): {len(per_run)} runs held by both, {len(every)} summary "
        f"values, {sum(d == 0.0 for d in every)} of them the same bits; median relative difference "
        f"{_quantile(every, 0.5):.2g}, 90th percentile {_quantile(every, 0.9):.2g}.",
        "",
        "| experiment | summary values | same bits | median relative difference | 90th percentile |",
        "|---|---|---|---|---|",
    ]
    for exp, vals in sorted(by_exp.items()):
        vals = sorted(vals)
        lines.append(
            f"| `{exp}` | {len(vals)} | {sum(v == 0.0 for v in vals)} | {_quantile(vals, 0.5):.2g} | "
            f"{_quantile(vals, 0.9):.2g} |"
        )
    return "\n".join(lines) + "\n"


def native_pairs(data: dict) -> list[tuple[str, str]]:
    """Every pair of the file's native CPU machine types, in key order."""
    natives = sorted(k for k, m in normalised(data)["machines"].items() if "cpu" in m)
    return [(a, b) for i, a in enumerate(natives) for b in natives[i + 1 :]]


def spread_tables(data: dict) -> str:
    """``spread_table`` for every pair of native machine types, one after the other."""
    return "\n".join(spread_table(data, a, b) for a, b in native_pairs(data))


def spread_summary(data: dict) -> str:
    """The first line of each pair's ``spread_table``, one per line."""
    return "".join(spread_table(data, a, b).split("\n")[0] + "\n" for a, b in native_pairs(data))


def _quantile(sorted_values: list[float], q: float) -> float:
    """The q-quantile of sorted values by the nearest rank (NaN for none)."""
    if not sorted_values:
        return math.nan
    return sorted_values[min(len(sorted_values) - 1, max(0, math.ceil(q * len(sorted_values)) - 1))]


LONG_COLUMNS = [
    "experiment",
    "variant",
    "seed",
    "run_id",
    "machine",
    "kind",
    "step",
    "point",
    "coords",
    "metric",
    "value",
]


def long_rows(data: dict):
    """The runs of a built reference as long-format rows (LONG_COLUMNS): every summary value, curve point
    and per-grid-point evaluation one row (``ctlrl export --format csv``)."""
    for r in data["runs"]:
        base = {
            "experiment": r["experiment"],
            "variant": r["variant"],
            "seed": r["seed"],
            "run_id": r["run_id"],
            "machine": r["machine"],
        }
        for m, v in sorted(r["summary"].items()):
            yield {**base, "kind": "summary", "step": "", "point": "", "coords": "", "metric": m, "value": v}
        for m, c in r["curves"].items():
            for s, v in zip(c["step"], c["value"]):
                yield {**base, "kind": "curve", "step": s, "point": "", "coords": "", "metric": m, "value": v}
        pts = r["evaluations"]["points"]
        for m, vals in sorted(r["evaluations"]["metrics"].items()):
            for i, v in enumerate(vals):
                coords = ";".join(f"{a}={pts[a][i]:g}" for a in sorted(pts))
                yield {**base, "kind": "evaluation", "step": "", "point": i, "coords": coords, "metric": m, "value": v}


class ReferenceResults:
    """The runs of a committed reference file (reference.py), read against ``catalog`` (default: the shipped one).

    Figures and claims read CPU runs. Where the file holds one run on several machine types, they read the
    one that carries its arrays (reference.carrier_rank: the portable arithmetic's, else the run of the
    machine type with the most native runs in the file, the main machine), so one figure does not mix
    machines where it need not; ``used`` counts the runs read per machine type, for the report and
    ``verify`` to name."""

    def __init__(self, path: str | Path, catalog: Catalog | None = None):
        self.source = str(path)
        self.data = load(Path(path))
        self.catalog = catalog if catalog is not None else default_catalog()
        main = main_machine(self.data) or ""
        chosen: dict[tuple, dict] = {}
        for r in self.data["runs"]:
            if "digests" in r or "device" in (r.get("execution") or {}):
                continue
            at = (r["experiment"], r["variant"], r["seed"])
            if at not in chosen or carrier_rank(r, main) < carrier_rank(chosen[at], main):
                chosen[at] = r
        self._runs = sorted(chosen.values(), key=lambda r: (r["experiment"], r["variant"], r["seed"]))
        self.used: dict[str, int] = {}
        for r in self._runs:
            self.used[r["machine"]] = self.used.get(r["machine"], 0) + 1

    @property
    def rows(self) -> list[dict]:
        """The runs read, as the file stores them (one per experiment, variant and seed: the carrier)."""
        return list(self._runs)

    def machine_names(self) -> str:
        """'Intel(R) Xeon(R) Processor (405 runs), AMD EPYC (12 runs)': the machine types the read runs come from."""
        label = lambda k: machine_label(self.data["machines"][k])  # noqa: E731
        return ", ".join(f"{label(k)} ({n} runs)" for k, n in sorted(self.used.items(), key=lambda kv: -kv[1]))

    def experiments(self, profile: str) -> set[str]:
        """The experiments with runs at ``profile`` (none at another profile: a file holds one)."""
        return {r["experiment"] for r in self._runs} if self.data.get("profile") == profile else set()

    def failures(self, experiment: str, profile: str) -> list[dict]:
        """The failed runs of ``experiment`` at ``profile`` that no finished run of the same key replaced."""
        if self.data.get("profile") != profile:
            return []
        done = {(r["experiment"], r["variant"], r["seed"]) for r in self._runs}
        return [  # a failure on one machine type that another computed is not a missing seed
            r
            for r in self.data.get("failed", [])
            if r["experiment"] == experiment and (r["experiment"], r["variant"], r["seed"]) not in done
        ]

    def runs(self, experiment: str, profile: str) -> list[RunResult]:
        """The finished runs of ``experiment`` at ``profile``, one machine type each (the file's main one first)."""
        if self.data.get("profile") != profile:
            return []
        out = []
        for r in self._runs:
            if r["experiment"] != experiment:
                continue
            curves = {m: list(zip(c["step"], c["value"])) for m, c in r["curves"].items()}
            out.append(
                RunResult(
                    r["experiment"],
                    r["variant"],
                    profile,
                    r["seed"],
                    r["run_id"],
                    r["summary"],
                    curves,
                    r["evaluations"]["points"],
                    r["evaluations"]["metrics"],
                    r.get("system", {}),
                    r["machine"],
                )
            )
        return sorted(out, key=lambda x: (x.variant, x.seed))


def _experiments(doc: dict, names: set[str], keep: bool) -> dict:
    """``doc`` with only the runs and failures of the experiments ``names`` (``keep``), or without them."""
    pick = lambda rows: [r for r in rows if (r["experiment"] in names) == keep]  # noqa: E731
    return {**doc, "runs": pick(doc["runs"]), "failed": pick(doc["failed"])}


def export(
    data: dict, path: Path, catalog: Catalog, profile: str, replace: bool = False, names: list[str] | None = None
) -> tuple[dict, dict, list]:
    """Write the built document ``data`` to the reference ``path`` (a folder or a file): merged with the
    runs it holds whose run ids still stand (``merge``), or alone with ``replace``. With ``names`` only
    those experiments' runs come from ``data`` (and ``replace`` replaces only theirs): every other
    experiment stays as the reference holds it. Returns (the document written, {database, kept, dropped}
    run counts, the files rewritten)."""
    if names is not None:
        data = _experiments(data, set(names), keep=True)
    if not (path.is_file() or folder_files(path)) or (replace and names is None):
        counts = {"database": len(data["runs"]), "kept": 0, "dropped": 0}
    else:
        try:
            held = load(path)
            if replace:
                held = _experiments(normalised(held), set(names or ()), keep=False)
            data, counts = merge(data, held, catalog, profile)
        except (ValueError, KeyError, TypeError, AttributeError) as e:
            raise UsageError(f"{path}: not a ctlrl reference file ({e}); --replace writes it anew") from None
    return data, counts, write(data, path)


def as_text(data: dict, fmt: str) -> str:
    """The document as indented JSON (``fmt`` 'json') or as the long CSV rows (LONG_COLUMNS)."""
    buf = io.StringIO()
    if fmt == "json":
        json.dump(data, buf, indent=1, sort_keys=True)
    else:
        w = csv.DictWriter(buf, fieldnames=LONG_COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(long_rows(data))
    return buf.getvalue()
