"""The planar-joint variant (3-D rigid bodies + Exudyn joints) moves like the planar model.

Case: 4 rollers, default operating point (24 000 r/min, 100 N), 2 ms, h = 1 us, recorded every
20 us.  References: the planar model :class:`models.engines.exudyn_model.ExudynBearing` (RK44) and the
same planar nodes under the variant's implicit solver (``bodies="planar"``).
docs/planar_joint_variant.md gives the numbers measured when these tolerances were set.
"""

from __future__ import annotations

import math

import exudyn as exu
import numpy as np
import pytest
from vpocket_crb.models.analysis.results import energy_audit
from vpocket_crb.models.engines.exudyn_model import ExudynBearing
from vpocket_crb.models.engines.joint_variant import JointVariantBearing, body_inertias
from vpocket_crb.models.params.parameters import BearingParams

P4 = BearingParams().replace(geometry__n_rollers=4)
T_END = 2.0e-3
STEP = 1.0e-6
REC = 2.0e-5
Z = 4
# a constant out-of-plane load on every body (N, N m, N m) that the joints must carry
LOAD = (10.0, 0.5, -0.3)


def _split(arr: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Roller x, y, spin speed and the cage angle and speed, from a planar-layout recording."""
    n = len(arr["t"])
    q = arr["q"].reshape(n, Z + 2, 3)
    qd = arr["qd"].reshape(n, Z + 2, 3)
    return {"roller_xy": q[:, 1:Z + 1, :2], "roller_spin": qd[:, 1:Z + 1, 2], "cage_angle": q[:, -1, 2],
            "cage_speed": qd[:, -1, 2], "ring_speed": qd[:, 0, 2]}


def _max_diff(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> dict[str, float]:
    return {k: float(np.max(np.abs(a[k] - b[k]))) for k in a}


@pytest.fixture(scope="module")
def runs():
    planar_rk4 = ExudynBearing(P4, step=STEP, record_period=REC, sensors=False)
    planar_rk4.run(T_END)
    joint = JointVariantBearing(P4, step=STEP, record_period=REC, out_of_plane_load=LOAD)
    joint.run(T_END)
    planar_ga = JointVariantBearing(P4, step=STEP, record_period=REC, bodies="planar")
    planar_ga.run(T_END)
    return {"planar_rk4": planar_rk4, "joint": joint, "planar_ga": planar_ga}


def test_same_record_times_and_planar_layout(runs):
    a = runs["joint"].recording.arrays()
    b = runs["planar_rk4"].recording.arrays()
    assert a["q"].shape == b["q"].shape == (101, 3 * (Z + 2))
    np.testing.assert_allclose(a["t"], b["t"], rtol=0, atol=1e-12)


def test_joints_hold_the_bodies_in_the_plane(runs):
    """Under a 10 N axial force and a 0.58 N m tilting moment on every body the out-of-plane
    coordinates stay at zero (index-3 constraints, linear in z and solved exactly) and each
    joint carries the load.  The reaction moments of the rollers are the Newton iterate's
    multipliers: 5e-6 off at the relative tolerance 1e-8, 3e-10 at 1e-12 (measured)."""
    m = runs["joint"]
    oop = np.asarray(m.out_of_plane)
    assert oop.shape == (101, 6)
    assert np.max(oop[:, :3]) < 1e-12  # |z| (m), |rx|, |ry| (rad)
    assert np.max(oop[:, 3:]) < 1e-9  # their rates
    reac = m.joint_reactions()
    assert reac.shape == (Z + 2, 6)
    np.testing.assert_allclose(np.abs(reac[:, 2]), LOAD[0], rtol=1e-9)
    np.testing.assert_allclose(np.hypot(reac[:, 3], reac[:, 4]), math.hypot(LOAD[1], LOAD[2]), rtol=2e-5)
    assert np.max(np.abs(reac[:, [0, 1, 5]])) == 0.0  # free axes carry nothing


def test_same_motion_as_planar_nodes_under_the_same_solver(runs):
    """3-D bodies + joints vs planar nodes, both generalized-alpha at h = 1 us: the same
    equations in the plane, so only the Newton stopping point differs (relative tolerance
    1e-8; the joint reactions enter the residual).  Measured: roller positions 4e-11 m,
    spins 2e-5 rad/s, roller angles 1e-8 rad, cage speed 1.2e-7 rad/s."""
    d = _max_diff(_split(runs["joint"].recording.arrays()), _split(runs["planar_ga"].recording.arrays()))
    assert d["roller_xy"] < 2e-10, d
    assert d["roller_spin"] < 1e-4, d
    assert d["cage_angle"] < 1e-9, d
    assert d["cage_speed"] < 1e-6, d
    assert d["ring_speed"] == 0.0, d


def test_same_motion_as_the_planar_rk4_model(runs):
    """3-D bodies + joints (generalized-alpha) vs the planar model (RK44), same step.

    The difference is the integrators' discretisation error - generalized-alpha is second
    order, RK4 fourth (RK4 at h vs h/2: 9e-10 m) - and it shrinks 4x per halving of the step
    (next test).  Measured at h = 1 us over 2 ms: roller positions 1.7e-8 m (the contact
    deformation is ~1.5 um), roller spins 0.047 rad/s of 13 800 (3.4e-6), cage angle 4.8e-8
    rad, cage speed 4.7e-5 rad/s of 1150.  Tolerances: 3x these."""
    a = _split(runs["joint"].recording.arrays())
    b = _split(runs["planar_rk4"].recording.arrays())
    d = _max_diff(a, b)
    assert d["roller_xy"] < 5e-8, d
    assert d["roller_spin"] < 0.15, d
    assert d["cage_angle"] < 1.5e-7, d
    assert d["cage_speed"] < 1.5e-4, d
    # the drive holds the ring at its set speed in both
    w_set = runs["joint"].derived.inner_speed_rad_s
    np.testing.assert_allclose(a["ring_speed"], w_set, rtol=1e-12)
    np.testing.assert_allclose(b["ring_speed"], w_set, rtol=1e-12)
    # and the motion is not trivial: rollers orbit (0.14 rad per ms) and spin, the cage turns
    assert np.min(np.abs(b["roller_spin"])) > 1.3e4
    assert b["cage_angle"][-1] > 2.0


def test_difference_to_rk4_is_discretisation_error(runs):
    """Halving the variant's step shrinks its distance to the RK4 solution by about 4
    (second order): the two models solve the same equations."""
    half = JointVariantBearing(P4, step=0.5 * STEP, record_period=REC)
    half.run(T_END)
    b = _split(runs["planar_rk4"].recording.arrays())
    d1 = _max_diff(_split(runs["joint"].recording.arrays()), b)
    d2 = _max_diff(_split(half.recording.arrays()), b)
    for key in ("roller_xy", "cage_angle", "cage_speed"):
        assert d1[key] / d2[key] > 3.0, (key, d1[key], d2[key])


def test_coordinate_constraints_with_rk4_reproduce_the_planar_model():
    """The explicit-compatible form (CoordinateConstraint on z, rx, ry, eliminated by RK44)
    integrates exactly the planar equations: equal to round-off."""
    m = JointVariantBearing(P4, step=STEP, record_period=REC, constraint="coordinate", solver="rk44")
    m.run(1.0e-3)
    ref = ExudynBearing(P4, step=STEP, record_period=REC, sensors=False)
    ref.run(1.0e-3)
    a, b = m.recording.arrays(), ref.recording.arrays()
    np.testing.assert_allclose(a["q"], b["q"], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(a["qd"], b["qd"], rtol=1e-12, atol=1e-10)
    np.testing.assert_allclose(a["acc"], b["acc"], rtol=1e-9, atol=1e-14)


def test_explicit_solver_cannot_hold_a_generic_joint():
    """RK44 with ObjectJointGeneric: the class refuses; Exudyn itself aborts, or - with
    eliminateConstraints=False - ignores the joint and the bodies leave the plane."""
    with pytest.raises(ValueError, match="explicit"):
        JointVariantBearing(P4, solver="rk44")
    m = JointVariantBearing(P4, step=STEP, out_of_plane_load=LOAD)
    s = m.simulation_settings(1.0e-4)
    with pytest.raises(Exception, match="constraints that cannot be solved"):
        m.mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44)
    m = JointVariantBearing(P4, step=STEP, out_of_plane_load=LOAD)
    s = m.simulation_settings(1.0e-4)
    s.timeIntegration.explicit.eliminateConstraints = False
    m.mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44)
    z_roller = LOAD[0] / m.derived.roller_mass_kg * 1.0e-4**2 / 2.0  # free fall along z: F t^2 / 2m
    # RK4 integrates a constant force exactly: measured 9e-16
    assert m.out_of_plane_state()[0] == pytest.approx(z_roller, rel=1e-12)


def test_recording_feeds_models_results(runs):
    """The planar-layout recording works with models.analysis.results: the energy audit closes."""
    m = runs["joint"]
    arr = m.recording.arrays()
    a = energy_audit(arr, m.params, m.derived, 0, len(arr["t"]) - 1)
    assert abs(a["relative_residual"]) < 1e-5, a
    assert a["dissipated_J"] > 0


def test_body_inertias_are_those_of_the_planar_model_about_z():
    from vpocket_crb.models.params.derived import derive

    d = derive(P4)
    inert = body_inertias(P4, d)
    assert len(inert) == Z + 2
    assert inert[0][1][2] == d.inner_ring_inertia_kg_m2
    assert inert[1][1][2] == d.roller_inertia_kg_m2
    assert inert[-1][1][2] == d.cage_inertia_kg_m2
    r, l_r = d.roller_radius_m, P4.geometry.roller_length
    assert inert[1][1][0] == pytest.approx(d.roller_mass_kg * (3 * r**2 + l_r**2) / 12, rel=1e-12)
    for _, (jx, jy, jz) in inert:  # axisymmetric bodies: Jxx = Jyy > 0, Jxx + Jyy >= Jzz
        assert jx == jy > 0 and 2 * jx >= jz
