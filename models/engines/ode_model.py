"""Independent hand-written ODE of the bearing (cross-check of :mod:`models.engines.exudyn_model`).

Nothing here imports Exudyn or :mod:`contact_callbacks.bearing_forces`.  Only the contact
*laws* are shared (:mod:`contact_callbacks.laws`, :mod:`contact_callbacks.pocket_geometry`,
numba ``register_jitable`` functions); the kinematics, frames, assembly and integration are
written again, in a different form:

* every interaction is a pair of material points on two bodies; a force ``F`` applied at a
  lever ``l`` from a body's centre adds ``F`` and ``l x F`` to that body
  (:func:`_apply`), and the power of an interaction is computed from the forces and the
  velocities of the material points it acts on (``F . (v_A - v_B)``), not from slip
  formulas;
* the pocket is handled in the cage's body frame: a rotation matrix ``R(theta_j)`` takes the
  roller offset and the relative velocity (in the rotating frame) into pocket coordinates
  ``(t, r)``; wall gaps, normals, sliding and entrainment speeds are formed there and the
  forces rotated back;
* the state is first order, ``y = [q, v, E]``, integrated with a classical fixed-step RK4
  compiled with numba.

Newton-Euler equations (the paper's eqs. 10-13 corrected).  With ``F_k``, ``M_k`` the sums of
all forces and moments (about the body's centre of mass) acting on body ``k``:

* roller i:  ``m_r r_i'' = F_i``,  ``I_r phi_i'' = M_i`` -- eq. (11) writes ``phi'`` for the
  angular acceleration, eq. (10) multiplies wall d's normal by ``F_cri`` instead of
  ``F_dri`` and mixes the signs of the traction terms; here every force carries its own
  direction from the contact geometry, and the moment of a force at the roller surface is
  ``(r n) x F``;
* cage:  ``m_c r_c'' = F_guide + sum_i(-F_pocket,i) - m_c g e_y``,
  ``I_c psi'' = sum_i (p_i - r_c) x (-F_pocket,i) + M_guide`` -- eq. (13) subtracts ``m_b g``
  from a moment (gravity has no moment about the centre of mass) and uses approximate lever
  arms; here the lever is the exact contact point;
* inner ring: ``m_i r_ir'' = F_ring - (W + m_i g) e_y`` with the rotation prescribed at
  constant speed: ``phi_ir'' = 0`` and the drive torque is the reaction
  ``T_drive = -M_ring`` (its power ``T_drive w_i`` is the drive work rate).

Dissipation of an interaction = -(power of its forces on all bodies) - (rate of its elastic
energy); the six rates are integrated as extra states with the same RK4 stages.

Why fixed-step RK4: the Hertz contacts (K ~ 1e9 N/m^(10/9)) and the pocket films make the
system stiff with frequent impacts; an adaptive explicit scheme spends its effort in step
rejections around each impact and an implicit one needs a Jacobian of non-smooth laws.  A
fixed step of a few us (``models.params.defaults.STEP``) is well inside RK4's stability limit for these
contacts, costs a known
number of force evaluations, and is exactly the scheme of the Exudyn model (RK44 at the
same step), so the two trajectories can be compared step for step.  ``integrator='LSODA'``
or ``'RK45'`` (scipy ``solve_ivp``) is offered for short horizons.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numba
import numpy as np
from numba.extending import register_jitable
from vpocket_crb.contact_callbacks import kernel_layout, laws, pocket_geometry
from vpocket_crb.contact_callbacks.jit_cache import invalidate_stale_cache
from vpocket_crb.contact_callbacks.kernel_layout import (  # noqa: F401 - read through this module too
    ACC_CHURN,
    ACC_DRIVE,
    ACC_EQ14,
    ACC_EQ15_IN,
    ACC_EQ15_OUT,
    ACC_EQ17,
    ACC_GUIDE,
    ACC_POCKET,
    ACC_RACE_IN,
    ACC_RACE_OUT,
    CONTACT_NAMES,
    FLAG_BODY,
    FLAG_CODE,
    FLAG_CONTACT,
    FLAG_GUIDE_LAND,
    FLAG_INNER_RACEWAY,
    FLAG_NOT_FINITE,
    FLAG_OUTER_RACEWAY,
    FLAG_OVER_LIMIT,
    FLAG_POCKET_WALL,
    FLAG_STATE,
    FLAG_TIME,
    G_DRIVE_TORQUE,
    G_ELASTIC,
    G_GUIDE_EPS,
    G_GUIDE_FC,
    G_GUIDE_FR,
    G_GUIDE_FRICTION,
    G_GUIDE_FT,
    G_GUIDE_TORQUE,
    G_GUIDE_U,
    G_P_GUIDE,
    G_P_RACE_IN,
    G_P_RACE_OUT,
    MAX_ROLLERS,
    N_ACC,
    N_GREC,
    N_Q,
    N_REC,
    Q_ALPHA,
    Q_BETA,
    Q_CD,
    Q_CG,
    Q_CLAND,
    Q_CP,
    Q_CR,
    Q_DCG,
    Q_DCL,
    Q_DSCALE,
    Q_ETA,
    Q_G,
    Q_IC,
    Q_II,
    Q_INNER,
    Q_IR,
    Q_KCOU,
    Q_KG,
    Q_KP,
    Q_KR,
    Q_L,
    Q_LIMI,
    Q_LIMO,
    Q_LLAND,
    Q_MC,
    Q_MI,
    Q_MR,
    Q_MUG,
    Q_MUN,
    Q_NLAND,
    Q_PEN,
    Q_R,
    Q_RHO,
    Q_RIN,
    Q_RLAND,
    Q_RM,
    Q_ROUT,
    Q_SHEAR,
    Q_SIG,
    Q_TA,
    Q_TB,
    Q_TC,
    Q_TD,
    Q_TSCALE,
    Q_VREG,
    Q_VSHAPE,
    Q_W,
    Q_Z,
    R_DELTA_IN,
    R_DELTA_OUT,
    R_F_DRAG,
    R_FN_IN,
    R_FN_OUT,
    R_FN_WALL,
    R_FT_IN,
    R_FT_OUT,
    R_FT_WALL,
    R_GAP_MIN,
    R_P_DRAG,
    R_P_POCKET,
    R_U_IN,
    R_U_OUT,
    R_U_WALL,
)
from vpocket_crb.models.engines.kernel_checks import check_ode_state
from vpocket_crb.models.engines.progress import STOPPED_EARLY, finish_bar, simulation_bar
from vpocket_crb.models.engines.recording import Recording, failure_message
from vpocket_crb.models.errors import OdeDivergenceError
from vpocket_crb.models.params import defaults
from vpocket_crb.models.params.derived import Derived, derive
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.initial_state import quasi_static_state

invalidate_stale_cache(__file__, [laws.__file__, pocket_geometry.__file__, kernel_layout.__file__])

_hertz = laws.hertz_lee_wang
_hertz_el = laws.hertz_elastic_force
_hertz_both = laws.hertz_forces
_hertz_energy = laws.hertz_elastic_energy
_sign = laws.regularised_sign
_traction = laws.traction_coefficient
_pocket = laws.pocket_force
_arc_pocket = laws.conformal_pocket_force
_short = laws.short_bearing_forces
_petroff = laws.petroff_torque
_drag = laws.churning_drag
_flat_gap = pocket_geometry.flat_wall_gap
_arc_film = pocket_geometry.arc_wall_film

PERTURB_KEYS = ("traction", "pocket_stiffness", "raceway_stiffness", "guide_friction", "drag",
                "pocket_friction")



def model_parameters(p: BearingParams, d: Derived, perturb: dict[str, float] | None = None,
                     penetration_limit: float = defaults.PENETRATION_LIMIT) -> np.ndarray:
    """The numbers of this model as one vector (layout ``Q_*``); ``perturb`` scales laws.

    Parameters
    ----------
    p : BearingParams
        The bearing and its operating point (SI).
    d : Derived
        Its derived data.
    perturb : dict of str to float, optional
        Factors / - on laws, keys ``PERTURB_KEYS``; 1 when absent.
    penetration_limit : float
        Interference / m above which the kernel reports a divergence.

    Returns
    -------
    ndarray
        The parameter vector, SI, shape (N_Q,).

    Raises
    ------
    ValueError
        For an unknown perturbation key.
    """
    g = p.geometry
    f = {k: 1.0 for k in PERTURB_KEYS}
    for k, v in (perturb or {}).items():
        if k not in f:
            raise ValueError(f"unknown perturbation {k!r}; known: {PERTURB_KEYS}")
        f[k] = float(v)
    v = np.zeros(N_Q)
    v[Q_Z] = g.n_rollers
    v[Q_R] = d.roller_radius_m
    v[Q_L] = g.roller_length
    v[Q_RM] = 0.5 * d.pitch_diameter_m
    v[Q_RIN] = 0.5 * d.inner_raceway_diameter_m
    v[Q_ROUT] = 0.5 * d.outer_raceway_diameter_m
    v[Q_KR] = d.stiffness_raceway_N_m10_9 * f["raceway_stiffness"]
    v[Q_CR] = d.damping_raceway * f["raceway_stiffness"]
    v[Q_KP] = d.stiffness_pocket_N_m10_9 * f["pocket_stiffness"]
    v[Q_CP] = d.damping_pocket * f["pocket_stiffness"]
    v[Q_KG] = d.stiffness_guide_N_m10_9
    v[Q_CG] = d.damping_guide
    v[Q_TA] = p.raceway.traction_A
    v[Q_TB] = p.raceway.traction_B
    v[Q_TC] = p.raceway.traction_C
    v[Q_TD] = p.raceway.traction_D
    v[Q_VREG] = p.damping.friction_regularisation_speed
    v[Q_ETA] = d.viscosity_Pa_s
    v[Q_SIG] = p.pocket.clearance
    v[Q_DCL] = p.pocket.film_threshold
    v[Q_MUN] = p.pocket.boundary_friction * f["pocket_friction"]
    v[Q_KCOU] = p.pocket.couette_coefficient
    v[Q_VSHAPE] = 1.0 if p.pocket.shape == "v" else 0.0
    v[Q_ALPHA] = math.radians(p.pocket.alpha_deg)
    v[Q_BETA] = math.radians(p.pocket.beta_deg)
    v[Q_LIMO] = d.arc_limit_outer_rad
    v[Q_LIMI] = d.arc_limit_inner_rad
    v[Q_RLAND] = 0.5 * d.guide_land_diameter_m
    v[Q_CLAND] = p.guide.clearance
    v[Q_LLAND] = p.guide.land_width
    v[Q_NLAND] = p.guide.n_lands
    v[Q_DCG] = p.guide.film_threshold
    v[Q_MUG] = p.guide.friction * f["guide_friction"]
    v[Q_INNER] = 1.0 if p.guide.guidance == "inner" else 0.0
    v[Q_RHO] = d.mixture_density_kg_m3
    v[Q_CD] = p.lubricant.drag_coefficient * f["drag"]
    v[Q_G] = p.operating.gravity
    v[Q_W] = p.operating.radial_load
    v[Q_MI] = d.inner_ring_mass_kg
    v[Q_II] = d.inner_ring_inertia_kg_m2
    v[Q_MR] = d.roller_mass_kg
    v[Q_IR] = d.roller_inertia_kg_m2
    v[Q_MC] = d.cage_mass_kg
    v[Q_IC] = d.cage_inertia_kg_m2
    v[Q_PEN] = penetration_limit
    v[Q_SHEAR] = p.guide.shear_film_fraction
    v[Q_TSCALE] = f["traction"]
    v[Q_DSCALE] = 1.0
    return v


# ---------------------------------------------------------------------------- kinematics
# Workspace of the V-pocket walls: one float64 array of WS_ROWS rows of WS_STRIDE slots, allocated per
# evaluation.  The roller loop stores each roller's pocket kinematics in the first rows; a second loop
# over the rollers evaluates the open-wall film and forces of all four walls into the wall rows; a third
# accumulates them in the original order (recomputing a wall in asperity contact in full).  Every row
# offset is a compile-time constant, so LLVM vectorises the second loop (4 rollers per AVX2 instruction;
# with offsets passed as arguments, or its stores in a helper, it does not); the arithmetic and the order
# of the sums are those of a single loop over rollers and walls, so the results are the same to the last
# bit (measured against that loop on states with open and closed walls, V and arc; the golden
# regression, tests/test_golden.py, is unchanged).
WS_STRIDE = MAX_ROLLERS  # slots per row: the largest roller count the kernel takes
(WS_ST, WS_SR, WS_SDT, WS_SDR, WS_DW, WS_COS, WS_SIN, WS_DDX, WS_DDY, WS_V_IN, WS_V_OUT, WS_D_IN,
 WS_D_OUT) = range(13)  # kinematics rows: pocket offset and rate (t, r), spin difference, frame, lever
WS_WALL0 = 13  # first row of wall a; wall w's rows start at WS_WALL0 + WS_NOUT * w
(WO_GAP, WO_FX, WO_FY, WO_M_ROLLER, WO_M_CAGE, WO_P_WALL, WO_FN, WO_FT, WO_U_SL) = range(9)
WS_NOUT = 9
WS_ROWS = WS_WALL0 + 4 * WS_NOUT
# slot offsets of the kinematics rows and of each wall's output rows
_K_ST, _K_SR, _K_SDT, _K_SDR, _K_DW = (k * WS_STRIDE for k in (WS_ST, WS_SR, WS_SDT, WS_SDR, WS_DW))
_K_COS, _K_SIN, _K_DDX, _K_DDY = (k * WS_STRIDE for k in (WS_COS, WS_SIN, WS_DDX, WS_DDY))
_K_V_IN, _K_V_OUT, _K_D_IN, _K_D_OUT = (k * WS_STRIDE for k in (WS_V_IN, WS_V_OUT, WS_D_IN, WS_D_OUT))
_WA, _WB, _WC, _WD = ((WS_WALL0 + WS_NOUT * w) * WS_STRIDE for w in range(4))
_O_GAP, _O_FX, _O_FY, _O_MR, _O_MC, _O_PW, _O_FN, _O_FT, _O_USL = (k * WS_STRIDE for k in
    (WO_GAP, WO_FX, WO_FY, WO_M_ROLLER, WO_M_CAGE, WO_P_WALL, WO_FN, WO_FT, WO_U_SL))


@register_jitable
def _v_wall_kinematics(s_t, s_r, sd_t, sd_r, dw, m_t, m_r, sig, r):
    """Gap, gap rate, sliding and entrainment speed at a flat wall with normal (m_t, m_r) of the
    pocket frame, for a roller at offset (s_t, s_r) moving at (sd_t, sd_r) with spin difference
    dw = w_roller - w_cage."""
    gap = _flat_gap(s_t, s_r, m_t, m_r, sig)
    gap_rate = -(sd_r * m_r + sd_t * m_t)
    # pocket-frame tangent k = e_z x m:  (k_t, k_r) = (m_r, -m_t)... in (x', y') = (r, t)
    # axes m = (m_r, m_t); e_z x m = (-m_t, m_r) in (x', y'), i.e. k_r = -m_t, k_t = m_r
    k_r = -m_t
    k_t = m_r
    rel_t = sd_r * k_r + sd_t * k_t
    u_sl = rel_t + dw * r  # roller surface relative to the wall surface
    u_sum = dw * r - rel_t  # both surfaces relative to the contact point
    return gap, gap_rate, u_sl, u_sum


@register_jitable
def _v_wall_forces(f_n, f_t, m_t, m_r, c, s, ddx, ddy, r, gap_rate, u_sl):
    """Force (fx, fy) on the roller from a wall's normal and tangential force, its moments about the
    roller and the cage centres, and the power of the pair -f . (roller point - cage point)."""
    k_r = -m_t
    k_t = m_r
    # force on the roller, pocket frame (r, t) -> global
    fr_ = -f_n * m_r - f_t * k_r
    ft_ = -f_n * m_t - f_t * k_t
    fx = c * fr_ - s * ft_
    fy = s * fr_ + c * ft_
    nx = c * m_r - s * m_t
    ny = s * m_r + c * m_t
    m_roller = (r * nx) * fy - (r * ny) * fx  # _apply(G, roller, fx, fy, r n)
    m_cage = (ddx + r * nx) * (-fy) - (ddy + r * ny) * (-fx)  # _apply(G, cage, -f, d + r n)
    # power of the pair = F . (roller point - cage point) in the rotating frame
    p_pair = -f_n * (-gap_rate) - f_t * u_sl
    return fx, fy, m_roller, m_cage, p_pair


@register_jitable
def _v_wall_open(s_t, s_r, sd_t, sd_r, dw, c, s, ddx, ddy, m_t, m_r, sig, dcl, eta, r, length, kcou):
    """The wall with normal (m_t, m_r) for a roller with no asperity contact there (gap >= dcl): the
    film alone, ``laws.pocket_force`` with F_c = 0, as (gap, fx, fy, m_roller, m_cage, p_wall, f_n, f_t,
    u_sl); for a wall in contact the values are discarded."""
    gap, gap_rate, u_sl, u_sum = _v_wall_kinematics(s_t, s_r, sd_t, sd_r, dw, m_t, m_r, sig, r)
    h_eff = np.maximum(gap, dcl)
    f_n = 0.0 + laws.martin_load(eta, u_sum, r, length, h_eff)
    f_t = laws.couette_shear(eta, length, r, h_eff, u_sl, kcou) + 0.0
    fx, fy, m_roller, m_cage, p_pair = _v_wall_forces(f_n, f_t, m_t, m_r, c, s, ddx, ddy, r, gap_rate, u_sl)
    return gap, fx, fy, m_roller, m_cage, -p_pair + 0.0 * gap_rate, f_n, f_t, u_sl


@numba.njit(cache=True, inline="always")
def _wx(w, lx, ly):
    """w e_z x l (planar angular velocity times a lever)."""
    return -w * ly, w * lx


@numba.njit(cache=True, inline="always")
def _apply(G, b, fx, fy, lx, ly):
    """Add force (fx, fy), applied at lever (lx, ly) from body b's centre, to G[b]."""
    G[b, 0] += fx
    G[b, 1] += fy
    G[b, 2] += lx * fy - ly * fx


@numba.njit(cache=True, inline="always")
def _mark(flag, code, body, contact, t):
    if flag[FLAG_CODE] == 0.0:
        flag[FLAG_CODE] = code
        flag[FLAG_BODY] = body
        flag[FLAG_CONTACT] = contact
        flag[FLAG_TIME] = t


@numba.njit(cache=True, error_model="numpy")
def _rhs(t, y, par, dy, G, rec, grec, flag, do_rec):
    """dy/dt of y = [q (3N), v (3N), E (6)];  G (N x 3) is scratch for forces/moments."""
    Z = int(par[Q_Z])
    N = Z + 2
    nq = 3 * N
    cage = Z + 1
    r = par[Q_R]
    rm = par[Q_RM]
    Kr = par[Q_KR]
    Cr = par[Q_CR]
    Kp = par[Q_KP]
    dcl = par[Q_DCL]
    pen = par[Q_PEN]
    tsc = par[Q_TSCALE]
    G[:, :] = 0.0
    W = np.empty(WS_ROWS * WS_STRIDE)
    e_in = 0.0
    e_out = 0.0
    e_pk = 0.0
    e_ch = 0.0
    s14 = 0.0
    s15i = 0.0
    s15o = 0.0
    v_el = 0.0
    xi, yi = y[0], y[1]
    ui, vi, wi = y[nq], y[nq + 1], y[nq + 2]
    kc = 3 * cage
    xc, yc, psi = y[kc], y[kc + 1], y[kc + 2]
    uc, vc, wc = y[nq + kc], y[nq + kc + 1], y[nq + kc + 2]
    # wall normals (t, r) of the V pocket
    na = math.sin(par[Q_ALPHA])
    ra = math.cos(par[Q_ALPHA])
    nb = math.sin(par[Q_BETA])
    rb = math.cos(par[Q_BETA])
    v_shape = par[Q_VSHAPE] > 0.5
    nwall = 4 if v_shape else 2
    pitch = 2.0 * math.pi / Z
    c_j = math.cos(psi)
    s_j = math.sin(psi)
    c_p = math.cos(pitch)
    s_p = math.sin(pitch)
    for i in range(1, Z + 1):
        xr, yr = y[3 * i], y[3 * i + 1]
        ur, vr, wr = y[nq + 3 * i], y[nq + 3 * i + 1], y[nq + 3 * i + 2]
        j = i - 1
        # ---- inner raceway: circle (ring) outside circle (roller), both convex
        dx = xr - xi
        dy_ = yr - yi
        L = math.sqrt(dx * dx + dy_ * dy_)
        n0 = dx / L
        n1 = dy_ / L
        t0, t1 = -n1, n0
        dlt = par[Q_RIN] + r - L
        lrx, lry = -r * n0, -r * n1  # roller lever
        lix, liy = par[Q_RIN] * n0, par[Q_RIN] * n1  # ring lever
        a0, a1 = _wx(wr, lrx, lry)
        b0, b1 = _wx(wi, lix, liy)
        rvx = ur + a0 - (ui + b0)  # roller point relative to ring point
        rvy = vr + a1 - (vi + b1)
        dlt_dot = -(rvx * n0 + rvy * n1)
        slip = rvx * t0 + rvy * t1
        fn, fel = _hertz_both(dlt, dlt_dot, Kr, Cr)
        mu = tsc * _traction(slip, par[Q_TA], par[Q_TB], par[Q_TC], par[Q_TD], par[Q_VREG]) if fn > 0.0 else 0.0
        fx = fn * n0 - mu * fn * t0  # on the roller
        fy = fn * n1 - mu * fn * t1
        _apply(G, i, fx, fy, lrx, lry)
        _apply(G, 0, -fx, -fy, lix, liy)
        p_in = -(fx * rvx + fy * rvy) - fel * dlt_dot
        e_in += p_in
        s15i += abs(mu * fn * slip)
        if do_rec:  # recorded only (added in loop C, in the original order)
            W[_K_V_IN + j] = _hertz_energy(dlt, Kr)
        W[_K_D_IN + j] = dlt
        if do_rec:
            rec[j, R_FN_IN] = fn
            rec[j, R_FT_IN] = mu * fn
            rec[j, R_U_IN] = slip
            rec[j, R_DELTA_IN] = dlt
        # ---- outer raceway: fixed concave circle about the origin
        L = math.sqrt(xr * xr + yr * yr)
        n0 = xr / L
        n1 = yr / L
        t0, t1 = -n1, n0
        dlt = L + r - par[Q_ROUT]
        lrx, lry = r * n0, r * n1
        a0, a1 = _wx(wr, lrx, lry)
        rvx = ur + a0
        rvy = vr + a1
        dlt_dot = rvx * n0 + rvy * n1
        slip = rvx * t0 + rvy * t1
        fn, fel = _hertz_both(dlt, dlt_dot, Kr, Cr)
        mu = tsc * _traction(slip, par[Q_TA], par[Q_TB], par[Q_TC], par[Q_TD], par[Q_VREG]) if fn > 0.0 else 0.0
        fx = -fn * n0 - mu * fn * t0
        fy = -fn * n1 - mu * fn * t1
        _apply(G, i, fx, fy, lrx, lry)
        e_out += -(fx * rvx + fy * rvy) - fel * dlt_dot
        s15o += abs(mu * fn * slip)
        if do_rec:  # recorded only (added in loop C, in the original order)
            W[_K_V_OUT + j] = _hertz_energy(dlt, Kr)
        W[_K_D_OUT + j] = dlt
        if do_rec:
            rec[j, R_FN_OUT] = fn
            rec[j, R_FT_OUT] = mu * fn
            rec[j, R_U_OUT] = slip
            rec[j, R_DELTA_OUT] = dlt
        # ---- pocket j: cage body frame rotated by theta = psi + j 2 pi / Z
        # (c, s) = (cos, sin)(psi + j pitch) by the rotation recurrence: two library calls per
        # evaluation instead of 2 Z (relative rounding drift < Z eps, about 6e-15)
        c = c_j
        s = s_j
        c_j = c * c_p - s * s_p
        s_j = s * c_p + c * s_p
        # roller centre relative to the cage centre, in the rotated frame: (x', y') = R^T d
        ddx = xr - xc
        ddy = yr - yc
        lx_ = c * ddx + s * ddy
        ly_ = -s * ddx + c * ddy
        s_r = lx_ - rm
        s_t = ly_
        # velocity of the roller centre relative to the rotating pocket frame, rotated
        wdx, wdy = _wx(wc, ddx, ddy)
        gvx = ur - uc - wdx
        gvy = vr - vc - wdy
        sd_r = c * gvx + s * gvy
        sd_t = -s * gvx + c * gvy
        W[_K_ST + j] = s_t
        W[_K_SR + j] = s_r
        W[_K_SDT + j] = sd_t
        W[_K_SDR + j] = sd_r
        W[_K_DW + j] = wr - wc
        W[_K_COS + j] = c
        W[_K_SIN + j] = s
        W[_K_DDX + j] = ddx
        W[_K_DDY + j] = ddy
    # ---- V pocket: the four walls' open-film forces for every roller (vectorised, see WS_STRIDE)
    if v_shape:
        sig = par[Q_SIG]
        eta = par[Q_ETA]
        length = par[Q_L]
        kcou = par[Q_KCOU]
        for j in range(Z):
            st = W[_K_ST + j]
            sr = W[_K_SR + j]
            sdt = W[_K_SDT + j]
            sdr = W[_K_SDR + j]
            dw = W[_K_DW + j]
            c = W[_K_COS + j]
            s = W[_K_SIN + j]
            ddx = W[_K_DDX + j]
            ddy = W[_K_DDY + j]
            v = _v_wall_open(st, sr, sdt, sdr, dw, c, s, ddx, ddy, na, ra, sig, dcl, eta, r, length, kcou)
            W[_WA + _O_GAP + j] = v[0]
            W[_WA + _O_FX + j] = v[1]
            W[_WA + _O_FY + j] = v[2]
            W[_WA + _O_MR + j] = v[3]
            W[_WA + _O_MC + j] = v[4]
            W[_WA + _O_PW + j] = v[5]
            W[_WA + _O_FN + j] = v[6]
            W[_WA + _O_FT + j] = v[7]
            W[_WA + _O_USL + j] = v[8]
            v = _v_wall_open(st, sr, sdt, sdr, dw, c, s, ddx, ddy, nb, -rb, sig, dcl, eta, r, length, kcou)
            W[_WB + _O_GAP + j] = v[0]
            W[_WB + _O_FX + j] = v[1]
            W[_WB + _O_FY + j] = v[2]
            W[_WB + _O_MR + j] = v[3]
            W[_WB + _O_MC + j] = v[4]
            W[_WB + _O_PW + j] = v[5]
            W[_WB + _O_FN + j] = v[6]
            W[_WB + _O_FT + j] = v[7]
            W[_WB + _O_USL + j] = v[8]
            v = _v_wall_open(st, sr, sdt, sdr, dw, c, s, ddx, ddy, -na, ra, sig, dcl, eta, r, length, kcou)
            W[_WC + _O_GAP + j] = v[0]
            W[_WC + _O_FX + j] = v[1]
            W[_WC + _O_FY + j] = v[2]
            W[_WC + _O_MR + j] = v[3]
            W[_WC + _O_MC + j] = v[4]
            W[_WC + _O_PW + j] = v[5]
            W[_WC + _O_FN + j] = v[6]
            W[_WC + _O_FT + j] = v[7]
            W[_WC + _O_USL + j] = v[8]
            v = _v_wall_open(st, sr, sdt, sdr, dw, c, s, ddx, ddy, -nb, -rb, sig, dcl, eta, r, length, kcou)
            W[_WD + _O_GAP + j] = v[0]
            W[_WD + _O_FX + j] = v[1]
            W[_WD + _O_FY + j] = v[2]
            W[_WD + _O_MR + j] = v[3]
            W[_WD + _O_MC + j] = v[4]
            W[_WD + _O_PW + j] = v[5]
            W[_WD + _O_FN + j] = v[6]
            W[_WD + _O_FT + j] = v[7]
            W[_WD + _O_USL + j] = v[8]
    # ---- loop C: per roller, in the original order: the raceways' energies and limits, the walls, drag
    for i in range(1, Z + 1):
        j = i - 1
        ur, vr, wr = y[nq + 3 * i], y[nq + 3 * i + 1], y[nq + 3 * i + 2]
        if do_rec:  # recorded only
            v_el += W[_K_V_IN + j]
        if W[_K_D_IN + j] > pen:
            _mark(flag, FLAG_OVER_LIMIT, j, FLAG_INNER_RACEWAY, t)
        if do_rec:  # recorded only
            v_el += W[_K_V_OUT + j]
        if W[_K_D_OUT + j] > pen:
            _mark(flag, FLAG_OVER_LIMIT, j, FLAG_OUTER_RACEWAY, t)
        s_t = W[_K_ST + j]
        s_r = W[_K_SR + j]
        sd_t = W[_K_SDT + j]
        sd_r = W[_K_SDR + j]
        c = W[_K_COS + j]
        s = W[_K_SIN + j]
        ddx = W[_K_DDX + j]
        ddy = W[_K_DDY + j]
        gmin = 1.0
        p_pk = 0.0
        for iw in range(nwall):
            if v_shape:
                if iw == 0:
                    m_t, m_r = na, ra
                elif iw == 1:
                    m_t, m_r = nb, -rb
                elif iw == 2:
                    m_t, m_r = -na, ra
                else:
                    m_t, m_r = -nb, -rb
                o = (WS_WALL0 + WS_NOUT * iw) * WS_STRIDE
                gap = W[o + _O_GAP + j]
                col = iw
                if gap >= dcl:  # open: the film of loop B
                    fx = W[o + _O_FX + j]
                    fy = W[o + _O_FY + j]
                    m_roller = W[o + _O_MR + j]
                    m_cage = W[o + _O_MC + j]
                    p_w = W[o + _O_PW + j]
                    f_n = W[o + _O_FN + j]
                    f_t = W[o + _O_FT + j]
                    u_sl = W[o + _O_USL + j]
                else:  # asperity contact: the full law
                    gap, gap_rate, u_sl, u_sum = _v_wall_kinematics(s_t, s_r, sd_t, sd_r, W[_K_DW + j], m_t, m_r,
                                                                    par[Q_SIG], r)
                    f_n, f_t, f_c = _pocket(gap, gap_rate, u_sum, u_sl, dcl, Kp, par[Q_CP], par[Q_ETA], r,
                                            par[Q_L], par[Q_MUN], par[Q_KCOU], par[Q_VREG])
                    fx, fy, m_roller, m_cage, p_pair = _v_wall_forces(f_n, f_t, m_t, m_r, c, s, ddx, ddy, r,
                                                                      gap_rate, u_sl)
                    fel = _hertz_el(dcl - gap, Kp)
                    p_w = -p_pair + fel * gap_rate
            else:  # arc pocket: conformal film over the arc's extent
                side = 1.0 - 2.0 * iw
                gap, m_t, m_r, ext_p, ext_m, g_film, c_film = _arc_film(s_t, s_r, side, r, par[Q_SIG],
                                                                        par[Q_LIMO], par[Q_LIMI])
                col = 2 * iw
                gap_rate = -(sd_r * m_r + sd_t * m_t)
                k_r = -m_t
                k_t = m_r
                rel_t = sd_r * k_r + sd_t * k_t
                u_sl = rel_t + (wr - wc) * r  # roller surface relative to the wall surface
                u_sum = (wr - wc) * r - rel_t  # both surfaces relative to the contact point
                f_n, f_t, f_c = _arc_pocket(gap, gap_rate, u_sum, u_sl, dcl, Kp, par[Q_CP], par[Q_ETA],
                                            c_film, g_film, ext_p, ext_m, par[Q_L], par[Q_MUN],
                                            par[Q_KCOU], par[Q_VREG])
                fx, fy, m_roller, m_cage, p_pair = _v_wall_forces(f_n, f_t, m_t, m_r, c, s, ddx, ddy, r,
                                                                  gap_rate, u_sl)
                fel = _hertz_el(dcl - gap, Kp)
                p_w = -p_pair + fel * gap_rate
            gmin = min(gmin, gap)
            G[i, 0] += fx
            G[i, 1] += fy
            G[i, 2] += m_roller
            G[cage, 0] += -fx
            G[cage, 1] += -fy
            G[cage, 2] += m_cage
            p_pk += p_w
            s14 += 0.5 * (2.0 * r) * abs(wr) * abs(f_t)
            if do_rec:  # recorded only
                v_el += _hertz_energy(dcl - gap, Kp)
            if dcl - gap > pen:
                _mark(flag, FLAG_OVER_LIMIT, j, FLAG_POCKET_WALL, t)
            if do_rec:
                rec[j, R_FN_WALL + col] = f_n
                rec[j, R_FT_WALL + col] = f_t
                rec[j, R_U_WALL + col] = u_sl
        e_pk += p_pk
        # ---- churning drag and gravity
        gx, gy = _drag(ur, vr, par[Q_RHO], par[Q_CD], 2.0 * r, par[Q_L])
        _apply(G, i, gx, gy - par[Q_MR] * par[Q_G], 0.0, 0.0)
        pd = -(gx * ur + gy * vr)
        e_ch += pd
        if do_rec:
            rec[j, R_F_DRAG] = math.hypot(gx, gy)
            rec[j, R_P_DRAG] = pd
            rec[j, R_P_POCKET] = p_pk
            rec[j, R_GAP_MIN] = gmin
    # ---- cage guide land: journal J inside bush B
    if par[Q_INNER] > 0.5:
        jb, bb = 0, cage
        xj, yj, uj, vj, wj = xi, yi, ui, vi, wi
        xb, yb, ub, vb, wb = xc, yc, uc, vc, wc
    else:
        jb, bb = cage, -1
        xj, yj, uj, vj, wj = xc, yc, uc, vc, wc
        xb, yb, ub, vb, wb = 0.0, 0.0, 0.0, 0.0, 0.0
    cl = par[Q_CLAND]
    R = par[Q_RLAND]
    ex = xj - xb
    ey = yj - yb
    eabs = math.sqrt(ex * ex + ey * ey + 1e-30)
    e0 = ex / eabs
    e1 = ey / eabs
    k0, k1 = -e1, e0
    rdx = uj - ub
    rdy = vj - vb
    ed = rdx * e0 + rdy * e1  # d|e|/dt
    whirl = (rdx * k0 + rdy * k1) / eabs
    eps = eabs / cl
    eps_f = min(eps, 1.0 - par[Q_DCG] / cl)
    fr_film, ft_film = _short(eps_f, ed / cl, 0.5 * (wj + wb) - whirl, par[Q_ETA], R, par[Q_LLAND], cl)
    fr_film *= par[Q_NLAND]
    ft_film *= par[Q_NLAND]
    dg = eabs - cl + par[Q_DCG]
    fcg = _hertz(dg, ed, par[Q_KG], par[Q_CG])
    # the contact point on the journal surface, in the eccentricity direction
    pjx, pjy = R * e0, R * e1
    pbx, pby = ex + pjx, ey + pjy
    a0, a1 = _wx(wj, pjx, pjy)
    b0, b1 = _wx(wb, pbx, pby)
    slx = uj + a0 - (ub + b0)
    sly = vj + a1 - (vb + b1)
    usl = slx * k0 + sly * k1
    ffr = par[Q_MUG] * (math.hypot(fr_film, ft_film) + fcg) * _sign(usl, par[Q_VREG])
    tsh = par[Q_SHEAR] * par[Q_NLAND] * _petroff(par[Q_ETA], R, par[Q_LLAND], cl, eps_f, wj - wb)
    # film + asperity force through both centres; friction at the contact point
    fx = -(fr_film + fcg) * e0 + ft_film * k0
    fy = -(fr_film + fcg) * e1 + ft_film * k1
    p_guide = fx * (uj - ub) + fy * (vj - vb)
    _apply(G, jb, fx, fy, 0.0, 0.0)
    G[jb, 2] -= tsh
    _apply(G, jb, -ffr * k0, -ffr * k1, pjx, pjy)
    p_guide += -ffr * usl - tsh * (wj - wb)
    if bb >= 0:
        _apply(G, bb, -fx, -fy, 0.0, 0.0)
        G[bb, 2] += tsh
        _apply(G, bb, ffr * k0, ffr * k1, pbx, pby)
    e_guide = -p_guide - _hertz_el(dg, par[Q_KG]) * ed
    if do_rec:  # recorded only
        v_el += _hertz_energy(dg, par[Q_KG])
    if dg > pen:
        _mark(flag, FLAG_OVER_LIMIT, Z, FLAG_GUIDE_LAND, t)
    # ---- external loads
    G[0, 1] -= par[Q_W] + par[Q_MI] * par[Q_G]
    G[cage, 1] -= par[Q_MC] * par[Q_G]
    # ---- Newton-Euler: prescribed ring speed, the drive torque is the reaction
    t_drive = -G[0, 2]
    G[0, 2] = 0.0
    # reciprocal masses and inertias: six divisions instead of 3 (Z + 2)
    inv_mi, inv_ii = 1.0 / par[Q_MI], 1.0 / par[Q_II]
    inv_mr, inv_ir = 1.0 / par[Q_MR], 1.0 / par[Q_IR]
    inv_mc, inv_ic = 1.0 / par[Q_MC], 1.0 / par[Q_IC]
    for b in range(N):
        dy[3 * b] = y[nq + 3 * b]
        dy[3 * b + 1] = y[nq + 3 * b + 1]
        dy[3 * b + 2] = y[nq + 3 * b + 2]
        if b == 0:
            inv_m, inv_i = inv_mi, inv_ii
        elif b == cage:
            inv_m, inv_i = inv_mc, inv_ic
        else:
            inv_m, inv_i = inv_mr, inv_ir
        dy[nq + 3 * b] = G[b, 0] * inv_m
        dy[nq + 3 * b + 1] = G[b, 1] * inv_m
        dy[nq + 3 * b + 2] = G[b, 2] * inv_i
    o = 2 * nq
    dy[o + ACC_DRIVE] = t_drive * wi
    dy[o + ACC_POCKET] = e_pk
    dy[o + ACC_RACE_IN] = e_in
    dy[o + ACC_RACE_OUT] = e_out
    dy[o + ACC_CHURN] = e_ch
    dy[o + ACC_GUIDE] = e_guide
    dy[o + ACC_EQ14] = s14
    dy[o + ACC_EQ15_IN] = s15i
    dy[o + ACC_EQ15_OUT] = s15o
    dy[o + ACC_EQ17] = R * abs(ffr) * abs(wj - wb)
    if do_rec:
        grec[G_DRIVE_TORQUE] = t_drive
        grec[G_ELASTIC] = v_el
        grec[G_GUIDE_FR] = fr_film
        grec[G_GUIDE_FT] = ft_film
        grec[G_GUIDE_FC] = fcg
        grec[G_GUIDE_FRICTION] = ffr
        grec[G_GUIDE_TORQUE] = tsh
        grec[G_GUIDE_U] = usl
        grec[G_GUIDE_EPS] = eps
        grec[G_P_GUIDE] = e_guide
        grec[G_P_RACE_IN] = e_in
        grec[G_P_RACE_OUT] = e_out


@numba.njit(cache=True, error_model="numpy")
def _rk4_steps(t0, y, h, n, par, flag):
    """n classical RK4 steps from (t0, y) in place; stops early at a divergence flag or a
    non-finite state.  Returns the number of steps done."""
    m = y.shape[0]
    Z = int(par[Q_Z])
    G = np.zeros((Z + 2, 3))
    rec = np.zeros((Z, N_REC))
    grec = np.zeros(N_GREC)
    k1 = np.empty(m)
    k2 = np.empty(m)
    k3 = np.empty(m)
    k4 = np.empty(m)
    ys = np.empty(m)
    for step in range(n):
        t = t0 + step * h
        _rhs(t, y, par, k1, G, rec, grec, flag, False)
        for a in range(m):
            ys[a] = y[a] + 0.5 * h * k1[a]
        _rhs(t + 0.5 * h, ys, par, k2, G, rec, grec, flag, False)
        for a in range(m):
            ys[a] = y[a] + 0.5 * h * k2[a]
        _rhs(t + 0.5 * h, ys, par, k3, G, rec, grec, flag, False)
        for a in range(m):
            ys[a] = y[a] + h * k3[a]
        _rhs(t + h, ys, par, k4, G, rec, grec, flag, False)
        finite = True
        for a in range(m):
            y[a] += h / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a])
            if not math.isfinite(y[a]):
                finite = False
        if not finite:
            _mark(flag, FLAG_NOT_FINITE, -1.0, FLAG_STATE, t + h)
        if flag[FLAG_CODE] != 0.0:
            return step + 1
    return n


class OdeBearing:
    """The bearing as a hand-written ODE, integrated with compiled fixed-step RK4.

    Parameters
    ----------
    params : BearingParams
        The bearing and its operating point (SI).
    step : float
        Fixed RK4 step / s.
    record_period : float
        Recording period / s (rounded to a whole number of steps).
    speed_fraction : float
        Without ``q0``/``v0``: roller and cage speeds as a fraction / - of the epicyclic ones.
    q0, v0 : ndarray, optional
        Initial coordinates / (m, rad) and velocities / (m/s, rad/s), ``[x, y, phi]`` per node.
    perturb : dict, optional
        Factors / - on single laws (keys ``PERTURB_KEYS``), to show that the cross-check detects them.
    integrator : {"rk4", "LSODA", "RK45"}
        Compiled fixed-step RK4, or scipy's ``solve_ivp`` for short horizons.
    rtol, atol : float
        Tolerances of the scipy integrators (relative / -, absolute in state units).

    Attributes
    ----------
    derived : Derived
        Quantities derived from ``params``.
    recording : Recording
        The recorded time series after :meth:`run`, in the layout of the Exudyn model.
    steps_done : int
        Steps integrated so far.
    """

    def __init__(self, params: BearingParams, step: float = defaults.STEP,
                 record_period: float = defaults.MODEL_RECORD_PERIOD,
                 speed_fraction: float = 1.0, q0: np.ndarray | None = None,
                 v0: np.ndarray | None = None, perturb: dict[str, float] | None = None,
                 integrator: str = "rk4", rtol: float = 1e-8, atol: float = 1e-12) -> None:
        if not (step > 0 and math.isfinite(step)):
            raise ValueError(f"step must be > 0, got {step!r}")
        if integrator not in ("rk4", "LSODA", "RK45"):
            raise ValueError(f"integrator must be 'rk4', 'LSODA' or 'RK45', got {integrator!r}")
        self.params = params
        self.derived: Derived = derive(params)
        self.step = step
        self.record_every = max(1, int(round(record_period / step)))
        self.z = params.geometry.n_rollers
        self.n_nodes = self.z + 2
        self.integrator = integrator
        self.rtol, self.atol = rtol, atol
        self.par = model_parameters(params, self.derived, perturb)
        if q0 is None or v0 is None:
            q0, v0, _ = quasi_static_state(params, self.derived, speed_fraction)
        nq = 3 * self.n_nodes
        self.q0 = np.asarray(q0, float)[:nq].copy()
        self.v0 = np.asarray(v0, float)[:nq].copy()
        self.y = np.concatenate([self.q0, self.v0, np.zeros(N_ACC)])
        self.t = 0.0
        self.steps_done = 0
        self.flag = np.zeros(4)
        self.recording = Recording()
        check_ode_state(self.y, self.par, self.flag)
        # compile (or load from numba's cache) once
        _rk4_steps(0.0, self.y.copy(), step, 1, self.par, np.zeros(4))

    # ------------------------------------------------------------------ evaluation
    def evaluate(self, y: np.ndarray | None = None, t: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """dy/dt, per-roller and global records for a state y = [q, v, E] (default: current).

        Parameters
        ----------
        y : ndarray, optional
            State [q (m, rad), v (m/s, rad/s), E / J], shape (6 (z + 2) + N_ACC,).
        t : float
            Time / s.

        Returns
        -------
        dy : ndarray
            dy/dt, shape of ``y`` (velocities, accelerations, powers / W).
        rec : ndarray
            Per-roller record, shape (z, N_REC).
        grec : ndarray
            Global record, shape (N_GREC,).

        Raises
        ------
        ValueError
            If ``y`` has the wrong shape or dtype.
        """
        y = self.y if y is None else np.asarray(y, float)
        check_ode_state(y, self.par)
        dy = np.zeros_like(y)
        rec = np.zeros((self.z, N_REC))
        grec = np.zeros(N_GREC)
        _rhs(t, y, self.par, dy, np.zeros((self.n_nodes, 3)), rec, grec, np.zeros(4), True)
        return dy, rec, grec

    def _record(self) -> None:
        nq = 3 * self.n_nodes
        _, rec, grec = self.evaluate(self.y, self.t)
        self.recording.append(self.t, self.y[:nq], self.y[nq:2 * nq], self.y[2 * nq:], rec, grec)

    def _failure(self) -> str:
        return failure_message(self.flag, self.z, self.par[Q_PEN]) or ""

    # ------------------------------------------------------------------ run
    def run(self, t_end: float, stop: Callable[[OdeBearing], bool] | None = None,
            check_every: float = defaults.CHECK_EVERY, progress: bool = False) -> float:
        """Integrate from the current time to t_end (chunks of ``record_every`` compiled RK4
        steps, a record after each), or until ``stop`` returns True at a check.  Returns the
        wall time.  Raises OdeDivergenceError (recording kept).

        Parameters
        ----------
        t_end : float
            Simulated time / s to integrate to.
        stop : callable, optional
            ``stop(model) -> bool``, checked every ``check_every``; True ends the run early.
        check_every : float
            Simulated time / s between the checks.
        progress : bool
            Progress bar on stderr.

        Returns
        -------
        float
            Wall-clock time of the run / s.

        Raises
        ------
        OdeDivergenceError
            If the state becomes non-finite or an interference exceeds the penetration limit.
        """
        t_wall0 = time.perf_counter()
        check_ode_state(self.y, self.par, self.flag)
        if not self.recording.t:
            self._record()
        n_total = int(round(t_end / self.step))
        if self.integrator != "rk4":
            self._run_scipy(n_total)
            return time.perf_counter() - t_wall0
        next_check = self.t + check_every
        bar = simulation_bar(n_total * self.step, progress, self.t)
        while self.steps_done < n_total:
            n = min(self.record_every - self.steps_done % self.record_every, n_total - self.steps_done)
            done = _rk4_steps(self.t, self.y, self.step, n, self.par, self.flag)
            self.steps_done += done
            self.t = self.steps_done * self.step
            if self.flag[FLAG_CODE] != 0.0:
                bar.close()
                raise OdeDivergenceError(self._failure())
            if self.steps_done % self.record_every == 0:
                self._record()
            bar.update(self.t * 1e3 - bar.n)
            if stop is not None and self.t >= next_check:
                next_check = self.t + check_every
                if stop(self):
                    finish_bar(bar, STOPPED_EARLY)
                    break
        bar.close()
        return time.perf_counter() - t_wall0

    def _run_scipy(self, n_total: int) -> None:
        from scipy.integrate import solve_ivp

        h = self.step
        k0 = self.steps_done // self.record_every + 1
        t_eval = np.arange(k0, n_total // self.record_every + 1) * self.record_every * h
        G = np.zeros((self.n_nodes, 3))
        rec = np.zeros((self.z, N_REC))
        grec = np.zeros(N_GREC)
        par, flag = self.par, self.flag

        def f(t, y):
            dy = np.empty_like(y)
            _rhs(t, y, par, dy, G, rec, grec, flag, False)
            return dy

        t1 = n_total * h
        sol = solve_ivp(f, (self.t, t1), self.y, method=self.integrator, t_eval=t_eval,
                        rtol=self.rtol, atol=self.atol, max_step=10 * h)
        for tk, yk in zip(sol.t, sol.y.T, strict=True):
            self.t, self.y = float(tk), yk.copy()
            self._record()
        self.steps_done = n_total
        self.t = t1
        self.y = sol.y[:, -1].copy()
        if flag[FLAG_CODE] != 0.0:
            raise OdeDivergenceError(self._failure())
        if not sol.success:
            raise OdeDivergenceError(f"solve_ivp failed at t = {sol.t[-1]:.6g} s: {sol.message}")
