"""A reference file holds several machine types: export adds or replaces only its own machine type's runs,
the check compares a run only with the run of its own machine type, readers say which machine's run they use."""

import json

import pytest

from ctlrl import reference, spec
from ctlrl.provenance import cpu_identity, machine_key, machine_label
from ctlrl.reference import ReferenceResults

A = {"machine": "x86_64", "cpu": "Fake CPU A", "system": "Linux", "python": "3", "numpy": "2", "torch": "2"}
B = {**A, "cpu": "Fake CPU B"}
KA, KB = machine_key(A), machine_key(B)


def run(variant: str, machine: str, score: float) -> dict:
    (r,) = spec.load()["chapter3-lqr"].runs("smoke", variants=[variant])
    return {
        "experiment": "chapter3-lqr",
        "variant": variant,
        "seed": 0,
        "run_id": r.id,
        "machine": machine,
        "summary": {"good_fraction": score},
        "curves": {},
        "evaluations": {"points": {}, "metrics": {}},
        "system": {},
    }


def doc(machines: dict, runs: list[dict]) -> dict:
    return {"format": 2, "profile": "smoke", "machines": machines, "runs": runs, "failed": []}


@pytest.mark.slow
def test_an_export_on_one_machine_type_keeps_every_other_machine_types_runs():
    existing = doc({KA: A, KB: B}, [run("nominal", KA, 0.1), run("nominal", KB, 0.2), run("matched", KB, 0.3)])
    fresh = doc({KA: A}, [run("nominal", KA, 0.5)])  # machine A exports its rerun of nominal
    merged, counts = reference.merge(fresh, existing, spec.load(), "smoke")
    assert counts == {"database": 1, "kept": 2, "dropped": 0}
    got = {(r["variant"], r["machine"]): r["summary"]["good_fraction"] for r in merged["runs"]}
    assert got == {("nominal", KA): 0.5, ("nominal", KB): 0.2, ("matched", KB): 0.3}
    assert set(merged["machines"]) == {KA, KB}

    stale = {**run("matched", KA, 0.9), "run_id": "0000000000000000"}  # a config that is gone
    merged, counts = reference.merge(fresh, doc({KA: A}, [stale]), spec.load(), "smoke")
    assert counts["dropped"] == 1 and [r["variant"] for r in merged["runs"]] == ["nominal"]


@pytest.mark.slow
def test_the_check_compares_each_run_only_with_its_own_machine_types_run():
    ref = doc({KA: A, KB: B}, [run("nominal", KA, 0.1), run("nominal", KB, 0.2)])
    compared, diffs = reference.compare(ref, doc({KA: A}, [run("nominal", KA, 0.1)]))
    assert compared == [KA] and diffs == []  # B's other number is another machine's, not a difference
    compared, diffs = reference.compare(ref, doc({KB: B}, [run("nominal", KB, 0.25)]))
    assert compared == [KB] and len(diffs) == 1 and "good_fraction: 0.2 -> 0.25" in diffs[0]
    C = {**A, "cpu": "Fake CPU C"}
    assert reference.compare(ref, doc({machine_key(C): C}, [run("nominal", machine_key(C), 0.1)])) == ([], [])


@pytest.mark.slow
def test_readers_take_the_files_main_machine_where_both_have_a_run_and_say_so(tmp_path):
    path = tmp_path / "ref.json"
    path.write_text(
        json.dumps(doc({KA: A, KB: B}, [run("nominal", KA, 0.1), run("nominal", KB, 0.2), run("matched", KB, 0.3)]))
    )
    results = ReferenceResults(path)
    got = {r.variant: (r.machine, r.summary["good_fraction"]) for r in results.runs("chapter3-lqr", "smoke")}
    assert got == {"nominal": (KB, 0.2), "matched": (KB, 0.3)}  # B holds more runs: its nominal is read
    assert results.used == {KB: 2} and results.machine_names() == "Fake CPU B (2 runs)"


CPUINFO = """processor\t: 0
vendor_id\t: AuthenticAMD
cpu family\t: {family}
model\t\t: {model}
model name\t: AMD EPYC
flags\t\t: fpu sse2 ht sse4_1 sse4_2 avx avx2 fma {extra}

processor\t: 1
vendor_id\t: SomeoneElse
"""


def test_two_cpus_of_one_model_name_with_other_features_are_two_machine_types():
    """The AVX2-only and the AVX-512 "AMD EPYC" of issue 30: one name, other bits, so other machine types;
    flags no library dispatches on (ht, a second processor's block) change nothing."""
    zen3 = cpu_identity(CPUINFO.format(family=25, model=1, extra="ht"))
    zen5 = cpu_identity(CPUINFO.format(family=26, model=2, extra="avx512f avx512bw avx512vl"))
    assert zen3 == {
        "cpu_vendor": "AuthenticAMD",
        "cpu_family": "25",
        "cpu_model_number": "1",
        "cpu_features": "avx avx2 fma sse4_1 sse4_2",
    }
    assert cpu_identity(CPUINFO.format(family=25, model=1, extra="")) == zen3
    masked = cpu_identity(CPUINFO.format(family=25, model=1, extra="avx512f"))  # a hypervisor shows more
    keys = {machine_key({**A, "cpu": "AMD EPYC", **i}) for i in (zen3, zen5, masked)}
    assert len(keys) == 3 and machine_key({**A, "cpu": "AMD EPYC"}) not in keys  # a name-only type matches none
    assert machine_label({**A, "cpu": "AMD EPYC", **zen5}) == "AMD EPYC (family 26 model 2, AVX-512)"
    assert machine_label({**A, "cpu": "AMD EPYC", **zen3}) == "AMD EPYC (family 25 model 1, AVX2)"
    assert machine_label({**A, "cpu": "AMD EPYC"}) == "AMD EPYC"


def test_a_format_1_file_reads_as_one_machine_type():
    old = {
        "profile": "smoke",
        "machine": A,
        "runs": [{k: v for k, v in run("nominal", "", 0.1).items() if k != "machine"}],
        "failed": [],
    }
    new = reference.normalised(old)
    assert new["machines"] == {KA: A} and [r["machine"] for r in new["runs"]] == [KA]


def _with_arrays(r: dict, values: list) -> dict:
    return {**r, "curves": {"score": {"step": [1, 2, 3, 4], "value": values}}}


def test_the_packed_file_gives_back_every_bit(tmp_path):
    """The .ref.xz format: floats as their exact bits (-0.0, inf, the last ulp), None kept apart from NaN-free
    numbers, ints as ints, and everything that is not a list of numbers as it was."""
    tricky = [0.1 + 0.2, -0.0, float("inf"), None, 5e-324, 1.0, -1.7976931348623157e308]
    data = doc({KA: A}, [_with_arrays(run("nominal", KA, 0.1), tricky)])
    data["runs"][0]["evaluations"] = {"points": {"xi1": [1, 2, 3]}, "metrics": {"flags": [True, False], "n": [7]}}
    path = tmp_path / "x.ref.xz"
    reference.write(data, path)
    back = reference.load(path)
    value = back["runs"][0]["curves"]["score"]["value"]
    assert [repr(v) for v in value] == [repr(v) for v in tricky]
    assert back["runs"][0]["evaluations"] == data["runs"][0]["evaluations"]
    assert back == reference.normalised(data)
    assert path.read_bytes()[:6] == b"\xfd7zXZ\x00"


@pytest.mark.slow
def test_one_run_per_seed_carries_arrays_the_others_are_checked_by_digest(tmp_path):
    """The main machine's run keeps its arrays; another machine type's run of the same seed keeps its summary
    and a digest per array: the check still finds a changed value there, and names the array."""
    a = _with_arrays(run("nominal", KA, 0.1), [1.0, 2.0, 3.0, 4.0])
    b = _with_arrays(run("nominal", KB, 0.1), [1.0, 2.0, 3.0, 4.5])
    extra = _with_arrays(run("matched", KA, 0.2), [0.0, 0.0, 0.0, 0.0])
    path = tmp_path / "x.ref.xz"
    reference.write(doc({KA: A, KB: B}, [a, extra, b]), path)
    stored = reference.load(path)
    kept = {(r["variant"], r["machine"]): "digests" in r for r in stored["runs"]}
    assert kept == {("nominal", KA): False, ("matched", KA): False, ("nominal", KB): True}
    assert ReferenceResults(path).runs("chapter3-lqr", "smoke")[0].machine == KA  # readers take the carrier
    same = doc({KB: B}, [b])
    assert reference.compare(stored, same) == ([KB], [])
    moved = doc({KB: B}, [_with_arrays(run("nominal", KB, 0.1), [1.0, 2.0, 3.0, 4.25])])
    compared, diffs = reference.compare(stored, moved)
    assert compared == [KB] and len(diffs) == 1 and "curves.score.value" in diffs[0]
    summary = doc({KB: B}, [_with_arrays(run("nominal", KB, 0.15), [1.0, 2.0, 3.0, 4.5])])
    assert any("good_fraction" in d and "0.15" in d for d in reference.compare(stored, summary)[1])


@pytest.mark.slow
def test_later_seeds_keep_only_the_curves_figures_and_claims_read(tmp_path):
    """chapter3-varying's later seeds keep ||x|| (reference.SEED_CURVES): Figs 3.10/3.11 and their claims come
    out the same from the thinned file as from the full one, and the check still sees a moved value."""
    import matplotlib

    matplotlib.use("Agg")
    from ctlrl import runner
    from ctlrl.claims import CLAIMS, evaluate
    from ctlrl.figures import FIGURES, render
    from ctlrl.store import Store

    store = Store(tmp_path / "v.db")
    variants = ["rising-authors", "falling-authors"]
    for specs in spec.load().select(["chapter3-varying"], "smoke", variants=variants):
        runner.execute(store, runner.plan(store, specs), show_progress=False)
    full = reference.build(store, spec.load(), "smoke")
    store.close()
    assert {r["seed"] for r in full["runs"] if r["experiment"] == "chapter3-varying"} == {0, 1}
    reference.write(full, tmp_path / "full.json")  # .json: written as it is, thinned the same way
    thin = reference.thinned(full)
    later = [r for r in thin["runs"] if r["experiment"] == "chapter3-varying" and r["seed"] == 1]
    assert later and all(set(r["curves"]) == {"norm"} and r["array_digests"] for r in later)
    (tmp_path / "thin.json").write_text(json.dumps(thin))
    (tmp_path / "whole.json").write_text(json.dumps(full))
    a, b = ReferenceResults(tmp_path / "whole.json"), ReferenceResults(tmp_path / "thin.json")
    for number in ("3.10", "3.11"):
        pa = render(FIGURES[number], a, "smoke", tmp_path / "a", formats=("png",), dpi=40)
        pb = render(FIGURES[number], b, "smoke", tmp_path / "b", formats=("png",), dpi=40)
        assert pa[0].read_bytes() == pb[0].read_bytes(), number
    ids = [CLAIMS[c] for c in ("3.10-adapts-rising/authors", "3.11-leaves-and-returns/authors")]
    assert [v.as_dict() for v in evaluate(a, "smoke", ids)] == [v.as_dict() for v in evaluate(b, "smoke", ids)]
    assert reference.compare(thin, full)[1] == []
    moved = json.loads(json.dumps(full))
    run = next(r for r in moved["runs"] if r["experiment"] == "chapter3-varying" and r["seed"] == 1)
    run["curves"]["x1"]["value"][5] += 1e-12
    assert any("curves.x1.value" in d for d in reference.compare(thin, moved)[1])


def _lqr_and_grid_doc(score: float) -> dict:
    grid = {**run("nominal", KA, 0.0), "experiment": "chapter3-grid", "variant": "authors", "run_id": "g"}
    return doc({KA: A}, [run("nominal", KA, score), grid])


@pytest.mark.slow
def test_an_export_of_one_experiment_rewrites_only_its_file(tmp_path):
    """A reference folder holds one file per experiment: writing a document in which one experiment's runs
    changed rewrites that file alone; every other file keeps its bytes and is not written at all."""
    folder = tmp_path / "quick"
    assert sorted(p.name for p in reference.write(_lqr_and_grid_doc(0.1), folder)) == [
        "chapter3-grid.ref.xz",
        "chapter3-lqr.ref.xz",
    ]
    other = folder / "chapter3-grid.ref.xz"
    before, stat = other.read_bytes(), other.stat()
    written = reference.write(_lqr_and_grid_doc(0.7), folder)
    assert written == [folder / "chapter3-lqr.ref.xz"]
    assert other.read_bytes() == before and other.stat().st_mtime_ns == stat.st_mtime_ns
    assert other.stat().st_ino == stat.st_ino
    back = reference.load(folder)
    assert [r["summary"]["good_fraction"] for r in back["runs"] if r["experiment"] == "chapter3-lqr"] == [0.7]
    assert back["runs"] == sorted(_lqr_and_grid_doc(0.7)["runs"], key=lambda r: r["experiment"])
    assert reference.write(_lqr_and_grid_doc(0.7), folder) == []  # nothing changed: nothing written


def test_a_folder_drops_the_file_of_an_experiment_gone_from_the_document(tmp_path):
    folder = tmp_path / "quick"
    reference.write(_lqr_and_grid_doc(0.1), folder)
    only_lqr = doc({KA: A}, [run("nominal", KA, 0.1)])
    assert reference.write(only_lqr, folder) == [folder / "chapter3-grid.ref.xz"]
    assert [p.name for p in reference.folder_files(folder)] == ["chapter3-lqr.ref.xz"]


@pytest.mark.slow
def test_the_committed_folders_read_as_one_reference():
    """Every committed profile is a folder; it reads as one document of one profile."""
    for profile in ("smoke", "quick", "paper"):
        path = reference.reference_path(profile)
        assert path.is_dir() and reference.folder_files(path)
        data = reference.load(path)
        assert data["profile"] == profile
        assert {f.name[: -len(reference.SUFFIX)] for f in reference.folder_files(path)} == {
            r["experiment"] for r in data["runs"] + data["failed"]
        }


def test_a_damaged_reference_file_is_a_value_error_naming_it(tmp_path):
    import pytest

    folder = tmp_path / "quick"
    reference.write(_lqr_and_grid_doc(0.1), folder)
    bad = folder / "chapter3-lqr.ref.xz"
    bad.write_bytes(bad.read_bytes()[:40])
    with pytest.raises(ValueError, match=r"chapter3-lqr\.ref\.xz"):
        reference.load(folder)


def test_a_packed_document_does_not_depend_on_the_order_its_keys_were_made_in(tmp_path):
    """A run fresh from a database and the same run read back from a file differ in key order only: they
    pack to the same bytes (the export of chapter6-ddpg alone rewrote 17 other experiments' files, written
    from a database in another order); a file of other bytes holding the same document is not rewritten."""
    import lzma

    fresh = _lqr_and_grid_doc(0.1)
    flipped = {k: fresh[k] for k in reversed(list(fresh))}
    flipped["runs"] = [{k: r[k] for k in reversed(list(r))} for r in fresh["runs"]]
    assert list(flipped) != list(fresh) and reference.pack(flipped) == reference.pack(fresh)
    folder = tmp_path / "quick"
    reference.write(fresh, folder)
    grid = folder / "chapter3-grid.ref.xz"
    other_bytes = lzma.compress(lzma.decompress(grid.read_bytes()), preset=1)  # the same document
    assert other_bytes != grid.read_bytes()
    grid.write_bytes(other_bytes)
    assert reference.write(flipped, folder) == [] and grid.read_bytes() == other_bytes
    moved = _lqr_and_grid_doc(0.1)
    moved["runs"][1]["seed"] = 9  # the grid's run changed: its file is rewritten
    assert reference.write(moved, folder) == [grid]
    assert not reference._same_document(b"not xz", grid.read_bytes())
