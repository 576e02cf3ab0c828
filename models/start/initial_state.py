"""Initial state: rollers seated by centrifugal force, the inner ring at its quasi-static
load position, rollers and cage at a chosen fraction of the epicyclic speeds."""

from __future__ import annotations

import math

import numpy as np
from vpocket_crb.contact_callbacks.laws import hertz_elastic_force
from vpocket_crb.models.params.derived import Derived
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.root_finding import brent_root


def _roller_radius(psi: float, u: float, d: Derived, f_cf: float) -> tuple[float, float]:
    """Radial position rho of a roller at angle psi with the inner ring moved down by u,
    from Q_out = Q_in + F_cf (inner and outer contacts in series); returns (rho, Q_in)."""
    r = d.roller_radius_m
    k = d.stiffness_raceway_N_m10_9
    r_out = 0.5 * d.outer_raceway_diameter_m
    r_in = 0.5 * d.inner_raceway_diameter_m

    def q(delta: float) -> float:
        return float(hertz_elastic_force(delta, k))

    def balance(rho: float) -> float:
        d_in = r_in + r - (rho + u * math.sin(psi))
        return q(rho + r - r_out) - q(d_in) - f_cf

    lo = r_out - r - 1e-3
    hi = r_out - r + 1e-3
    rho = brent_root(balance, lo, hi, xtol=1e-15)
    return rho, q(r_in + r - (rho + u * math.sin(psi)))


def quasi_static_state(p: BearingParams, d: Derived, speed_fraction: float = 1.0
                       ) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
    """Absolute coordinates q0 and velocities v0 of all nodes (ring, rollers, cage).

    The rollers sit at the pocket centres' angles, the ring is displaced (downwards) so that
    the inner contact forces carry the radial load and its weight; roller orbit and spin and
    cage speed are ``speed_fraction`` times the epicyclic values (centrifugal force too).

    Parameters
    ----------
    p : BearingParams
        The bearing and its operating point (SI).
    d : Derived
        Its derived data.
    speed_fraction : float
        Roller and cage speeds as a fraction / - of the epicyclic ones.

    Returns
    -------
    q0 : ndarray
        Coordinates [x / m, y / m, phi / rad] per node (inner ring, z rollers, cage), shape (3 (z + 2),).
    v0 : ndarray
        Velocities [vx, vy / (m/s), omega / (rad/s)] per node, same shape.
    info : dict of str to float
        ``inner_ring_drop_m``: the inner ring's downward displacement / m.

    Raises
    ------
    ValueError
        If a roller's or the ring's force balance has no root in its bracket (brent_root).
    """
    z = p.geometry.n_rollers
    w_c = speed_fraction * d.epicyclic_cage_speed_rad_s
    w_r = speed_fraction * d.epicyclic_roller_speed_rad_s
    f_cf = d.roller_mass_kg * w_c**2 * 0.5 * d.pitch_diameter_m
    load = p.operating.radial_load + d.inner_ring_mass_kg * p.operating.gravity
    psis = 2.0 * math.pi * np.arange(z) / z

    def ring_balance(u: float) -> float:
        total = 0.0
        for psi in psis:
            _, q_in = _roller_radius(psi, u, d, f_cf)
            total += -q_in * math.sin(psi)
        return total - load

    if load > 0.0:
        u = brent_root(ring_balance, -1e-4, 1e-3, xtol=1e-13)
    else:
        u = 0.0
    n = z + 2
    q0 = np.zeros(3 * n)
    v0 = np.zeros(3 * n)
    q0[1] = -u
    v0[2] = d.inner_speed_rad_s
    for j, psi in enumerate(psis):
        rho, _ = _roller_radius(psi, u, d, f_cf)
        k = 3 * (j + 1)
        q0[k] = rho * math.cos(psi)
        q0[k + 1] = rho * math.sin(psi)
        q0[k + 2] = 0.0
        v0[k] = -w_c * rho * math.sin(psi)
        v0[k + 1] = w_c * rho * math.cos(psi)
        v0[k + 2] = w_r
    v0[3 * (z + 1) + 2] = w_c
    return q0, v0, {"inner_ring_drop_m": u}
