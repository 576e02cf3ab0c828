"""Every hostile or careless input gets a message naming the option or file, exit 2 (nothing
written) or 1 (a run that failed), never a traceback.  Each command runs in a child process."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest_safety import ROOT, cli
from vpocket_crb.models.params import checks
from vpocket_crb.models.params.parameters import BearingParams, ParameterError, load_toml

QUICK = ("--rollers", "6", "--engine", "ode", "--no-plots", "--quiet")

# (arguments after "case", exit code, a fragment the message must hold)
CASE_INPUTS = [
    (["--rollers", "2", "--t-end", "0.004"], 2, "at least 3 rollers"),
    (["--rollers", "35", "--t-end", "0.004"], 2, "neighbouring pockets (10.3 mm wide) overlap in the cage"),
    (["--t-end", "1e-7"], 2, "--t-end 1e-07 s is shorter than 2 recording periods"),
    (["--t-max", "1e-9"], 2, "--t-max 1e-09 s is shorter than 2 recording periods"),
    (["--t-end", "0.004", "--t-max", "0.01"], 2, "--t-max has no effect with --t-end"),
    (["--t-end", "0.004", "--record-period", "0.01"], 2, "shorter than 2 recording periods (2 x 0.01 s)"),
    (["--t-end", "0.004", "--record-period", "1e-7"], 2, "--record-period 1e-07 s is shorter than the step"),
    (["--load", "1000000", "--start", "epicyclic", "--t-end", "0.004"], 2, "radial_load = 1e+06 N"),
    (["--load", "100000", "--t-end", "0.004"], 2, "in [0, 10000] N"),
    (["--speed", "200000", "--t-end", "0.004"], 2, "inner_speed_rpm = 200000"),
    (["--speed", "0", "--t-end", "0.004"], 2, "--speed must be > 0"),
    (["--speed-fraction", "1e9", "--start", "epicyclic", "--t-end", "0.004"], 2, "--speed-fraction 1e+09 is above 3"),
    (["--speed-fraction", "0.5", "--t-end", "0.004"], 2, "--speed-fraction has no effect with the balanced start"),
    (["--pocket", "arc", "--alpha", "30", "--t-end", "0.004"], 2, "--alpha has no effect with the arc pocket"),
    (["--pocket", "arc", "--alpha", "30", "--beta", "20", "--t-end", "0.004"], 2, "--alpha and --beta have no"),
    (["--step", "1e-5", "--t-end", "0.004"], 2, "beyond the step study's accuracy limit 4e-06 s"),
    (["--step", "2e-5", "--allow-coarse-step", "--t-end", "0.004"], 2, "runs diverge above 1e-05 s"),
    (["--step", "nan", "--t-end", "0.004"], 2, "--step must be a finite number > 0"),
    (["--tol", "5", "--t-end", "0.004"], 2, "--tol must lie in (0, 0.5]"),
    (["--params", "no_such.toml", "--t-end", "0.004"], 2, "--params: no such file no_such.toml"),
]


def _assert_clean(r: subprocess.CompletedProcess, code: int, fragment: str) -> None:
    assert r.returncode == code, (r.returncode, r.stderr)
    assert fragment in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and "Error in Python" not in r.stderr, r.stderr


@pytest.mark.parametrize("args, code, fragment", CASE_INPUTS, ids=[" ".join(a[0][:2]) for a in CASE_INPUTS])
def test_case_inputs(tmp_path, args, code, fragment):
    r = cli("case", *QUICK, *args, "--out", str(tmp_path / "out"), cwd=tmp_path)
    _assert_clean(r, code, fragment)
    assert "running" not in r.stderr  # refused before any simulation
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("content, fragment", [
    (b"[operating]\nradial_load = true\n",
     "operating.radial_load = True is not admissible: it must lie in [0, 1e+06] N"),
    (b"[operating]\ninner_speed_rpm = 0\n",
     "operating.inner_speed_rpm = 0 is not admissible: it must lie in (0, 200000] r/min"),
    (b"[geometry]\nn_rollers = 26.0\n",
     "geometry.n_rollers = 26.0 is not admissible: it must be an integer in [3, 200]"),
    (b"[pocket]\nalpha_deg = \"40\"\n", "pocket.alpha_deg = '40' is not admissible: it must lie in (0, 90) deg"),
    (b"\xff\xfe[\x00o\x00", "not a UTF-8 text file"),
    (b"[pocket\n", "not valid TOML"),
])
def test_params_files(tmp_path, content, fragment):
    f = tmp_path / "p.toml"
    f.write_bytes(content)
    r = cli("case", *QUICK, "--t-end", "0.004", "--params", str(f), "--out", str(tmp_path / "out"))
    _assert_clean(r, 2, fragment)
    assert not (tmp_path / "out").exists()
    r = cli("case", *QUICK, "--t-end", "0.004", "--params", str(tmp_path), "--out", str(tmp_path / "out"))
    _assert_clean(r, 2, "--params: no such file")


def test_output_paths_checked_before_simulating(tmp_path):
    (tmp_path / "a_file").write_text("x")
    for out, fragment in ((tmp_path / "a_file", "exists and is a file"),
                          (tmp_path / "a_file" / "sub", "is a file, not a folder"),
                          (Path("/proc/vpocket-crb-out"), "cannot write in /proc")):
        r = cli("case", *QUICK, "--t-end", "0.004", "--out", str(out))
        _assert_clean(r, 2, fragment)
        assert "running" not in r.stderr


def test_toml_booleans_are_not_numbers(tmp_path):
    for key in ("radial_load", "gravity", "inner_speed_rpm"):
        f = tmp_path / "p.toml"
        f.write_text(f"[operating]\n{key} = true\n")
        with pytest.raises(ParameterError, match=f"operating.{key}.*got True"):
            load_toml(f)


def test_study_inputs(tmp_path):
    (tmp_path / "bad.csv").write_bytes(b"case_id,study\n\xff\xfe,x\n")
    trunc = tmp_path / "trunc"
    trunc.mkdir()
    (trunc / "speed.csv").write_text("case_id,study,speed_rpm\nn1,speed,12000\nn2,spe")
    nonutf = tmp_path / "nonutf"
    nonutf.mkdir()
    (nonutf / "speed.csv").write_bytes(b"case_id,study\n\xff\xfe,x\n")
    for args, fragment in (
        (["plot", "--out", str(trunc)], "speed.csv: not a study CSV of this program (ParameterError: "),
        (["plot", "--out", str(nonutf)], "speed.csv: not a study CSV of this program (UnicodeDecodeError"),
        (["plot", "--out", str(tmp_path / "none")], "no study CSV in"),
        (["speed", "--quick", "--out", ""], "--out is empty"),
        (["speed", "--quick", "--out", "."], "it is the current folder"),
        (["speed", "--quick", "--step", "1e-5", "--out", str(tmp_path / "s")], "a smaller --step"),
        (["speed", "--quick", "--t-max", "1e-9", "--out", str(tmp_path / "s")], "--t-max 1e-09 s is shorter"),
        (["speed", "--quick", "--out", str(tmp_path / "bad.csv")], "exists and is a file"),
        (["speed", "--quick", "--workers", "999", "--out", str(tmp_path / "s")], "--workers 999: this machine has"),
        (["plot", "--workers", "2", "--out", str(trunc)], "--workers has no effect with 'plot'"),
        (["early", "--t-max", "1", "--out", str(tmp_path / "s")], "--t-max has no effect with 'early'"),
    ):
        r = cli("study", *args, cwd=tmp_path)
        _assert_clean(r, 2, fragment)
    assert not (tmp_path / "s").exists()


def test_unreachable_scheduler(tmp_path):
    r = cli("study", "speed", "--quick", "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "s"))
    _assert_clean(r, 2, "--scheduler tcp://127.0.0.1:9: cannot reach a Dask scheduler")
    assert not (tmp_path / "s").exists()


def _interrupt_when(args: list[str], cwd: Path, marker: str, timeout: float = 240.0,
                    delay: float = 0.0) -> tuple[int, str]:
    """Start ``python -m vpocket_crb ARGS``, send SIGINT ``delay`` seconds after ``marker`` is in its stderr
    (a file, read while it grows); return (exit code, stderr)."""
    log = cwd.parent / f"{cwd.name}.stderr"
    with open(log, "w") as fh:
        proc = subprocess.Popen([sys.executable, "-m", "vpocket_crb", *args], stdout=subprocess.DEVNULL, stderr=fh,
                                cwd=cwd)
        t0 = time.monotonic()
        while marker not in log.read_text():
            assert time.monotonic() - t0 < timeout and proc.poll() is None, log.read_text()
            time.sleep(0.05)
        time.sleep(delay)
        assert proc.poll() is None, log.read_text()
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=120)
    return code, log.read_text()


def test_ctrl_c_in_a_case_run(tmp_path):
    """Ctrl-C while Exudyn runs the user function: exit 130, one line, no Exudyn error, nothing written."""
    code, err = _interrupt_when(["case", "--rollers", "6", "--start", "epicyclic", "--t-end", "0.5", "--no-plots",
                                 "--out", str(tmp_path / "out")], tmp_path, "simulated:", delay=1.0)
    assert code == 130, err
    assert "interrupted (SIGINT); nothing was written" in err
    assert "Traceback" not in err and "USER FUNCTION" not in err
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_in_a_study(tmp_path):
    code, err = _interrupt_when(["study", "speed", "--quick", "--engine", "ode", "--workers", "1", "--out",
                                 str(tmp_path / "s")], tmp_path, "1 running")
    assert code == 130, err
    assert "interrupted (SIGINT); finished cases are kept" in err and "Traceback" not in err
    assert not (tmp_path / "s" / ".vpocket-crb.lock").exists()
    assert not list((tmp_path / "s").rglob(".*.tmp"))  # no half-written case file


def test_balanced_start_failure_names_time_body_and_contact():
    """A burst from a state with roller 2 pushed 0.2 mm into the inner raceway: the message names
    the time, the roller and the contact instead of the raw flag vector."""
    from vpocket_crb.models.engines.ode_model import OdeBearing, OdeDivergenceError
    from vpocket_crb.models.params.derived import derive
    from vpocket_crb.models.run.steady_start import _burst
    from vpocket_crb.models.start.initial_state import quasi_static_state

    p = BearingParams().replace(geometry__n_rollers=6)
    q0, v0, _ = quasi_static_state(p, derive(p), 1.0)
    m = OdeBearing(p, step=4e-6, q0=q0, v0=v0)
    y = m.y.copy()
    k = 3 * 2  # roller 2 (node 2)
    r = math.hypot(y[k], y[k + 1])
    y[k:k + 2] *= (r - 2e-4) / r
    with pytest.raises(OdeDivergenceError, match=r"balanced start: the burst from cage speed .* diverged: "
                                                  r"penetration beyond 50 um at t = .* s: roller 2, inner"):
        _burst(m, y, 1e-3, 1e-4)


def test_result_guard_limits():
    good = {"power_loss_W": {"total": 480.0}, "dissipated_power_W": {"total": 484.0}, "drive_power_W": 490.0,
            "cage_speed_rad_s": 700.0, "energy_residual": 0.004}
    assert checks.result_failure(good) is None
    assert "energy residual -3.30%" in checks.result_failure({**good, "energy_residual": -0.033})
    assert "exceeds the limit 1%" in checks.result_failure({**good, "energy_residual": 0.0101})
    assert "not a number" in checks.result_failure({**good, "energy_residual": math.nan})
    assert "total power loss" in checks.result_failure({**good, "power_loss_W": {"total": math.nan}})
    assert "cage speed" in checks.result_failure({**good, "cage_speed_rad_s": None})


def test_accuracy_limit_is_the_step_study_largest_step():
    """The step limit without override is the largest step docs/data/step_study.csv shows."""
    import csv

    with open(ROOT / "docs" / "data" / "step_study.csv", newline="") as fh:
        steps = [float(r["step_s"]) for r in csv.DictReader(fh)]
    assert checks.ACCURATE_STEP == max(steps)
    checks.check_run_options({"step": 1e-5, "t_end": 4e-3, "allow_coarse_step": True})
    with pytest.raises(ParameterError, match="allow_coarse_step"):
        checks.check_run_options({"step": 5e-6, "t_end": 4e-3})


def test_a_real_tiny_run_passes_the_guard():
    """The energy audit of a 6-roller, 4 ms run closes far inside the 1 % limit: summary
    "failed" is None, strict JSON."""
    from vpocket_crb.models.run.case import run_case

    p = BearingParams().replace(geometry__n_rollers=6)
    summary, arr, _ = run_case(p, engine="ode", t_end=4e-3, start="epicyclic")
    assert summary["failed"] is None and abs(summary["energy_residual"]) < 1e-4
    assert np.all(np.isfinite(arr["acc"]))


def test_limits_sit_between_a_probe_that_ran_and_one_that_failed():
    """docs/data/range_probe.csv (scripts/range_probe.py) holds the short runs behind models/params/checks.py."""
    import csv

    with open(ROOT / "docs" / "data" / "range_probe.csv", newline="") as fh:
        outcome = {r["probe"]: r["outcome"] for r in csv.DictReader(fh)}
    assert outcome[f"rollers {checks.MIN_ROLLERS}"] == "ran" and outcome[f"rollers {checks.MIN_ROLLERS - 1}"] == "error"
    assert outcome[f"speed {checks.MAX_SPEED_RPM:.0f} r/min"] == "ran"
    assert outcome[f"load {checks.MAX_LOAD_N:.0f} N"] == "ran"
    assert outcome["load 100000 N, 6 rollers, epicyclic"] == "error"
    assert outcome[f"speed fraction {checks.MAX_SPEED_FRACTION:g}, 6 rollers"] == "ran"
    assert outcome["speed fraction 1e9, 6 rollers"] == "error"
    assert checks.ACCURATE_STEP == 4e-6 and outcome["step 4e-6 s, Exudyn, 20 ms epicyclic"] == "ran"
    assert outcome["step 1.1e-5 s, Exudyn, 20 ms epicyclic"] == "error"


def test_the_documented_limits_themselves_are_accepted():
    """docs/input_checks.md gives closed ranges: the largest accurate step, the largest load and speed,
    the fewest rollers and a recording period equal to the step run; the next float beyond each does not."""
    checks.check_run_options({"step": checks.ACCURATE_STEP, "t_end": 4e-3})
    with pytest.raises(ParameterError, match="accuracy limit"):
        checks.check_run_options({"step": math.nextafter(checks.ACCURATE_STEP, 1.0), "t_end": 4e-3})
    checks.check_run_options({"step": 2e-6, "record_period": 2e-6, "t_end": 4e-3})
    with pytest.raises(ParameterError, match="shorter than the step"):
        checks.check_run_options({"step": 2e-6, "record_period": math.nextafter(2e-6, 0.0), "t_end": 4e-3})
    base = BearingParams()
    for edge in ({"operating__radial_load": checks.MAX_LOAD_N}, {"operating__inner_speed_rpm": checks.MAX_SPEED_RPM},
                 {"geometry__n_rollers": checks.MIN_ROLLERS}):
        checks.check_run_range(base.replace(**edge))
    for beyond in ({"operating__radial_load": math.nextafter(checks.MAX_LOAD_N, math.inf)},
                   {"operating__inner_speed_rpm": math.nextafter(checks.MAX_SPEED_RPM, math.inf)},
                   {"geometry__n_rollers": checks.MIN_ROLLERS - 1}):
        with pytest.raises(ParameterError):
            checks.check_run_range(base.replace(**beyond))
