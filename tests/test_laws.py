"""Unit tests of contact_callbacks/laws.py against hand or closed-form results.

Every reference number is built here from first principles (explicit arithmetic,
quadrature of the underlying film integrals, Reynolds' equation solved numerically),
never pasted back from the function under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq
from vpocket_crb.contact_callbacks import laws
from vpocket_crb.models.params.parameters import Raceway

RNG = np.random.default_rng(20240601)
N_ROLLERS = 26

# typical magnitudes of the pocket contact (SI)
K_POCKET = 4.0e9  # N / m^(10/9)
C_POCKET = 1.0e9 * 0.05
ETA = 0.033
R_ROLLER = 5.0e-3
L_ROLLER = 7.0e-3
THRESH = 2.5e-6
MU_N = 0.16
V_REG = 0.01


# --------------------------------------------------------------------------- Hertz
class TestHertzLeeWang:
    def test_hand_value(self):
        # K = 2e9, d = 1e-6 m, d' = 0.1 m/s, C = 1e8:
        # d^(10/9) = exp(10/9 * ln 1e-6) = 10^(-60/9) = 10^(-6.6667) = 2.1544e-7
        dn = 10.0 ** (-60.0 / 9.0)
        assert dn == pytest.approx(2.15443469e-7, rel=1e-8)
        expected = 2e9 * dn + 1e8 * dn * 0.1  # = 430.887 + 2.154 N
        assert laws.hertz_lee_wang(1e-6, 0.1, 2e9, 1e8) == pytest.approx(expected, rel=1e-12)
        assert expected == pytest.approx(433.04, rel=1e-4)

    def test_zero_and_negative_penetration(self):
        assert laws.hertz_lee_wang(0.0, 5.0, 2e9, 1e8) == 0.0
        assert laws.hertz_lee_wang(-1e-6, 5.0, 2e9, 1e8) == 0.0
        assert laws.hertz_lee_wang(-1e-6, -5.0, 2e9, 1e8) == 0.0

    def test_zero_speed_is_elastic(self):
        d = 3e-6
        assert laws.hertz_lee_wang(d, 0.0, 2e9, 1e8) == pytest.approx(2e9 * d ** (10 / 9), rel=1e-12)

    def test_no_pull_while_parting_fast(self):
        # K + C d' < 0 <=> d' < -K/C = -20 m/s: the undamped formula would pull
        d = 1e-6
        assert 2e9 + 1e8 * (-50.0) < 0
        assert laws.hertz_lee_wang(d, -50.0, 2e9, 1e8) == 0.0
        # parting slowly still pushes, reduced by the damping
        f = laws.hertz_lee_wang(d, -10.0, 2e9, 1e8)
        assert f == pytest.approx((2e9 - 1e9) * d ** (10 / 9), rel=1e-12)
        assert f > 0

    def test_approaching_increases_force(self):
        assert laws.hertz_lee_wang(1e-6, 1.0, 2e9, 1e8) > laws.hertz_lee_wang(1e-6, 0.0, 2e9, 1e8)

    def test_vectorised(self):
        d = RNG.uniform(-2e-6, 5e-6, N_ROLLERS)
        dd = RNG.uniform(-40.0, 40.0, N_ROLLERS)
        out = laws.hertz_lee_wang(d, dd, 2e9, 1e8)
        assert out.shape == (N_ROLLERS,)
        ref = np.array([laws.hertz_lee_wang(float(a), float(b), 2e9, 1e8) for a, b in zip(d, dd, strict=True)])
        np.testing.assert_allclose(out, ref, rtol=1e-14, atol=0)
        assert np.all(out >= 0.0)


class TestHertzElastic:
    def test_force_and_energy_hand(self):
        K, d = 3e9, 2e-6
        assert laws.hertz_elastic_force(d, K) == pytest.approx(K * d ** (10 / 9), rel=1e-12)
        # V = Int_0^d K x^(10/9) dx = K d^(19/9) / (19/9)
        v_quad, _ = quad(lambda x: K * x ** (10 / 9), 0.0, d, epsabs=0, epsrel=1e-12)
        assert laws.hertz_elastic_energy(d, K) == pytest.approx(v_quad, rel=1e-9)
        assert laws.hertz_elastic_energy(d, K) == pytest.approx(K * d ** (19 / 9) * 9 / 19, rel=1e-12)

    def test_energy_gradient_is_force(self):
        K = 3e9
        for d in (0.5e-6, 2e-6, 8e-6):
            h = 1e-6 * d
            grad = (laws.hertz_elastic_energy(d + h, K) - laws.hertz_elastic_energy(d - h, K)) / (2 * h)
            assert grad == pytest.approx(laws.hertz_elastic_force(d, K), rel=1e-7)

    def test_separated(self):
        assert laws.hertz_elastic_force(-1e-6, 3e9) == 0.0
        assert laws.hertz_elastic_energy(-1e-6, 3e9) == 0.0
        assert laws.hertz_elastic_force(0.0, 3e9) == 0.0
        assert laws.hertz_elastic_energy(0.0, 3e9) == 0.0

    def test_vectorised(self):
        d = RNG.uniform(-2e-6, 5e-6, N_ROLLERS)
        f = laws.hertz_elastic_force(d, 3e9)
        e = laws.hertz_elastic_energy(d, 3e9)
        assert f.shape == e.shape == (N_ROLLERS,)
        np.testing.assert_allclose(f, [laws.hertz_elastic_force(float(x), 3e9) for x in d], rtol=1e-14)
        np.testing.assert_allclose(e, [laws.hertz_elastic_energy(float(x), 3e9) for x in d], rtol=1e-14)


# --------------------------------------------------------------------------- friction
class TestRegularisedSign:
    def test_values(self):
        assert laws.regularised_sign(0.0, 0.01) == 0.0
        # u = v_reg: 1/sqrt(2)
        assert laws.regularised_sign(0.01, 0.01) == pytest.approx(1 / math.sqrt(2), rel=1e-12)
        # u = 3 v_reg: 3/sqrt(10)
        assert laws.regularised_sign(-0.03, 0.01) == pytest.approx(-3 / math.sqrt(10), rel=1e-12)
        assert laws.regularised_sign(100.0, 0.01) == pytest.approx(1.0, abs=1e-8)

    def test_odd_bounded_monotone(self):
        u = np.linspace(-1.0, 1.0, 2001)
        s = laws.regularised_sign(u, 0.01)
        np.testing.assert_allclose(s, -s[::-1], atol=1e-15)
        assert np.all(np.abs(s) < 1.0)
        assert np.all(np.diff(s) > 0)


class TestTraction:
    A, B, C, D = (Raceway().traction_A, Raceway().traction_B, Raceway().traction_C, Raceway().traction_D)

    def mu(self, u, v_reg=1e-6):
        return laws.traction_coefficient(u, self.A, self.B, self.C, self.D, v_reg)

    def test_zero_at_zero(self):
        assert self.A + self.D == 0.0  # the default curve starts at 0
        assert self.mu(0.0, 0.01) == 0.0

    def test_odd(self):
        u = np.linspace(0.0, 30.0, 301)
        np.testing.assert_allclose(self.mu(-u, 0.01), -self.mu(u, 0.01), rtol=0, atol=1e-15)

    def test_hand_value(self):
        # u = 1 m/s: (A + B) e^-C + D = 0.13 e^-2 + 0.03 = 0.13 * 0.135335 + 0.03 = 0.0475936
        assert self.mu(1.0) == pytest.approx(0.13 * math.exp(-2.0) + 0.03, rel=1e-9)
        assert self.mu(1.0) == pytest.approx(0.0475936, rel=1e-5)

    def test_peak(self):
        # d mu/du = [B - C (A + B u)] e^{-Cu} = 0  =>  u* = (B/C - A)/B = (0.08 + 0.03)/0.16 = 0.6875
        u_star = (self.B / self.C - self.A) / self.B
        assert u_star == pytest.approx(0.6875)
        # mu* = (B/C) e^{-C u*} + D = 0.08 e^{-1.375} + 0.03 = 0.05022
        mu_star = self.B / self.C * math.exp(-self.C * u_star) + self.D
        assert mu_star == pytest.approx(0.0502, abs=2e-4)
        u = np.linspace(0.0, 5.0, 50001)
        m = self.mu(u)
        assert u[np.argmax(m)] == pytest.approx(0.69, abs=0.01)
        assert m.max() == pytest.approx(0.050, abs=5e-4)
        assert self.mu(u_star) == pytest.approx(mu_star, rel=1e-9)

    def test_asymptote(self):
        assert self.mu(50.0) == pytest.approx(self.D, rel=1e-9)
        assert self.mu(-50.0) == pytest.approx(-self.D, rel=1e-9)

    def test_regularisation_continuous_when_a_plus_d_nonzero(self):
        # A + D = 0.05: the unregularised curve jumps by 0.1 at u = 0, the regularised one not
        a, b, c, d = 0.02, 0.1, 1.0, 0.03
        u = np.linspace(-1e-4, 1e-4, 2001)
        m = laws.traction_coefficient(u, a, b, c, d, 0.01)
        assert np.max(np.abs(np.diff(m))) < 1e-4
        assert laws.traction_coefficient(1.0, a, b, c, d, 1e-9) == pytest.approx(0.12 * math.exp(-1) + 0.03)

    def test_vectorised(self):
        u = RNG.uniform(-5, 5, N_ROLLERS)
        m = self.mu(u, 0.01)
        assert m.shape == (N_ROLLERS,)
        np.testing.assert_allclose(m, [self.mu(float(x), 0.01) for x in u], rtol=1e-14)


# --------------------------------------------------------------------------- hydrodynamics
def _martin_reynolds_load_factor() -> float:
    """Solve Reynolds' equation for a rigid cylinder on a plane, fully flooded inlet,
    Reynolds (Swift-Stieber) outlet p = dp/dx = 0.  With X = x / sqrt(2 R h0), H = 1 + X^2:
        dp/dx = 6 eta (u1 + u2) (h - h_e) / h^3
    and W/l = Int p dx = -Int x dp/dx dx = 12 eta (u1 + u2) R / h0 * (-I),
        I = Int_{-inf}^{X_e} X (H - H_e) / H^3 dX,  X_e from Int_{-inf}^{X_e} (H - H_e)/H^3 dX = 0.
    Returns -12 I, i.e. W h0 / (eta (u1 + u2) R l)."""

    def p_end(xe):
        he = 1 + xe * xe
        val, _ = quad(lambda x: (1 + x * x - he) / (1 + x * x) ** 3, -np.inf, xe, epsabs=1e-14)
        return val

    xe = brentq(p_end, 0.1, 1.0, xtol=1e-14)
    he = 1 + xe * xe
    i_val, _ = quad(lambda x: x * (1 + x * x - he) / (1 + x * x) ** 3, -np.inf, xe, epsabs=1e-14)
    assert xe == pytest.approx(0.475, abs=1e-3)  # Martin's outlet X_e = 0.475
    return -12.0 * i_val


class TestMartin:
    def test_martin_coefficient_from_reynolds(self):
        # 2.45 = 4.9 / 2: Martin's W/l = 4.9 eta U R / h with U = (u1 + u2)/2
        factor = _martin_reynolds_load_factor()
        assert factor == pytest.approx(2.45, rel=2e-3)
        u1, u2 = 3.0, 1.0
        W = laws.martin_load(ETA, u1 + u2, R_ROLLER, L_ROLLER, 4e-6)
        assert W == pytest.approx(factor * ETA * (u1 + u2) * R_ROLLER * L_ROLLER / 4e-6, rel=2e-3)

    def test_hand_value(self):
        # W = 4.9 eta U R l / h, U = (u1+u2)/2 = 2 m/s:
        # 4.9 * 0.033 * 2 * 5e-3 * 7e-3 / 4e-6 = 2.8297 N
        W = laws.martin_load(ETA, 4.0, R_ROLLER, L_ROLLER, 4e-6)
        assert W == pytest.approx(4.9 * 0.033 * 2.0 * 5e-3 * 7e-3 / 4e-6, rel=1e-12)
        assert W == pytest.approx(2.82975, rel=1e-5)

    def test_sign_and_zero_speed(self):
        assert laws.martin_load(ETA, 0.0, R_ROLLER, L_ROLLER, 4e-6) == 0.0
        assert laws.martin_load(ETA, -4.0, R_ROLLER, L_ROLLER, 4e-6) == laws.martin_load(
            ETA, 4.0, R_ROLLER, L_ROLLER, 4e-6)
        assert laws.martin_load(ETA, -4.0, R_ROLLER, L_ROLLER, 4e-6) > 0

    def test_inverse_gap(self):
        assert laws.martin_load(ETA, 4.0, R_ROLLER, L_ROLLER, 2e-6) == pytest.approx(
            2 * laws.martin_load(ETA, 4.0, R_ROLLER, L_ROLLER, 4e-6), rel=1e-12)


class TestCouette:
    def test_film_integral_by_quadrature(self):
        R, h0 = R_ROLLER, 3e-6
        integral, _ = quad(lambda x: 1.0 / (h0 + x * x / (2 * R)), -np.inf, np.inf, epsabs=0, epsrel=1e-12)
        assert integral == pytest.approx(math.pi * math.sqrt(2 * R / h0), rel=1e-9)
        # F = eta l du Int dx/h with coefficient pi (fully flooded)
        du = 2.5
        F = laws.couette_shear(ETA, L_ROLLER, R, h0, du, math.pi)
        assert F == pytest.approx(ETA * L_ROLLER * du * integral, rel=1e-9)

    def test_hand_value_and_sign(self):
        # 2R/h0 = 1e-2/4e-6 = 2500, sqrt = 50;  F = pi * 0.033 * 7e-3 * 1 * 50 = 0.036285 N
        F = laws.couette_shear(ETA, L_ROLLER, R_ROLLER, 4e-6, 1.0, math.pi)
        assert F == pytest.approx(math.pi * 0.033 * 7e-3 * 50.0, rel=1e-12)
        assert laws.couette_shear(ETA, L_ROLLER, R_ROLLER, 4e-6, -1.0, math.pi) == -F
        assert laws.couette_shear(ETA, L_ROLLER, R_ROLLER, 4e-6, 0.0, math.pi) == 0.0
        # coefficient 2 (the paper's eq. 5 reading) scales linearly
        assert laws.couette_shear(ETA, L_ROLLER, R_ROLLER, 4e-6, 1.0, 2.0) == pytest.approx(F * 2 / math.pi)


# --------------------------------------------------------------------------- pocket law
def _pocket(gap, gap_rate=0.0, u_sum=4.0, u_slide=1.5):
    return laws.pocket_force(gap, gap_rate, u_sum, u_slide, THRESH, K_POCKET, C_POCKET, ETA,
                             R_ROLLER, L_ROLLER, MU_N, math.pi, V_REG)


class TestPocketForce:
    def test_hydrodynamic_regime(self):
        # gap > threshold: only Martin load (at the gap) and Couette shear (at the gap)
        gap = 10e-6
        f_n, f_t, f_c = _pocket(gap, gap_rate=-0.3)
        assert f_c == 0.0
        assert f_n == pytest.approx(2.45 * ETA * 4.0 * R_ROLLER * L_ROLLER / gap, rel=1e-12)
        assert f_t == pytest.approx(math.pi * ETA * L_ROLLER * 1.5 * math.sqrt(2 * R_ROLLER / gap), rel=1e-12)

    def test_asperity_regime(self):
        # gap < threshold: d = threshold - gap = 1.5 um, d' = -gap_rate = 0.2 m/s
        gap, rate = 1.0e-6, -0.2
        d = THRESH - gap
        dn = d ** (10 / 9)
        f_c_ref = K_POCKET * dn + C_POCKET * dn * 0.2
        f_n_ref = f_c_ref + 2.45 * ETA * 4.0 * R_ROLLER * L_ROLLER / THRESH
        s = 1.5 / math.sqrt(1.5**2 + V_REG**2)
        f_t_ref = math.pi * ETA * L_ROLLER * 1.5 * math.sqrt(2 * R_ROLLER / THRESH) + MU_N * f_c_ref * s
        f_n, f_t, f_c = _pocket(gap, gap_rate=rate)
        assert f_c == pytest.approx(f_c_ref, rel=1e-12)
        assert f_n == pytest.approx(f_n_ref, rel=1e-12)
        assert f_t == pytest.approx(f_t_ref, rel=1e-12)

    def test_at_threshold(self):
        f_n, f_t, f_c = _pocket(THRESH, gap_rate=-1.0)
        assert f_c == 0.0
        assert f_n == pytest.approx(2.45 * ETA * 4.0 * R_ROLLER * L_ROLLER / THRESH, rel=1e-12)

    @pytest.mark.parametrize("gap_rate", [0.0, -0.5, 0.5])
    def test_continuous_at_threshold(self, gap_rate):
        at = _pocket(THRESH, gap_rate=gap_rate)
        jumps = []
        for eps in (1e-14, 1e-16, 1e-18):  # 4e-9 .. 4e-13 of the threshold
            below = _pocket(THRESH - eps, gap_rate=gap_rate)
            above = _pocket(THRESH + eps, gap_rate=gap_rate)
            # below: the asperity force is at most (K + C |rate|) eps^(10/9), friction mu times it;
            # above: Martin ~ 1/h and Couette ~ h^-1/2 change by at most eps/threshold relatively
            asp = (K_POCKET + C_POCKET * abs(gap_rate)) * eps ** (10 / 9)
            for i, bound in ((0, asp), (1, MU_N * asp)):  # normal and tangential
                assert abs(below[i] - at[i]) <= 1.01 * bound + 2 * abs(at[i]) * eps / THRESH + 1e-15
                assert abs(above[i] - at[i]) <= 2 * abs(at[i]) * eps / THRESH + 1e-15
            jumps.append([abs(below[i] - above[i]) for i in (0, 1)])
        # the jump vanishes with eps (no finite step hidden below the tolerance): the asperity
        # force K d^(10/9) and the Martin/Couette terms are all continuous at d = 0
        jumps = np.array(jumps)
        assert np.all(jumps[-1] < 1e-9 * np.abs(at[:2]))
        assert np.all(jumps[-1] < 0.1 * jumps[0])

    def test_monotone_in_gap(self):
        gaps = np.linspace(0.0, 20e-6, 401)
        f_n, _, _ = _pocket(gaps)
        assert np.all(np.diff(f_n) <= 0)

    def test_zero_speeds(self):
        # no entrainment, no sliding: only the asperity force, no friction at all
        f_n, f_t, f_c = _pocket(1e-6, 0.0, 0.0, 0.0)
        assert f_n == f_c == pytest.approx(K_POCKET * 1.5e-6 ** (10 / 9), rel=1e-12)
        assert f_t == 0.0
        f_n, f_t, f_c = _pocket(5e-6, 0.0, 0.0, 0.0)
        assert f_n == f_t == f_c == 0.0

    def test_signs(self):
        for u_sum in (-4.0, 4.0):
            for u_slide in (-1.5, 1.5):
                for gap in (1e-6, 8e-6):
                    f_n, f_t, f_c = _pocket(gap, 0.1, u_sum, u_slide)
                    assert f_n > 0 and f_c >= 0
                    assert np.sign(f_t) == np.sign(u_slide)
        # tangential force odd in the slide speed, normal force even in u_sum
        a = _pocket(1e-6, 0.1, 4.0, 1.5)
        b = _pocket(1e-6, 0.1, -4.0, -1.5)
        assert a[0] == b[0] and a[1] == -b[1]

    def test_no_pull_parting_fast(self):
        f_n, f_t, f_c = _pocket(1e-6, gap_rate=+1e3, u_sum=0.0, u_slide=0.0)
        assert f_c == 0.0 and f_n == 0.0

    def test_vectorised(self):
        gap = RNG.uniform(-1e-6, 8e-6, N_ROLLERS)
        rate = RNG.uniform(-1, 1, N_ROLLERS)
        us = RNG.uniform(-10, 10, N_ROLLERS)
        ud = RNG.uniform(-2, 2, N_ROLLERS)
        out = _pocket(gap, rate, us, ud)
        for arr in out:
            assert arr.shape == (N_ROLLERS,)
        for i in range(N_ROLLERS):
            ref = _pocket(float(gap[i]), float(rate[i]), float(us[i]), float(ud[i]))
            for k in range(3):
                assert out[k][i] == pytest.approx(ref[k], rel=1e-14, abs=0)


# --------------------------------------------------------------------------- conformal (arc) film
# A roller in the arc pocket: film h(x) = h + g x + c x^2 on each side of the minimum, over the
# arc's finite extent (docs/model.md §4.4).  References: Reynolds' equation integrated here with
# quad (pressure, outlet, load) and the Couette integral by quad, independently of the closed forms.
R_ARC = R_ROLLER + 0.15e-3
SPAN = R_ARC * (math.asin(2.23 / 5.15) + math.asin(2.77 / 5.15))  # 5.23 mm, the default arc
C_CONTACT = 1.0 / R_ROLLER - 1.0 / R_ARC  # 1/R_eq at contact: R_eq = r (r + sigma) / sigma
KW = dict(epsabs=0.0, epsrel=1e-11, limit=400)


def _reynolds_load_quad(h, g, c, x_a, x_b):
    """W / (eta (u1 + u2) l) of the film h(x) = h + g |x| + c x^2 on [x_a, x_b] (x_a <= 0 <= x_b,
    g only where the film is one-sided), entrained along +x, flooded (p = 0) at x_a, with the
    Swift-Stieber outlet (p = p' = 0) or p = 0 at x_b, whichever comes first:
        dp/dx = 6 eta (u1 + u2) (h - h_m) / h^3,  W = Int p dx  (nested quadrature)."""
    def film(x):
        return h + g * abs(x) + c * x * x

    def pend(xe, hm):
        return quad(lambda x: (film(x) - hm) / film(x) ** 3, x_a, xe, **KW)[0]

    x_min = min(max(0.0, x_a), x_b)
    if x_min <= x_a:  # minimum at the inlet: divergent film, cavitated at once
        return 0.0, None
    x_hi = x_b
    if x_b > x_min and pend(x_b, film(x_b)) < 0.0:  # Reynolds outlet inside the film
        x_hi = brentq(lambda xe: pend(xe, film(xe)), x_min + 1e-15, x_b, xtol=1e-16, rtol=1e-14)
        hm = film(x_hi)
    else:  # p = 0 at the end of the wall
        hm = (quad(lambda x: film(x) ** -2, x_a, x_b, **KW)[0] / quad(lambda x: film(x) ** -3, x_a, x_b, **KW)[0])

    def p(x):
        return 6.0 * quad(lambda s: (film(s) - hm) / film(s) ** 3, x_a, x, **KW)[0]

    return quad(p, x_a, x_hi, **KW)[0], (p, x_hi)


def _conformal(gap, curvature, slope, span_plus, span_minus, u_sum=4.0, u_slide=1.5):
    return (laws.conformal_film_load(ETA, u_sum, L_ROLLER, gap, curvature, slope, span_plus, span_minus),
            laws.conformal_couette_shear(ETA, L_ROLLER, gap, curvature, slope, span_plus, span_minus,
                                         u_slide, math.pi))


class TestConformalFilm:
    def test_martin_integral_is_the_reynolds_solution(self):
        # 12 Pi_inf = W h / (eta (u1+u2) R l) of the fully flooded rigid cylinder (Martin 2.4475;
        # MARTIN_COEFFICIENT = 2.45 is Martin's rounded 4.9 / 2)
        assert 12.0 * laws.MARTIN_INTEGRAL_INF == pytest.approx(_martin_reynolds_load_factor(), rel=1e-9)
        assert laws.martin_load_fraction(-math.pi / 2, math.pi / 2) == pytest.approx(1.0, abs=1e-15)
        assert math.tan(laws.reynolds_outlet(-math.pi / 2)) == pytest.approx(0.4751, abs=1e-4)

    @pytest.mark.parametrize("theta_in", [-1.5707, -1.3, -1.0, -0.6, -0.2, -0.02])
    def test_reynolds_outlet_root(self, theta_in):
        # p(theta_e) = 0 with h_m = h(theta_e): Int_{X_i}^{X_e} (H - H_e) / H^3 dX = 0
        xi = math.tan(theta_in)
        xe = math.tan(laws.reynolds_outlet(theta_in))
        he = 1.0 + xe * xe
        res = quad(lambda x: (1 + x * x - he) / (1 + x * x) ** 3, xi, xe, **KW)[0]
        scale = quad(lambda x: 1.0 / (1 + x * x) ** 2, xi, xe, **KW)[0]
        # one Newton step from a fitted start: |theta error| ~1e-8, the load is stationary in it
        assert abs(res) < 1e-7 * scale
        assert 0.0 < xe < 0.4752

    @pytest.mark.parametrize("gap", [2.5e-6, 1e-5, 4e-5, 1.2e-4])
    @pytest.mark.parametrize("l_in, l_out", [(2.6e-3, 2.6e-3), (4.1e-3, 1.1e-3), (0.8e-3, 4.4e-3), (5.0e-3, 0.2e-3),
                                             (0.3e-3, 4.9e-3), (5.23e-3, 1e-5)])
    def test_inside_span_equals_reynolds_quadrature(self, gap, l_in, l_out):
        curvature = C_CONTACT * (1.0 - gap / 0.15e-3)  # any curvature; the default arc's at this gap
        c = 0.5 * curvature
        w_ref, _ = _reynolds_load_quad(gap, 0.0, c, -l_in, l_out)
        couette_ref = quad(lambda x: 1.0 / (gap + c * x * x), -l_in, l_out, **KW)[0]
        # u_sum > 0 entrains along +t: the inlet is the -t side (span_minus)
        w, f = _conformal(gap, curvature, 0.0, l_out, l_in, u_sum=4.0, u_slide=1.5)
        norm = laws.MARTIN_COEFFICIENT / (12.0 * laws.MARTIN_INTEGRAL_INF)  # 2.45 / 2.4475
        assert w == pytest.approx(norm * w_ref * ETA * 4.0 * L_ROLLER, rel=1e-8)
        assert f == pytest.approx(ETA * L_ROLLER * 1.5 * couette_ref, rel=1e-10)
        # reversed entrainment: the inlet is the +t side; shear unchanged, odd in u_slide
        w_rev, f_rev = _conformal(gap, curvature, 0.0, l_in, l_out, u_sum=-4.0, u_slide=-1.5)
        assert w_rev == pytest.approx(w, rel=1e-12) and f_rev == pytest.approx(-f, rel=1e-12)

    def test_truncated_outlet_pressure_stays_positive(self):
        # a short outlet side ends the film before the Swift-Stieber point: p = 0 at the wall's
        # end, and the pressure does not go negative (no cavitation inside the film)
        gap, c = 1e-5, 0.5 * C_CONTACT
        w_ref, (p, x_hi) = _reynolds_load_quad(gap, 0.0, c, -4e-3, 0.2e-3)
        assert x_hi == 0.2e-3
        xs = np.linspace(-4e-3, 0.2e-3, 401)
        assert min(p(x) for x in xs) > -1e-9 * max(p(x) for x in xs)

    @pytest.mark.parametrize("gap, slope, curvature", [(2.5e-6, 0.01, 7.0), (1e-5, 0.035, 6.7), (3e-5, 0.003, 5.5),
                                                       (3e-4, 0.0255, -2.7), (1e-5, 0.0, 5.8)])
    def test_edge_film_equals_reynolds_quadrature(self, gap, slope, curvature):
        # roller beyond the span: the minimum is the arc's end, the film h + g x + c x^2 lies on
        # one side (the whole arc, SPAN); span_minus = 0 here
        c = 0.5 * curvature
        couette_ref = quad(lambda x: 1.0 / (gap + slope * x + c * x * x), 0.0, SPAN, **KW)[0]
        # entrained towards the end (u_sum < 0 along +t: the inlet is the +t side, the arc)
        w_ref, _ = _reynolds_load_quad(gap, slope, c, -SPAN, 0.0)
        w, f = _conformal(gap, curvature, slope, SPAN, 0.0, u_sum=-4.0, u_slide=1.5)
        norm = laws.MARTIN_COEFFICIENT / (12.0 * laws.MARTIN_INTEGRAL_INF)
        if curvature > 0:  # convergent all the way: the truncated film is the Reynolds solution
            assert w == pytest.approx(norm * w_ref * ETA * 4.0 * L_ROLLER, rel=1e-8)
        else:  # far arc (concave film): p = 0 at both ends, the law keeps the uncavitated film
            hm_num = quad(lambda x: (gap + slope * x + c * x * x) ** -2, 0, SPAN, **KW)[0]
            hm = hm_num / quad(lambda x: (gap + slope * x + c * x * x) ** -3, 0, SPAN, **KW)[0]
            w_trunc = 6.0 * quad(lambda x: x * (gap + slope * x + c * x * x - hm) / (gap + slope * x + c * x * x) ** 3,
                                 0.0, SPAN, **KW)[0]
            assert w == pytest.approx(norm * max(w_trunc, 0.0) * ETA * 4.0 * L_ROLLER, rel=1e-8, abs=1e-12)
        assert f == pytest.approx(ETA * L_ROLLER * 1.5 * couette_ref, rel=1e-10)
        # entrained away from the end: divergent film, no load; the shear does not care
        w_away, f_away = _conformal(gap, curvature, slope, SPAN, 0.0, u_sum=4.0, u_slide=1.5)
        assert w_away == 0.0 and f_away == pytest.approx(f, rel=1e-14)

    def test_flat_limit_is_the_v_wall_law(self):
        # flat unbounded wall: 1/R_eq = 1/r, g = 0, extents -> infinity: Martin and Couette with
        # R = r; the finite-extent deficits fall like (b / L)^2 (load) and b / L (shear)
        gap = 1e-5
        b = math.sqrt(2.0 * R_ROLLER * gap)
        w_flat = laws.martin_load(ETA, 4.0, R_ROLLER, L_ROLLER, gap)
        f_flat = laws.couette_shear(ETA, L_ROLLER, R_ROLLER, gap, 1.5, math.pi)
        for span in (1e-2, 1e-1, 1.0, 10.0):
            w, f = _conformal(gap, 1.0 / R_ROLLER, 0.0, span, span)
            # Couette: 2 arctan(L/b) / pi = 1 - 2 b / (pi L) + ...;  load: the pressure ahead of
            # an inlet at -L is O((b/L)^3), its load deficit O((b/L)^2)
            # next-order terms: measured 3.3e-4 relative at span 1e-2 m, falling as (b / L)^2
            assert abs(f / f_flat - 1.0) == pytest.approx(2.0 / math.pi * b / span, rel=1e-3)
            assert abs(w / w_flat - 1.0) < 2.5 * (b / span) ** 2  # measured 2.44-2.45 (b / L)^2
        # the pocket law as a whole
        a = laws.conformal_pocket_force(1e-6, -0.2, 4.0, 1.5, THRESH, K_POCKET, C_POCKET, ETA, 1.0 / R_ROLLER, 0.0,
                                        1e4, 1e4, L_ROLLER, MU_N, math.pi, V_REG)
        ref = _pocket(1e-6, gap_rate=-0.2)
        np.testing.assert_allclose(a, ref, rtol=2e-7)

    def test_conformal_load_and_shear_exceed_the_cylinder_on_plane(self):
        # near contact the arc's film (R_eq = r (r + sigma)/sigma = 172 mm over 5.2 mm of arc)
        # carries and shears far more than the cylinder-on-plane law with R = r
        assert 1.0 / C_CONTACT == pytest.approx(R_ROLLER * R_ARC / 0.15e-3, rel=1e-12)
        assert 1.0 / C_CONTACT == pytest.approx(0.17167, rel=1e-4)
        for gap in (THRESH, 1e-5):
            w, f = _conformal(gap, C_CONTACT, 0.0, 0.5 * SPAN, 0.5 * SPAN)
            assert w > 10.0 * laws.martin_load(ETA, 4.0, R_ROLLER, L_ROLLER, gap)
            assert f > 2.0 * laws.couette_shear(ETA, L_ROLLER, R_ROLLER, gap, 1.5, math.pi)
            # and stay below the unbounded conformal film (the arc's span bounds it)
            assert w < laws.martin_load(ETA, 4.0, 1.0 / C_CONTACT, L_ROLLER, gap)
            assert f < laws.couette_shear(ETA, L_ROLLER, 1.0 / C_CONTACT, gap, 1.5, math.pi)

    def test_uniform_film_of_a_centred_roller(self):
        # centred in the arc: the gap is sigma everywhere (curvature 0): no load, Couette span/h
        sigma = 0.15e-3
        w, f = _conformal(sigma, 0.0, 0.0, 2.3e-3, 2.9e-3)
        assert w < 1e-100  # (R_eq -> infinity is floored at b = 1e60 m)
        assert f == pytest.approx(ETA * L_ROLLER * 1.5 * 5.2e-3 / sigma, rel=1e-12)
        # and it is approached continuously as the curvature vanishes
        # (for small curvature the load of the nearly uniform film is proportional to it)
        w2, f2 = _conformal(sigma, 1e-6, 0.0, 2.3e-3, 2.9e-3)
        w3, _ = _conformal(sigma, 1e-5, 0.0, 2.3e-3, 2.9e-3)
        assert w2 == pytest.approx(0.1 * w3, rel=1e-6)  # measured 4.2e-7 (the quadratic term)
        assert f2 == pytest.approx(f, rel=2e-8)  # measured 7.8e-9

    def test_continuous_where_the_outlet_meets_the_wall_end(self):
        # the Swift-Stieber outlet x_e and the end of the outlet side: min(x_e, L_out), no step
        gap, curvature = 1e-5, C_CONTACT
        b = math.sqrt(gap / (0.5 * curvature))
        x_e = b * math.tan(laws.reynolds_outlet(-math.atan(4e-3 / b)))
        w0, _ = _conformal(gap, curvature, 0.0, x_e, 4e-3)
        for d in (1e-9, 1e-12):
            wa, _ = _conformal(gap, curvature, 0.0, x_e * (1 - d), 4e-3)
            wb, _ = _conformal(gap, curvature, 0.0, x_e * (1 + d), 4e-3)
            assert abs(wa - w0) < 10 * d * w0 and abs(wb - w0) < 10 * d * w0

    @pytest.mark.parametrize("u_sum", [4.0, -4.0])
    def test_continuous_at_the_span_limit(self, u_sum):
        # inside the span near its end (extent e -> 0, g = 0) vs at the end (extent 0, g -> 0)
        gap, curvature = 8e-6, C_CONTACT
        at = np.array(_conformal(gap, curvature, 0.0, SPAN, 0.0, u_sum=u_sum))
        for d in (1e-9, 1e-12):
            inside = np.array(_conformal(gap, curvature, 0.0, SPAN - d, d, u_sum=u_sum))
            beyond = np.array(_conformal(gap, curvature, 0.02 * d / 1e-9 * 1e-9, SPAN, 0.0, u_sum=u_sum))
            np.testing.assert_allclose(inside, at, rtol=1e-8 + 1e3 * d / SPAN, atol=1e-12)
            np.testing.assert_allclose(beyond, at, rtol=1e-8 + 1e3 * d / SPAN, atol=1e-12)

    @pytest.mark.parametrize("gap_rate", [0.0, -0.5, 0.5])
    def test_continuous_at_threshold(self, gap_rate):
        def f(gap):
            return np.array(laws.conformal_pocket_force(gap, gap_rate, 4.0, 1.5, THRESH, K_POCKET, C_POCKET, ETA,
                                                        C_CONTACT, 0.0, 3e-3, 2e-3, L_ROLLER, MU_N, math.pi, V_REG)[:2])
        at = f(THRESH)
        for eps in (1e-14, 1e-17):
            asp = (K_POCKET + C_POCKET * abs(gap_rate)) * eps ** (10 / 9)
            assert np.all(np.abs(f(THRESH - eps) - at) <= [1.01 * asp, 1.01 * MU_N * asp] + 1e-12 * at)
            assert np.all(np.abs(f(THRESH + eps) - at) <= 1e-12 * at + 10 * at * eps / THRESH)

    def test_pocket_force_regimes(self):
        # hydrodynamic regime: film only; asperity regime: Hertz + mu_n + film at the threshold
        film = _conformal(1e-5, C_CONTACT, 0.0, 3e-3, 2e-3)
        f_n, f_t, f_c = laws.conformal_pocket_force(1e-5, -0.3, 4.0, 1.5, THRESH, K_POCKET, C_POCKET, ETA, C_CONTACT,
                                                    0.0, 3e-3, 2e-3, L_ROLLER, MU_N, math.pi, V_REG)
        assert f_c == 0.0 and (f_n, f_t) == pytest.approx(film, rel=1e-14)
        gap, rate = 1e-6, -0.2
        dn = (THRESH - gap) ** (10 / 9)
        f_c_ref = K_POCKET * dn + C_POCKET * dn * 0.2
        w_th, f_th = _conformal(THRESH, C_CONTACT, 0.0, 3e-3, 2e-3)
        f_n, f_t, f_c = laws.conformal_pocket_force(gap, rate, 4.0, 1.5, THRESH, K_POCKET, C_POCKET, ETA, C_CONTACT,
                                                    0.0, 3e-3, 2e-3, L_ROLLER, MU_N, math.pi, V_REG)
        assert f_c == pytest.approx(f_c_ref, rel=1e-12)
        assert f_n == pytest.approx(f_c_ref + w_th, rel=1e-12)
        assert f_t == pytest.approx(f_th + MU_N * f_c_ref * 1.5 / math.hypot(1.5, V_REG), rel=1e-12)
        # couette_coefficient k scales the shear as k / pi (the paper's k = 2)
        f2 = laws.conformal_couette_shear(ETA, L_ROLLER, 1e-5, C_CONTACT, 0.0, 3e-3, 2e-3, 1.5, 2.0)
        assert f2 == pytest.approx(film[1] * 2.0 / math.pi, rel=1e-14)

    def test_vectorised_and_compiled(self):
        numba = pytest.importorskip("numba")
        n = N_ROLLERS
        gap = RNG.uniform(1e-6, 2e-4, n)
        curv = RNG.uniform(-3.0, 8.0, n)
        slope = RNG.uniform(0.0, 0.04, n) * (RNG.uniform(size=n) > 0.5)
        sp = RNG.uniform(0.0, SPAN, n)
        sm = np.where(slope > 0, 0.0, SPAN - sp)
        sp = np.where(slope > 0, SPAN, sp)
        us = RNG.uniform(-10, 10, n)
        ud = RNG.uniform(-2, 2, n)
        args = (gap, -0.1, us, ud, THRESH, K_POCKET, C_POCKET, ETA, curv, slope, sp, sm, L_ROLLER, MU_N, math.pi, V_REG)
        out = laws.conformal_pocket_force(*args)

        @numba.njit
        def kernel(g, u1, u2, c, s, a, b):
            return laws.conformal_pocket_force(g, -0.1, u1, u2, THRESH, K_POCKET, C_POCKET, ETA, c, s, a, b, L_ROLLER,
                                               MU_N, math.pi, V_REG)

        for i in range(n):
            ref = laws.conformal_pocket_force(float(gap[i]), -0.1, float(us[i]), float(ud[i]), THRESH, K_POCKET,
                                              C_POCKET, ETA, float(curv[i]), float(slope[i]), float(sp[i]),
                                              float(sm[i]), L_ROLLER, MU_N, math.pi, V_REG)
            jit = kernel(float(gap[i]), float(us[i]), float(ud[i]), float(curv[i]), float(slope[i]), float(sp[i]),
                         float(sm[i]))
            for k in range(3):
                assert out[k][i] == pytest.approx(ref[k], rel=1e-14, abs=0)
                assert jit[k] == pytest.approx(ref[k], rel=1e-12, abs=1e-300)
            assert np.isfinite(ref).all() and ref[0] >= 0.0


# --------------------------------------------------------------------------- guide land
def _short_bearing_quad(eps, eps_dot, W, eta, R, L, c):
    """Ocvirk short bearing from Reynolds' equation.

    d/dz (h^3/(12 eta) dp/dz) = (U/2) dh/dx + dh/dt, x = R th, h = c (1 + eps cos th),
    U/2 = W R (W = mean surface speed minus whirl), dh/dt = c eps' cos th:
        RHS = c (-eps W sin th + eps' cos th)
    p = 6 eta RHS (z^2 - L^2/4) / h^3, so Int_{-L/2}^{L/2} p dz = eta L^3 (eps W sin th - eps' cos th)
    / (c^2 (1 + eps cos th)^3) = P(th), kept where positive (pi-film 0 < th < pi).
    th = 0 is the widest gap; the journal is displaced towards th = pi (unit e = -x_th0).
    Pressure pushes the journal along -n(th) = -(cos th, sin th):
        F = -Int P (cos th, sin th) R dth.
    Restoring (against e): F_r = -F . e = F . x_th0 ... = -Int P cos th R dth (> 0);
    +90 deg from e in the sense of W is the direction th = 3 pi/2, (0, -1):
        F_t = +Int P sin th R dth."""

    def P(th):
        return eta * L**3 * (eps * W * math.sin(th) - eps_dot * math.cos(th)) / (c**2 * (1 + eps * math.cos(th)) ** 3)

    kw = dict(epsabs=0, epsrel=1e-12, limit=200)
    fr, _ = quad(lambda th: -P(th) * math.cos(th) * R, 0.0, math.pi, **kw)
    ft, _ = quad(lambda th: P(th) * math.sin(th) * R, 0.0, math.pi, **kw)
    return fr, ft


class TestShortBearing:
    eta, R, L, c = 0.033, 0.0570, 4e-3, 0.25e-3

    @pytest.mark.parametrize("eps", [0.05, 0.3, 0.6, 0.9, 0.98])
    @pytest.mark.parametrize("eps_dot", [0.0, 5.0, -5.0, 80.0])
    def test_against_quadrature(self, eps, eps_dot):
        W = 1200.0
        fr, ft = laws.short_bearing_forces(eps, eps_dot, W, self.eta, self.R, self.L, self.c)
        fr_q, ft_q = _short_bearing_quad(eps, eps_dot, W, self.eta, self.R, self.L, self.c)
        assert fr == pytest.approx(fr_q, rel=1e-8)
        assert ft == pytest.approx(ft_q, rel=1e-8)

    @pytest.mark.parametrize("eps", [0.1, 0.5, 0.8])
    def test_paper_eq8(self, eps):
        # journal (inner ring land) at omega, bush (cage) still, no whirl: W = omega/2
        omega = 24000 * 2 * math.pi / 60
        D_b, B, sb = 2 * self.R, self.L, self.c
        F_e = self.eta * D_b * omega * B**3 / (2 * sb**2) * eps**2 / (1 - eps**2) ** 2
        F_o = self.eta * D_b * omega * B**3 / (8 * sb**2) * math.pi * eps / (1 - eps**2) ** 1.5
        fr, ft = laws.short_bearing_forces(eps, 0.0, omega / 2, self.eta, self.R, self.L, self.c)
        assert fr == pytest.approx(F_e, rel=1e-12)
        assert ft == pytest.approx(F_o, rel=1e-12)

    def test_limits_and_signs(self):
        args = (self.eta, self.R, self.L, self.c)
        # centred, still: no force
        assert laws.short_bearing_forces(0.0, 0.0, 1000.0, *args) == (0.0, 0.0)
        assert laws.short_bearing_forces(0.5, 0.0, 0.0, *args) == (0.0, 0.0)
        # pure squeeze from the centre: restoring pi/2 k eps', no tangential force
        k = self.eta * self.R * self.L**3 / self.c**2
        fr, ft = laws.short_bearing_forces(0.0, 3.0, 0.0, *args)
        assert fr == pytest.approx(k * math.pi / 2 * 3.0, rel=1e-12)
        assert ft == 0.0
        # steady: restoring and tangential in the sense of W; F_r even, F_t odd in W
        fr1, ft1 = laws.short_bearing_forces(0.5, 0.0, 1000.0, *args)
        fr2, ft2 = laws.short_bearing_forces(0.5, 0.0, -1000.0, *args)
        assert fr1 > 0 and ft1 > 0
        assert fr2 == fr1 and ft2 == -ft1
        # approaching (eps' > 0) stiffens the film
        assert laws.short_bearing_forces(0.5, 1.0, 1000.0, *args)[0] > fr1

    def test_vectorised(self):
        eps = RNG.uniform(0, 0.95, N_ROLLERS)
        ed = RNG.uniform(-10, 10, N_ROLLERS)
        w = RNG.uniform(0, 2000, N_ROLLERS)
        fr, ft = laws.short_bearing_forces(eps, ed, w, self.eta, self.R, self.L, self.c)
        assert fr.shape == ft.shape == (N_ROLLERS,)
        for i in range(N_ROLLERS):
            a, b = laws.short_bearing_forces(float(eps[i]), float(ed[i]), float(w[i]),
                                             self.eta, self.R, self.L, self.c)
            assert fr[i] == pytest.approx(a, rel=1e-14) and ft[i] == pytest.approx(b, rel=1e-14)


class TestPetroff:
    def test_against_quadrature(self):
        # tau = eta R dw / h(th), T = Int tau R (L R dth), h = c (1 + eps cos th), full film
        eta, R, L, c, dw = 0.033, 0.057, 4e-3, 0.25e-3, 2000.0
        for eps in (0.0, 0.4, 0.9):
            T_q, _ = quad(lambda th, e=eps: eta * R * dw / (c * (1 + e * math.cos(th))) * R * L * R,
                          0, 2 * math.pi, epsabs=0, epsrel=1e-12)
            assert laws.petroff_torque(eta, R, L, c, eps, dw) == pytest.approx(T_q, rel=1e-9)

    def test_hand_value(self):
        # Petroff, eps = 0: 2 pi eta R^3 L dw / c = 2 pi 0.033 0.05^3 0.004 1000 / 2.5e-4
        T = laws.petroff_torque(0.033, 0.05, 4e-3, 2.5e-4, 0.0, 1000.0)
        assert T == pytest.approx(2 * math.pi * 0.033 * 0.05**3 * 0.004 * 1000 / 2.5e-4, rel=1e-12)
        assert T == pytest.approx(0.41469, rel=1e-4)
        assert laws.petroff_torque(0.033, 0.05, 4e-3, 2.5e-4, 0.0, -1000.0) == -T
        assert laws.petroff_torque(0.033, 0.05, 4e-3, 2.5e-4, 0.5, 0.0) == 0.0


class TestChurning:
    rho, cd, D, l = 9.79, 1.0, 10e-3, 7e-3

    def test_power_and_direction(self):
        for vx, vy in [(3.0, 4.0), (-60.0, 0.0), (0.0, -12.5), (20.0, -35.0)]:
            fx, fy = laws.churning_drag(vx, vy, self.rho, self.cd, self.D, self.l)
            v = math.hypot(vx, vy)
            power = -(fx * vx + fy * vy)
            assert power == pytest.approx(0.5 * self.rho * self.cd * self.D * self.l * v**3, rel=1e-12)
            # antiparallel to v: cross product zero, dot product negative
            assert abs(fx * vy - fy * vx) <= 1e-12 * math.hypot(fx, fy) * v
            assert fx * vx + fy * vy < 0
            assert math.hypot(fx, fy) == pytest.approx(0.5 * self.rho * self.cd * self.D * self.l * v**2)

    def test_hand_value(self):
        # |v| = 5: F = 1/2 9.79 1 0.01 0.007 25 = 0.0085663 N
        fx, fy = laws.churning_drag(3.0, 4.0, self.rho, self.cd, self.D, self.l)
        assert math.hypot(fx, fy) == pytest.approx(0.5 * 9.79 * 0.01 * 0.007 * 25, rel=1e-12)
        assert (fx, fy) == pytest.approx((-0.0085663 * 0.6, -0.0085663 * 0.8), rel=1e-4)

    def test_at_rest(self):
        assert laws.churning_drag(0.0, 0.0, self.rho, self.cd, self.D, self.l) == (0.0, 0.0)

    def test_vectorised(self):
        vx = RNG.uniform(-60, 60, N_ROLLERS)
        vy = RNG.uniform(-60, 60, N_ROLLERS)
        fx, fy = laws.churning_drag(vx, vy, self.rho, self.cd, self.D, self.l)
        assert fx.shape == fy.shape == (N_ROLLERS,)
        for i in range(N_ROLLERS):
            a, b = laws.churning_drag(float(vx[i]), float(vy[i]), self.rho, self.cd, self.D, self.l)
            assert fx[i] == pytest.approx(a, rel=1e-14) and fy[i] == pytest.approx(b, rel=1e-14)


# --------------------------------------------------------------------------- numba
def test_numba_compiled_laws_agree_with_python():
    """The same source compiled by numba (as in bearing_forces) gives the Python values."""
    numba = pytest.importorskip("numba")

    @numba.njit
    def kernel(gap, rate, us, ud, eps, eps_dot, w):
        f_n, f_t, f_c = laws.pocket_force(gap, rate, us, ud, THRESH, K_POCKET, C_POCKET, ETA,
                                          R_ROLLER, L_ROLLER, MU_N, math.pi, V_REG)
        fr, ft = laws.short_bearing_forces(eps, eps_dot, w, 0.033, 0.057, 4e-3, 2.5e-4)
        mu = laws.traction_coefficient(ud, -0.03, 0.16, 2.0, 0.03, V_REG)
        dx, dy = laws.churning_drag(us, ud, 9.79, 1.0, 0.01, 0.007)
        return f_n, f_t, f_c, fr, ft, mu, dx, dy

    for gap in (1e-6, THRESH, 6e-6):
        args = (gap, -0.1, 4.0, 1.5, 0.4, 2.0, 1000.0)
        jit = kernel(*args)
        py = kernel.py_func(*args)
        np.testing.assert_allclose(jit, py, rtol=1e-12, atol=0)


def test_short_bearing_mirror_symmetry_in_the_sense_of_rotation():
    """Reversing the mean surface speed W mirrors the film: F_r unchanged, F_t reversed
    (the squeeze part included, since the pi-film moves to the other half)."""
    from vpocket_crb.contact_callbacks.laws import short_bearing_forces
    for eps, eps_dot in ((0.3, 0.0), (0.5, 2.0), (0.8, -1.5)):
        fr_p, ft_p = short_bearing_forces(eps, eps_dot, 100.0, 0.03, 0.057, 0.004, 2.5e-4)
        fr_m, ft_m = short_bearing_forces(eps, eps_dot, -100.0, 0.03, 0.057, 0.004, 2.5e-4)
        assert fr_m == fr_p
        assert ft_m == -ft_p
