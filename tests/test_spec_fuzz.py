"""Malformed experiments files: `ctlrl list` and `ctlrl show` answer exit 0 or exit 2 naming the file, never a
traceback. Hypothesis mutates the shipped file line by line (delete, duplicate, replace a value by a
list, a mapping, a string, a number or null) and feeds the result to both commands."""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from ctlrl.cli import app

SHIPPED = (Path(__file__).resolve().parent.parent / "ctlrl" / "experiments.yaml").read_text().splitlines()
VALUES = ["[1, 2]", "{a: 1}", "'text'", "7", "-1", "0", "null", "true", "[]", "{}", "*xi_grid", "[[1]]", "3.5"]


def _mutate(lines: list[str], kind: str, i: int, value: str) -> list[str]:
    out = list(lines)
    if kind == "delete":
        del out[i]
    elif kind == "duplicate":
        out.insert(i, out[i])
    else:  # replace what follows the first ': ' (or a list item's '- ') by another kind of value
        line = out[i]
        head, sep, _ = line.partition(": ")
        if not sep:
            head, sep, _ = line.partition("- ")
        out[i] = head + (sep or ": ") + value
    return out


@pytest.mark.expensive
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(
        st.tuples(
            st.sampled_from(["delete", "duplicate", "replace"]),
            st.integers(0, len(SHIPPED) - 1),
            st.sampled_from(VALUES),
        ),
        min_size=1,
        max_size=3,
    )
)
def test_a_mutated_experiments_file_is_exit_0_or_2_with_the_file_named(tmp_path, mutations):
    lines = SHIPPED
    for kind, i, value in mutations:
        lines = _mutate(lines, kind, min(i, len(lines) - 1), value)
    path = tmp_path / "experiments.yaml"
    path.write_text("\n".join(lines) + "\n")
    runner = CliRunner()
    for args in (["list"], ["show", "chapter5-td3", "--profile", "smoke"], ["show", "chapter3-case1"]):
        result = runner.invoke(app, ["--experiments", str(path), *args])
        assert result.exception is None or isinstance(result.exception, SystemExit), (
            f"{args}: {type(result.exception).__name__}: {result.exception}\n{''.join(lines)}"
        )
        assert result.exit_code in (0, 2), (args, result.output)
        if result.exit_code == 2 and args == ["list"]:
            assert str(path) in " ".join(result.output.split()) or "experiments.yaml" in result.output, result.output


# -- path arguments -------------------------------------------------------------------------------
def _bad_paths(root: Path) -> dict[str, Path]:
    """Wrong paths of each kind (as root, permission bits do not stop this process, so 'unwritable' is a
    path under a regular file or inside /proc, which no one can write)."""
    root.mkdir()
    (root / "a-file").write_text("not a directory\n")
    (root / "a-dir").mkdir()
    (root / "junk.json").write_text("{not json")
    return {
        "missing": root / "missing" / "x.json",
        "under a file": root / "a-file" / "x.json",
        "a directory": root / "a-dir",
        "not json": root / "junk.json",
        "unwritable": Path("/proc/ctlrl-x/y"),
    }


# (command, option, the kinds of bad path it is given); --db and --experiments are global options
PATH_ARGUMENTS = [
    (["list"], "--experiments", ["missing", "under a file", "a directory"]),
    (["run", "chapter3-lqr", "--profile", "smoke", "-q"], "--db", ["under a file", "a directory", "unwritable"]),
    (["status"], "--db", ["missing", "under a file", "a directory", "not json"]),
    (["plot", "--fig", "lqr", "--from"], None, ["missing", "under a file", "a directory", "not json"]),
    (["verify", "--from"], None, ["missing", "under a file", "a directory", "not json"]),
    (["check", "chapter3-lqr", "--reference"], None, ["missing", "under a file", "a directory", "not json"]),
    (
        ["plot", "--fig", "lqr", "--from", "results/reference/smoke", "--out"],
        None,
        ["under a file", "unwritable"],
    ),
    (["export", "--profile", "smoke", "--out"], None, ["under a file", "a directory", "unwritable"]),
    # a directory is a reference folder for --reference (one file per experiment): not a bad path there
    (["export", "--profile", "smoke", "--reference", "--out"], None, ["under a file", "unwritable"]),
    (
        ["run", "chapter3-lqr", "--profile", "smoke", "--executor", "ray", "--artifacts"],
        None,
        ["under a file", "unwritable"],
    ),
]


@pytest.mark.slow
def test_every_path_argument_given_a_bad_path_exits_2_naming_it_and_writes_nothing(tmp_path, monkeypatch):
    import pytest

    monkeypatch.chdir(Path(__file__).resolve().parent.parent)
    runner = CliRunner()
    good_db = tmp_path / "good.db"
    assert (
        runner.invoke(
            app, ["--db", str(good_db), "run", "chapter3-lqr", "--profile", "smoke", "--variant", "nominal", "-q"]
        ).exit_code
        == 0
    )
    bad = _bad_paths(tmp_path / "bad")
    before = sorted(p.name for p in (tmp_path / "bad").rglob("*"))
    for command, option, kinds in PATH_ARGUMENTS:
        if "--executor" in command:
            pytest.importorskip("ray")
        for kind in kinds:
            path = bad[kind]
            if option is None:  # the path follows the command's own option
                args = ["--db", str(good_db), *command, str(path)]
            else:
                args = [option, str(path), *command]
            result = runner.invoke(app, args)
            said = " ".join(result.output.split())
            assert result.exit_code == 2, (args, result.output, result.exception)
            assert str(path) in said or str(path.parent) in said, (args, said)
            assert "Traceback" not in result.output, args
    assert sorted(p.name for p in (tmp_path / "bad").rglob("*")) == before  # nothing written there
