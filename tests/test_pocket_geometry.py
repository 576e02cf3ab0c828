"""Unit tests of contact_callbacks/pocket_geometry.py (V pocket and arc pocket)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from vpocket_crb.contact_callbacks import pocket_geometry as pg
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams

ALPHA, BETA = math.radians(40.0), math.radians(50.0)
SIGMA = 0.15e-3
R = 5.0e-3
RNG = np.random.default_rng(7)

# default cage ring: ro - rm = 62.23 - 60 = 2.23 mm, rm - ri = 60 - 57.23 = 2.77 mm
RM, RO, RI = 60.0e-3, 62.23e-3, 57.23e-3
R_ARC = R + SIGMA
LIM_OUT = math.asin((RO - RM) / R_ARC)
LIM_IN = math.asin((RM - RI) / R_ARC)


def gaps(s_t, s_r, alpha=ALPHA, beta=BETA, sigma=SIGMA):
    g, n = pg.v_pocket_gaps(s_t, s_r, alpha, beta, sigma)
    return np.asarray(g), np.asarray(n)


def arc(s_t, s_r, side, lim_out=LIM_OUT, lim_in=LIM_IN):
    return pg.arc_wall(s_t, s_r, side, R, SIGMA, lim_out, lim_in)


def test_arc_limits_match_derived():
    d = derive(BearingParams())
    assert d.arc_limit_outer_rad == pytest.approx(LIM_OUT, rel=1e-12)
    assert d.arc_limit_inner_rad == pytest.approx(LIM_IN, rel=1e-12)
    # asin(2.23/5.15) = 25.66 deg, asin(2.77/5.15) = 32.54 deg
    assert math.degrees(LIM_OUT) == pytest.approx(25.66, abs=0.01)
    assert math.degrees(LIM_IN) == pytest.approx(32.54, abs=0.01)


# --------------------------------------------------------------------------- V pocket
class TestVPocket:
    def test_normals_are_unit_and_as_documented(self):
        sa, ca, sb, cb = math.sin(ALPHA), math.cos(ALPHA), math.sin(BETA), math.cos(BETA)
        expected = ((sa, ca), (sb, -cb), (-sa, ca), (-sb, -cb))
        normals = pg.v_wall_normals(ALPHA, BETA)
        for (nt, nr), (et, er) in zip(normals, expected, strict=True):
            assert math.hypot(nt, nr) == pytest.approx(1.0, abs=1e-15)
            assert (nt, nr) == pytest.approx((et, er), abs=1e-15)
        for a in np.radians([1.0, 17.0, 45.0, 63.0, 89.0]):
            for nt, nr in pg.v_wall_normals(a, 0.5 * a):
                assert nt * nt + nr * nr == pytest.approx(1.0, abs=1e-15)

    def test_wall_sides(self):
        # a, b leading (n_t > 0); c, d trailing; a, c outer (n_r > 0); b, d inner
        (at, ar), (bt, br), (ct, cr), (dt, dr) = pg.v_wall_normals(ALPHA, BETA)
        assert at > 0 and bt > 0 and ct < 0 and dt < 0
        assert ar > 0 and cr > 0 and br < 0 and dr < 0

    def test_centred_roller(self):
        g, n = gaps(0.0, 0.0)
        np.testing.assert_allclose(g, SIGMA, rtol=0, atol=1e-18)
        assert n.shape == (4, 2)

    def test_flat_wall_gap_hand(self):
        # n = (0.6, 0.8), s = (1e-4, -5e-5): s.n = 6e-5 - 4e-5 = 2e-5, h = 1.5e-4 - 2e-5
        assert pg.flat_wall_gap(1e-4, -5e-5, 0.6, 0.8, SIGMA) == pytest.approx(1.3e-4, rel=1e-12)

    def test_circumferential_shift_delta_z(self):
        # the paper's Delta Z: a shift x approaches walls a, b by x sin(alpha), x sin(beta)
        # and opens c, d by the same amounts
        for x in (1e-5, 5e-5, 1e-4):
            g, _ = gaps(x, 0.0)
            assert SIGMA - g[0] == pytest.approx(x * math.sin(ALPHA), rel=1e-12)
            assert SIGMA - g[1] == pytest.approx(x * math.sin(BETA), rel=1e-12)
            assert g[2] - SIGMA == pytest.approx(x * math.sin(ALPHA), rel=1e-12)
            assert g[3] - SIGMA == pytest.approx(x * math.sin(BETA), rel=1e-12)
        # contact with wall a after x = sigma / sin(alpha) = 0.15 / 0.6428 = 0.2334 mm
        x_c = SIGMA / math.sin(ALPHA)
        assert x_c == pytest.approx(0.2334e-3, rel=1e-3)
        assert gaps(x_c, 0.0)[0][0] == pytest.approx(0.0, abs=1e-18)

    def test_straight_pocket_limit(self):
        # phi -> 90 deg: flat radial walls, gap = sigma -/+ s_t, independent of s_r
        g, _ = gaps(4e-5, 1e-4, math.pi / 2, math.pi / 2)
        np.testing.assert_allclose(g, [SIGMA - 4e-5, SIGMA - 4e-5, SIGMA + 4e-5, SIGMA + 4e-5], atol=1e-18)

    def test_mirror_about_pitch_line_when_alpha_eq_beta(self):
        a = math.radians(35.0)
        s_t = RNG.uniform(-1e-4, 1e-4, 50)
        s_r = RNG.uniform(-1e-4, 1e-4, 50)
        g, n = gaps(s_t, s_r, a, a)
        gm, nm = gaps(s_t, -s_r, a, a)
        # s_r -> -s_r swaps a <-> b and c <-> d; normals mirror (n_t, n_r) -> (n_t, -n_r)
        perm = [1, 0, 3, 2]
        np.testing.assert_allclose(gm, g[perm], rtol=0, atol=1e-18)
        np.testing.assert_allclose(nm[:, 0], n[perm, 0], atol=1e-15)
        np.testing.assert_allclose(nm[:, 1], -n[perm, 1], atol=1e-15)
        # and it is not a symmetry when alpha != beta
        g2, _ = gaps(s_t, s_r)
        g2m, _ = gaps(s_t, -s_r)
        assert not np.allclose(g2m, g2[perm], rtol=0, atol=1e-9)

    @pytest.mark.parametrize("alpha_deg,beta_deg", [(40, 50), (20, 70), (60, 30), (45, 45)])
    def test_mirror_about_radial_line(self, alpha_deg, beta_deg):
        a, b = math.radians(alpha_deg), math.radians(beta_deg)
        s_t = RNG.uniform(-1e-4, 1e-4, 50)
        s_r = RNG.uniform(-1e-4, 1e-4, 50)
        g, n = gaps(s_t, s_r, a, b)
        gm, nm = gaps(-s_t, s_r, a, b)
        perm = [2, 3, 0, 1]  # a <-> c, b <-> d
        np.testing.assert_allclose(gm, g[perm], rtol=0, atol=1e-18)
        np.testing.assert_allclose(nm[:, 0], -n[perm, 0], atol=1e-15)
        np.testing.assert_allclose(nm[:, 1], n[perm, 1], atol=1e-15)

    def test_radial_positioning(self):
        # a purely radial travel s_r reaches walls a and c at sigma / cos(alpha) (outwards)
        # and b, d at sigma / cos(beta) (inwards): the V pocket positions the roller radially
        out = SIGMA / math.cos(ALPHA)  # 0.15 / 0.7660 = 0.1958 mm
        inn = SIGMA / math.cos(BETA)  # 0.15 / 0.6428 = 0.2334 mm
        assert out == pytest.approx(0.1958e-3, rel=1e-3)
        assert inn == pytest.approx(0.2334e-3, rel=1e-3)
        g, _ = gaps(0.0, out)
        assert g[0] == pytest.approx(0.0, abs=1e-18) and g[2] == pytest.approx(0.0, abs=1e-18)
        g, _ = gaps(0.0, -inn)
        assert g[1] == pytest.approx(0.0, abs=1e-18) and g[3] == pytest.approx(0.0, abs=1e-18)

    def test_gap_is_distance_to_the_wall_line(self):
        # independent construction: the wall is the line tangent to the circle of radius
        # r + sigma at the point (r + sigma) n; the roller surface is at distance r from s.
        for (nt, nr), gi in zip(pg.v_wall_normals(ALPHA, BETA), range(4), strict=True):
            p0 = np.array([nt, nr]) * (R + SIGMA)
            s = np.array([3e-5, -7e-5])
            dist_line = np.dot(p0 - s, np.array([nt, nr]))  # signed distance centre -> line
            assert gaps(s[0], s[1])[0][gi] == pytest.approx(dist_line - R, rel=1e-9)

    def test_paper_gamma_bug(self):
        # The paper's gamma_a = -[cos(k - alpha), sin(k - alpha)], gamma_c = [-cos(k + alpha),
        # sin(k + alpha)] with k = kappa_c + tau_i: at k = 0 both are (-cos a, sin a).
        k = 0.0
        gamma_a = np.array([-math.cos(k - ALPHA), -math.sin(k - ALPHA)])
        gamma_c = np.array([-math.cos(k + ALPHA), math.sin(k + ALPHA)])
        np.testing.assert_allclose(gamma_a, gamma_c, atol=1e-15)
        # ours: a and c are mirror images (n_t flips), distinct unless alpha = 0
        (at, ar), _, (ct, cr), _ = pg.v_wall_normals(ALPHA, BETA)
        assert math.hypot(at - ct, ar - cr) == pytest.approx(2 * math.sin(ALPHA), rel=1e-12)
        assert (at, ar) != pytest.approx((ct, cr))

    def test_vectorised(self):
        s_t = RNG.uniform(-1e-4, 1e-4, 26)
        s_r = RNG.uniform(-1e-4, 1e-4, 26)
        g, n = gaps(s_t, s_r)
        assert g.shape == (4, 26) and n.shape == (4, 2, 26)
        for i in range(26):
            gi, ni = gaps(float(s_t[i]), float(s_r[i]))
            np.testing.assert_allclose(g[:, i], gi, rtol=1e-15, atol=1e-20)
            np.testing.assert_allclose(n[:, :, i], ni, rtol=0, atol=0)
        np.testing.assert_allclose(np.hypot(n[:, 0], n[:, 1]), 1.0, atol=1e-15)

    def test_outline(self):
        segs = pg.v_pocket_outline(ALPHA, BETA, R, SIGMA, 1e-3)
        assert len(segs) == 4
        for seg, (nt, nr) in zip(segs, pg.v_wall_normals(ALPHA, BETA), strict=True):
            mid = seg.mean(axis=0)
            np.testing.assert_allclose(mid, np.array([nt, nr]) * (R + SIGMA), atol=1e-15)
            # the segment lies on the wall line (perpendicular to n) with half length extent
            d = seg[1] - seg[0]
            assert np.dot(d, [nt, nr]) == pytest.approx(0.0, abs=1e-15)
            assert np.linalg.norm(d) == pytest.approx(2e-3, rel=1e-12)


# --------------------------------------------------------------------------- arc pocket
class TestArcPocket:
    def test_centred(self):
        for side in (1.0, -1.0):
            g, nt, nr = arc(0.0, 0.0, side)
            assert g == pytest.approx(SIGMA, rel=1e-12)
            assert (nt, nr) == pytest.approx((side, 0.0), abs=1e-15)

    @pytest.mark.parametrize("side", [1.0, -1.0])
    def test_inside_span(self, side):
        # angle of s from the side's axis within [-lim_in, lim_out]: gap = sigma - |s|, n = s/|s|
        for ang in np.radians([-30.0, -10.0, 0.0, 12.0, 25.0]):
            for rho in (2e-5, 1e-4, 1.4e-4):
                s_t, s_r = side * rho * math.cos(ang), rho * math.sin(ang)
                g, nt, nr = arc(s_t, s_r, side)
                assert g == pytest.approx(SIGMA - rho, rel=1e-9)
                assert (nt, nr) == pytest.approx((s_t / rho, s_r / rho), abs=1e-12)

    @pytest.mark.parametrize("side", [1.0, -1.0])
    def test_beyond_span_distance_to_end_point(self, side):
        # end points of the arc: E = (side R cos lim, +R sin lim_out) and (.., -R sin lim_in)
        e_out = np.array([side * R_ARC * math.cos(LIM_OUT), R_ARC * math.sin(LIM_OUT)])
        e_in = np.array([side * R_ARC * math.cos(LIM_IN), -R_ARC * math.sin(LIM_IN)])
        for ang_deg, e in ((40.0, e_out), (89.0, e_out), (135.0, e_out), (-45.0, e_in), (-100.0, e_in)):
            ang = math.radians(ang_deg)
            rho = 1e-4
            s = np.array([side * rho * math.cos(ang), rho * math.sin(ang)])
            g, nt, nr = arc(s[0], s[1], side)
            dist = np.linalg.norm(e - s)
            assert g == pytest.approx(dist - R, rel=1e-9)
            np.testing.assert_allclose([nt, nr], (e - s) / dist, atol=1e-12)

    def test_continuity_across_span_limit(self):
        rho = 1.2e-4
        for side in (1.0, -1.0):
            for lim, sgn in ((LIM_OUT, 1.0), (LIM_IN, -1.0)):
                res = []
                for da in (-1e-9, 1e-9):
                    ang = sgn * (lim + da)
                    res.append(arc(side * rho * math.cos(ang), rho * math.sin(ang), side))
                (g0, t0, r0), (g1, t1, r1) = res
                assert abs(g1 - g0) < 1e-15
                assert math.hypot(t1 - t0, r1 - r0) < 1e-8

    def test_far_arc_continuous_when_pressed_against_other_side(self):
        # roller pushed towards the leading arc (s_t > 0) and crossing the pitch line: s points
        # away from the trailing arc (angle ~ pi from its axis), the nearest end point of the
        # trailing arc is the inner one (lim_in > lim_out) on both sides of s_r = 0
        s_t = 0.9 * SIGMA
        e_in = np.array([-R_ARC * math.cos(LIM_IN), -R_ARC * math.sin(LIM_IN)])
        res = [arc(s_t, s_r, -1.0) for s_r in (-1e-12, -0.0, 0.0, 1e-12)]
        for g, nt, nr in res:
            dist = np.linalg.norm(e_in - [s_t, 0.0])
            assert g == pytest.approx(dist - R, rel=1e-8)
            np.testing.assert_allclose([nt, nr], (e_in - [s_t, 0.0]) / dist, atol=1e-8)

    def test_normal_is_unit(self):
        s_t = RNG.uniform(-3e-3, 3e-3, 500)
        s_r = RNG.uniform(-3e-3, 3e-3, 500)
        for side in (1.0, -1.0):
            _, nt, nr = arc(s_t, s_r, side)
            np.testing.assert_allclose(np.hypot(nt, nr), 1.0, atol=1e-14)

    def test_mirror_symmetry_leading_trailing(self):
        s_t = RNG.uniform(-2e-4, 2e-4, 40)
        s_r = RNG.uniform(-2e-3, 2e-3, 40)
        g1, t1, r1 = arc(s_t, s_r, 1.0)
        g2, t2, r2 = arc(-s_t, s_r, -1.0)
        np.testing.assert_allclose(g1, g2, atol=1e-18)
        np.testing.assert_allclose(t1, -t2, atol=1e-14)
        np.testing.assert_allclose(r1, r2, atol=1e-14)

    def test_arc_gap_never_below_true_distance(self):
        # the closest point of the clipped arc: the gap is never more than the distance to any
        # sampled arc point minus r (and equals the minimum of those)
        angles = np.linspace(-LIM_IN, LIM_OUT, 20001)
        pts = np.stack([R_ARC * np.cos(angles), R_ARC * np.sin(angles)], axis=1)
        for _ in range(30):
            s = RNG.uniform(-1e-3, 1e-3, 2)
            g, _, _ = arc(s[0], s[1], 1.0)
            d_min = np.min(np.linalg.norm(pts - s, axis=1)) - R
            assert g == pytest.approx(d_min, abs=1e-10)

    def test_no_radial_positioning_within_v_travel(self):
        """A roller moved radially (s_t = 0) does not meet the arcs within the radial travel
        at which the V pocket already holds it: its gap is the distance to the arc's end
        point, which stays far above zero, whereas the V walls close at sigma / cos(alpha)."""
        v_out = SIGMA / math.cos(ALPHA)
        v_in = SIGMA / math.cos(BETA)
        e_out = np.array([R_ARC * math.cos(LIM_OUT), RO - RM])
        for s_r in np.linspace(0.0, v_out, 11):
            g, _, _ = arc(0.0, s_r, 1.0)
            if s_r > 0:  # straight up from the centre is beyond the span: the end point rules
                assert g == pytest.approx(np.linalg.norm(e_out - [0.0, s_r]) - R, rel=1e-9)
            assert g >= np.linalg.norm(e_out - [0.0, v_out]) - R - 1e-15
            assert g > 0.3 * SIGMA
        # inwards the margin is smaller: at s_r = -sigma/cos(beta) = -0.2334 mm the inner end
        # point (4.342, -2.77) mm is sqrt(4.342^2 + 2.537^2) - 5 = 0.0286 mm away
        e_in = np.array([R_ARC * math.cos(LIM_IN), -(RM - RI)])
        assert np.linalg.norm(e_in - [0.0, -v_in]) - R == pytest.approx(0.0286e-3, rel=0.02)
        for s_r in np.linspace(0.0, v_in, 11):
            for side in (1.0, -1.0):
                g, _, _ = arc(0.0, -s_r, side)
                assert g >= np.linalg.norm(e_in - [0.0, -v_in]) - R - 1e-15
                assert g > 0.15 * SIGMA
        assert gaps(0.0, v_out)[0][0] == pytest.approx(0.0, abs=1e-18)

    def test_radial_travel_to_arc_edge(self):
        # beyond the V travel the arc edges do stop the roller, because the pocket opening at
        # the cage surface, 2 R_arc cos(lim) = 2 sqrt(R_arc^2 - (ro - rm)^2) = 9.28 mm, is
        # narrower than the roller (10 mm): travel to contact s* = h - sqrt(r^2 - w^2),
        # h = ro - rm = 2.23 mm, w = R_arc cos(lim_out) = 4.642 mm  =>  s* = 0.373 mm (outwards)
        h, w = RO - RM, math.sqrt(R_ARC**2 - (RO - RM) ** 2)
        assert 2 * w == pytest.approx(9.284e-3, rel=1e-3)
        s_star = h - math.sqrt(R**2 - w**2)
        assert s_star == pytest.approx(0.373e-3, rel=2e-3)
        assert arc(0.0, s_star, 1.0)[0] == pytest.approx(0.0, abs=1e-15)
        assert arc(0.0, s_star, -1.0)[0] == pytest.approx(0.0, abs=1e-15)
        assert s_star > 1.8 * SIGMA / math.cos(ALPHA)
        # inwards: h = 2.77 mm, w = 4.342 mm  =>  s* = 0.290 mm
        h, w = RM - RI, math.sqrt(R_ARC**2 - (RM - RI) ** 2)
        s_star_in = h - math.sqrt(R**2 - w**2)
        assert s_star_in == pytest.approx(0.290e-3, rel=5e-3)
        assert arc(0.0, -s_star_in, 1.0)[0] == pytest.approx(0.0, abs=1e-15)
        assert s_star_in > 1.2 * SIGMA / math.cos(BETA)

    def test_vectorised(self):
        s_t = RNG.uniform(-2e-4, 2e-4, 26)
        s_r = RNG.uniform(-5e-4, 5e-4, 26)
        g, nt, nr = arc(s_t, s_r, 1.0)
        assert g.shape == nt.shape == nr.shape == (26,)
        for i in range(26):
            gi, ti, ri = arc(float(s_t[i]), float(s_r[i]), 1.0)
            assert g[i] == pytest.approx(gi, rel=1e-14, abs=1e-20)
            assert nt[i] == pytest.approx(ti, rel=1e-14, abs=1e-16)
            assert nr[i] == pytest.approx(ri, rel=1e-14, abs=1e-16)


def test_numba_compiled_geometry_agrees():
    numba = pytest.importorskip("numba")

    @numba.njit
    def kernel(s_t, s_r):
        g = pg.flat_wall_gap(s_t, s_r, math.sin(0.7), math.cos(0.7), SIGMA)
        a = pg.arc_wall(s_t, s_r, 1.0, R, SIGMA, LIM_OUT, LIM_IN)
        return g, a[0], a[1], a[2]

    for s in ((0.0, 0.0), (1e-4, 3e-4), (-5e-5, -1e-4)):
        np.testing.assert_allclose(kernel(*s), kernel.py_func(*s), rtol=1e-13, atol=1e-19)


# --------------------------------------------------------------------------- arc film geometry
def arc_film(s_t, s_r, side):
    return pg.arc_wall_film(s_t, s_r, side, R, SIGMA, LIM_OUT, LIM_IN)


def _normal_gap(phi, s, side):
    """Gap along the arc's normal at angle phi (from the side's axis): R_a minus the distance from
    the pocket centre to the roller surface along that ray."""
    u = np.array([side * math.cos(phi), math.sin(phi)])
    us = u @ s
    return R_ARC - (us + math.sqrt(R * R - s @ s + us * us))


class TestArcFilm:
    SPAN = R_ARC * (LIM_OUT + LIM_IN)

    @pytest.mark.parametrize("side", [1.0, -1.0])
    def test_gap_and_normal_are_arc_wall(self, side):
        s_t = RNG.uniform(-3e-4, 3e-4, 60)
        s_r = RNG.uniform(-4e-4, 4e-4, 60)
        a = arc(s_t, s_r, side)
        b = arc_film(s_t, s_r, side)
        for k in range(3):
            np.testing.assert_array_equal(a[k], b[k])
        # the two extents add up to the whole arc; both >= 0
        np.testing.assert_allclose(b[3] + b[4], self.SPAN, rtol=1e-14)
        assert np.all(b[3] >= 0) and np.all(b[4] >= 0)

    @pytest.mark.parametrize("side", [1.0, -1.0])
    def test_extents_along_the_contact_tangent(self, side):
        # inside the span: moving the contact point along t = e_z x n = (n_r, -n_t) walks along the
        # arc towards the end at span_plus; the leading arc's +t runs to the inner end
        for ang_deg, rho in ((10.0, 1e-4), (-25.0, 1.2e-4), (20.0, 0.5e-4)):
            ang = math.radians(ang_deg)
            s = np.array([side * rho * math.cos(ang), rho * math.sin(ang)])
            g, nt, nr, sp, sm, slope, _ = arc_film(s[0], s[1], side)
            assert slope == pytest.approx(0.0, abs=1e-15)
            e_pt = s + (g + R) * np.array([nt, nr])  # the minimum-film point on the arc
            t = np.array([nr, -nt])
            step = R_ARC * 1e-4
            moved = e_pt + step * t
            ang_moved = math.atan2(moved[1], side * moved[0])
            to_inner, to_outer = R_ARC * (ang + LIM_IN), R_ARC * (LIM_OUT - ang)
            if ang_moved < ang:  # +t goes to the inner end
                assert sp == pytest.approx(to_inner, rel=1e-12) and sm == pytest.approx(to_outer, rel=1e-12)
            else:
                assert sp == pytest.approx(to_outer, rel=1e-12) and sm == pytest.approx(to_inner, rel=1e-12)
            assert (ang_moved < ang) == (side > 0)

    @pytest.mark.parametrize("side", [1.0, -1.0])
    @pytest.mark.parametrize("rho, ang_deg", [(1e-4, 10.0), (1.4e-4, -20.0), (2e-4, 40.0), (2.5e-4, 70.0),
                                              (2e-4, -60.0), (1e-4, 170.0), (1.5e-4, -150.0)])
    def test_slope_and_curvature_of_the_film(self, side, rho, ang_deg):
        # g and h'' of the gap along the arc from the minimum-film point into the arc, against a
        # polynomial fit of the gap along the arc's normal (independent geometry)
        ang = math.radians(ang_deg)
        s = np.array([side * rho * math.cos(ang), rho * math.sin(ang)])
        g, nt, nr, sp, sm, slope, curv = arc_film(s[0], s[1], side)
        ang_c = math.atan2(s[1] + (g + R) * nr, side * (s[0] + (g + R) * nt))
        into = 1.0 if ang_c < LIM_OUT - 1e-12 else -1.0  # the arc continues towards +angle unless at lim_out
        beyond = not (-LIM_IN < ang < LIM_OUT)
        x = np.linspace(0.0, 4e-5, 41) if beyond else np.linspace(-2e-5, 2e-5, 41)
        h = np.array([_normal_gap(ang_c + into * xi / R_ARC, s, side) for xi in x])
        c2, c1, c0 = np.polyfit(x, h, 4)[2:]
        # the normal gap at the minimum is the closest distance to O(e^2 sin^2 D / r)
        assert c0 == pytest.approx(g, rel=1e-3, abs=1e-9)
        assert slope == pytest.approx(c1, abs=1e-6 * max(1.0, abs(c1)) + 1e-9)
        assert curv == pytest.approx(2.0 * c2, rel=1e-6, abs=1e-6)
        if beyond:
            assert min(sp, sm) == 0.0 and max(sp, sm) == pytest.approx(self.SPAN, rel=1e-14)
            assert slope > 0.0
        else:
            assert slope == pytest.approx(0.0, abs=1e-15)

    def test_equivalent_radius(self):
        # inside the span 1/R_eq = e (r + e)/(r R_a^2), e = sigma - h: at contact the conformal
        # 1/r - 1/R_a = sigma/(r R_a) (R_eq = r (r + sigma)/sigma = 171.7 mm), centred 0
        _, _, _, _, _, _, curv = arc_film(SIGMA, 0.0, 1.0)
        assert curv == pytest.approx(1.0 / R - 1.0 / R_ARC, rel=1e-12)
        assert 1.0 / curv == pytest.approx(R * (R + SIGMA) / SIGMA, rel=1e-12)
        assert 1.0 / curv == pytest.approx(0.17167, rel=1e-4)
        assert arc_film(0.0, 0.0, 1.0)[6] == 0.0
        e = 0.6 * SIGMA
        assert arc_film(-e, 0.0, -1.0)[6] == pytest.approx(e * (R + e) / (R * R_ARC**2), rel=1e-12)
        # flat limit: a wall at R_a -> infinity (sigma = R_a - r) recovers the plane, 1/R_eq = 1/r
        for big in (1.0, 1e3):
            sig = big - R
            g, _, _, _, _, slope, curv = pg.arc_wall_film(sig - 1e-5, 0.0, 1.0, R, sig, 0.5, 0.5)
            assert g == pytest.approx(1e-5, rel=1e-6 * big)
            assert curv * R == pytest.approx(1.0, abs=1.01 * R / big) and slope == 0.0  # 1 - r/R_a

    @pytest.mark.parametrize("side", [1.0, -1.0])
    def test_continuity_across_span_limit(self, side):
        rho = 1.45e-4
        for lim, sgn in ((LIM_OUT, 1.0), (LIM_IN, -1.0)):
            for da in (1e-7, 1e-9):
                res = []
                for d in (-da, da):
                    ang = sgn * (lim + d)
                    res.append(np.array(arc_film(side * rho * math.cos(ang), rho * math.sin(ang), side)))
                jump = np.abs(res[1] - res[0])
                assert jump[0] < 1e-15 and jump[5] < 0.05 * da and jump[6] < 1e-2 * da  # g ~ (e / R_a) D
                assert jump[3] < 2 * R_ARC * da + 1e-18 and jump[4] < 2 * R_ARC * da + 1e-18

    def test_pocket_law_continuous_across_span_limit(self):
        # geometry and conformal law together: the wall forces do not jump where the roller's
        # direction leaves the arc's span (the film changes from the parabola to the edge film)
        from vpocket_crb.contact_callbacks import laws

        rho = SIGMA - 6e-6
        for side in (1.0, -1.0):
            for u_sum in (30.0, -30.0):
                out = []
                for d in (-1e-9, 1e-9):
                    ang = LIM_OUT + d
                    g, _, _, sp, sm, slope, curv = arc_film(side * rho * math.cos(ang), rho * math.sin(ang), side)
                    out.append(np.array(laws.conformal_pocket_force(g, 0.0, u_sum, 40.0, 2.5e-6, 6.7e8, 1e8, 0.033,
                                                                    curv, slope, sp, sm, 7e-3, 0.16, math.pi, 0.01)))
                np.testing.assert_allclose(out[1], out[0], rtol=1e-6, atol=1e-12)
                assert out[0][1] > 0.0


def test_numba_compiled_arc_film_agrees():
    numba = pytest.importorskip("numba")

    @numba.njit
    def kernel(s_t, s_r, side):
        return pg.arc_wall_film(s_t, s_r, side, R, SIGMA, LIM_OUT, LIM_IN)

    for s in ((0.0, 0.0), (1e-4, 3e-4), (-5e-5, -1e-4), (1.2e-4, 1e-5), (-2e-4, 2.5e-4)):
        for side in (1.0, -1.0):
            np.testing.assert_allclose(kernel(*s, side), kernel.py_func(*s, side), rtol=1e-12, atol=1e-19)
