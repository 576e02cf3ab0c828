"""The paper's power formulas, eqs. (14)-(18), against values computed here by hand.

A real loaded state: 8 rollers, 900 N, rollers and cage started at 0.9 of the epicyclic
speeds (so that rollers strike the pocket walls), 1 ms at 2 us, recorded at every step, in
both engines.  At every recorded sample the test takes the recorded contact forces and the
node velocities and evaluates (docs/model.md §7, §8):

* eq. (14): sum over rollers and walls of 1/2 D_r |omega_m| |T_n|, omega_m the roller's spin;
* eq. (15): sum over rollers of |T_N V_N| at each raceway, the sliding speed V_N recomputed
  here from the node velocities and the raceway geometry (roller surface point at -r n on
  the inner raceway, +r n on the outer one, the ring's surface point at R_in n);
* eq. (16), restored: sum over rollers of 1/2 rho_e C_D D l |v|^3, v the roller centre's
  absolute velocity, rho_e = phi rho_oil + (1 - phi) rho_air;
* eq. (17): 1/2 D_b |F_friction| |omega_b - omega_land|, D_b the land diameter (cage bore
  less twice the guide clearance), the land on the inner ring;
* eq. (18): their sum.

Each is compared with the power the kernel returns for that state through the public
evaluation call (the rate of the accumulator integrating it), with the per-sample series of
``models.analysis.results.paper_power_series``, and - integrated over the run by the trapezoidal rule -
with the accumulated energy.  Geometry, densities and speeds are formed here from the
parameter set, not from the model's derived quantities.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.analysis.results import paper_power_series
from vpocket_crb.models.engines import ode_model
from vpocket_crb.models.engines.exudyn_model import ExudynBearing
from vpocket_crb.models.engines.ode_model import OdeBearing
from vpocket_crb.models.params.parameters import BearingParams

Z = 8
STEP = 2e-6
HORIZON = 1e-3
FRACTION = 0.9
# the records are stored as float32 (relative resolution 6e-8); the kernel evaluates in float64
REL = 2e-6


def _params() -> BearingParams:
    return BearingParams().replace(geometry__n_rollers=Z, operating__radial_load=900.0)


@pytest.fixture(scope="module", params=["exudyn", "ode"])
def run(request):
    p = _params()
    ode = OdeBearing(p, step=STEP, record_period=STEP, speed_fraction=FRACTION)
    if request.param == "ode":
        ode.run(HORIZON)
        model = ode
    else:
        model = ExudynBearing(p, step=STEP, record_period=STEP, q0=ode.q0, v0=ode.v0, sensors=False)
        model.run(HORIZON)
    return request.param, p, model, model.recording.arrays()


def _hand(p: BearingParams, arr: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Eqs. 14-18 per sample from recorded forces and node velocities (all by hand)."""
    g = p.geometry
    n = len(arr["t"])
    q = arr["q"].reshape(n, Z + 2, 3)
    v = arr["qd"].reshape(n, Z + 2, 3)
    rec = arr["rec"].astype(float)
    grec = arr["grec"]
    r = 0.5 * g.roller_diameter
    dm = 0.5 * (g.bore_diameter + g.outside_diameter)
    r_in = 0.5 * (dm - g.roller_diameter - 0.5 * p.raceway.radial_clearance)
    x_r, v_r, w_r = q[:, 1:Z + 1, :2], v[:, 1:Z + 1, :2], v[:, 1:Z + 1, 2]
    x_i, v_i, w_i = q[:, :1, :2], v[:, :1, :2], v[:, :1, 2]
    # eq. 14
    t_walls = np.abs(rec[:, :, bf.R_FT_WALL:bf.R_FT_WALL + 4]).sum(axis=2)
    eq14 = np.sum(0.5 * g.roller_diameter * np.abs(w_r) * t_walls, axis=1)
    # eq. 15, inner: n from the ring centre to the roller centre, tangent t = e_z x n
    d = x_r - x_i
    n_in = d / np.linalg.norm(d, axis=2, keepdims=True)
    t_in = np.stack([-n_in[..., 1], n_in[..., 0]], axis=2)
    # roller point -r n moves at v_r + w_r e_z x (-r n) = v_r - w_r r t; ring point R_in n at v_i + w_i R_in t
    u_in = np.sum((v_r - v_i) * t_in, axis=2) - w_r * r - w_i * r_in
    # outer: n = x_r / |x_r| (the fixed ring's centre is the origin); roller point +r n
    n_out = x_r / np.linalg.norm(x_r, axis=2, keepdims=True)
    t_out = np.stack([-n_out[..., 1], n_out[..., 0]], axis=2)
    u_out = np.sum(v_r * t_out, axis=2) + w_r * r
    eq15_in = np.sum(np.abs(rec[:, :, bf.R_FT_IN] * u_in), axis=1)
    eq15_out = np.sum(np.abs(rec[:, :, bf.R_FT_OUT] * u_out), axis=1)
    # eq. 16 restored
    lub = p.lubricant
    rho_e = lub.oil_volume_fraction * lub.density + (1.0 - lub.oil_volume_fraction) * lub.air_density
    speed = np.linalg.norm(v_r, axis=2)
    eq16 = np.sum(0.5 * rho_e * lub.drag_coefficient * g.roller_diameter * g.roller_length * speed**3, axis=1)
    # eq. 17, inner-ring guided: the land turns with the inner ring
    d_b = g.cage_inner_diameter - 2.0 * p.guide.clearance
    eq17 = 0.5 * d_b * np.abs(grec[:, bf.G_GUIDE_FRICTION]) * np.abs(v[:, -1, 2] - v[:, 0, 2])
    return {"pocket": eq14, "raceway_inner": eq15_in, "raceway_outer": eq15_out, "churning": eq16,
            "cage_guide": eq17, "total": eq14 + eq15_in + eq15_out + eq16 + eq17,
            "u_in": u_in, "u_out": u_out, "speed": speed}


def _kernel_rates(kind: str, model, arr: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The kernel's power entries for eqs. 14-17 and the churning dissipation, per sample,
    from the public evaluation call of each engine at the recorded state."""
    n = len(arr["t"])
    nb = 3 * (Z + 2)
    out = np.zeros((n, 5))
    for k in range(n):
        if kind == "exudyn":
            qf = np.concatenate([arr["q"][k], np.zeros(bf.N_ACC)])
            vf = np.concatenate([arr["qd"][k], arr["acc"][k]])
            F, _, _ = model.evaluate(qf, vf, arr["t"][k])
            cols = (bf.ACC_EQ14, bf.ACC_EQ15_IN, bf.ACC_EQ15_OUT, bf.ACC_CHURN, bf.ACC_EQ17)
            out[k] = [F[nb + c] for c in cols]
        else:
            y = np.concatenate([arr["q"][k], arr["qd"][k], arr["acc"][k]])
            dy, _, _ = model.evaluate(y, arr["t"][k])
            cols = (ode_model.ACC_EQ14, ode_model.ACC_EQ15_IN, ode_model.ACC_EQ15_OUT, ode_model.ACC_CHURN,
                    ode_model.ACC_EQ17)
            out[k] = [dy[2 * nb + c] for c in cols]
    names = ("pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide")
    rates = {name: out[:, i] for i, name in enumerate(names)}
    rates["total"] = out.sum(axis=1)
    return rates


def test_the_state_is_loaded_and_the_terms_are_large(run):
    kind, p, model, arr = run
    h = _hand(p, arr)
    rec = arr["rec"].astype(float)
    assert rec[:, :, bf.R_FN_IN].max() > 300.0  # the 900 N load zone
    assert np.max(rec[:, :, bf.R_FN_WALL:bf.R_FN_WALL + 4]) > 10.0  # pocket impacts
    assert np.max(np.abs(arr["grec"][:, bf.G_GUIDE_FRICTION])) > 0.1
    for name in ("pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide"):
        assert np.max(h[name]) > 1.0, (name, np.max(h[name]))  # every term is watts, not round-off


def test_sliding_speeds_recomputed_from_the_nodes(run):
    """The kinematic slips the kernel records equal those formed here from the node velocities."""
    kind, p, model, arr = run
    h = _hand(p, arr)
    rec = arr["rec"].astype(float)
    scale = np.max(np.abs(h["u_in"]))
    assert scale > 1.0
    np.testing.assert_allclose(rec[:, :, bf.R_U_IN], h["u_in"], rtol=1e-6, atol=1e-6 * scale)
    np.testing.assert_allclose(rec[:, :, bf.R_U_OUT], h["u_out"], rtol=1e-6, atol=1e-6 * scale)


def test_raceway_traction_is_the_law_times_the_normal_force(run):
    """T_N = mu(u) F_N with mu = [(A + B|u|) e^(-C|u|) + D] u / sqrt(u^2 + v_reg^2) written here."""
    kind, p, model, arr = run
    h = _hand(p, arr)
    rec = arr["rec"].astype(float)
    rw, v_reg = p.raceway, p.damping.friction_regularisation_speed
    for u, fn, ft in ((h["u_in"], bf.R_FN_IN, bf.R_FT_IN), (h["u_out"], bf.R_FN_OUT, bf.R_FT_OUT)):
        au = np.abs(u)
        mu = ((rw.traction_A + rw.traction_B * au) * np.exp(-rw.traction_C * au) + rw.traction_D) * u / np.sqrt(
            u * u + v_reg * v_reg)
        expected = mu * rec[:, :, fn]
        np.testing.assert_allclose(rec[:, :, ft], expected, rtol=1e-5, atol=1e-6 * np.max(np.abs(expected)))


@pytest.mark.parametrize("name", ["pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide", "total"])
def test_kernel_power_entries_equal_the_hand_values(run, name):
    kind, p, model, arr = run
    h = _hand(p, arr)
    k = _kernel_rates(kind, model, arr)
    assert np.max(h[name]) > 1.0
    np.testing.assert_allclose(k[name], h[name], rtol=REL, atol=REL * np.max(h[name]))


@pytest.mark.parametrize("name", ["pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide", "total"])
def test_sampled_series_of_results_equal_the_hand_values(run, name):
    kind, p, model, arr = run
    h = _hand(p, arr)
    s = paper_power_series(arr, p, model.derived)
    np.testing.assert_allclose(s[name], h[name], rtol=REL, atol=REL * np.max(h[name]))


def test_accumulated_integrals_equal_the_hand_integrals(run):
    """The accumulators (integrated with the RK4 stages) against the trapezoidal integral of the
    hand values sampled at every step: equal to the quadrature error of the trapezoid (the
    impacts are resolved by 10-20 steps)."""
    kind, p, model, arr = run
    h = _hand(p, arr)
    t = arr["t"]
    acc = arr["acc"]
    cols = {"pocket": bf.ACC_EQ14, "raceway_inner": bf.ACC_EQ15_IN, "raceway_outer": bf.ACC_EQ15_OUT,
            "churning": bf.ACC_CHURN, "cage_guide": bf.ACC_EQ17}
    total_acc = 0.0
    for name, col in cols.items():
        e_acc = acc[-1, col] - acc[0, col]
        total_acc += e_acc
        assert e_acc == pytest.approx(np.trapezoid(h[name], t), rel=2e-3), name
    assert total_acc == pytest.approx(np.trapezoid(h["total"], t), rel=1e-3)
    # window mean of eq. 18 as reported (accumulated) against the hand mean
    assert total_acc / (t[-1] - t[0]) == pytest.approx(np.trapezoid(h["total"], t) / (t[-1] - t[0]), rel=1e-3)


def test_the_hand_churning_is_the_drag_law_per_roller(run):
    """The recorded drag force is 1/2 rho_e C_D D l v^2 and its power the same times |v|,
    per roller and at every sample (a drag acting along v instead of against it would
    keep |F| but reverse the power's sign)."""
    kind, p, model, arr = run
    h = _hand(p, arr)
    rec = arr["rec"].astype(float)
    g, lub = p.geometry, p.lubricant
    rho_e = lub.oil_volume_fraction * lub.density + (1.0 - lub.oil_volume_fraction) * lub.air_density
    assert rho_e == pytest.approx(0.01 * 860.0 + 0.99 * 1.2, rel=1e-12)  # 9.788 kg/m^3, docs/model.md §7
    k = 0.5 * rho_e * lub.drag_coefficient * g.roller_diameter * g.roller_length
    np.testing.assert_allclose(rec[:, :, bf.R_F_DRAG], k * h["speed"] ** 2, rtol=1e-6)
    np.testing.assert_allclose(rec[:, :, bf.R_P_DRAG], k * h["speed"] ** 3, rtol=1e-6)
    assert math.isclose(np.min(h["speed"]), np.max(h["speed"]), rel_tol=0.2)  # all orbiting at ~0.9 epicyclic


def test_guide_land_film_from_the_node_kinematics(run):
    """The land film's forces (eq. 8 corrected, docs/model.md §5) at every sample with their inputs
    formed here from the nodes of inner ring (journal, the land) and cage (bush): eccentricity
    e = x_ring - x_cage, eps = |e| / c (capped where the asperity threshold begins, 1 - delta_cg / c),
    eps' = e . e' / (|e| c), the whirl rate of the line of centres (e x e') / |e|^2 and the film's
    speed W = (omega_ring + omega_cage) / 2 - whirl; c the guide clearance, R = D_b / 2 the land
    radius (cage bore less twice the clearance), L the land width, two lands; Ocvirk's closed form
    k [2 eps^2 |W| / (1 - eps^2)^2 + pi (1 + 2 eps^2) eps' / (2 (1 - eps^2)^(5/2))] and
    k [pi eps W / (2 (1 - eps^2)^(3/2)) + 2 eps eps' sgn(W) / (1 - eps^2)^2], k = eta R L^3 / c^2."""
    kind, p, model, arr = run
    g, gd, lub = p.geometry, p.guide, p.lubricant
    assert gd.guidance == "inner"
    n = len(arr["t"])
    q = arr["q"].reshape(n, Z + 2, 3).astype(float)
    v = arr["qd"].reshape(n, Z + 2, 3).astype(float)
    e = q[:, 0, :2] - q[:, Z + 1, :2]
    de = v[:, 0, :2] - v[:, Z + 1, :2]
    en = np.hypot(e[:, 0], e[:, 1])
    c = gd.clearance
    eps = np.minimum(en / c, 1.0 - gd.film_threshold / c)
    eps_dot = np.sum(e * de, axis=1) / (en * c)
    whirl = (e[:, 0] * de[:, 1] - e[:, 1] * de[:, 0]) / en**2
    w = 0.5 * (v[:, 0, 2] + v[:, Z + 1, 2]) - whirl
    eta = lub.viscosity * math.exp(-lub.temperature_viscosity * (lub.temperature_C - lub.reference_temperature_C))
    k = eta * 0.5 * (g.cage_inner_diameter - 2.0 * c) * gd.land_width**3 / c**2 * gd.n_lands
    one = 1.0 - eps * eps
    f_r = k * (2 * eps**2 * np.abs(w) / one**2 + math.pi * (1 + 2 * eps**2) * eps_dot / (2 * one**2.5))
    f_t = k * (math.pi * eps * w / (2 * one**1.5) + 2 * eps * eps_dot * np.sign(w) / one**2)
    assert np.max(np.abs(whirl)) > 0.1 * np.max(np.abs(0.5 * (v[:, 0, 2] + v[:, Z + 1, 2])))  # the whirl counts
    assert np.max(f_r) > 1.0
    for col, hand in ((bf.G_GUIDE_FR, f_r), (bf.G_GUIDE_FT, f_t)):
        np.testing.assert_allclose(arr["grec"][:, col], hand, rtol=1e-5, atol=1e-6 * np.max(np.abs(hand)))


def _pocket_films(p: BearingParams, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gap, sliding speed and Martin's film load of every V-pocket wall (samples, rollers, walls a-d)
    formed from the node positions q and velocities v (samples, nodes, 3), docs/model.md §3-§4:
    pocket j's frame e_r = (cos, sin)(theta_c + 2 pi j / Z), e_t = e_z x e_r, its centre on the pitch
    circle, the roller offset s, the wall normal n = n_t e_t + n_r e_r (walls inclined at alpha and
    beta), gap sigma - s . n, tangent t = e_z x n, the contact point x + r n moving with the roller
    centre and turning with the cage; the surfaces' speeds relative to it u_1 = (omega - omega_c) r
    (roller) and u_2 (the cage's material point); sliding u_1 - u_2, load
    W = 4.9 eta U r l / h with U = (u_1 + u_2) / 2 (Martin), h the gap."""
    g, pk, lub = p.geometry, p.pocket, p.lubricant
    r, rm, sigma = 0.5 * g.roller_diameter, 0.25 * (g.bore_diameter + g.outside_diameter), pk.clearance
    eta = lub.viscosity * math.exp(-lub.temperature_viscosity * (lub.temperature_C - lub.reference_temperature_C))
    a, b = math.radians(pk.alpha_deg), math.radians(pk.beta_deg)
    normals = ((math.sin(a), math.cos(a)), (math.sin(b), -math.cos(b)), (-math.sin(a), math.cos(a)),
               (-math.sin(b), -math.cos(b)))
    n = q.shape[0]
    gaps, slide, load = (np.empty((n, Z, 4)) for _ in range(3))
    xc, vc, wc = q[:, Z + 1, :2], v[:, Z + 1, :2], v[:, Z + 1, 2]
    for j in range(Z):
        ang = q[:, Z + 1, 2] + 2.0 * math.pi * j / Z
        er = np.stack([np.cos(ang), np.sin(ang)], axis=1)
        et = np.stack([-er[:, 1], er[:, 0]], axis=1)
        x, vr, w = q[:, j + 1, :2], v[:, j + 1, :2], v[:, j + 1, 2]
        s = x - (xc + rm * er)
        s_t, s_r = np.sum(s * et, axis=1), np.sum(s * er, axis=1)
        for iw, (n_t, n_r) in enumerate(normals):
            nv = n_t * et + n_r * er
            t = np.stack([-nv[:, 1], nv[:, 0]], axis=1)
            arm = x + r * nv - xc
            v_cage = vc + wc[:, None] * np.stack([-arm[:, 1], arm[:, 0]], axis=1)
            u1 = (w - wc) * r
            u2 = np.sum((v_cage - (vr + wc[:, None] * r * t)) * t, axis=1)
            gaps[:, j, iw] = sigma - (s_t * n_t + s_r * n_r)
            slide[:, j, iw] = u1 - u2
            load[:, j, iw] = 4.9 * eta * 0.5 * np.abs(u1 + u2) * r * g.roller_length / gaps[:, j, iw]
    return gaps, slide, load


def test_pocket_film_load_from_the_node_kinematics(run):
    """Every open V-pocket wall (gap above the film threshold, no asperity load) at every recorded
    sample carries the load and the sliding speed of ``_pocket_films``."""
    kind, p, model, arr = run
    assert p.pocket.shape == "v"
    n = len(arr["t"])
    gaps, slide, load = _pocket_films(p, arr["q"].reshape(n, Z + 2, 3).astype(float),
                                      arr["qd"].reshape(n, Z + 2, 3).astype(float))
    rec = arr["rec"].astype(float)
    film = gaps > p.pocket.film_threshold
    u = rec[:, :, bf.R_U_WALL:bf.R_U_WALL + 4]
    np.testing.assert_allclose(u, slide, rtol=1e-5, atol=1e-6 * np.max(np.abs(slide)))
    np.testing.assert_allclose(rec[:, :, bf.R_FN_WALL:bf.R_FN_WALL + 4][film], load[film], rtol=1e-5)
    assert np.sum(film) > 0.5 * film.size  # most walls are open


def test_pocket_film_load_when_the_rollers_slide_along_the_walls(run):
    """The same at states where each roller also moves along its pocket, +-0.5 m/s relative to the
    cage (every 25th recorded sample, evaluated by each engine's public call in double precision):
    the wall's surface then entrains the film as much as the roller's, and the load tells their sum
    from their difference."""
    kind, p, model, arr = run
    n = len(arr["t"])
    idx = np.arange(0, n, 25)
    q = arr["q"].reshape(n, Z + 2, 3)[idx].astype(float)
    v = arr["qd"].reshape(n, Z + 2, 3)[idx].astype(float).copy()
    ang = q[:, Z + 1, 2][:, None] + 2.0 * math.pi * np.arange(Z)[None, :] / Z
    push = 0.5 * np.where(np.arange(Z) % 2 == 0, 1.0, -1.0)[None, :]
    v[:, 1:Z + 1, 0] += -np.sin(ang) * push
    v[:, 1:Z + 1, 1] += np.cos(ang) * push
    gaps, slide, load = _pocket_films(p, q, v)
    nb = 3 * (Z + 2)
    rec = np.empty((len(idx), Z, bf.N_REC))
    for k, i in enumerate(idx):
        qk, vk = q[k].ravel(), v[k].ravel()
        if kind == "exudyn":
            _, rec[k], _ = model.evaluate(np.concatenate([qk, np.zeros(bf.N_ACC)]),
                                          np.concatenate([vk, arr["acc"][i]]), arr["t"][i])
        else:
            _, rec[k], _ = model.evaluate(np.concatenate([qk, vk, arr["acc"][i]]), arr["t"][i])
    assert vk.size == nb
    film = gaps > p.pocket.film_threshold
    np.testing.assert_allclose(rec[:, :, bf.R_U_WALL:bf.R_U_WALL + 4], slide, rtol=1e-9,
                               atol=1e-12 * np.max(np.abs(slide)))
    np.testing.assert_allclose(rec[:, :, bf.R_FN_WALL:bf.R_FN_WALL + 4][film], load[film], rtol=1e-9)
    assert np.sum(film) > 0.5 * film.size
