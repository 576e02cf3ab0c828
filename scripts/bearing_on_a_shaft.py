#!/usr/bin/env python3
"""The bearing inside a larger Exudyn model: a rotor disk carried by the inner ring through a flexible
shaft section, built with :func:`vpocket_crb.models.engines.assembly.add_bearing`.

    python scripts/bearing_on_a_shaft.py                  # 10 ms at 24000 r/min, 100 N on the disk
    python scripts/bearing_on_a_shaft.py --stiffness 5e6 --t-end 0.02

The system: the bearing's items (inner ring, 26 rollers, cage, the contact forces) added into the
caller's ``mbs``; a disk (``NodeRigidBody2D``) joined to the inner ring's centre by a Cartesian
spring-damper (the shaft's bending stiffness k, critically damped against the disk's mass); the radial
load on the disk instead of on the ring. Starting with the spring unstretched, the disk sinks until the
spring carries the load: its deflection relative to the ring tends to W / k, which the script prints
beside the closed form.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from typing import Any

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from vpocket_crb.models.engines.assembly import BearingItems, add_bearing, rk44_settings
from vpocket_crb.models.params.checks import check_run_range
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams, ParameterError
from vpocket_crb.models.start.initial_state import quasi_static_state


@dataclass
class Rotor:
    """The system (not yet assembled) and the numbers of the items around the bearing."""

    SC: Any
    mbs: Any
    bearing: BearingItems
    disk_node: int
    spring: int
    load_N: float
    stiffness_N_m: float


def build(params: BearingParams, stiffness: float = 2.0e6, disk_mass: float = 2.0) -> Rotor:
    """The rotor: the bearing of ``params`` with its radial load moved onto a disk on a shaft spring.

    Parameters
    ----------
    params : BearingParams
        The bearing and its operating point; ``operating.radial_load`` / N becomes the disk's load.
    stiffness : float
        Shaft stiffness k / (N/m) between the disk and the inner ring's centre (both directions).
    disk_mass : float
        Disk mass / kg; the spring's damping is critical for it, 2 sqrt(k m).
    """
    load = params.operating.radial_load
    # the bearing starts in its quasi-static state under the load it will carry, but its own force
    # function applies no load: the shaft spring brings it
    q0, v0, _ = quasi_static_state(params, derive(params), 1.0)
    bearing_params = params.replace(operating__radial_load=0.0)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    bearing = add_bearing(mbs, bearing_params, q0=q0, v0=v0)
    ring_xy = q0[:2]
    disk = mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0],
                                           initialCoordinates=[ring_xy[0], ring_xy[1], 0.0]))
    disk_body = mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=disk, mass=disk_mass, inertia=1.0e-3))
    m_ring = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=bearing.inner_ring_node))
    m_disk = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=disk))
    damping = 2.0 * math.sqrt(stiffness * disk_mass)
    spring = mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
        markerNumbers=[m_ring, m_disk], stiffness=[stiffness, stiffness, 0.0], damping=[damping, damping, 0.0]))
    m_body = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=disk_body, localPosition=[0.0, 0.0, 0.0]))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=m_body, loadVector=[0.0, -load, 0.0]))
    return Rotor(SC, mbs, bearing, disk, spring, load, stiffness)


def run(rotor: Rotor, t_end: float, step: float = 2.0e-6) -> dict[str, Any]:
    """Integrate with RK44 at a fixed step, with node sensors on the disk and the inner ring.

    Returns
    -------
    dict
        ``t`` / s, ``deflection_m`` (ring y minus disk y at each sample), ``disk_velocity_m_s`` (the
        disk's y velocity), ``closed_form_m`` (W / k), ``ring_speed_rad_s`` and ``cage_speed_rad_s``
        at the end.
    """
    mbs = rotor.mbs
    ovt = exu.OutputVariableType
    sensors = {(node, var): mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                                         outputVariableType=var))
               for node in (rotor.bearing.inner_ring_node, rotor.disk_node) for var in (ovt.Position, ovt.Velocity)}
    mbs.Assemble()
    rotor.bearing.warm_up()
    s = rk44_settings(t_end, step)
    s.solution.sensors.writePeriod = step
    mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44)
    data = {key: mbs.GetSensorStoredData(num) for key, num in sensors.items()}
    ring, disk = rotor.bearing.inner_ring_node, rotor.disk_node
    cur = exu.ConfigurationType.Current
    return {"t": data[ring, ovt.Position][:, 0],
            "deflection_m": data[ring, ovt.Position][:, 2] - data[disk, ovt.Position][:, 2],
            "deflection_rate_m_s": data[ring, ovt.Velocity][:, 2] - data[disk, ovt.Velocity][:, 2],
            "disk_velocity_m_s": data[disk, ovt.Velocity][:, 2],
            "closed_form_m": rotor.load_N / rotor.stiffness_N_m,
            "ring_speed_rad_s": float(mbs.GetNodeOutput(ring, ovt.AngularVelocity, cur)[2]),
            "cage_speed_rad_s": float(mbs.GetNodeOutput(rotor.bearing.cage_node, ovt.AngularVelocity, cur)[2])}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="bearing_on_a_shaft.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--speed", type=float, default=24000.0, help="inner-ring speed / (r/min) [24000]")
    ap.add_argument("--load", type=float, default=100.0, help="radial load on the disk / N [100]")
    ap.add_argument("--stiffness", type=float, default=2.0e6, help="shaft stiffness / (N/m) [2e6]")
    ap.add_argument("--t-end", type=float, default=0.01, help="simulated time / s [0.01]")
    a = ap.parse_args(argv)
    for name, value in (("--speed", a.speed), ("--load", a.load), ("--stiffness", a.stiffness),
                        ("--t-end", a.t_end)):
        if not (math.isfinite(value) and value > 0):
            ap.error(f"{name} must be a positive number, got {value!r}")
    try:
        params = BearingParams().replace(operating__inner_speed_rpm=a.speed, operating__radial_load=a.load)
        check_run_range(params)  # the case command's admissibility and run range
    except ParameterError as exc:
        ap.error(str(exc))
    out = run(build(params, a.stiffness), a.t_end)
    late = out["t"] >= 0.5 * a.t_end
    print(f"disk deflection relative to the ring over the second half of the run: mean "
          f"{np.mean(out['deflection_m'][late]) * 1e6:.3f} um (W / k = {out['closed_form_m'] * 1e6:.3f} um), "
          f"range {np.ptp(out['deflection_m'][late]) * 1e6:.3f} um; inner ring {out['ring_speed_rad_s']:.1f} "
          f"rad/s, cage {out['cage_speed_rad_s']:.1f} rad/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
