"""add_bearing: the bearing's items inside a caller's system behave as the bearing alone, and forces of
the caller's items reach it.

* Beside an unrelated body added first (so that every item number is shifted), the bearing follows the
  same trajectory as ``ExudynBearing`` (same items, same solver), to rounding.
* On a shaft spring carrying a disk (scripts/bearing_on_a_shaft.py), the disk's momentum balance closes
  over the run: k mean(delta) + c (delta(T) - delta(0)) / T - W = m (v(T) - v(0)) / T, with the
  deflection delta from the sensors, and the mean deflection tends to W / k.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
import pytest
from vpocket_crb.models.engines.assembly import add_bearing, rk44_settings
from vpocket_crb.models.engines.exudyn_model import ExudynBearing
from vpocket_crb.models.params.parameters import BearingParams

ROOT = Path(__file__).resolve().parents[1]
STEP = 2.0e-6
PARAMS = BearingParams().replace(geometry__n_rollers=8, operating__radial_load=500.0)


def test_items_beside_another_body_follow_the_bearing_alone():
    alone = ExudynBearing(PARAMS, step=STEP, sensors=False, speed_fraction=0.9)
    alone.run(1.0e-3)
    q_alone = np.asarray(alone.mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Current))

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    other = mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0], initialVelocities=[0.0, 0.0, 5.0]))
    mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=other, mass=1.0, inertia=0.01))
    items = add_bearing(mbs, PARAMS, speed_fraction=0.9)
    assert [int(n) for n in items.nodes] == list(range(1, PARAMS.geometry.n_rollers + 3))  # shifted by one
    assert int(items.inner_ring_node) == 1 and int(items.cage_node) == PARAMS.geometry.n_rollers + 2
    mbs.Assemble()
    items.warm_up()
    mbs.SolveDynamic(rk44_settings(1.0e-3, STEP), solverType=exu.DynamicSolverType.RK44)
    cur = exu.ConfigurationType.Current
    for k, node in enumerate(items.nodes):
        q = np.asarray(mbs.GetNodeOutput(node, exu.OutputVariableType.Coordinates, cur))
        np.testing.assert_allclose(q, q_alone[3 * k:3 * k + 3], rtol=1e-12, atol=1e-15)
    # the unrelated body spins on untouched
    assert mbs.GetNodeOutput(other, exu.OutputVariableType.AngularVelocity, cur)[2] == pytest.approx(5.0, rel=1e-14)
    # the accumulators integrate the same drive work
    e = np.asarray(mbs.GetNodeOutput(items.accumulator_node, exu.OutputVariableType.Coordinates, cur))
    np.testing.assert_allclose(e, q_alone[-len(e):], rtol=1e-10)


def test_shaft_spring_carries_the_load_to_the_bearing():
    spec = importlib.util.spec_from_file_location("bearing_on_a_shaft", ROOT / "scripts" / "bearing_on_a_shaft.py")
    example = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = example  # its dataclass looks its module up
    spec.loader.exec_module(example)
    # critically damped at omega = sqrt(k / m) = 3162 rad/s: from 3 ms on, the step response's remainder
    # (1 + omega t) exp(-omega t) is below 8e-4
    k, m = 5.0e6, 0.5
    rotor = example.build(PARAMS, stiffness=k, disk_mass=m)
    out = example.run(rotor, 6.0e-3, step=STEP)
    t, delta, v = out["t"], out["deflection_m"], out["disk_velocity_m_s"]
    late = t >= 3.0e-3
    t, delta, v = t[late], delta[late], v[late]
    T = t[-1] - t[0]
    c = 2.0 * np.sqrt(k * m)
    mean_delta = np.trapezoid(delta, t) / T
    W = PARAMS.operating.radial_load
    # the disk's momentum balance over the window (trapezoid mean: exact to the integrator's order)
    residual = k * mean_delta + c * (delta[-1] - delta[0]) / T - W - m * (v[-1] - v[0]) / T
    assert abs(residual) < 2e-6 * W  # measured 1.8e-7 W
    # the spring carries the load: the mean deflection is W / k to within the ring's vibration
    assert mean_delta == pytest.approx(W / k, rel=2e-3)  # measured -1.9e-4
