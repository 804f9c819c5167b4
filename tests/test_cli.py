"""The CLI end to end through Typer's CliRunner: run -> store -> plot -> verify -> export -> check."""

import json
from pathlib import Path

import pytest
from conftest import REPO

from ctlrl import checking, reference
from ctlrl.provenance import machine_key, name_only
from ctlrl.store import Store


@pytest.mark.slow
def test_list_and_show(cli):
    result = cli("list")
    assert result.exit_code == 0 and "chapter3-lqr" in result.output and "lqr" in result.output
    result = cli("show", "chapter3-lqr", "--profile", "smoke", "--variant", "matched")
    assert result.exit_code == 0 and "design: matched" in result.output and "runs:" in result.output


def test_unknown_experiment_exits_2_and_writes_nothing(cli):
    result = cli("run", "chapter3-lqx")
    assert result.exit_code == 2 and "no experiment named 'chapter3-lqx'" in result.output
    assert not cli.db.exists()


def test_bad_experiments_file_exits_2_naming_file_and_key(cli, experiments, shipped):
    shipped["experiments"]["chapter3-lqr"]["protocol"]["stepz"] = 3
    path = experiments(shipped)
    result = cli("run", "chapter3-lqr", experiments=path)
    assert result.exit_code == 2
    assert str(path) in result.output and "experiments.chapter3-lqr.protocol.stepz" in result.output
    assert not cli.db.exists()


def test_bad_options_exit_2(cli):
    assert cli("run", "chapter3-lqr", "--profile", "huge").exit_code == 2
    assert cli("run", "chapter3-lqr", "--seeds", "a-b").exit_code == 2
    assert cli("run", "chapter3-lqr", "--device", "tpu").exit_code == 2


@pytest.mark.slow
def test_plot_before_any_run_names_the_command(cli):
    cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    result = cli("plot", "--fig", "lqr", "--profile", "quick")
    assert result.exit_code == 2 and "ctlrl run chapter3-lqr --profile quick" in result.output
    # after a smoke run the default profile (quick) reads nothing: each reader names the profile that has runs
    hint = "holds runs at smoke: add --profile smoke"

    def said(result):
        return " ".join(result.output.split())  # a message wrapped at the console's width reads the same

    assert hint in said(result)
    result = cli("plot", "--all")
    assert result.exit_code == 2 and hint in said(result)
    result = cli("export", "chapter3-lqr")
    assert result.exit_code == 2 and hint in said(result)
    result = cli("verify", "chapter3-lqr")
    assert result.exit_code == 3 and hint in said(result)
    result = cli("plot", "--fig", "9.99", "--profile", "smoke")
    assert result.exit_code == 2 and "no figure '9.99'" in result.output


@pytest.mark.expensive
def test_run_plot_verify_export_check(cli, tmp_path):
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    assert result.exit_code == 0 and "2 finished" in result.output
    assert "2 skipped" in cli("run", "chapter3-lqr", "--profile", "smoke", "-q").output

    result = cli("plot", "--fig", "lqr", "--profile", "smoke", "--out", tmp_path / "plots")
    assert result.exit_code == 0
    for ext in ("png", "pdf"):
        assert (tmp_path / "plots" / f"fig-lqr-smoke.{ext}").stat().st_size > 1000
    assert cli("plot", "--all", "--profile", "smoke", "--out", tmp_path / "plots").exit_code == 0

    result = cli("verify", "--profile", "smoke")
    assert result.exit_code == 0 and "holds" in result.output and "lqr-identification-error" in result.output

    result = cli("export", "chapter3-lqr", "--format", "csv", "--profile", "smoke")
    lines = result.output.splitlines()
    assert lines[0] == "experiment,variant,seed,run_id,machine,kind,step,point,coords,metric,value"
    assert sum(",evaluation," in line and ",score," in line for line in lines) == 2 * 30
    data = json.loads(cli("export", "chapter3-lqr", "--format", "json", "--profile", "smoke").output)
    assert {r["variant"] for r in data["runs"]} == {"nominal", "matched"}

    assert cli("export", "--reference", "--profile", "smoke").exit_code == 0
    ref_file = Path("results/reference/smoke")
    result = cli("verify", "--from", ref_file)
    assert result.exit_code == 0 and "holds" in result.output

    result = cli("check", "chapter3-lqr", "--profile", "smoke", "--arithmetic", "native")
    assert result.exit_code == 0 and "OK" in result.output and "bit for bit" in result.output
    result = cli("check", "chapter3-lqr", "--profile", "smoke")  # auto: this machine type is in the file
    assert result.exit_code == 0 and "native arithmetic" in result.output
    result = cli("check", "chapter3-lqr", "--profile", "smoke", "--arithmetic", "portable")  # no portable runs
    assert result.exit_code == 2 and "no runs of this machine type with portable arithmetic" in result.output

    doc = reference.load(ref_file)  # the packed file reads back as the document
    doc["runs"][0]["summary"]["good_fraction"] += 0.01
    reference.write(doc, ref_file)
    result = cli("check", "chapter3-lqr", "--profile", "smoke", "--arithmetic", "native")
    assert result.exit_code == 1 and "summary.good_fraction" in result.output


@pytest.mark.slow
def test_a_named_reference_export_writes_that_experiment_alone(cli, tmp_path):
    """`export NAME --reference` takes only NAME's runs from the database: another experiment's finished
    runs there are not exported with it, and --replace replaces NAME's file only."""
    folder = tmp_path / "smoke"
    cli("run", "chapter3-lqr", "--variant", "nominal", "--profile", "smoke", "-q")
    cli("run", "chapter3-authors", "--variant", "v1", "--profile", "smoke", "-q")
    result = cli("export", "chapter3-lqr", "--reference", "--profile", "smoke", "--out", folder)
    assert result.exit_code == 0 and "files rewritten: chapter3-lqr.ref.xz" in result.output, result.output
    assert [p.name for p in reference.folder_files(folder)] == ["chapter3-lqr.ref.xz"]
    cli("export", "--reference", "--profile", "smoke", "--out", folder)  # all: the other experiment too
    authors = folder / "chapter3-authors.ref.xz"
    before = authors.read_bytes()
    cli("run", "chapter3-lqr", "--variant", "matched", "--profile", "smoke", "-q")
    result = cli("export", "chapter3-lqr", "--reference", "--replace", "--profile", "smoke", "--out", folder)
    assert result.exit_code == 0 and "files rewritten: chapter3-lqr.ref.xz" in result.output, result.output
    assert authors.read_bytes() == before
    assert {r["variant"] for r in reference.load(folder)["runs"] if r["experiment"] == "chapter3-lqr"} == {
        "nominal",
        "matched",
    }
    assert cli("export", "chapter9-nothing", "--reference", "--profile", "smoke", "--out", folder).exit_code == 2


@pytest.mark.slow
def test_reference_export_keeps_the_files_runs_a_fresh_database_lacks(cli, tmp_path):
    ref_file = tmp_path / "ref.json"
    cli("run", "chapter3-lqr", "--variant", "nominal", "--profile", "smoke", "-q")
    cli("export", "--reference", "--profile", "smoke", "--out", ref_file)
    (nominal,) = json.loads(ref_file.read_text())["runs"]
    doc = json.loads(ref_file.read_text())
    doc["runs"] += [
        {**nominal, "seed": 99},  # its run id is seed 0's: stale
        {**nominal, "experiment": "chapter3-gone"},
    ]
    ref_file.write_text(json.dumps(doc))

    cli.db.unlink()  # a fresh clone: the database holds only what runs next
    cli("run", "chapter3-lqr", "--variant", "matched", "--profile", "smoke", "-q")
    result = cli("export", "--reference", "--profile", "smoke", "--out", ref_file)
    assert result.exit_code == 0 and "1 from" in result.output and "1 kept" in result.output
    assert "2 of its runs dropped" in result.output
    runs = json.loads(ref_file.read_text())["runs"]
    assert [r["variant"] for r in runs] == ["matched", "nominal"] and runs[1] == nominal

    doc = json.loads(ref_file.read_text())
    (mine,) = doc["machines"]
    for r in doc["runs"]:  # the file's nominal run now comes from another CPU: no export here may drop it
        if r["variant"] == "nominal":
            other = {**doc["machines"][mine], "cpu": "Another CPU"}
            r["machine"] = machine_key(other)
            doc["machines"][r["machine"]] = other
    ref_file.write_text(json.dumps(doc))
    result = cli("export", "--reference", "--profile", "smoke", "--out", ref_file)
    assert "1 kept" in result.output and "0 of its runs dropped" in result.output
    runs = json.loads(ref_file.read_text())["runs"]
    assert [(r["variant"], r["machine"] == mine) for r in runs] == [("matched", True), ("nominal", False)]

    cli("export", "--reference", "--profile", "smoke", "--out", tmp_path / "other.json")
    ref_file.write_text("{not json")
    result = cli("export", "--reference", "--profile", "smoke", "--out", ref_file)
    assert result.exit_code == 2 and str(ref_file) in result.output and "--replace" in result.output
    assert cli("export", "--reference", "--replace", "--profile", "smoke", "--out", ref_file).exit_code == 0
    assert json.loads(ref_file.read_text()) == json.loads((tmp_path / "other.json").read_text())


@pytest.mark.slow
def test_verify_exits_1_when_a_claim_with_data_does_not_hold(cli, tmp_path):
    cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    cli("export", "--reference", "--profile", "smoke", "--out", tmp_path / "ref.json")
    doc = json.loads((tmp_path / "ref.json").read_text())
    for r in doc["runs"]:
        if r["variant"] == "nominal":
            r["summary"]["good_fraction"] = 1.0
    (tmp_path / "ref.json").write_text(json.dumps(doc))
    result = cli("verify", "--from", tmp_path / "ref.json")
    assert result.exit_code == 1 and "does not hold" in result.output


@pytest.mark.slow
def test_bench_json_records(cli, monkeypatch):
    monkeypatch.setenv("CTLRL_BENCH_MIN_TIME", "0.005")
    result = cli("bench", "--only", "systems", "--json")
    assert result.exit_code == 0
    records = [json.loads(line) for line in result.output.splitlines()]
    names = {r["name"] for r in records}
    assert {"systems/xi-pendulum/k1", "systems/xi-pendulum/k450"} <= names
    assert {"systems/pendulum-rk4/k10", "systems/lorenz-rk4/k10", "systems/robot/k10"} <= names
    assert all(r["value"] > 0 and r["baseline"] > 0 and r["baseline_name"] and r["peak_rss_mb"] > 0 for r in records)
    assert cli("bench", "--only", "nothing").exit_code == 2


@pytest.mark.expensive
def test_an_experiment_that_loads_trained_networks_needs_them_first(cli):
    result = cli("run", "chapter3-plain-naf", "--variant", "rising", "--profile", "smoke", "-q", "--no-deps")
    assert result.exit_code == 2 and "ctlrl run chapter3-pretrain --variant v2 --profile smoke" in result.output
    # by default the runs it loads (only chapter3-pretrain/v2 here) run first
    result = cli("run", "chapter3-plain-naf", "--variant", "rising", "--profile", "smoke", "-q")
    assert result.exit_code == 0, result.output
    assert "2 finished" in result.output


@pytest.mark.expensive
def test_every_figure_is_drawn_from_the_committed_smoke_reference(cli, tmp_path):
    from ctlrl.figures import FIGURES

    smoke = REPO / "results" / "reference" / "smoke"
    result = cli("plot", "--all", "--from", smoke, "--out", tmp_path / "p", "--formats", "png", "--dpi", 30)
    assert result.exit_code == 0 and "skip figure" not in result.output
    drawn = {p.stem for p in (tmp_path / "p").glob("*.png")}
    assert {f"fig-{n.replace('.', '_')}-smoke" for n in FIGURES} <= drawn
    assert not list((tmp_path / "p").glob("*.pdf"))  # PDFs only where asked (`ctlrl plot` writes both by default)
    result = cli("plot", "--fig", "3.4", "--from", smoke, "--out", tmp_path / "q", "--formats", "svg")
    assert result.exit_code == 2 and "--formats 'svg'" in result.output and not (tmp_path / "q").exists()
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    result = cli("plot", "--all", "--from", bad)
    assert result.exit_code == 2 and "bad.json" in result.output and "not a ctlrl reference" in result.output


def test_without_ray_the_executor_is_a_usage_error(cli, monkeypatch):
    import builtins

    real = builtins.__import__

    def no_ray(name, *a, **k):
        if name == "ray" or name.startswith("ray."):
            raise ImportError(name)
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_ray)
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "--executor", "ray")
    assert result.exit_code == 2 and "pip install -e '.[ray]'" in result.output


@pytest.mark.slow
def test_list_for_scripts_and_names_that_never_break(cli):
    names = cli("list", "--format", "names").output.split()
    rows = json.loads(cli("list", "--format", "json").output)
    assert [r["name"] for r in rows] == names and "chapter5-preprocess-sac" in names and len(names) >= 40
    assert {"figures", "variants", "seeds_paper", "profiles", "algorithm", "system"} <= set(rows[0])
    table = cli("list").output  # 160 columns in a pipe: every name whole on its line
    assert all(any(n in line for line in table.splitlines()) for n in names)


@pytest.mark.slow
def test_a_dry_run_prints_the_plan_and_runs_nothing(cli):
    result = cli("run", "chapter3-case1", "--variant", "reproduced", "--profile", "smoke", "--dry-run")
    assert result.exit_code == 0 and not cli.db.exists()
    assert "chapter3-pretrain/v1" in result.output and "after stage" in result.output  # its dependencies first
    cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    result = cli("run", "chapter3-lqr", "chapter4-pendulum-latest", "--profile", "smoke", "--dry-run")
    assert result.exit_code == 0 and "skip" in result.output and "finished" in result.output
    assert "2 to compute" in result.output
    assert {r["status"] for r in Store(cli.db).runs()} == {"finished"} and len(Store(cli.db).runs()) == 2


@pytest.mark.expensive
def test_the_check_compares_with_a_name_only_machine_type_and_falls_back_to_portable(cli, tmp_path, monkeypatch):
    """A machine type stored before the CPU identity (issue 30: two "AMD EPYC" of other instruction sets
    under one key): auto compares natively with it where this machine matches it by name; where the bits
    differ it says so and compares in portable arithmetic, which decides; a short native probe (the first
    experiment) decides which, so a machine of another generation does not run the whole check twice."""
    cli("run", "chapter3-lqr", "--profile", "smoke", "-q")
    ref_file = tmp_path / "ref.json"
    cli("export", "--reference", "--profile", "smoke", "--out", ref_file)
    doc = reference.load(ref_file)
    (mine,) = doc["machines"]
    legacy = name_only(doc["machines"][mine])
    portable = reference.load(REPO / "results" / "reference" / "smoke")  # exact on any x86-64 CPU
    portable_key = next(k for k, m in portable["machines"].items() if m.get("arithmetic") == "portable")
    two = ("chapter3-lqr", "chapter3-authors")  # 2 + 8 runs, the shortest two in the portable reference
    held = [r for r in reference.of_machine(portable, portable_key)["runs"] if r["experiment"] in two]
    held.sort(key=lambda r: r["experiment"] != "chapter3-lqr")  # an lqr run first: the one shifted below

    def write(native_score_shift: float, portable_score_shift: float) -> None:
        native = [{**r, "machine": machine_key(legacy)} for r in doc["runs"]]
        native[0] = {**native[0], "summary": {**native[0]["summary"]}}
        native[0]["summary"]["good_fraction"] += native_score_shift
        port = [{**r, "summary": dict(r["summary"])} for r in held]
        port[0]["summary"]["good_fraction"] += portable_score_shift
        machines = {machine_key(legacy): legacy, portable_key: portable["machines"][portable_key]}
        reference.write({**doc, "machines": machines, "runs": native + port, "failed": []}, ref_file)

    reruns = []  # (experiments, arithmetic) of each rerun the check makes
    rerun = checking.rerun
    monkeypatch.setattr(checking, "rerun", lambda *a: reruns.append((a[2], a[4]["arithmetic"])) or rerun(*a))
    write(0.0, 0.0)  # this machine's own bits under the name-only type
    result = cli("check", "chapter3-lqr", "--profile", "smoke", "--reference", ref_file)
    assert result.exit_code == 0 and "gave every bit" in result.output and "native arithmetic" in result.output
    assert reruns == [(["chapter3-lqr"], "native")] * 2  # the probe, then the rest (here nothing more)
    write(0.01, 0.0)  # another CPU generation of the same name: the probe differs, the rest runs portable only
    reruns.clear()
    result = cli("check", *two, "--profile", "smoke", "--reference", ref_file)
    assert result.exit_code == 0 and "comparing in portable arithmetic" in result.output
    assert "portable arithmetic): 10 runs" in result.output and "OK" in result.output
    assert reruns == [(["chapter3-lqr"], "native"), (list(two), "portable")]
    write(0.01, 0.01)  # and a real difference: red
    result = cli("check", "chapter3-lqr", "--profile", "smoke", "--reference", ref_file)
    assert result.exit_code == 1 and "summary.good_fraction" in result.output


def test_status_shows_a_running_run_s_wall_so_far_and_the_time_left(cli):
    from ctlrl.store import now

    store = Store(cli.db)
    t = now()
    base = {
        "experiment": "chapter6-phi1",
        "variant": "case2",
        "profile": "paper",
        "config": '{"protocol": {"steps": 600000}}',
    }
    store.db["runs"].insert_all(
        [
            {
                **base,
                "id": "r0",
                "seed": 0,
                "status": "running",
                "started_at": t - 1200,
                "heartbeat_at": t,
                "wall_s": 0.0,
            },
            {**base, "id": "r1", "seed": 1, "status": "running", "started_at": t - 9e4, "heartbeat_at": t - 9e4 + 600},
        ],
        alter=True,
    )
    store.db["runs"].update("r0", {"steps_done": 200000})  # 1200 s for a third: ~40 min left
    store.db["runs"].update("r1", {"steps_done": 100000, "wall_s": 0.0})  # its heartbeat is a day old: stale
    store.close()
    rows = [[c.strip() for c in line.split("│")[1:-1]] for line in cli("status").output.splitlines() if "│" in line]
    by_seed = {row[3]: row[4:8] for row in rows}  # status, steps, wall s, left
    assert by_seed == {"0": ["running", "200000", "1200.0", "~40 min"], "1": ["stale", "100000", "600.0", ""]}


@pytest.mark.slow
def test_global_options_work_after_the_command_too(tmp_path):
    """``ctlrl status --db X`` is ``ctlrl --db X status`` (main hoists them; Typer reads them before the command)."""
    import subprocess
    import sys

    from ctlrl.cli.common import hoist_global_options

    assert hoist_global_options(["run", "a", "--db", "x.db", "-j", "2"]) == ["--db", "x.db", "run", "a", "-j", "2"]
    assert hoist_global_options(["verify", "--experiments=e.yaml"]) == ["--experiments=e.yaml", "verify"]
    assert hoist_global_options(["--db", "x.db", "list"]) == ["--db", "x.db", "list"]
    missing = tmp_path / "none.db"
    run = subprocess.run(
        [sys.executable, "-c", "from ctlrl.cli import main; main()", "status", "--db", str(missing)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2 and str(missing) in run.stderr.replace("\n", "")


@pytest.mark.slow
def test_list_fits_an_80_column_terminal_without_breaking_a_name():
    """``COLUMNS=80 ctlrl list``: no line wider than 80, every experiment name whole on its row."""
    import os
    import subprocess
    import sys

    from ctlrl import spec

    run = subprocess.run(
        [sys.executable, "-c", "from ctlrl.cli import main; main()", "list"],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "80"},
    )
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert max(len(ln) for ln in lines) <= 80
    for exp in spec.load():
        assert any(f"│ {exp.name} " in ln for ln in lines), exp.name


@pytest.mark.slow
def test_the_check_leaves_out_the_reference_runs_a_rerun_does_not_make():
    """A reference keeps a run whose run id still stands after its profile dropped the seed
    (reference.merge); the check compares only what its rerun makes, the runs it loads included."""
    from ctlrl import spec

    cat = spec.load()
    row = {"experiment": "chapter3-pretrain", "variant": "v1", "seed": 0}
    doc = {"runs": [row, {**row, "seed": 1}], "failed": [{**row, "seed": 2, "error": "x"}]}
    kept = checking.declared(doc, cat, "smoke", ["chapter3-pretrain"])  # smoke declares seed 0 only
    assert kept["runs"] == [row] and kept["failed"] == []
    # a selection at smoke competes pre-training seeds 0-2: checking everything reruns (and compares) them
    assert checking.declared(doc, cat, "smoke")["runs"] == doc["runs"]


@pytest.mark.slow
def test_a_read_only_database_stops_a_run_naming_it_and_still_reads(cli, monkeypatch):
    """A database this process cannot write (a read-only mount, chattr +i: root is refused too) is exit 2
    for a run, naming the file, and nothing is written beside it; plot and verify still read it."""
    from ctlrl import store

    assert cli("run", "chapter3-lqr", "--profile", "smoke", "-q").exit_code == 0
    before = sorted(p.name for p in cli.db.parent.iterdir())
    monkeypatch.setattr(store, "_writable", lambda path: False)
    result = cli("run", "chapter3-lqr", "--profile", "smoke", "--force", "-q")
    assert result.exit_code == 2 and str(cli.db) in result.output and "read-only" in result.output
    assert cli("verify", "chapter3-lqr", "--profile", "smoke").exit_code == 0
    assert {p.name for p in cli.db.parent.iterdir()} <= set(before)  # no -wal / -shm left beside it
