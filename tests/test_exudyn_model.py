"""The Exudyn model against independent numbers (short spans; few rollers where allowed)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.analysis.results import detect_stable_window, energy_audit, summarise
from vpocket_crb.models.engines.exudyn_model import DivergenceError, ExudynBearing
from vpocket_crb.models.params.parameters import BearingParams

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def high_speed_run():
    """Default bearing, 24000 r/min, 100 N, 4 ms."""
    m = ExudynBearing(BearingParams(), step=1e-6, record_period=1e-5)
    m.run(4e-3)
    return m


def test_inner_ring_turns_at_set_speed(high_speed_run):
    m = high_speed_run
    w_set = 24000 * 2 * math.pi / 60  # 2513.27 rad/s
    arr = m.recording.arrays()
    assert np.allclose(arr["qd"][:, 2], w_set, rtol=1e-12, atol=0)
    # Exudyn's own sensor on the ring node, written by the engine
    sens = m.sensor_data("inner_ring_angular_velocity")
    assert sens[-1, 0] == pytest.approx(4e-3, rel=1e-12)  # the sensor's last sample is the end time
    assert np.allclose(sens[:, -1], w_set, rtol=1e-12, atol=0)
    # the ring angle advanced by w t over the run
    assert arr["q"][-1, 2] == pytest.approx(w_set * arr["t"][-1], rel=1e-12)  # measured 2.2e-13 (round-off)


def test_outer_force_is_centrifugal_plus_load_share(high_speed_run):
    """Rollers out of the load zone: F_out = m w_orbit^2 rho (+ tiny gravity/pocket terms)."""
    m = high_speed_run
    arr = m.recording.arrays()
    z = m.z
    sl = slice(len(arr["t"]) // 2, None)
    q = arr["q"][sl].reshape(-1, z + 2, 3)
    qd = arr["qd"][sl].reshape(-1, z + 2, 3)
    rec = arr["rec"][sl].astype(float)
    mass = 7850 * math.pi * 0.005**2 * 0.007  # rho pi r^2 l, by hand
    x, y, vx, vy = q[:, 1:z + 1, 0], q[:, 1:z + 1, 1], qd[:, 1:z + 1, 0], qd[:, 1:z + 1, 1]
    rho2 = x * x + y * y
    w_orb = (x * vy - y * vx) / rho2
    f_cf = mass * w_orb**2 * np.sqrt(rho2)
    unloaded = rec[:, :, bf.R_FN_IN].max(axis=0) == 0.0
    assert unloaded.sum() >= 10
    ratio = rec[:, unloaded, bf.R_FN_OUT].mean(axis=0) / f_cf[:, unloaded].mean(axis=0)
    # measured 3.7e-3: gravity and the pocket film act on the roller too
    assert np.all(np.abs(ratio - 1.0) < 5e-3), ratio
    # near the epicyclic value m (w_i/2 (1 - D/dm))^2 dm/2 = 343.6 N at this speed
    w_c = 0.5 * 2513.2741 * (1 - 10 / 120)
    assert mass * w_c**2 * 0.06 == pytest.approx(343.6, rel=1e-3)
    # measured -2.7 %: the cage, and the rollers with it, slip behind the epicyclic speed
    assert rec[:, unloaded, bf.R_FN_OUT].mean() == pytest.approx(343.6, rel=0.04)


def test_energy_audit_closes(high_speed_run):
    m = high_speed_run
    arr = m.recording.arrays()
    n = len(arr["t"]) - 1
    for i0, i1 in ((0, n), (n // 2, n), (n // 4, n // 2)):
        a = energy_audit(arr, m.params, m.derived, i0, i1)
        assert abs(a["relative_residual"]) < 1e-7, a  # measured 2.0e-8 (RK4 truncation of the energies)
        assert a["dissipated_J"] > 0


def test_sensors_and_summary_agree(high_speed_run):
    m = high_speed_run
    arr = m.recording.arrays()
    sens = m.sensor_data("cage_angular_velocity")
    # recorded values and Exudyn's sensor at the same times
    w_rec = np.interp(sens[:, 0], arr["t"], arr["qd"][:, -1])
    # the sensor reads the node state the recording stores, at the same times: equal to the last bit
    np.testing.assert_array_equal(sens[:, -1], w_rec)
    win = detect_stable_window(arr["t"], arr["acc"], arr["q"][:, -1])
    s = summarise(arr, m.params, m.derived, win, m.steps_done, m.step, 1.0)
    sel = (sens[:, 0] >= s["stable_window_s"][0]) & (sens[:, 0] <= s["stable_window_s"][1])
    # angle difference over the window against the mean of the samples: measured 7.2e-7
    assert s["cage_speed_rad_s"] == pytest.approx(np.mean(sens[sel, -1]), rel=2e-6)
    assert s["cage_slip"] == pytest.approx(1 - s["cage_speed_rad_s"] / m.derived.epicyclic_cage_speed_rad_s)
    # the components add up
    for key in ("power_loss_W", "dissipated_power_W"):
        parts = [v for k, v in s[key].items() if k != "total"]
        assert s[key]["total"] == pytest.approx(sum(parts), rel=1e-12)


def _palmgren_k_mm(l_mm: float) -> float:
    """Q = K delta^(10/9) from Palmgren delta = 3.84e-5 Q^0.9 / l^0.8 (mm, N)."""
    return (l_mm**0.8 / 3.84e-5) ** (1 / 0.9)


def test_low_speed_heavy_load_matches_quasi_static():
    """1000 r/min, 900 N: inner roller loads against a quasi-static distribution computed here.

    Each roller at angle psi: outer and inner Hertz contacts in series, Q_out = Q_in + F_c;
    the inner ring drops by u until sum(Q_in sin(-psi)) = W + m_ring g."""
    p = BearingParams().replace(operating__inner_speed_rpm=1000.0, operating__radial_load=900.0)
    m = ExudynBearing(p, step=1e-6, record_period=1e-5, sensors=False)
    m.run(6e-3)
    arr = m.recording.arrays()
    sl = slice(len(arr["t"]) // 2, None)
    rec = arr["rec"][sl].astype(float)
    q = arr["q"][sl].reshape(-1, 28, 3)
    # independent quasi-static calculation (mm, N)
    k = _palmgren_k_mm(7.0) * 113003.6 / 113186.8  # Palmgren's E* ratio (207 GPa, nu 0.29 vs 206, 0.3)
    r_in, r_out, r = 109.975 / 2, 130.025 / 2, 5.0
    w_c = 0.5 * 1000 * math.pi / 30 * (1 - 10 / 120)
    f_c = 7850e-9 * math.pi * 25 * 7 * w_c**2 * 0.06  # m w^2 r_m (kg, m)
    ring_mass = 7850e-9 * math.pi * (r_in**2 - 50.0**2) * 20.0
    def loads(u, psis):
        out = []
        for psi in psis:
            def bal(rho, psi=psi):
                d_o = max(rho + r - r_out, 0.0)
                d_i = max(r_in + r - rho - u * math.sin(psi), 0.0)
                return k * d_o ** (10 / 9) - k * d_i ** (10 / 9) - f_c
            rho = brentq(bal, r_out - r - 0.5, r_out - r + 0.5, xtol=1e-13)
            out.append(k * max(r_in + r - rho - u * math.sin(psi), 0.0) ** (10 / 9))
        return np.array(out)

    def distribution(psis):
        u = brentq(lambda u: np.sum(-loads(u, psis) * np.sin(psis)) - 900.0 - ring_mass * 9.81, 0.0, 0.2,
                   xtol=1e-12)
        return loads(u, psis)

    # compare at ten instants, each with the rollers' actual angles
    errors, peaks = [], []
    for i in np.linspace(0, len(rec) - 1, 10).astype(int):
        psi_now = np.arctan2(q[i, 1:27, 1], q[i, 1:27, 0])
        q_qs = distribution(psi_now)
        errors.append(np.max(np.abs(rec[i, :, bf.R_FN_IN] - q_qs)))
        peaks.append(q_qs.max())
    peak = float(np.mean(peaks))
    assert peak > 141.0  # Stribeck 4.08 W / Z = 141 N with zero clearance; clearance raises it
    assert np.mean(errors) < 0.03 * peak, (errors, peak)
    # the inner contact forces carry the load: vertical balance of the ring
    psi_all = np.arctan2(q[:, 1:27, 1], q[:, 1:27, 0])
    support = np.sum(-rec[:, :, bf.R_FN_IN] * np.sin(psi_all), axis=1).mean()
    assert support == pytest.approx(900.0 + ring_mass * 9.81, rel=0.02)


def test_few_rollers_is_the_same_code():
    p = BearingParams().replace(geometry__n_rollers=8)
    m = ExudynBearing(p, step=1e-6, record_period=1e-5, sensors=False)
    m.run(1e-3)
    arr = m.recording.arrays()
    assert arr["rec"].shape[1] == 8
    assert arr["q"].shape[1] == 3 * 10
    a = energy_audit(arr, m.params, m.derived, 0, len(arr["t"]) - 1)
    assert abs(a["relative_residual"]) < 1e-4


def test_divergence_names_time_body_and_contact():
    p = BearingParams().replace(geometry__n_rollers=6)
    m = ExudynBearing(p, step=1e-6, record_period=1e-5, sensors=False, penetration_limit=1e-7)
    with pytest.raises(DivergenceError, match=r"t = .* s: roller \d+, outer raceway contact"):
        m.run(1e-3)
    assert len(m.recording.t) >= 1  # what was computed so far is kept


@pytest.mark.parametrize("args, msg", [
    (["--load", "-5"], "--load"),
    (["--pocket", "square"], "invalid choice"),
    (["--alpha", "95"], "pocket.alpha_deg"),
    (["--rollers", "60"], "n_rollers"),
    (["--step", "0"], "--step"),
])
def test_bad_options_exit_2_and_write_nothing(tmp_path, args, msg):
    out = tmp_path / "case"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "run_case.py"), "--out", str(out), *args],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    assert msg in r.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_run_case_writes_outputs(tmp_path):
    out = tmp_path / "case"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "run_case.py"), "--rollers", "8", "--t-end", "0.002",
                        "--out", str(out), "--quiet"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 3, r.stderr  # 2 ms at a fixed --t-end: written, but not converged
    assert "warning: the stable stage has not converged within --t-end 0.002 s" in r.stderr
    import json
    s = json.loads((out / "summary.json").read_text())
    assert list(s)[:2] == ["status", "warnings"] and s["status"] == "warning"
    for key in ("inputs", "derived", "stable_window_s", "power_loss_W", "dissipated_power_W", "drive_power_W",
                "energy_residual", "cage_speed_rad_s", "cage_slip", "roller_mean_force_N",
                "pocket_wall_max_force_N", "steps", "step_s", "wall_s"):
        assert key in s
    for comp in ("pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide", "total"):
        assert comp in s["power_loss_W"] and comp in s["dissipated_power_W"]
    assert s["steps"] == round(0.002 / s["step_s"])
    assert s["start"]["kind"] == "balanced" and s["start"]["iterations"]
    assert len(s["roller_mean_force_N"]["inner"]) == 8
    for name in ("pocket_power.png", "speeds.png", "pocket_forces.png", "timeseries.npz", "timeseries.csv"):
        assert (out / name).is_file()


def test_paper_power_integrals_match_the_sampled_formulas():
    """The accumulated eqs. 14-17 equal the trapezoidal time integral of the same formulas
    evaluated from the per-step records by models.analysis.results.paper_power_series (separate code)."""
    from vpocket_crb.models.analysis.results import PAPER_ACC, paper_power_series

    p = BearingParams().replace(geometry__n_rollers=8, operating__radial_load=900.0)
    m = ExudynBearing(p, step=2e-6, record_period=2e-6, sensors=False, speed_fraction=0.9)
    m.run(0.002)
    arr = m.recording.arrays()
    series = paper_power_series(arr, p, m.derived)
    t = arr["t"]
    for name, col in PAPER_ACC.items():
        integral = np.trapezoid(series[name], t)
        acc = arr["acc"][-1, col] - arr["acc"][0, col]
        # RK4-stage accumulation against the trapezoidal rule over 2 us samples: measured <= 6.9e-4
        assert acc == pytest.approx(integral, rel=1e-3, abs=1e-9), name


def test_kernel_compile_in_a_second_process_only_when_it_can_help(monkeypatch):
    """With the kernels in numba's cache (built above or loaded), nothing is started; neither when the
    cache cannot be written (a second process's work would not reach the case)."""
    from vpocket_crb.models.engines import exudyn_model as em

    ExudynBearing(BearingParams().replace(geometry__n_rollers=6), sensors=False)  # compiles or loads them
    if em.cache_writable():
        assert em.kernels_cached()
    assert em.start_kernel_compile() is None
    monkeypatch.setattr(em, "kernels_cached", lambda: False)
    monkeypatch.setattr(em, "cache_writable", lambda: False)
    assert em.start_kernel_compile() is None
