"""A result that is not good does not look good, and no case silently replaces another.

- Without ``--out`` a case writes to a folder named after its inputs and refuses to replace one
  holding a case of other inputs (exit 2, nothing changed).
- summary.json begins with ``status`` and ``warnings``; a run whose stable stage has not converged,
  whose balanced start was not accepted or whose thermal loop has not converged is written, warned
  about on stderr with what to do, and ends with exit code 3 (docs/input_checks.md).
- The shipped quick example converges as shipped."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest_safety import ROOT, cli, tree
from vpocket_crb.models.params import checks
from vpocket_crb.models.params.defaults import case_folder
from vpocket_crb.models.params.parameters import BearingParams

TINY = ("--rollers", "6", "--engine", "ode", "--start", "epicyclic", "--no-plots", "--quiet")
TINY_FOLDER = case_folder(BearingParams().replace(geometry__n_rollers=6), "ode")


def test_default_folder_is_named_after_the_inputs_and_never_replaces_other_inputs(tmp_path):
    r = cli("case", *TINY, "--t-end", "0.002", cwd=tmp_path)
    assert r.returncode == checks.EXIT_WARNING, r.stderr
    folder = tmp_path / TINY_FOLDER
    assert TINY_FOLDER.as_posix() == "out/case_24000rpm_100N_v40-50_z6_ode"
    assert [p.name for p in (tmp_path / "out").iterdir()] == [TINY_FOLDER.name]
    s = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    assert list(s)[:2] == ["status", "warnings"] and s["status"] == checks.STATUS_WARNING
    assert s["case_inputs"]["run_options"]["t_end"] == 0.002
    # a 2 ms run from the epicyclic start has no converged stable stage: said on stderr, with the remedy
    assert "vpocket-crb case: warning: the stable stage has not converged within --t-end 0.002 s" in r.stderr
    assert "run without --t-end" in r.stderr and "exit code 3" in r.stderr
    before = tree(tmp_path)
    # the same folder name, other inputs (a step, a t_end): refused before any simulation
    for args, diff in ((("--t-end", "0.003"), "run_options.t_end: 0.002 -> 0.003"),
                       (("--t-end", "0.002", "--step", "1e-6"), "run_options.step: 2e-06 -> 1e-06")):
        again = cli("case", *TINY, *args, cwd=tmp_path)
        assert again.returncode == checks.EXIT_BAD_INPUT, again.stderr
        assert "holds a case of other inputs" in again.stderr and diff in again.stderr, again.stderr
        assert "give --out" in again.stderr and "running" not in again.stderr
    assert tree(tmp_path) == before


def test_default_folder_holding_foreign_files_is_refused(tmp_path):
    folder = tmp_path / TINY_FOLDER
    folder.mkdir(parents=True)
    (folder / "notes.txt").write_text("mine")
    r = cli("case", *TINY, "--t-end", "0.002", cwd=tmp_path)
    assert r.returncode == checks.EXIT_BAD_INPUT and "did not write" in r.stderr, r.stderr
    assert [p.name for p in folder.iterdir()] == ["notes.txt"]


def test_the_quick_example_converges_as_shipped(tmp_path):
    out = tmp_path / "quick"
    r = cli("case", "--params", str(ROOT / "docs" / "examples" / "quick.toml"), "--out", str(out), "--quiet",
            "--no-plots")
    assert r.returncode == checks.EXIT_GOOD, r.stderr
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert (s["status"], s["warnings"], s["stable_converged"], s["start"]["accepted"]) == ("good", [], True, True)
    assert "warning" not in r.stderr
    # converged: the standard errors of the total dissipated power and the cage speed below 1 % (tol)
    assert s["dissipated_power_W_se"]["total"] < 0.01 * s["dissipated_power_W"]["total"]
    assert s["cage_speed_rad_s_se"] < 0.01 * s["cage_speed_rad_s"]


RUN_OPTS = {"provenance": {"run_options": {"t_end": None, "t_max": 0.25}}}


@pytest.mark.parametrize("summary, fragments", [
    ({"stable_converged": False, "stable_stage": {"reason": "SE 4 % > 1 %"}, **RUN_OPTS},
     ["not converged by --t-max 0.25 s (SE 4 % > 1 %)", "raise --t-max (e.g. to 0.5 s)"]),
    ({"stable_converged": True, "start": {"kind": "balanced", "accepted": False, "speed_error": 0.034}, **RUN_OPTS},
     ["balanced start was not accepted (implied cage-speed error 3.4%)", "--start epicyclic"]),
    ({"stable_converged": True, "thermal_converged": False, "thermal_iterations": 8, **RUN_OPTS},
     ["thermal loop has not converged in 8 iterations", "raise --t-max"]),
])
def test_each_finding_is_a_warning_with_a_remedy(summary, fragments, capsys):
    from vpocket_crb.commands import report_status

    s = checks.with_status(summary)
    assert list(s)[:2] == ["status", "warnings"] and s["status"] == checks.STATUS_WARNING
    assert len(s["warnings"]) == 1 and all(f in s["warnings"][0] for f in fragments), s["warnings"]
    assert report_status(s, Path("out/x")) == checks.EXIT_WARNING
    err = capsys.readouterr().err
    assert all(f in err for f in fragments) and '"status": "warning"' in err


def test_status_of_good_and_failed_results():
    good = {"stable_converged": True, "start": {"kind": "balanced", "accepted": True}, "thermal_converged": True,
            "failed": None}
    assert checks.with_status(good)["status"] == checks.STATUS_GOOD
    # a failed self-check or a divergence outranks the warnings; a stale status is recomputed
    for bad in ({"failed": "energy residual"}, {"diverged": "penetration", "failed": "diverged: penetration"}):
        s = checks.with_status({"status": "good", "warnings": [], **good, **bad, "stable_converged": False})
        assert s["status"] == checks.STATUS_FAILED and s["warnings"]
    codes = (checks.EXIT_GOOD, checks.EXIT_FAILED, checks.EXIT_BAD_INPUT, checks.EXIT_WARNING)
    assert codes == (0, 1, 2, 3)  # docs/input_checks.md's table
    doc = (ROOT / "docs" / "input_checks.md").read_text(encoding="utf-8")
    assert "| 3 | a result that is not good" in doc
