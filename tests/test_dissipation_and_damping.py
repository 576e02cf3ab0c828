"""Lee-Wang damping measured by an impact, and the sign of every dissipation in real runs.

Lee-Wang damping (contact_callbacks/laws.py, derived.lee_wang_damping): F = K d^n + C d^n d'
with C = 3 K (1 - e) / (4 v0).  Energy lost in one impact at the approach speed v, to first
order in C v / K (the motion taken from the undamped impact, d'^2 = v^2 - 2 K d^(n+1) / ((n+1) m)):

    dE = 2 C int_0^dmax d^n sqrt(v^2 - 2 K d^(n+1) / ((n+1) m)) dd = (2/3) C m v^3 / K,

using s = (d / dmax)^(n+1) and int_0^1 sqrt(1 - s) ds = 2/3; it does not depend on n.  With
1 - e_m^2 = dE / (m v^2 / 2) = (4/3) C v / K the measured restitution obeys
1 - e_m = (2/3) C v / K + O((C v / K)^2), i.e. for Lee and Wang's C at v = v0:

    1 - e_m = (1 - e) / 2 + O((1 - e)^2).

(Hunt and Crossley's C = 3 K (1 - e) / (2 v0) is the one whose impact restitution is e.)  The
test integrates the impact of a mass on the law (scipy DOP853, tolerances 1e-12) and
measures e_m = -(rebound speed) / (approach speed).

Dissipation signs: every dissipated power the kernels record - per roller the pocket and the
churning, globally the inner and outer raceways and the guide land - is >= 0 at every
recorded sample of loaded and lightly loaded V-pocket runs, the accumulated energies never
decrease, and the drag power of each roller is 1/2 rho_e C_D D l |v|^3 with |v| from the
node velocities.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.contact_callbacks import laws
from vpocket_crb.models.engines.exudyn_model import ExudynBearing
from vpocket_crb.models.engines.ode_model import OdeBearing
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams

K = 9.775e8  # N/m^(10/9), roller-raceway (docs/model.md §5)
MASS = 4.316e-3  # kg, roller


def _restitution(stiffness: float, damping: float, v: float, mass: float = MASS) -> float:
    """-(rebound speed)/(approach speed) of a mass striking the contact law at speed v."""
    def rhs(_t, y):
        return [y[1], -laws.hertz_lee_wang(y[0], y[1], stiffness, damping) / mass]

    def separated(_t, y):
        return y[0]

    separated.terminal = True
    separated.direction = -1
    n = 10.0 / 9.0
    d_max = ((n + 1.0) * mass * v * v / (2.0 * stiffness)) ** (1.0 / (n + 1.0))  # undamped
    sol = solve_ivp(rhs, (0.0, 20.0 * d_max / v), [0.0, v], method="DOP853", rtol=1e-12,
                    atol=[1e-12 * d_max, 1e-12 * v], events=separated)
    assert sol.status == 1, "no rebound"
    return -float(sol.y_events[0][0][1]) / v


def test_undamped_impact_is_elastic():
    """The measurement itself: C = 0 returns the approach speed."""
    assert _restitution(K, 0.0, 1.0) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("e", [0.99, 0.98, 0.95])
def test_lee_wang_restitution_at_the_reference_speed(e):
    c = 3.0 * K * (1.0 - e) / (4.0 * 1.0)
    e_m = _restitution(K, c, 1.0)
    # first order: 1 - e_m = (1 - e)/2, relative error O(1 - e)
    assert (1.0 - e_m) / (0.5 * (1.0 - e)) == pytest.approx(1.0, abs=1.0 - e)
    # energy: 1 - e_m^2 = (4/3) C v / K, relative error O(1 - e)
    assert (1.0 - e_m**2) / (4.0 / 3.0 * c / K) == pytest.approx(1.0, abs=2.0 * (1.0 - e))


def test_default_restitution_is_not_the_rebound_of_the_law():
    """The default e = 0.8 with Lee and Wang's coefficient rebounds at 0.909 at v0
    (docs/test_quality.md); Hunt and Crossley's C = 3 K (1 - e) / (2 v0) rebounds near e."""
    d = derive(BearingParams())
    e, v0 = 0.8, 1.0
    assert BearingParams().damping.restitution == e and BearingParams().damping.reference_speed == v0
    assert _restitution(d.stiffness_raceway_N_m10_9, d.damping_raceway, v0) == pytest.approx(0.909, abs=1e-3)
    hunt_crossley = 3.0 * K * (1.0 - 0.98) / (2.0 * 1.0)
    assert _restitution(K, hunt_crossley, 1.0) == pytest.approx(0.98, abs=(1.0 - 0.98) ** 2)


def test_lee_wang_loss_grows_with_the_impact_speed():
    """Hunt-Crossley-type damping: 1 - e_m proportional to the approach speed."""
    c = 3.0 * K * 0.02 / 4.0
    losses = np.array([1.0 - _restitution(K, c, v) for v in (0.25, 0.5, 1.0, 2.0)])
    np.testing.assert_allclose(losses / np.array([0.25, 0.5, 1.0, 2.0]), 0.01, rtol=0.03)


@pytest.mark.parametrize("contact", ["raceway", "pocket", "guide"])
def test_model_damping_gives_the_lee_wang_restitution(contact):
    """The model's own coefficients (derived from stiffness, e and v0) in an impact at v0."""
    e, v0 = 0.98, 0.5
    p = BearingParams().replace(damping__restitution=e, damping__reference_speed=v0)
    d = derive(p)
    k, c = {"raceway": (d.stiffness_raceway_N_m10_9, d.damping_raceway),
            "pocket": (d.stiffness_pocket_N_m10_9, d.damping_pocket),
            "guide": (d.stiffness_guide_N_m10_9, d.damping_guide)}[contact]
    assert k > 1e8
    e_m = _restitution(k, c, v0)
    assert (1.0 - e_m) / (0.5 * (1.0 - e)) == pytest.approx(1.0, abs=1.0 - e)


# ------------------------------------------------------------------ dissipation signs in real runs
CASES = {
    # 8 rollers; (radial load N, speed fraction of the epicyclic start, engine)
    "900N_impacts_exudyn": (900.0, 0.9, "exudyn"),
    "900N_impacts_ode": (900.0, 0.9, "ode"),
    "100N_spin_up_ode": (100.0, 0.1, "ode"),
}


@pytest.fixture(scope="module", params=list(CASES))
def run(request):
    load, fraction, engine = CASES[request.param]
    p = BearingParams().replace(geometry__n_rollers=8, operating__radial_load=load)
    ode = OdeBearing(p, step=2e-6, record_period=2e-6, speed_fraction=fraction)
    if engine == "ode":
        ode.run(2e-3)
        return p, ode.recording.arrays()
    m = ExudynBearing(p, step=2e-6, record_period=2e-6, q0=ode.q0, v0=ode.v0, sensors=False)
    m.run(2e-3)
    return p, m.recording.arrays()


def test_every_dissipation_is_non_negative_at_every_sample(run):
    p, arr = run
    rec = arr["rec"].astype(float)
    grec = arr["grec"]
    parts = {"pocket": rec[:, :, bf.R_P_POCKET], "churning": rec[:, :, bf.R_P_DRAG],
             "raceway_inner": grec[:, bf.G_P_RACE_IN], "raceway_outer": grec[:, bf.G_P_RACE_OUT],
             "cage_guide": grec[:, bf.G_P_GUIDE]}
    for name, power in parts.items():
        assert np.min(power) >= 0.0, (name, np.min(power))
        assert np.max(power) > 1e-3, name  # each term is active in the run
    # the dissipation accumulators never decrease between samples
    assert np.min(np.diff(arr["acc"][:, 1:6], axis=0)) >= 0.0


def test_drag_power_is_the_cube_law_per_roller(run):
    p, arr = run
    n = len(arr["t"])
    v = arr["qd"].reshape(n, 10, 3)[:, 1:9, :2]
    speed = np.linalg.norm(v, axis=2)
    g, lub = p.geometry, p.lubricant
    rho_e = lub.oil_volume_fraction * lub.density + (1.0 - lub.oil_volume_fraction) * lub.air_density
    expected = 0.5 * rho_e * lub.drag_coefficient * g.roller_diameter * g.roller_length * speed**3
    rec = arr["rec"].astype(float)
    assert np.min(expected) > 0.01  # W: every roller moves
    np.testing.assert_allclose(rec[:, :, bf.R_P_DRAG], expected, rtol=1e-6)
    # its accumulated energy is the time integral of the per-roller cube law
    e_churn = arr["acc"][-1, bf.ACC_CHURN] - arr["acc"][0, bf.ACC_CHURN]
    assert e_churn == pytest.approx(np.trapezoid(expected.sum(axis=1), arr["t"]), rel=1e-5)
    assert math.isfinite(e_churn)
