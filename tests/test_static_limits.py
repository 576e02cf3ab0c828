"""Static limits of both engines, asserted absolutely (numbers formed here, not by the model).

1. Every contact open, nothing moving: every body falls at exactly g (the inner ring at
   g + W/m_ring under a radial load W), whatever the engine.
2. A roller out of contact with the inner raceway and the pocket, orbiting at omega at the
   angle psi: the outer raceway carries m (omega^2 rho - g sin psi).  Derivation: with psi
   measured from +X towards +Y (Y up) the roller's radial unit vector is
   e_r = (cos psi, sin psi); gravity -m g e_Y has the radial component -m g sin psi; the
   outer raceway pushes along -e_r with F_out, its traction is tangential.  Newton along e_r:
   m (rho'' - rho omega^2) = -F_out - m g sin psi, so
   F_out = m (omega^2 rho - g sin psi) - m rho''.  Integrated over a window the last term is
   -m [rho']: the time mean of F_out is checked against the time mean of
   m (omega^2 rho - g sin psi) less m [rho'] / T.  At 1000 r/min omega^2 rho is 14 g, so the
   weight is 7 % of the force.  The pocket and land films are switched off (viscosity
   1e-12 Pa s) and so is the churning drag (C_D = 0) - their radial parts would otherwise
   enter the balance.
3. The energy audit of a case whose centre of mass moves: the inner ring (and everything
   else) dropping from a lifted start, so that gravity's and the load's work enter the
   balance W_drive = E_diss + dT + dV_elastic + dV_gravity + dV_load, evaluated here with
   masses formed from the geometry.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.analysis.results import energy_audit
from vpocket_crb.models.engines.exudyn_model import ExudynBearing
from vpocket_crb.models.engines.ode_model import OdeBearing
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.initial_state import quasi_static_state

Z = 8
STEP = 1e-6
ENGINES = ["exudyn", "ode"]


def _run(engine: str, p: BearingParams, q0: np.ndarray, v0: np.ndarray, t_end: float, record_period: float,
         step: float = STEP):
    if engine == "exudyn":
        m = ExudynBearing(p, step=step, record_period=record_period, q0=q0, v0=v0, sensors=False)
    else:
        m = OdeBearing(p, step=step, record_period=record_period, q0=q0, v0=v0)
    m.run(t_end)
    return m, m.recording.arrays()


def _geometry(p: BearingParams) -> dict[str, float]:
    """Radii and masses by hand from the parameter set (docs/model.md §1)."""
    g = p.geometry
    dm = 0.5 * (g.bore_diameter + g.outside_diameter)
    d_in = dm - g.roller_diameter - 0.5 * p.raceway.radial_clearance
    d_out = dm + g.roller_diameter + 0.5 * p.raceway.radial_clearance
    r = 0.5 * g.roller_diameter
    m_r = p.materials.rollers.density * math.pi * r * r * g.roller_length
    m_i = p.materials.rings.density * math.pi * ((0.5 * d_in) ** 2 - (0.5 * g.bore_diameter) ** 2) * g.width
    ro, ri = 0.5 * g.cage_outer_diameter, 0.5 * g.cage_inner_diameter
    pocket = (g.roller_diameter + 2.0 * p.pocket.clearance) * (ro - ri) * g.roller_length
    m_c = p.materials.cage.density * (math.pi * (ro * ro - ri * ri) * g.cage_width - g.n_rollers * pocket)
    return {"rm": 0.5 * dm, "R_in": 0.5 * d_in, "R_out": 0.5 * d_out, "r": r, "m_r": m_r, "m_i": m_i, "m_c": m_c,
            "I_r": 0.5 * m_r * r * r,
            "I_i": 0.5 * m_i * ((0.5 * d_in) ** 2 + (0.5 * g.bore_diameter) ** 2),
            "I_c": p.materials.cage.density * (0.5 * math.pi * (ro**4 - ri**4) * g.cage_width
                                               - g.n_rollers * pocket * (0.5 * (ro + ri)) ** 2)}


def _mid_gap_state(p: BearingParams) -> tuple[np.ndarray, np.ndarray]:
    """Ring and cage centred, each roller midway between the raceways at its pocket centre
    (12.5 um from either raceway, 150 um from every pocket wall), nothing moving."""
    geo = _geometry(p)
    rho = 0.5 * (geo["R_in"] + geo["R_out"])
    q0 = np.zeros(3 * (Z + 2))
    for j in range(Z):
        psi = 2.0 * math.pi * j / Z
        q0[3 * (j + 1)] = rho * math.cos(psi)
        q0[3 * (j + 1) + 1] = rho * math.sin(psi)
    return q0, np.zeros_like(q0)


# ------------------------------------------------------------------ 1. free fall
@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("load", [0.0, 100.0])
def test_open_contacts_every_body_falls_at_g(engine, load):
    """The falling rollers meet the mist's drag (1.4e-9 N at 2 mm/s, 3e-8 of the weight): it is
    switched off (C_D = 0).  Under a load the ring falls faster than the cage and squeezes the
    land's film; that film (a force, not a contact) is switched off there (1e-12 Pa s)."""
    p = BearingParams().replace(geometry__n_rollers=Z, operating__radial_load=load,
                                operating__inner_speed_rpm=0.0, lubricant__drag_coefficient=0.0)
    if load:
        p = p.replace(lubricant__viscosity=1e-12)
    q0, v0 = _mid_gap_state(p)
    t_end = 2e-4  # the ring falls 8 um under 100 N: the inner gap is 12.5 um
    m, arr = _run(engine, p, q0, v0, t_end, 2e-5)
    g = p.operating.gravity
    geo = _geometry(p)
    t = arr["t"]
    assert t[-1] == pytest.approx(t_end, rel=1e-12)
    n = len(t)
    q = arr["q"].reshape(n, Z + 2, 3)
    v = arr["qd"].reshape(n, Z + 2, 3)
    a = np.full(Z + 2, g)
    a[0] = g + load / geo["m_i"]  # W on the inner ring, mass by hand
    # no contact force anywhere: the raceway records are exactly zero; the pocket films see
    # only the round-off of the common motion (1e-13 N against the 0.04 N weight)
    assert np.all(arr["rec"][:, :, [bf.R_FN_IN, bf.R_FN_OUT, bf.R_FT_IN, bf.R_FT_OUT]] == 0.0)
    assert np.max(np.abs(arr["rec"][:, :, bf.R_FN_WALL:bf.R_FN_WALL + 8])) < 1e-9
    assert np.max(np.abs(arr["acc"][:, 1:6])) < 1e-12  # J: nothing dissipates (the land film of 1e-12 Pa s: 3e-16 J)
    # RK4 integrates a constant acceleration exactly: only round-off remains (and, under the
    # load, the 1e-12 Pa s land film's 7e-12 of the cage's weight)
    np.testing.assert_allclose(v[:, :, 1], -a[None, :] * t[:, None], rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(q[:, :, 1] - q[0, :, 1], -0.5 * a[None, :] * t[:, None] ** 2, rtol=1e-10,
                               atol=1e-14)  # 200 additions to coordinates of 0.06 m: 200 x 0.06 m x 1.1e-16
    assert np.max(np.abs(v[:, :, 0])) < 1e-15 and np.max(np.abs(v[:, :, 2])) < 1e-12
    assert np.max(np.abs(q[:, :, 0] - q[0, :, 0])) < 1e-18 and np.max(np.abs(q[:, :, 2])) < 1e-15


@pytest.mark.parametrize("engine", ENGINES)
def test_open_contacts_kernel_force_is_the_weight(engine):
    """The generalised force on each body at the mid-gap state is its weight, from the
    public evaluation call (the masses here are formed from the geometry)."""
    p = BearingParams().replace(geometry__n_rollers=Z, operating__radial_load=0.0, operating__inner_speed_rpm=0.0)
    q0, v0 = _mid_gap_state(p)
    geo = _geometry(p)
    g = p.operating.gravity
    weights = np.array([geo["m_i"]] + [geo["m_r"]] * Z + [geo["m_c"]]) * g
    inertia = np.array([geo["I_i"]] + [geo["I_r"]] * Z + [geo["I_c"]])
    masses = weights / g
    if engine == "exudyn":
        m = ExudynBearing(p, step=STEP, q0=q0, v0=v0, sensors=False)
        F, _, _ = m.evaluate(np.concatenate([q0, np.zeros(bf.N_ACC)]), np.concatenate([v0, np.zeros(bf.N_ACC)]))
        G = F[:3 * (Z + 2)].reshape(Z + 2, 3)
        acc_y = G[:, 1] / masses
        np.testing.assert_allclose(G[:, 1], -weights, rtol=1e-14)
        assert np.all(G[:, 0] == 0.0) and np.all(G[:, 2] == 0.0)
        # Exudyn's own mass: the bodies' mass matrix entries equal the hand masses
        mbs = m.mbs
        for k in range(Z + 2):
            assert mbs.GetObjectParameter(k, "mass") == pytest.approx(masses[k], rel=1e-12)
            assert mbs.GetObjectParameter(k, "inertia") == pytest.approx(inertia[k], rel=1e-12)
    else:
        m = OdeBearing(p, step=STEP, q0=q0, v0=v0)
        dy, _, _ = m.evaluate(np.concatenate([q0, v0, np.zeros(10)]))
        nq = 3 * (Z + 2)
        acc = dy[nq:2 * nq].reshape(Z + 2, 3)
        acc_y = acc[:, 1]
        assert np.all(acc[:, 0] == 0.0) and np.all(acc[:, 2] == 0.0)
    np.testing.assert_allclose(acc_y, -g, rtol=1e-14)


# ------------------------------------------------------------------ 2. outer force at low speed
def _orbiting_state(p: BearingParams) -> tuple[np.ndarray, np.ndarray, float]:
    """Rollers rolling on the outer raceway at the epicyclic cage speed omega (pure rolling,
    spin -omega rho / r), seated near their equilibrium including the weight; the cage
    turning with them, the ring centred (inner contacts open by about 25 um)."""
    geo = _geometry(p)
    g = p.operating.gravity
    omega = 0.5 * p.operating.inner_speed_rpm * math.pi / 30.0 * (1.0 - p.geometry.roller_diameter / (2 * geo["rm"]))
    k = derive(p).stiffness_raceway_N_m10_9
    q0 = np.zeros(3 * (Z + 2))
    v0 = np.zeros_like(q0)
    for j in range(Z):
        psi = 2.0 * math.pi * j / Z
        rho = geo["R_out"] - geo["r"]
        for _ in range(50):  # K d^(10/9) = m (omega^2 rho - g sin psi): only a near-equilibrium start
            f = geo["m_r"] * (omega**2 * rho - g * math.sin(psi))
            rho = geo["R_out"] - geo["r"] + (f / k) ** 0.9
        q0[3 * (j + 1):3 * (j + 1) + 2] = rho * math.cos(psi), rho * math.sin(psi)
        spin = -omega * rho / geo["r"]  # rolling on the fixed outer raceway
        v0[3 * (j + 1):3 * (j + 1) + 3] = -omega * rho * math.sin(psi), omega * rho * math.cos(psi), spin
    v0[2] = p.operating.inner_speed_rpm * math.pi / 30.0
    v0[-1] = omega
    return q0, v0, omega


@pytest.mark.parametrize("engine", ENGINES)
def test_outer_force_on_an_unloaded_roller_is_centrifugal_less_weight(engine):
    p = BearingParams().replace(geometry__n_rollers=Z, operating__radial_load=0.0,
                                operating__inner_speed_rpm=1000.0, lubricant__viscosity=1e-12,
                                lubricant__drag_coefficient=0.0)
    q0, v0, omega = _orbiting_state(p)
    t_end = 1.5e-3  # the free ring falls 11 um of the 25 um inner gap
    m, arr = _run(engine, p, q0, v0, t_end, STEP)
    geo = _geometry(p)
    g = p.operating.gravity
    t = arr["t"]
    n = len(t)
    rec = arr["rec"].astype(float)
    assert np.all(rec[:, :, bf.R_FN_IN] == 0.0)  # every roller unloaded at the inner raceway
    assert np.max(np.abs(rec[:, :, bf.R_FN_WALL:bf.R_FN_WALL + 4])) < 1e-9  # no pocket force
    q = arr["q"].reshape(n, Z + 2, 3)[:, 1:Z + 1]
    v = arr["qd"].reshape(n, Z + 2, 3)[:, 1:Z + 1]
    x, y, vx, vy = q[..., 0], q[..., 1], v[..., 0], v[..., 1]
    rho = np.hypot(x, y)
    psi = np.arctan2(y, x)
    w_orb = (x * vy - y * vx) / rho**2
    rho_dot = (x * vx + y * vy) / rho
    assert np.allclose(w_orb, omega, rtol=0.01)
    span = t[-1] - t[0]
    f_out = np.trapezoid(rec[:, :, bf.R_FN_OUT], t, axis=0) / span
    expected = (np.trapezoid(geo["m_r"] * (w_orb**2 * rho - g * np.sin(psi)), t, axis=0)
                - geo["m_r"] * (rho_dot[-1] - rho_dot[0])) / span
    weight = geo["m_r"] * g
    assert geo["m_r"] * omega**2 * geo["rm"] > 10 * weight  # centrifugal 14 weights at 1000 r/min
    # 1 % of the roller's weight (0.4 mN): the weight, dropped or reversed, moves it by 70-200 %
    np.testing.assert_allclose(f_out, expected, rtol=0, atol=0.01 * weight)
    # the weight's share itself, seen in the recorded forces: top roller lighter than bottom one
    top, bottom = 2, 6  # psi = 90 and 270 degrees
    assert f_out[bottom] - f_out[top] == pytest.approx(2 * weight, rel=0.02)


# ------------------------------------------------------------------ 3. energy audit with a moving centre of mass
def _audit_by_hand(p: BearingParams, arr: dict[str, np.ndarray], i0: int, i1: int) -> dict[str, float]:
    geo = _geometry(p)
    n = len(arr["t"])
    q = arr["q"].reshape(n, Z + 2, 3)
    v = arr["qd"].reshape(n, Z + 2, 3)
    m = np.array([geo["m_i"]] + [geo["m_r"]] * Z + [geo["m_c"]])
    inertia = np.array([geo["I_i"]] + [geo["I_r"]] * Z + [geo["I_c"]])
    ke = 0.5 * np.sum(m * (v[..., 0] ** 2 + v[..., 1] ** 2) + inertia * v[..., 2] ** 2, axis=1)
    v_grav = p.operating.gravity * np.sum(m * q[..., 1], axis=1)
    v_load = p.operating.radial_load * q[:, 0, 1]
    acc = arr["acc"]
    drive = acc[i1, bf.ACC_DRIVE] - acc[i0, bf.ACC_DRIVE]
    diss = np.sum(acc[i1, 1:6] - acc[i0, 1:6])
    d_el = arr["grec"][i1, bf.G_ELASTIC] - arr["grec"][i0, bf.G_ELASTIC]
    d_pot = (v_grav[i1] - v_grav[i0]) + (v_load[i1] - v_load[i0])
    residual = drive - diss - (ke[i1] - ke[i0]) - d_el - d_pot
    return {"residual": residual, "potential": d_pot, "gravity_rollers": float(
        p.operating.gravity * geo["m_r"] * np.sum(q[i1, 1:Z + 1, 1] - q[i0, 1:Z + 1, 1])),
        "drive": drive, "diss": diss}


@pytest.mark.parametrize("engine", ENGINES)
def test_audit_of_a_dropping_bearing_books_gravity(engine):
    """Nothing turns; ring, rollers and cage start mid-gap and fall, the ring under 200 N:
    it lands on the lower rollers and drives them into the outer raceway, which rebounds.
    No drive work: the potential energy released equals dissipation + kinetic + elastic."""
    p = BearingParams().replace(geometry__n_rollers=Z, operating__radial_load=200.0, operating__inner_speed_rpm=0.0)
    q0, v0 = _mid_gap_state(p)
    m, arr = _run(engine, p, q0, v0, 5e-4, 1e-5, step=1.25e-7)
    n = len(arr["t"]) - 1
    rec = arr["rec"]
    assert np.max(rec[:, :, bf.R_FN_IN]) > 50.0 and np.max(rec[:, :, bf.R_FN_OUT]) > 50.0
    a = _audit_by_hand(p, arr, 0, n)
    assert a["drive"] == 0.0
    assert a["potential"] < -2e-3  # J: the load and the weights have done work
    # the rollers' weights did 1.1e-6 J of it (4e-4); the residual (integration error at the
    # impacts, 4e-9 J measured at this step, 3e-8 J with twice the damping) resolves that to 10 %
    assert abs(a["gravity_rollers"]) > 4e-4 * abs(a["potential"])
    assert abs(a["residual"]) < 0.1 * abs(a["gravity_rollers"]), a
    for i0, i1 in ((0, n), (n // 3, n)):
        # the project's audit agrees with the one formed here
        a = _audit_by_hand(p, arr, i0, i1)
        b = energy_audit(arr, p, m.derived, i0, i1)
        assert b["residual_J"] == pytest.approx(a["residual"], abs=1e-9 * abs(a["potential"]))


@pytest.mark.parametrize("engine", ENGINES)
def test_audit_of_a_turning_ring_dropping_under_load(engine):
    """1000 r/min, 900 N: the ring starts 20 um above its quasi-static position (inner contacts
    open) and drops into the load zone while it turns; the load's work is the dominant term."""
    p = BearingParams().replace(geometry__n_rollers=Z, operating__radial_load=900.0,
                                operating__inner_speed_rpm=1000.0)
    q0, v0, _ = quasi_static_state(p, derive(p), 1.0)
    q0 = q0.copy()
    q0[1] += 20e-6
    m, arr = _run(engine, p, q0, v0, 5e-4, 1e-5, step=2.5e-7)
    n = len(arr["t"]) - 1
    a = _audit_by_hand(p, arr, 0, n)
    assert arr["q"][-1, 1] < q0[1] - 20e-6  # the ring came down into the load zone
    assert abs(a["potential"]) > 900.0 * 20e-6
    # integration error at the impact: 4e-8 J measured at this step (2e-5 J at 1 us; 2.5e-7 J
    # with twice the damping)
    assert abs(a["residual"]) < 3e-5 * abs(a["potential"]), a
