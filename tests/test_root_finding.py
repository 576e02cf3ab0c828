"""The start's root finder against scipy.optimize.brentq, whose iteration it reproduces: the same
float for the same function and bracket, on functions that exercise every branch (secant, inverse
quadratic, bisection, the minimum step), and the same refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start import initial_state
from vpocket_crb.models.start.root_finding import brent_root

FUNCTIONS = {
    "cubic": (lambda x: (x - 0.3) * (x + 1.7) * (x - 2.9), -1.0, 1.0),
    "steep exponential": (lambda x: math.expm1(40.0 * (x - 0.123)), -1.0, 2.0),
    "flat away from the root": (lambda x: math.tanh(30.0 * (x - 0.5)) + 1e-3 * x, 0.0, 1.3),
    "sign step": (lambda x: -1.0 if x < math.pi / 7 else 1.0, 0.0, 1.0),
    "cosine": (math.cos, 1.0, 3.0),
    "root at the left end": (lambda x: x * (x + 3.0), 0.0, 1.0),
    "root at the right end": (lambda x: x - 2.0, -5.0, 2.0),
    "hertz-like": (lambda x: 5e9 * max(x, 0.0) ** (10 / 9) - 120.0, -1e-4, 1e-4),
    # at the coarse tolerances a trial step falls between 3 |half bracket| - tol and 3 |half bracket|
    "weak cubic": (lambda x: 0.0044 * (x - 1.74) * (x - 0.25) * (x + 1.18) + 0.01 * x, -3.5, 4.0),
}


@pytest.mark.parametrize("name", sorted(FUNCTIONS))
@pytest.mark.parametrize(("xtol", "rtol"), [(2e-12, 8.9e-16), (1e-15, 8.9e-16), (1e-6, 8.9e-16), (0.05, 8.9e-16),
                                            (1e-12, 1e-3), (0.2, 0.1)])
def test_same_root_as_scipy(name: str, xtol: float, rtol: float) -> None:
    f, a, b = FUNCTIONS[name]
    assert brent_root(f, a, b, xtol=xtol, rtol=rtol) == brentq(f, a, b, xtol=xtol, rtol=rtol)
    assert brent_root(f, b, a, xtol=xtol, rtol=rtol) == brentq(f, b, a, xtol=xtol, rtol=rtol)


@settings(max_examples=300, deadline=None)
@given(roots=st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=4), scale=st.floats(1e-6, 1e6),
       a=st.floats(-4.0, -3.5), b=st.floats(3.5, 4.0), xtol=st.sampled_from([2e-12, 1e-8, 1e-4, 1e-2, 0.3]),
       rtol=st.sampled_from([8.9e-16, 1e-6, 1e-2]))
def test_same_root_as_scipy_on_random_polynomials(roots: list[float], scale: float, a: float, b: float,
                                                  xtol: float, rtol: float) -> None:
    def f(x: float) -> float:
        return scale * math.prod(x - r for r in roots) + 0.01 * x

    if f(a) * f(b) > 0.0:
        b = -a if f(a) * f(-a) <= 0.0 else b
    if f(a) * f(b) > 0.0:
        return
    assert brent_root(f, a, b, xtol=xtol, rtol=rtol) == brentq(f, a, b, xtol=xtol, rtol=rtol)


def test_refusals_match_scipy() -> None:
    f = lambda x: x * x + 1.0  # noqa: E731 - no root
    with pytest.raises(ValueError):
        brentq(f, -1.0, 1.0)
    with pytest.raises(ValueError, match="opposite signs"):
        brent_root(f, -1.0, 1.0)
    with pytest.raises(ValueError, match="xtol"):
        brent_root(math.sin, -1.0, 1.0, xtol=0.0)
    with pytest.raises(ValueError, match="rtol"):
        brent_root(math.sin, -1.0, 1.0, rtol=1e-17)
    with pytest.raises(ValueError, match="NaN"):
        brent_root(lambda x: math.nan if x > 0.5 else x - 0.7, 0.0, 1.0)
    with pytest.raises(RuntimeError, match="2 iterations"):
        brent_root(FUNCTIONS["cubic"][0], -1.0, 1.0, maxiter=2)
    with pytest.raises(RuntimeError):
        brentq(FUNCTIONS["cubic"][0], -1.0, 1.0, maxiter=2)


def test_same_last_estimate_when_neither_converges() -> None:
    """A ninth power is too flat for 100 iterations at the default tolerance: both give up, at the
    same estimate."""
    f = lambda x: (x - 0.5) ** 9  # noqa: E731
    root, info = brentq(f, 0.0, 1.3, full_output=True, disp=False)
    assert not info.converged
    with pytest.raises(RuntimeError, match=r"last estimate (\S+)\)") as err:
        brent_root(f, 0.0, 1.3)
    assert float(err.value.args[0].rsplit(" ", 1)[1].rstrip(")")) == root


@pytest.mark.parametrize("changes", [{}, {"operating__radial_load": 900.0, "operating__inner_speed_rpm": 12000.0},
                                     {"geometry__n_rollers": 8}, {"operating__radial_load": 0.0}])
def test_quasi_static_state_as_with_scipy(monkeypatch: pytest.MonkeyPatch, changes: dict) -> None:
    """The start's positions and speeds are those scipy's brentq gives, to the bit."""
    params = BearingParams().replace(**changes)
    d = derive(params)
    q0, v0, _ = initial_state.quasi_static_state(params, d, 1.0)
    monkeypatch.setattr(initial_state, "brent_root", lambda f, a, b, xtol: brentq(f, a, b, xtol=xtol))
    q1, v1, _ = initial_state.quasi_static_state(params, d, 1.0)
    assert np.array_equal(q0, q1) and np.array_equal(v0, v1)


def test_case_imports_no_scipy_optimize() -> None:
    """A case's modules leave scipy.optimize out (it costs about 0.8 s to import)."""
    import subprocess
    import sys

    code = ("import sys, vpocket_crb.commands.case, vpocket_crb.models.run.case, "
            "vpocket_crb.models.run.steady_start, "
            "vpocket_crb.models.engines.exudyn_model, vpocket_crb.models.start.initial_state; "
            "print('scipy.optimize' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
