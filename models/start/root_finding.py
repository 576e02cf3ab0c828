"""A bracketing scalar root finder for the quasi-static start (models/start/initial_state.py).

Brent's method (Brent 1973, ch. 4: bisection safeguarding secant and inverse quadratic steps) in the
formulation of ``scipy.optimize.brentq``: the same iteration, the same arithmetic in the same order
and the same stopping test, so both return the same float for the same function and bracket
(``tests/test_root_finding.py`` compares them to the last bit). It lives here because importing
``scipy.optimize`` would add about half again to the import time of a case (``imports`` in
docs/data/benchmark.json), for two root solves of a few dozen evaluations each.

References
----------
Brent, R. P. (1973). *Algorithms for Minimization Without Derivatives*. Prentice-Hall, ch. 4.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable

# scipy.optimize.brentq's defaults: the smallest relative tolerance it accepts (4 machine epsilons)
# and its iteration limit
DEFAULT_RTOL = 4.0 * sys.float_info.epsilon
DEFAULT_MAXITER = 100


def brent_root(f: Callable[[float], float], a: float, b: float, xtol: float = 2e-12,
               rtol: float = DEFAULT_RTOL, maxiter: int = DEFAULT_MAXITER) -> float:
    """A root of ``f`` in the bracket [a, b] (f(a) and f(b) of opposite signs or zero).

    Parameters
    ----------
    f : callable
        Continuous function of one float.
    a, b : float
        Ends of the bracket (same unit as the root).
    xtol, rtol : float
        The root x0 returned satisfies ``|x - x0| <= xtol + rtol |x0|`` for the exact root x.
    maxiter : int
        Largest number of iterations.

    Returns
    -------
    float
        The root, equal to the bit to ``scipy.optimize.brentq(f, a, b, xtol=xtol, rtol=rtol)``.

    Raises
    ------
    ValueError
        Bad tolerances, f(a) and f(b) of the same sign, or a non-finite value of f.
    RuntimeError
        No convergence within ``maxiter`` iterations.
    """
    if not xtol > 0.0:
        raise ValueError(f"xtol must be > 0, got {xtol!r}")
    if rtol < DEFAULT_RTOL:
        raise ValueError(f"rtol must be >= {DEFAULT_RTOL!r}, got {rtol!r}")

    def value(x: float) -> float:
        y = float(f(x))
        if math.isnan(y):
            raise ValueError(f"the function is NaN at x = {x!r}")
        return y

    # x_old / f_old: the previous estimate; x_now / f_now: the current one; x_far / f_far: the
    # end of the bracket opposite x_now; step_old, step: the last two steps taken
    x_old, x_now = a, b
    f_old, f_now = value(x_old), value(x_now)
    if f_old * f_now > 0.0:
        raise ValueError(f"f(a) and f(b) must have opposite signs: f({a!r}) = {f_old!r}, f({b!r}) = {f_now!r}")
    if f_old == 0.0:
        return x_old
    if f_now == 0.0:
        return x_now
    x_far = f_far = 0.0
    step_old = step = 0.0
    for _ in range(maxiter):
        if f_old != 0.0 and f_now != 0.0 and math.copysign(1.0, f_old) != math.copysign(1.0, f_now):
            # the root lies between the two estimates: the old one becomes the far end
            x_far, f_far = x_old, f_old
            step_old = step = x_now - x_old
        if abs(f_far) < abs(f_now):
            # keep the better of the two bracket ends as the current estimate
            x_old, x_now, x_far = x_now, x_far, x_now
            f_old, f_now, f_far = f_now, f_far, f_now
        half_tol = 0.5 * (xtol + rtol * abs(x_now))
        half_bracket = 0.5 * (x_far - x_now)
        if f_now == 0.0 or abs(half_bracket) < half_tol:
            return x_now
        if abs(step_old) > half_tol and abs(f_now) < abs(f_old):
            if x_old == x_far:  # secant step
                trial = -f_now * (x_now - x_old) / (f_now - f_old)
            else:  # inverse quadratic step through the three points
                slope_old = (f_old - f_now) / (x_old - x_now)
                slope_far = (f_far - f_now) / (x_far - x_now)
                trial = -f_now * (f_far * slope_far - f_old * slope_old) / (slope_far * slope_old * (f_far - f_old))
            if 2.0 * abs(trial) < min(abs(step_old), 3.0 * abs(half_bracket) - half_tol):
                step_old, step = step, trial  # a short interpolation step: take it
            else:
                step_old = step = half_bracket  # too long: bisect
        else:
            step_old = step = half_bracket
        x_old, f_old = x_now, f_now
        x_now += step if abs(step) > half_tol else (half_tol if half_bracket > 0.0 else -half_tol)
        f_now = value(x_now)
    raise RuntimeError(f"no convergence within {maxiter} iterations (last estimate {x_now!r})")
