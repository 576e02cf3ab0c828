"""A command only ever replaces what it wrote itself (models/output/safe_io.py, models/run/case.write_outputs)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from conftest_safety import cli, strict_load, tree
from vpocket_crb.models.output import safe_io
from vpocket_crb.models.output.safe_io import (
    MANIFEST,
    OutputPathError,
    check_output_folder,
    replace_folder,
    strict_json,
)


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A current folder that looks like a user's checkout: own files, a .git folder."""
    w = tmp_path / "home" / "user" / "checkout"
    (w / ".git").mkdir(parents=True)
    (w / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (w / "notes.txt").write_text("mine\n")
    monkeypatch.chdir(w)
    return w


def _fill(files: dict[str, str]):
    def fill(tmp: Path) -> None:
        for name, text in files.items():
            (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / name).write_text(text)
    return fill


@pytest.mark.parametrize("path, why", [("", "is empty"), ("   ", "is empty"), (".", "current folder"),
                                       ("..", "parent of the current folder"), ("../..", "parent of the current"),
                                       ("/", "root folder"), ("~", "home folder")])
def test_protected_folders_are_refused(workdir, path, why):
    with pytest.raises(OutputPathError, match=why):
        check_output_folder(path)


def test_a_folder_with_a_foreign_file_survives(workdir):
    user = workdir / "results"
    user.mkdir()
    (user / "thesis.tex").write_text("years of work\n")
    before = tree(workdir)
    with pytest.raises(OutputPathError, match="holds files this program did not write.*thesis.tex"):
        replace_folder(user, _fill({"summary.json": "{}"}))
    assert tree(workdir) == before
    assert [p.name for p in workdir.iterdir() if p.name.startswith(".results")] == []  # no temporary left


def test_files_and_paths_under_files_are_refused(workdir):
    with pytest.raises(OutputPathError, match="exists and is a file"):
        check_output_folder("notes.txt")
    with pytest.raises(OutputPathError, match="notes.txt is a file, not a folder"):
        check_output_folder("notes.txt/out")
    os.symlink(workdir / ".git", workdir / "link")
    with pytest.raises(OutputPathError, match="symbolic link"):
        check_output_folder("link")
    with pytest.raises(OutputPathError, match="cannot write"):
        check_output_folder("/proc/vpocket-crb-test-out")


def test_earlier_output_is_replaced_atomically_and_only_it(workdir, monkeypatch):
    out = replace_folder("out/case", _fill({"summary.json": "1", "figures/a.png": "x"}))
    man = json.loads((out / MANIFEST).read_text())
    assert man["program"] == "vpocket-crb" and man["kind"] == "case"
    assert man["files"] == ["figures/a.png", "summary.json"]
    replace_folder("out/case", _fill({"summary.json": "2"}))  # renameat2 exchange
    assert tree(out) == {MANIFEST: (out / MANIFEST).read_bytes(), "summary.json": b"2"}
    monkeypatch.setattr(safe_io, "_exchange", lambda a, b: False)  # two renames where there is no exchange
    replace_folder("out/case", _fill({"summary.json": "3"}))
    assert (out / "summary.json").read_text() == "3"
    assert sorted(p.name for p in out.parent.iterdir()) == ["case"]  # no temporary sibling left

    def broken(tmp: Path) -> None:
        (tmp / "summary.json").write_text("half")
        raise RuntimeError("the run diverged while writing")

    with pytest.raises(RuntimeError):
        replace_folder("out/case", broken)
    assert (out / "summary.json").read_text() == "3"
    assert sorted(p.name for p in out.parent.iterdir()) == ["case"]
    # a file the user put into an earlier output: the folder is no longer replaced
    (out / "my_plot.png").write_text("mine")
    with pytest.raises(OutputPathError, match="also holds files it did not write.*my_plot.png"):
        replace_folder("out/case", _fill({"summary.json": "4"}))
    assert (out / "my_plot.png").read_text() == "mine" and (out / "summary.json").read_text() == "3"
    # a study folder is not a case folder
    replace_folder("out/study", _fill({"speed.csv": ""}), kind="study")
    with pytest.raises(OutputPathError, match="output of a 'study' run"):
        check_output_folder("out/study", kind="case")


def test_strict_json_writes_null_for_missing_numbers():
    doc = {"a": math.nan, "b": [1.0, math.inf, -math.inf], "c": np.float64("nan"), "d": np.arange(2),
           "e": (np.bool_(True), np.int64(3))}
    assert strict_load(strict_json(doc)) == {"a": None, "b": [1.0, None, None], "c": None, "d": [0, 1],
                                             "e": [True, 3]}


def test_cli_refuses_dot_and_parents_before_simulating(workdir):
    before = tree(workdir)
    for out in (".", "..", "", str(workdir.parent), "notes.txt"):
        r = cli("case", "--rollers", "6", "--t-end", "0.001", "--out", out, cwd=workdir)
        assert r.returncode == 2, (out, r.stderr)
        assert "Traceback" not in r.stderr and "--out" in r.stderr and "running" not in r.stderr
    assert tree(workdir) == before


def test_failed_run_never_replaces_a_good_result(workdir, monkeypatch, capsys):
    """An earlier good output is kept when a later run fails its self-check; the failed run is
    written where there is no good result, marked "failed" (strict JSON)."""
    from vpocket_crb.models.params.parameters import BearingParams
    from vpocket_crb.models.run import case as case_mod

    from vpocket_crb.commands import case as case_cmd

    good = replace_folder("good", _fill({"summary.json": json.dumps({"failed": None})}))
    p = BearingParams().replace(geometry__n_rollers=3)
    n = 3 * (3 + 2)
    t = np.linspace(0.0, 1e-3, 11)
    arr = {"t": t, "q": np.zeros((11, n)), "qd": np.zeros((11, n)), "acc": np.zeros((11, 10)),
           "rec": np.zeros((11, 3, 24), np.float32), "grec": np.zeros((11, 12))}
    from vpocket_crb.models.params.derived import derive

    summary = {"failed": "energy residual +5.00 % of the drive work exceeds the limit 1 %", "energy_residual": 0.05,
               "derived": derive(p).to_dict(), "power_loss_W": {"total": math.nan}}
    monkeypatch.setattr(case_mod, "run_case", lambda *a, **k: (summary, arr, None))
    assert case_cmd.main(["--rollers", "3", "--t-end", "0.001", "--out", "good", "--quiet"]) == 1
    assert "kept" in capsys.readouterr().err
    assert json.loads((good / "summary.json").read_text()) == {"failed": None}
    assert case_cmd.main(["--rollers", "3", "--t-end", "0.001", "--out", "fresh", "--quiet"]) == 1
    written = strict_load((workdir / "fresh" / "summary.json").read_text())
    assert written["failed"].startswith("energy residual") and written["power_loss_W"]["total"] is None


def test_generated_pages_checked_and_written_only_where_stale(tmp_path, capsys):
    """update_generated_pages: --check names the stale pages (a missing one too) and writes nothing; a write
    replaces only what differs."""
    from vpocket_crb.models.output.safe_io import update_generated_pages

    same, old, missing = tmp_path / "same.md", tmp_path / "old.md", tmp_path / "missing.md"
    same.write_text("a\n", encoding="utf-8")
    old.write_text("b\n", encoding="utf-8")
    os.utime(same, (1_000_000, 1_000_000))
    pages = {same: "a\n", old: "B\n", missing: "c\n"}
    assert update_generated_pages(pages, True, "scripts/x.py") == 1
    err = capsys.readouterr().err
    assert str(old) in err and str(missing) in err and str(same) not in err and "run scripts/x.py" in err
    assert old.read_text(encoding="utf-8") == "b\n" and not missing.exists()
    assert update_generated_pages(pages, False, "scripts/x.py") == 0
    assert [p.read_text(encoding="utf-8") for p in pages] == ["a\n", "B\n", "c\n"]
    assert same.stat().st_mtime == 1_000_000  # not rewritten
    assert update_generated_pages(pages, True, "scripts/x.py") == 0
