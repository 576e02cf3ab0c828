"""The provenance record: package, git state, library versions, run options and the full parameter set, in
summary.json (run_case), beside each study CSV and in benchmark.json."""

from __future__ import annotations

import json
import platform
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.run import provenance as prov_mod
from vpocket_crb.models.run.provenance import provenance
from vpocket_crb.models.studies import study as st

ROOT = Path(__file__).resolve().parents[1]


def test_record_holds_versions_options_and_parameters():
    p = BearingParams().replace(operating__radial_load=300.0)
    rec = provenance({"step": np.float64(2e-6), "engine": "ode"}, p)
    json.dumps(rec)  # plain JSON
    assert rec["package"]["version"] == metadata.version("vpocket-crb")
    assert rec["python"] == platform.python_version()
    for lib in ("exudyn", "numba", "numpy", "scipy"):
        assert rec["libraries"][lib] == metadata.version(lib)
    assert rec["run_options"] == {"step": 2e-6, "engine": "ode"}
    assert BearingParams.from_dict(rec["parameters"]) == p  # the full set: it rebuilds the parameters


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(), reason="needs a git checkout")
def test_git_commit_and_dirty_flag_of_the_checkout():
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True).stdout
    status = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                            capture_output=True, text=True).stdout
    assert provenance()["git"] == {"commit": head.strip(), "dirty": bool(status.strip())}


def test_git_fails_soft(monkeypatch, tmp_path):
    assert prov_mod._git_state(tmp_path) is None  # not a checkout (an installed wheel)
    (tmp_path / ".git").mkdir()
    monkeypatch.setenv("PATH", str(tmp_path))  # no git executable
    assert prov_mod._git_state(tmp_path) is None
    assert provenance()["package"]["name"] == "vpocket-crb"


def fake_case(spec: st.CaseSpec) -> dict:
    return {"converged": True, "total_power_W": 1.0, "wall_s": 0.0}


def test_study_csv_has_a_sidecar(tmp_path):
    specs = st.speed_sweep([12000, 24000], 100, [st.OPTIMISED_V], run_options={"t_max": 0.01})
    with ThreadPoolExecutor(1) as ex:
        st.run_study(specs, tmp_path, executor=ex, case_fn=fake_case, progress=False)
    doc = json.loads(st.provenance_path(tmp_path, "speed").read_text())
    assert doc["csv"] == "speed.csv" and (tmp_path / doc["csv"]).is_file()
    assert doc["provenance"]["run_options"] == specs[0].run_options
    assert set(doc["cases"]) == {s.case_id for s in specs}
    for s in specs:
        case = doc["cases"][s.case_id]
        assert BearingParams.from_dict(case["parameters"]) == s.params()
        assert case["run_options"] == s.run_options


def test_summary_of_a_run_carries_it():
    from vpocket_crb.models.run.case import run_case

    p = BearingParams().replace(geometry__n_rollers=6)
    summary, _, _ = run_case(p, engine="ode", t_end=2e-4, start="epicyclic", record_period=5e-5)
    rec = summary["provenance"]
    assert rec["run_options"]["engine"] == "ode" and rec["run_options"]["t_end"] == 2e-4
    assert BearingParams.from_dict(rec["parameters"]) == p
    json.dumps(summary)


def test_benchmark_writes_it(monkeypatch, tmp_path):
    from vpocket_crb.benchmarks import suite

    from vpocket_crb.commands import benchmark as bm

    for name in ("time_model", "time_model_sensors", "time_builtin", "time_ode"):  # the timings take minutes
        monkeypatch.setattr(suite, name, lambda n, step, params=None: (0.1, 0.1))
    monkeypatch.setattr(suite, "_floor", lambda variant: (lambda n, step: (0.05, 0.05)))
    monkeypatch.setattr(suite, "import_times", lambda runs=3: {"case_modules_s": 0.5})
    monkeypatch.setattr(suite, "end_to_end", lambda out: {"wall_s": 1.0, "cpu_s": 1.0, "peak_rss_mb": 1.0,
                                                          "stable_converged": True, "dissipated_total_W": 1.0,
                                                          "power_loss_total_W": 1.0,
                                                          "balanced_start_simulated_s": 0.4})
    assert bm.main(["--out", str(tmp_path), "--quick"]) == 0
    rec = json.loads((tmp_path / "benchmark.json").read_text())["provenance"]
    assert rec["run_options"]["quick"] is True and rec["libraries"]["exudyn"] == metadata.version("exudyn")
    assert BearingParams.from_dict(rec["parameters"]) == BearingParams()
