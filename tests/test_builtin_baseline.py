"""The built-in-contact benchmark baseline against independent physics (8 rollers, 2000 steps of 2 us).

No wall-clock time is asserted anywhere: the machine is shared and timings are noise.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from vpocket_crb.benchmarks.builtin_contact import (
    build_builtin_bearing,
    hunt_crossley_restitution,
    time_builtin,
)
from vpocket_crb.models.params.parameters import BearingParams

ROOT = Path(__file__).resolve().parents[1]

Z = 8
STEP = 2e-6
N_STEPS = 2000
W_SET = 24000 * 2 * math.pi / 60  # 2513.27 rad/s
M_ROLLER = 7850 * math.pi * 0.005**2 * 0.007  # rho pi r^2 l, by hand
R_ROLLER = 0.005
R_OUTER = 0.5 * (0.120 + 0.010 + 25e-6)  # (d_m + D + c/2) / 2: raceway opened by a quarter of the 50 um clearance
# Palmgren line contact, steel: delta[mm] = 3.84e-5 Q^0.9 / l[mm]^0.8  ->  Q = K delta[m]^(10/9), for
# Palmgren's steel (206 GPa, nu 0.3); the model's steel (Table 2: 207 GPa, nu 0.29) is stiffer in
# proportion to the effective modulus E* = E / (2 (1 - nu^2)) of the pair.
K_PALMGREN = (1e3 * 7.0**0.8 / 3.84e-5) ** (10.0 / 9.0) * (207.0 / (1 - 0.29**2)) / (206.0 / (1 - 0.3**2))


def _params() -> BearingParams:
    return BearingParams().replace(geometry__n_rollers=Z)


@pytest.fixture(scope="module")
def run():
    """8 rollers, 4 ms, with every contact force stored at every step."""
    m = build_builtin_bearing(_params(), STEP, sensor_period=STEP, contact_sensors=True)
    f0 = m.contact_forces()  # at the initial state, before any step
    m.run(N_STEPS)
    f_out = np.array([m.mbs.GetSensorStoredData(s) for s in m.sensors["outer_forces"]])  # [Z, n_t, 1 + 3]
    f_in = np.array([m.mbs.GetSensorStoredData(s) for s in m.sensors["inner_forces"]])
    return m, f0, f_out, f_in


def test_outer_radius_convention_at_start(run):
    """Hollow sphere radius = raceway radius: at t = 0 every outer contact carries Palmgren's force
    of the seated overlap, and the unloaded ones carry just the centrifugal force m w_c^2 d_m/2."""
    m, f0, _, _ = run
    q0 = m.q0.reshape(-1, 3)[1:Z + 1, :2]
    rho = np.hypot(q0[:, 0], q0[:, 1])
    overlap = rho + R_ROLLER - R_OUTER
    assert np.all(overlap > 0)
    radial = -np.einsum("ij,ij->i", f0["outer"][:, :2], q0 / rho[:, None])  # force on roller points inwards
    np.testing.assert_allclose(radial, K_PALMGREN * overlap ** (10 / 9), rtol=1e-9)
    w_c = 0.5 * W_SET * (1 - 0.010 / 0.120)
    unloaded = np.linalg.norm(f0["inner"], axis=1) == 0.0
    assert unloaded.sum() >= Z - 2
    np.testing.assert_allclose(radial[unloaded], M_ROLLER * w_c**2 * 0.060, rtol=1e-9)  # measured 1.3e-10


def test_stays_finite_seated_and_at_speed(run):
    m, _, f_out, _ = run
    c = m.checks()
    assert c["finite"]
    assert c["history_samples"] == N_STEPS + 1
    assert c["max_radial_deviation_m"] < 3e-6  # measured 1.6e-6, well inside the +-50 um band
    assert c["rollers_seated"] and c["ring_speed_held"]
    assert abs(c["ring_speed_rad_s"] - W_SET) < 1e-9 * W_SET  # prescribed; measured 2.2e-11
    # no roller ever leaves the outer raceway: centrifugal force keeps every outer contact closed
    normal = np.linalg.norm(f_out[:, :, 1:3], axis=2)
    assert normal.min() > 0.85 * M_ROLLER * 1150.0**2 * 0.06  # measured 0.90


def test_unloaded_rollers_carry_centrifugal_force(run):
    """Out of the load zone the outer raceway alone holds the roller on its orbit: F = m w^2 rho."""
    m, _, _, _ = run
    q, v = m.state()
    x, y = q.reshape(-1, 3)[1:Z + 1, 0], q.reshape(-1, 3)[1:Z + 1, 1]
    vx, vy = v.reshape(-1, 3)[1:Z + 1, 0], v.reshape(-1, 3)[1:Z + 1, 1]
    rho = np.hypot(x, y)
    w_orbit = (x * vy - y * vx) / rho**2
    f = m.contact_forces()
    radial = -(f["outer"][:, 0] * x + f["outer"][:, 1] * y) / rho
    unloaded = np.linalg.norm(f["inner"], axis=1) == 0.0
    assert unloaded.sum() >= Z // 2
    # measured 6.3e-4: damping and friction of the snapshot's contacts
    np.testing.assert_allclose(radial[unloaded], M_ROLLER * w_orbit[unloaded] ** 2 * rho[unloaded], rtol=2e-3)
    # and the rollers roll: orbit near the epicyclic cage speed (measured 7.7e-4)
    np.testing.assert_allclose(w_orbit, 0.5 * W_SET * (1 - 0.010 / 0.120), rtol=2e-3)


def test_outer_ring_reaction_balances_load_and_weight(run):
    """Impulse balance of ring + rollers: the time mean of the outer-ring forces on the rollers is the
    radial load plus the weights plus the momentum change over the run (Newton's 2nd law)."""
    m, _, f_out, f_in = run
    d = m.derived
    t = f_out[0, :, 0]
    T = t[-1] - t[0]
    assert T == pytest.approx(N_STEPS * STEP, rel=1e-12)
    _, v = m.state()
    dv = (v - m.v0).reshape(-1, 3)
    m_ring = 7850 * math.pi * ((0.5 * 0.109975) ** 2 - 0.05**2) * 0.020  # bore to raceway, by hand
    assert d.inner_ring_mass_kg == pytest.approx(m_ring, rel=1e-12)
    dp = m_ring * dv[0, :2] + M_ROLLER * dv[1:Z + 1, :2].sum(axis=0)
    weight = 100.0 + (m_ring + Z * M_ROLLER) * 9.81
    mean_x = np.trapezoid(f_out[:, :, 1].sum(axis=0), t) / T
    mean_y = np.trapezoid(f_out[:, :, 2].sum(axis=0), t) / T
    # trapezoidal time means of 2 us samples: measured 1.2e-3 and 4.2e-5
    assert mean_y == pytest.approx(weight + dp[1] / T, rel=3e-3)
    assert abs(mean_x - dp[0] / T) < 1e-4 * weight
    # the inner ring alone: its raceway forces carry the load and its weight
    mean_ring = -np.trapezoid(f_in[:, :, 2].sum(axis=0), t) / T
    assert mean_ring == pytest.approx(100.0 + m_ring * 9.81 + m_ring * dv[0, 1] / T, rel=5e-3)  # measured 2.1e-3


def test_hunt_crossley_matches_lee_wang():
    # Exudyn: lambda = 1.5 K (e_HC - 1) / v0; Lee-Wang: C = 0.75 K (1 - e) / v0
    for e in (0.0, 0.5, 0.8, 1.0):
        assert 1.5 * (1.0 - hunt_crossley_restitution(e)) == pytest.approx(0.75 * (1.0 - e))


def test_time_builtin_returns_its_fields():
    res = time_builtin(_params(), STEP, n_steps=200, repeats=2)
    assert set(res) >= {"ms_per_step", "ms_per_step_all", "n_steps", "step_s", "n_rollers", "checks"}
    assert res["n_steps"] == 200 and res["step_s"] == STEP and res["n_rollers"] == Z
    assert len(res["ms_per_step_all"]) == 2 and res["ms_per_step"] == min(res["ms_per_step_all"])
    assert res["checks"]["all_finite"] and res["checks"]["rollers_seated"] and res["checks"]["ring_speed_held"]
    assert res["checks"]["t_s"] == pytest.approx(200 * STEP)
