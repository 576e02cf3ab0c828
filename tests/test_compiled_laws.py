"""The compiled scalar forms of the laws (numba overloads that skip pow, sqrt and division for
open contacts) give the values of the numpy forms, for open, touching and loaded contacts."""

import numba
import numpy as np
import pytest
from vpocket_crb.contact_callbacks import laws

K, C = 1.2e9, 3.0e7
DELTAS = np.array([-1e-5, -1e-12, 0.0, 1e-12, 3e-7, 2e-6, 4e-5])
RATES = np.array([-0.3, 0.0, 0.2])


@numba.njit
def _compiled_hertz(delta, rate):
    fn, fel = laws.hertz_forces(delta, rate, K, C)
    return (laws.hertz_lee_wang(delta, rate, K, C), laws.hertz_elastic_force(delta, K),
            laws.hertz_elastic_energy(delta, K), fn, fel)


@numba.njit
def _compiled_sign(force, u, v_reg):
    return laws.scaled_sign(force, u, v_reg), laws.positive_power(force, 1.5)


@pytest.mark.parametrize("rate", RATES)
def test_compiled_hertz_matches_numpy(rate):
    for d in DELTAS:
        got = _compiled_hertz(float(d), float(rate))
        want = (laws.hertz_lee_wang(d, rate, K, C), laws.hertz_elastic_force(d, K),
                laws.hertz_elastic_energy(d, K))
        assert got[0] == want[0] and got[1] == want[1] and got[2] == want[2]
        assert got[3] == want[0] and got[4] == want[1]
        if d <= 0.0:
            assert got[:3] == (0.0, 0.0, 0.0)
        else:  # K d^(10/9), the closed form
            assert got[1] == pytest.approx(K * d ** (10.0 / 9.0), rel=1e-15)


def test_compiled_scaled_sign_matches_numpy():
    for f in (0.0, 1e-9, 2.5, -3.0):
        for u in (-1.0, 0.0, 1e-4, 2.0):
            s, pw = _compiled_sign(f, u, 0.01)
            assert s == f * laws.regularised_sign(u, 0.01)
            assert pw == laws.positive_power(f, 1.5)
    # |scaled_sign| < |force|, the regularisation: u = v_reg gives 1/sqrt(2)
    assert _compiled_sign(2.0, 0.01, 0.01)[0] == pytest.approx(2.0 / np.sqrt(2.0), rel=1e-15)


@numba.njit
def _compiled_film(u_sum, gap, curvature, slope, span_plus, span_minus):
    return laws._conformal_film(u_sum, gap, curvature, slope, span_plus, span_minus)


@numba.njit
def _compiled_tuv(z):
    return laws._film_tuv(z)


def test_compiled_conformal_film_evaluates_one_form_with_the_blend_s_values():
    """The compiled scalar film evaluates only the form that applies (inside the span or at the wall's
    end; series or closed T, U, V; arctan or arctanh); the numpy form blends both with weights 0 and 1.
    Both give the same numbers, to the bit, on either side of every switch and on it."""
    cases = []
    for span_p, span_m in ((4e-3, 3e-3), (0.0, 5e-3), (6e-3, 0.0), (1e-9, 2e-3)):  # inside, edges, nearly edge
        for slope in (0.0, 2e-3, 5e-2):
            for curv in (0.0, 1.0, 25.0, 400.0):  # uniform film up to a tight conformal one, 1/m
                for gap in (2.5e-6, 8e-6, 4e-5):
                    for u in (-3.0, 0.0, 2.0):
                        cases.append((u, gap, curv, slope, span_p, span_m))
    for args in cases:
        got = _compiled_film(*args)
        want = laws._conformal_film(*(np.float64(a) for a in args))
        assert got[0] == want[0] and got[1] == want[1], args
    # T, U, V: series below |z| = 0.03, closed form above (arctan for z > 0, arctanh below), blend at it
    for z in (-0.9, -0.5, -0.0300001, -0.03, -0.01, 0.0, 0.02, 0.03, 0.0300001, 0.7, 40.0):
        got = _compiled_tuv(z)
        want = laws._film_tuv(np.float64(z))
        assert got == tuple(float(w) for w in want), z
    # and the closed form is what the definition says: T(z) = arctan(sqrt z)/sqrt z
    assert _compiled_tuv(0.7)[0] == pytest.approx(np.arctan(np.sqrt(0.7)) / np.sqrt(0.7), rel=1e-15)
    assert _compiled_tuv(-0.5)[0] == pytest.approx(np.arctanh(np.sqrt(0.5)) / np.sqrt(0.5), rel=1e-15)


@numba.njit
def _compiled_integrals(beta, gamma):
    return laws._film_integrals(beta, gamma)


def test_compiled_film_integrals_match_the_blend_on_both_sides_of_the_switch():
    """K1..N3 by the regular form (|D| < P^2 / 2) or the reduction (beyond), compiled one at a time,
    equal the numpy form that blends both, to the bit; and K1 = Int dxi / Q by quadrature."""
    for beta in (0.0, 0.3, 2.0):
        p2 = (2.0 + beta) ** 2
        for gamma in (-0.2, 0.0, 0.05, 1.0, 30.0, (beta * beta + 0.5 * p2) / 4.0):  # the last: |D| = P^2 / 2
            got = _compiled_integrals(beta, gamma)
            want = laws._film_integrals(np.float64(beta), np.float64(gamma))
            assert got == tuple(float(w) for w in want), (beta, gamma)
            xi = np.linspace(0.0, 1.0, 20001)
            q = 1.0 + beta * xi + gamma * xi * xi
            assert got[0] == pytest.approx(np.trapezoid(1.0 / q, xi), rel=1e-8)
