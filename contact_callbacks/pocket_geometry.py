"""Pocket geometry in the pocket frame (docs/model.md §3).

The pocket frame has its origin at the pocket centre on the pitch circle; ``t`` points
along the circumference in the sense of rotation, ``r`` radially outwards.  A roller
centre at offset ``s = (s_t, s_r)`` has, to each wall, a gap and a unit normal ``n``
(pointing from the roller centre towards the wall, so the wall pushes the roller along
``-n``).

V pocket (Fig. 1): on each circumferential side a V of two flat walls.  Walls a (leading,
outer) and c (trailing, outer) are inclined at alpha to the pitch-circle tangent, walls b
(leading, inner) and d (trailing, inner) at beta.  A wall inclined at angle phi has its
normal at phi from the radial direction, so a circumferential shift x of the roller
approaches it by x sin(phi), as in the paper's Delta Z = x cos(psi) sin(alpha); phi -> 90 deg
is the flat radial wall of a straight pocket.  Every wall is at distance r + sigma from the
pocket centre, so a centred roller has the gap sigma to all four.

Arc pocket (the paper's "ordinary" pocket): on each side a circular arc of radius
r + sigma about the pocket centre, existing only across the cage ring's radial extent
(angles -lim_in .. +lim_out from the circumferential axis); beyond it the roller meets the
arc's edge.  The closest point of the clipped arc gives gap and normal in one formula.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable

WALLS = ("a", "b", "c", "d")


@register_jitable
def v_wall_normals(alpha, beta):
    """Unit normals (n_t, n_r) of walls a, b, c, d for inclination angles alpha, beta (rad).

    a: (+sin a, +cos a)  leading, outer     c: (-sin a, +cos a)  trailing, outer
    b: (+sin b, -cos b)  leading, inner     d: (-sin b, -cos b)  trailing, inner
    (The paper's gamma_a and gamma_c coincide when kappa_c + tau_i = 0; these do not.)
    """
    sa, ca, sb, cb = np.sin(alpha), np.cos(alpha), np.sin(beta), np.cos(beta)
    return ((sa, ca), (sb, -cb), (-sa, ca), (-sb, -cb))


@register_jitable
def flat_wall_gap(s_t, s_r, n_t, n_r, clearance):
    """Gap from a roller at offset s to the flat wall with normal n at distance r + sigma:
    h = sigma - s . n (the roller radius cancels)."""
    return clearance - (s_t * n_t + s_r * n_r)


@register_jitable
def arc_wall(s_t, s_r, side, radius, clearance, lim_out, lim_in):
    """Gap and normal to one arc wall of the ordinary pocket (side = +1 leading, -1 trailing).

    The arc has radius R = radius + clearance about the pocket centre and spans the angles
    [-lim_in, +lim_out] from the side's circumferential axis.  With E the point of the arc
    closest to the roller centre (the clipped direction of s), gap = |E - s| - radius and
    n = (E - s) / |E - s|; inside the span this is gap = sigma - |s|, n = s / |s|.
    Returns (gap, n_t, n_r)."""
    big_r = radius + clearance
    # "+ 0.0" turns -0.0 (side = -1, s_t = 0) into +0.0, else arctan2(0, -0) = pi; the angle
    # is wrapped into [mid - pi, mid + pi) about the span's middle so that clipping picks the
    # nearer end point also when s points away from the arc (ang near pi)
    mid = 0.5 * (lim_out - lim_in)
    ang = np.arctan2(s_r, side * s_t + 0.0)
    ang = (ang - mid + np.pi) % (2.0 * np.pi) - np.pi + mid
    ang_c = np.minimum(np.maximum(ang, -lim_in), lim_out)
    e_t = side * big_r * np.cos(ang_c)
    e_r = big_r * np.sin(ang_c)
    dt = e_t - s_t
    dr = e_r - s_r
    dist = np.sqrt(dt * dt + dr * dr)
    return dist - radius, dt / dist, dr / dist


def v_pocket_gaps(s_t, s_r, alpha, beta, clearance):
    """Gaps (4, ...) and normals (4, 2, ...) of walls a, b, c, d for roller offsets s."""
    normals = v_wall_normals(alpha, beta)
    gaps = np.array([flat_wall_gap(s_t, s_r, nt, nr, clearance) for nt, nr in normals])
    nvec = np.array([[nt * np.ones_like(np.asarray(s_t, float)), nr * np.ones_like(np.asarray(s_t, float))]
                     for nt, nr in normals])
    return gaps, nvec


def v_pocket_outline(alpha, beta, radius, clearance, extent):
    """Polyline points (t, r) of the four walls for drawing: each wall is drawn as a segment
    of the given half length around its tangent point with a centred roller."""
    segs = []
    big_r = radius + clearance
    for nt, nr in v_wall_normals(alpha, beta):
        p0 = np.array([nt, nr]) * big_r
        tang = np.array([-nr, nt])
        segs.append(np.array([p0 - extent * tang, p0 + extent * tang]))
    return segs
