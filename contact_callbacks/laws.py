"""The contact laws, each in one place (docs/model.md gives the derivations).

Every function is pure and written with numpy ufuncs only (no ``if`` on values), so it
takes arrays of all rollers at once and returns arrays, and the same source compiles
with numba for scalars inside the force kernel (:mod:`contact_callbacks.bearing_forces`).
Sign conventions: ``delta`` is an interference (> 0 in contact), ``h`` a gap; a force
magnitude returned here is >= 0 and acts to push the bodies apart; a tangential force
is signed like the sliding speed ``u`` and acts against it.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable

HERTZ_EXPONENT = 10.0 / 9.0
MARTIN_COEFFICIENT = 2.45  # Martin (1916): W/l = 4.9 eta U R / h with U = (u1 + u2)/2


@register_jitable
def hertz_lee_wang(delta, delta_dot, stiffness, damping):
    """Eq. (6): F = K d^(10/9) + C d^(10/9) d', zero when separated (d <= 0), and never
    pulling (F >= 0) while the bodies part quickly (Lee & Wang 1983 damping)."""
    d = np.maximum(delta, 0.0)
    dn = d**HERTZ_EXPONENT
    return np.maximum(stiffness * dn + damping * dn * delta_dot, 0.0)


@register_jitable
def hertz_elastic_force(delta, stiffness):
    """Conservative part K d^(10/9) of eq. (6) (the potential's gradient)."""
    return stiffness * np.maximum(delta, 0.0) ** HERTZ_EXPONENT


@register_jitable
def hertz_elastic_energy(delta, stiffness):
    """V = K d^(19/9) / (19/9): the elastic energy stored in a Hertz line contact."""
    return stiffness * np.maximum(delta, 0.0) ** (HERTZ_EXPONENT + 1.0) / (HERTZ_EXPONENT + 1.0)


@register_jitable
def regularised_sign(u, v_reg):
    """Smooth sign u / sqrt(u^2 + v_reg^2) for Coulomb friction (|.| < 1, odd, C^inf)."""
    return u / np.sqrt(u * u + v_reg * v_reg)


@register_jitable
def traction_coefficient(u, a, b, c, d, v_reg):
    """EHL traction at the raceways (eq. 7, standing in for Sekiya's model):
    mu = [(A + B|u|) exp(-C|u|) + D] sgn(u), u the slip speed in m/s.  The sign is
    regularised over v_reg so that mu is continuous at u = 0 even when A + D != 0."""
    au = np.abs(u)
    return ((a + b * au) * np.exp(-c * au) + d) * regularised_sign(u, v_reg)


@register_jitable
def martin_load(viscosity, u_sum, radius, length, gap):
    """Hydrodynamic load of a rigid cylinder on a plane, fully flooded (Martin 1916):
    W = 2.45 eta |u1 + u2| R l / h.  Corrected eq. (4): the gap h, not the threshold."""
    return MARTIN_COEFFICIENT * viscosity * np.abs(u_sum) * radius * length / gap


@register_jitable
def couette_shear(viscosity, length, radius, gap, u_slide, coefficient):
    """Viscous (Couette) shear force of the film between a cylinder and a plane:
    F = eta l du * Int dx / h(x),  h = h0 + x^2 / (2R)  =>  Int = pi sqrt(2R/h0) over the
    fully flooded film.  ``coefficient`` replaces pi for a partly flooded film.  Corrected
    eq. (5) (signed like u_slide)."""
    return coefficient * viscosity * length * u_slide * np.sqrt(2.0 * radius / gap)


@register_jitable
def pocket_force(gap, gap_rate, u_sum, u_slide, threshold, stiffness, damping, viscosity,
                 radius, length, boundary_friction, couette_coefficient, v_reg):
    """Roller-pocket wall law, eqs. (2)-(5) corrected (docs/model.md §4).

    Inside the film threshold (gap < threshold) the asperities carry
    F_c = K d^(10/9) + C d^(10/9) d' with d = threshold - gap (eq. 2) and add boundary
    friction mu_n F_c (eq. 3).  The hydrodynamic load (Martin) and the Couette shear act
    at every gap, evaluated at max(gap, threshold), so normal and tangential forces are
    continuous where the regimes meet.

    Returns (normal force >= 0, tangential force signed like u_slide, asperity part F_c).
    """
    f_c = hertz_lee_wang(threshold - gap, -gap_rate, stiffness, damping)
    h_eff = np.maximum(gap, threshold)
    f_n = f_c + martin_load(viscosity, u_sum, radius, length, h_eff)
    f_t = (couette_shear(viscosity, length, radius, h_eff, u_slide, couette_coefficient)
           + boundary_friction * f_c * regularised_sign(u_slide, v_reg))
    return f_n, f_t, f_c


@register_jitable
def short_bearing_forces(eps, eps_dot, omega_eff, viscosity, radius, land_width, clearance):
    """Short-bearing (Ocvirk) pi-film forces on the journal, eq. (8) corrected.

    Reynolds' equation without circumferential flow, h = c (1 + eps cos th), integrated over
    the film 0 < th < pi (half-Sommerfeld):
      F_r = k [2 eps^2 |W| / (1-eps^2)^2 + pi (1 + 2 eps^2) eps' / (2 (1-eps^2)^(5/2))]
      F_t = k [pi eps W / (2 (1-eps^2)^(3/2)) + 2 eps eps' / (1-eps^2)^2],  k = eta R L^3 / c^2
    with W = (omega_journal + omega_bush)/2 - whirl rate.  F_r pushes the journal back
    towards the bush centre, F_t acts at +90 deg from the eccentricity in the sense of W.
    For W = omega/2 and eps' = 0 this is the paper's F_e, F_o with eps = e / c.
    Returns (F_r, F_t)."""
    k = viscosity * radius * land_width**3 / clearance**2
    one = 1.0 - eps * eps
    f_r = k * (2.0 * eps * eps * np.abs(omega_eff) / one**2
               + np.pi * (1.0 + 2.0 * eps * eps) * eps_dot / (2.0 * one**2.5))
    # for W < 0 the film lies on the other half (pi < th < 2 pi): the squeeze part of F_t flips too
    f_t = k * (np.pi * eps * omega_eff / (2.0 * one**1.5) + 2.0 * eps * eps_dot * np.sign(omega_eff) / one**2)
    return f_r, f_t


@register_jitable
def petroff_torque(viscosity, radius, land_width, clearance, eps, omega_rel):
    """Couette shear torque of an eccentric full film: T = 2 pi eta R^3 L dw / (c sqrt(1-eps^2))
    (Petroff's law with the eccentricity correction, Hamrock, Fundamentals of Fluid Film
    Lubrication, ch. 10).  Acts against the relative speed dw on the faster surface."""
    return 2.0 * np.pi * viscosity * radius**3 * land_width * omega_rel / (clearance * np.sqrt(1.0 - eps * eps))


@register_jitable
def churning_drag(vx, vy, mixture_density, drag_coefficient, diameter, length):
    """Oil-air drag on a roller moving through the mist at velocity v (eq. 16 restored):
    F = -1/2 rho_e C_D D l |v| v, so the power lost is 1/2 rho_e C_D D l |v|^3 (the paper's
    eq. 16 with its empirical exponent 1.95 -> 2 and the weight density nu/g -> rho_e)."""
    s = np.sqrt(vx * vx + vy * vy)
    k = -0.5 * mixture_density * drag_coefficient * diameter * length * s
    return k * vx, k * vy
