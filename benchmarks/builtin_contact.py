"""Benchmark baseline: the engine's speed when no Python runs per step.

The same bodies, solver and step as :class:`models.engines.exudyn_model.ExudynBearing`, but every raceway
contact is Exudyn's built-in ``ObjectContactSphereSphere`` (a sphere contact evaluated in the plane,
so a circle against a circle) and nothing in Python is called while ``SolveDynamic`` runs.

Bodies
    Inner ring, the Z rollers and the cage are ``NodeRigidBody2D`` + ``ObjectRigidBody2D`` with the
    masses and inertias of :func:`models.params.derived.derive`; the outer ring is ground (a ``NodePointGround``
    carrying the contact marker, or an ``ObjectGround`` with ``node_markers=False``).
    Node order and initial state are those of the model: ring, rollers, cage, each ``[x, y, theta]``,
    from :func:`models.start.initial_state.quasi_static_state`. **The cage body is present but has no contacts**
    (no pockets, no guide land): it turns freely at its initial speed and carries no gravity load, so
    it stays where it starts. The rollers are therefore not held apart (they have no roller-roller
    contact either); over the tens of milliseconds benchmarked they drift only slightly.

Contacts (2 Z of them: roller-inner ring and roller-outer ring)
    * Marker 0 is always the roller (a solid sphere of radius ``r = D/2``); marker 1 the ring.
    * Inner ring: ``isHollowSphere1=False``, ``spheresRadii=[r, d_in/2]``; gap
      ``g = |p1 - p0| - (r0 + r1)``.
    * Outer ring: ``isHollowSphere1=True``, ``spheresRadii=[r, d_out/2]``. The radius of the hollow
      sphere is the radius of its *inner surface*, i.e. the raceway radius: with ``h1 = -1`` the gap is
      ``g = r1 - r0 - |p1 - p0|`` (Exudyn docs, ``docs/RST/items/ObjectContactSphereSphere.rst``, and
      ``main/src/Objects/CObjectContactSphereSphere.cpp``; the example
      ``main/pythonDev/Examples/rollerBearningModel.py`` passes the hollow radius ``radiusOuter`` that
      its graphics use as the bore of the hollow cylinder).
    * Normal law: the built-in law supports a stiffness exponent (``contactStiffnessExponent``,
      ``f = k_c delta^n``, sign-respecting), so Hertz/Palmgren ``n = 10/9`` with
      ``k_c = derived.stiffness_raceway_N_m10_9`` is used, exactly the model's elastic law.
    * Damping: its own Hunt-Crossley model (``impactModel=1``), ``f = k_c delta^n + lambda delta^n
      v_sep`` with ``lambda = 1.5 k_c (e_HC - 1) / v_min``. With ``v_min = minimumImpactVelocity =
      damping.reference_speed`` and ``e_HC = 1 - (1 - e) / 2`` this is the model's Lee-Wang term
      ``C delta^n delta'``, ``C = 0.75 K (1 - e) / v0``. (The engine uses the recorded impact speed
      instead of ``v_min`` when that is larger, which damps hard impacts a little less.) The *linear*
      ``contactDamping`` is left at 0: the model's damping constant (1.5e8 N s/m) used as a linear
      damper gives ``h c / m`` ~ 7e4 per step and the run leaves the physical range within ~10 steps
      (tried: t = 2e-5 s).
    * Friction: the built-in regularised Coulomb law (``dynamicFriction`` ``mu_d``, linear below
      ``frictionProportionalZone`` ``v_reg``). It stands in for the model's EHL traction curve
      ``mu(u) = (A + B u) exp(-C u) + D``: ``mu_d`` is the curve's peak (0.050) and
      ``v_reg = mu_d / mu'(0)`` (0.23 m/s) so the linear zone has the curve's slope at zero slip. The
      linear zone acts as a tangential damper ``mu_d F / v_reg`` (75 N s/m at the 344 N centrifugal
      load) on the roller's slip mode (effective mass m/3), which RK4 at 2 us integrates only below
      ~2.8 (m/3) / h ~ 2000 N s/m: with the model's 0.01 m/s (1700 N s/m) it is marginal, with Exudyn's
      default 1e-3 m/s it chatters between its stick and slip branches (rollers jitter radially by
      ~10 um within 1 ms).
    * No cage contacts, no lubrication (no pocket film, no churning, no guide land).

    The engine takes the contact state (touching or not, and stick zone or slip) from a
    ``NodeGenericData`` per contact, updated after each step; it is initialised here with the true
    initial gaps, otherwise every seated contact would be "open" during the first step.

Loads and drive
    Radial load: a constant ``LoadForceVector`` ``[0, -F_r, 0]`` on the inner ring; gravity (optional,
    on by default) as ``LoadMassProportional`` on the ring and the rollers. The model prescribes the
    ring speed (its drive torque cancels every other moment on the ring, so the angular acceleration is
    zero). Here the same is obtained without any callback by giving the ring a rotational inertia
    ``ring_inertia_factor`` (default 1e6) times its own: its mass (translation) is unchanged, and the
    raceway friction torques (< 1 N m) then change its speed by less than 1e-6 relative over a run.
    (A constant drive torque would need the loss torque in advance; a velocity constraint is dropped by
    the explicit solvers, see the project notes.)

Solver
    RK44, fixed step (``adaptiveStep = False``), ``discontinuous.useRecommendedStepSize = False``
    (otherwise the contact switches make the engine cut the step until it stops at ~2e-5 s),
    ``computeEndOfStepAccelerations = False``, no solution file, no sensors (or sensors stored at a
    period >= 1e-4 s when asked for), one thread. ``discontinuous.maxIterations`` (default 1 here, with
    ``ignoreMaxIterations = True``) bounds how often a step is redone when a contact opens or closes, or
    its friction changes branch, during it; 1 means never: the change takes effect from the next step
    (a contact that closes in a step gets its force one step late, one that opens pulls, by the
    sign-respecting power law, for the rest of that step). The model's own laws have no such state: they
    are evaluated afresh at every RK stage. Exudyn's default 5 redoes the steps in which a contact
    switches (about 4 % of the steps at 26 rollers) and passes the same checks.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from typing import Any

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from vpocket_crb.models.params.derived import Derived, derive
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.initial_state import quasi_static_state

HERTZ_LINE_EXPONENT = 10.0 / 9.0
SEATED_TOLERANCE_M = 50e-6  # rollers must stay within +-50 um of their seated radial position
SPEED_TOLERANCE = 0.01  # relative tolerance on the inner-ring speed
MIN_SENSOR_PERIOD = 1e-4  # s; the shortest sensor period used when timing


def traction_friction(params: BearingParams) -> tuple[float, float]:
    """``(mu_d, v_reg)`` of the built-in regularised Coulomb friction matched to the traction curve.

    ``mu_d`` is the peak of ``mu(u) = (A + B u) exp(-C u) + D`` for slip speeds ``u >= 0``; ``v_reg`` is
    ``mu_d / mu'(0)`` with ``mu'(0) = B - A C``, so the linear zone ``mu_d u / v_reg`` has the curve's
    initial slope. If that slope is not positive, ``damping.friction_regularisation_speed`` is used.
    """
    rw = params.raceway
    u = np.linspace(0.0, 50.0, 50001)
    mu = (rw.traction_A + rw.traction_B * u) * np.exp(-rw.traction_C * u) + rw.traction_D
    mu_peak = float(np.max(mu))
    slope0 = rw.traction_B - rw.traction_A * rw.traction_C
    if mu_peak <= 0.0:
        return 0.0, params.damping.friction_regularisation_speed
    if slope0 > 0.0:
        return mu_peak, mu_peak / slope0
    return mu_peak, params.damping.friction_regularisation_speed


def hunt_crossley_restitution(restitution: float) -> float:
    """Restitution for Exudyn's Hunt-Crossley law that reproduces Lee-Wang damping.

    Exudyn: ``lambda = 1.5 k (e_HC - 1) / v0``; Lee-Wang: ``C = 0.75 K (1 - e) / v0``; equal for
    ``e_HC = 1 - (1 - e) / 2``.
    """
    return 1.0 - 0.5 * (1.0 - restitution)


@dataclass
class BuiltinBearing:
    """The built-in-contact bearing: system container, system and item numbers.

    ``nodes`` lists the body nodes in the model's order (ring, rollers, cage); ``inner_contacts[j]``
    and ``outer_contacts[j]`` are the contact objects of roller ``j``.
    """

    SC: Any
    mbs: Any
    params: BearingParams
    derived: Derived
    step: float
    q0: np.ndarray
    v0: np.ndarray
    ring_node: int
    roller_nodes: list[int]
    cage_node: int
    inner_contacts: list[int]
    outer_contacts: list[int]
    load_number: int
    max_discontinuous_iterations: int = 1
    sensor_period: float | None = None
    sensors: dict[str, Any] = field(default_factory=dict)
    steps_done: int = 0
    wall_s: float = 0.0

    @property
    def nodes(self) -> list[int]:
        return [self.ring_node, *self.roller_nodes, self.cage_node]

    @property
    def n_rollers(self) -> int:
        return len(self.roller_nodes)

    def settings(self, n_steps: int) -> Any:
        """Simulation settings of one run of ``n_steps`` fixed RK44 steps."""
        s = exu.SimulationSettings()
        ti = s.timeIntegration
        ti.numberOfSteps = int(n_steps)
        ti.startTime = self.steps_done * self.step
        ti.endTime = (self.steps_done + int(n_steps)) * self.step
        ti.verboseMode = 0
        ti.adaptiveStep = False
        ti.explicit.computeEndOfStepAccelerations = False
        ti.discontinuous.useRecommendedStepSize = False
        ti.discontinuous.maxIterations = int(self.max_discontinuous_iterations)
        ti.discontinuous.ignoreMaxIterations = True
        s.solution.file.write = False
        s.solution.sensors.active = bool(self.sensors)
        s.solution.sensors.writePeriod = self.sensor_period if self.sensor_period else int(n_steps) * self.step
        s.show.statistics = False
        s.show.computationTime = False
        s.parallel.numberOfThreads = 1
        return s

    def run(self, n_steps: int) -> float:
        """Integrate ``n_steps`` steps on from the current state; returns the wall time of SolveDynamic only.

        The end state becomes the system's initial state (``updateInitialValues``), so consecutive
        calls continue the motion. Stored sensor data hold the last call only.
        """
        s = self.settings(n_steps)
        t0 = time.perf_counter()
        ok = self.mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44, updateInitialValues=True)
        wall = time.perf_counter() - t0
        if not ok:
            raise RuntimeError("SolveDynamic did not finish")
        self.steps_done += int(n_steps)
        self.wall_s += wall
        return wall

    # ---------------------------------------------------------------- state and checks
    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """Current ODE2 coordinates and velocities (absolute: the reference coordinates are zero)."""
        cfg = exu.ConfigurationType.Current
        q = np.asarray(self.mbs.systemData.GetODE2Coordinates(configuration=cfg), float)
        v = np.asarray(self.mbs.systemData.GetODE2Coordinates_t(configuration=cfg), float)
        return q, v

    def contact_forces(self) -> dict[str, np.ndarray]:
        """Contact force vectors on the rollers (``[Z, 3]``) from the engine's ``Force`` output.

        ``Force`` is the force the contact puts on marker 0, the roller (normal + friction).
        """
        ovt = exu.OutputVariableType.Force
        f_in = np.array([self.mbs.GetObjectOutput(c, ovt) for c in self.inner_contacts], float)
        f_out = np.array([self.mbs.GetObjectOutput(c, ovt) for c in self.outer_contacts], float)
        return {"inner": f_in, "outer": f_out}

    def checks(self) -> dict[str, Any]:
        """Sanity numbers of the current state, and of the stored sensor histories if any.

        ``finite``; ``max_radial_deviation_m`` (largest ``| |x_roller| - seated value |``, seated value =
        the initial radial position) and ``rollers_seated`` (<= 50 um); ``ring_speed_rad_s`` (end),
        ``ring_speed_rel_error`` (largest) and ``ring_speed_held`` (<= 1 %); at the end state also
        ``max_outer_penetration_m``, ``min_inner_gap_m`` and ``min_roller_spacing_ratio`` (closest
        neighbours' angular distance over 2 pi / Z; there is no cage to keep them apart).
        """
        d = self.derived
        z = self.n_rollers
        q, v = self.state()
        finite = bool(np.all(np.isfinite(q)) and np.all(np.isfinite(v)))
        xy0 = self.q0.reshape(-1, 3)[1:z + 1, :2]
        rho0 = np.hypot(xy0[:, 0], xy0[:, 1])
        xy = q.reshape(-1, 3)[1:z + 1, :2]
        rho = np.hypot(xy[:, 0], xy[:, 1])
        dev = np.abs(rho - rho0)
        w_set = d.inner_speed_rad_s
        w_ring = float(v[2])
        out: dict[str, Any] = {
            "finite": finite,
            "t_s": self.steps_done * self.step,
            "max_radial_deviation_m": float(np.max(dev)) if finite else math.inf,
            "ring_speed_rad_s": w_ring,
            "ring_speed_rel_error": abs(w_ring - w_set) / w_set if w_set else abs(w_ring),
        }
        ring_xy = q[0:2]
        r = d.roller_radius_m
        out["max_outer_penetration_m"] = float(np.max(rho + r - 0.5 * d.outer_raceway_diameter_m))
        gap_in = np.hypot(xy[:, 0] - ring_xy[0], xy[:, 1] - ring_xy[1]) - r - 0.5 * d.inner_raceway_diameter_m
        out["min_inner_gap_m"] = float(np.min(gap_in))
        # no cage: how close have neighbouring rollers come, as a fraction of the nominal pitch angle
        ang = np.sort(np.mod(np.arctan2(xy[:, 1], xy[:, 0]), 2.0 * math.pi))
        spacing = np.diff(np.concatenate([ang, ang[:1] + 2.0 * math.pi]))
        out["min_roller_spacing_ratio"] = float(np.min(spacing) * z / (2.0 * math.pi)) if finite else math.nan
        if "roller_positions" in self.sensors:
            hist = [np.asarray(self.mbs.GetSensorStoredData(sn), float) for sn in self.sensors["roller_positions"]]
            rho_hist = np.array([np.hypot(h[:, 1], h[:, 2]) for h in hist])  # [Z, n_t]
            w_hist = np.asarray(self.mbs.GetSensorStoredData(self.sensors["ring_angular_velocity"]), float)[:, -1]
            out["history_samples"] = int(rho_hist.shape[1])
            if np.all(np.isfinite(rho_hist)) and np.all(np.isfinite(w_hist)):
                out["max_radial_deviation_m"] = max(out["max_radial_deviation_m"],
                                                    float(np.max(np.abs(rho_hist - rho0[:, None]))))
                out["ring_speed_rel_error"] = max(out["ring_speed_rel_error"],
                                                  float(np.max(np.abs(w_hist - w_set))) / w_set)
            else:
                out["finite"] = False
        out["rollers_seated"] = bool(out["finite"] and out["max_radial_deviation_m"] <= SEATED_TOLERANCE_M)
        out["ring_speed_held"] = bool(out["finite"] and out["ring_speed_rel_error"] <= SPEED_TOLERANCE)
        return out


def _initial_gaps(q0: np.ndarray, d: Derived, z: int) -> tuple[np.ndarray, np.ndarray]:
    """Initial inner and outer gaps of every roller (negative: in contact), as the engine computes them."""
    nodes = q0.reshape(-1, 3)
    ring = nodes[0, :2]
    xy = nodes[1:z + 1, :2]
    r = d.roller_radius_m
    g_in = np.hypot(xy[:, 0] - ring[0], xy[:, 1] - ring[1]) - (r + 0.5 * d.inner_raceway_diameter_m)
    g_out = 0.5 * d.outer_raceway_diameter_m - r - np.hypot(xy[:, 0], xy[:, 1])
    return g_in, g_out


def build_builtin_bearing(params: BearingParams | None = None, step: float = 2e-6, *, gravity: bool = True,
                          ring_inertia_factor: float = 1e6, speed_fraction: float = 1.0,
                          max_discontinuous_iterations: int = 1, sensor_period: float | None = None,
                          contact_sensors: bool = False, node_markers: bool = True) -> BuiltinBearing:
    """Build the built-in-contact bearing (see the module docstring for every modelling choice).

    ``params`` default to :class:`BearingParams`; ``step`` is the fixed RK44 step in s. ``gravity``
    False removes gravity (the initial state is then computed without it too). ``sensor_period``
    adds internal sensors on the roller positions and the ring speed for the checks, stored every
    ``sensor_period`` s (keep it >= 1e-4 s when timing: sensors cost time); None (default) adds no
    sensor. ``contact_sensors`` (needs ``sensor_period``) also stores the ``Force`` output of every
    contact, under ``sensors["inner_forces"]`` and ``sensors["outer_forces"]``. ``node_markers``
    (default) puts the contact markers on the nodes (``MarkerNodeRigid``, ground: ``NodePointGround``);
    False puts them on the bodies (``MarkerBodyRigid``, ground: ``ObjectGround``): the same points and
    the same results to the last bit, but about a third slower per step.
    """
    if params is None:
        params = BearingParams()
    if not (step > 0.0 and math.isfinite(step)):
        raise ValueError(f"step must be > 0, got {step!r}")
    if sensor_period is not None and not (sensor_period > 0.0 and math.isfinite(sensor_period)):
        raise ValueError(f"sensor_period must be > 0, got {sensor_period!r}")
    if contact_sensors and sensor_period is None:
        raise ValueError("contact_sensors needs a sensor_period")
    if ring_inertia_factor < 1.0:
        raise ValueError(f"ring_inertia_factor must be >= 1, got {ring_inertia_factor!r}")
    if not gravity:
        params = params.replace(operating__gravity=0.0)
    d = derive(params)
    z = params.geometry.n_rollers
    q0, v0, _ = quasi_static_state(params, d, speed_fraction)

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()

    masses = [(d.inner_ring_mass_kg, d.inner_ring_inertia_kg_m2 * ring_inertia_factor)]
    masses += [(d.roller_mass_kg, d.roller_inertia_kg_m2)] * z
    masses += [(d.cage_mass_kg, d.cage_inertia_kg_m2)]
    nodes: list[int] = []
    bodies: list[int] = []
    for i, (m, inertia) in enumerate(masses):
        k = 3 * i
        node = mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0],
                                               initialCoordinates=[float(x) for x in q0[k:k + 3]],
                                               initialVelocities=[float(x) for x in v0[k:k + 3]]))
        bodies.append(mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=m, inertia=inertia)))
        nodes.append(node)
    if node_markers:  # markers on the nodes: the same point (the body centre), cheaper to evaluate
        ground_node = mbs.AddNode(eii.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
        m_ground = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=ground_node))
        markers = [mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=n)) for n in nodes]
    else:
        ground = mbs.AddObject(eii.ObjectGround())
        m_ground = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
        markers = [mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=b, localPosition=[0.0, 0.0, 0.0])) for b in bodies]
    m_ring = markers[0]

    load = mbs.AddLoad(eii.LoadForceVector(markerNumber=m_ring,
                                           loadVector=[0.0, -params.operating.radial_load, 0.0]))
    g = params.operating.gravity
    if g > 0.0:
        for b in bodies[:z + 1]:  # ring and rollers; the contact-free cage carries none
            mm = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=b))
            mbs.AddLoad(eii.LoadMassProportional(markerNumber=mm, loadVector=[0.0, -g, 0.0]))

    mu_d, v_reg = traction_friction(params)
    contact = {
        "contactStiffness": d.stiffness_raceway_N_m10_9,
        "contactStiffnessExponent": HERTZ_LINE_EXPONENT,
        "contactDamping": 0.0,
        "impactModel": 1,
        "restitutionCoefficient": hunt_crossley_restitution(params.damping.restitution),
        "minimumImpactVelocity": params.damping.reference_speed,
        "dynamicFriction": mu_d,
        "frictionProportionalZone": v_reg,
    }
    r = d.roller_radius_m
    g_in, g_out = _initial_gaps(q0, d, z)
    inner: list[int] = []
    outer: list[int] = []
    for j in range(z):
        m_roller = markers[j + 1]
        # data: [gap, |tangential velocity|, impact velocity, plastic overlap]; the initial state is
        # (nearly) pure rolling, so the slip starts in the proportional zone (0 < v_reg)
        nd_in = mbs.AddNode(eii.NodeGenericData(initialCoordinates=[float(g_in[j]), 0.0, 0.0, 0.0],
                                                numberOfDataCoordinates=4))
        inner.append(mbs.AddObject(eii.ObjectContactSphereSphere(
            markerNumbers=[m_roller, m_ring], nodeNumber=nd_in,
            spheresRadii=[r, 0.5 * d.inner_raceway_diameter_m], isHollowSphere1=False, **contact)))
        nd_out = mbs.AddNode(eii.NodeGenericData(initialCoordinates=[float(g_out[j]), 0.0, 0.0, 0.0],
                                                 numberOfDataCoordinates=4))
        outer.append(mbs.AddObject(eii.ObjectContactSphereSphere(
            markerNumbers=[m_roller, m_ground], nodeNumber=nd_out,
            spheresRadii=[r, 0.5 * d.outer_raceway_diameter_m], isHollowSphere1=True, **contact)))

    sensors: dict[str, Any] = {}
    if sensor_period is not None:
        ovt = exu.OutputVariableType
        sensors["roller_positions"] = [
            mbs.AddSensor(eii.SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False,
                                         outputVariableType=ovt.Position)) for n in nodes[1:z + 1]]
        sensors["ring_angular_velocity"] = mbs.AddSensor(eii.SensorNode(
            nodeNumber=nodes[0], storeInternal=True, writeToFile=False, outputVariableType=ovt.AngularVelocity))
        if contact_sensors:
            for key, items in (("inner_forces", inner), ("outer_forces", outer)):
                sensors[key] = [mbs.AddSensor(eii.SensorObject(objectNumber=c, storeInternal=True, writeToFile=False,
                                                               outputVariableType=ovt.Force)) for c in items]
    mbs.Assemble()
    return BuiltinBearing(SC=SC, mbs=mbs, params=params, derived=d, step=step, q0=q0, v0=v0,
                          ring_node=nodes[0], roller_nodes=nodes[1:z + 1], cage_node=nodes[-1],
                          inner_contacts=inner, outer_contacts=outer, load_number=load,
                          max_discontinuous_iterations=max_discontinuous_iterations,
                          sensor_period=sensor_period, sensors=sensors)


def time_builtin(params: BearingParams | None = None, step: float = 2e-6, n_steps: int = 5000,
                 repeats: int = 3, sensor_period: float | None = MIN_SENSOR_PERIOD,
                 **build_options: Any) -> dict[str, Any]:
    """Time ``n_steps`` RK44 steps of the built-in-contact bearing, best of ``repeats``.

    Each repeat rebuilds the system (fresh initial state, fresh contact data); only the
    ``SolveDynamic`` call is timed (``time.perf_counter``). The timed runs store the roller positions
    and the ring speed every ``sensor_period`` s (>= 1e-4 s; the cost is below the timing noise), so
    ``checks`` (see :meth:`BuiltinBearing.checks`) covers the whole last run, not only its end;
    ``sensor_period=None`` times without any sensor and checks the end state only. ``all_finite``:
    every repeat ended finite. ``build_options`` go to :func:`build_builtin_bearing`.
    """
    if n_steps < 1 or repeats < 1:
        raise ValueError("n_steps and repeats must be >= 1")
    if sensor_period is not None and sensor_period < MIN_SENSOR_PERIOD:
        raise ValueError(f"sensor_period must be >= {MIN_SENSOR_PERIOD} s when timing, got {sensor_period!r}")
    walls: list[float] = []
    all_finite = True
    model: BuiltinBearing | None = None
    for _ in range(repeats):
        model = build_builtin_bearing(params, step, sensor_period=sensor_period, **build_options)
        walls.append(model.run(n_steps))
        q, v = model.state()
        all_finite = all_finite and bool(np.all(np.isfinite(q)) and np.all(np.isfinite(v)))
    assert model is not None
    ms = [1e3 * w / n_steps for w in walls]
    checks = model.checks()
    checks["all_finite"] = all_finite
    return {
        "ms_per_step": min(ms),
        "ms_per_step_all": ms,
        "n_steps": int(n_steps),
        "step_s": float(step),
        "n_rollers": model.n_rollers,
        "checks": checks,
    }


def check_builtin(params: BearingParams | None = None, step: float = 2e-6, t_end: float = 0.02,
                  sensor_period: float = 1e-4, **build_options: Any) -> dict[str, Any]:
    """Run ``t_end`` seconds with sensors every ``sensor_period`` and return the checks over the whole run."""
    if sensor_period < MIN_SENSOR_PERIOD:
        raise ValueError(f"sensor_period must be >= {MIN_SENSOR_PERIOD} s, got {sensor_period!r}")
    model = build_builtin_bearing(params, step, sensor_period=sensor_period, **build_options)
    n_steps = int(round(t_end / step))
    wall = model.run(n_steps)
    out = model.checks()
    out["wall_s"] = wall
    out["ms_per_step_with_sensors"] = 1e3 * wall / n_steps
    return out


def time_model(step: float = 2e-6, n_steps: int = 5000, repeats: int = 3) -> dict[str, Any]:
    """Time the project's model (:class:`models.engines.exudyn_model.ExudynBearing`, default parameters, no
    sensors, records every 1e-4 s) over the same span; ``ms_per_step`` = 1e3 wall / steps_done, best of
    ``repeats``. Its wall time is that of its ``run`` (SolveDynamic plus its per-step Python checks)."""
    from vpocket_crb.models.engines.exudyn_model import ExudynBearing

    ms = []
    for _ in range(repeats):
        m = ExudynBearing(BearingParams(), step=step, record_period=1e-4, sensors=False)
        wall = m.run(n_steps * step)
        ms.append(1e3 * wall / m.steps_done)
    return {"ms_per_step": min(ms), "ms_per_step_all": ms, "n_steps": int(n_steps), "step_s": float(step)}


def main() -> None:  # pragma: no cover - a measuring script, not part of the tests
    """Time the baseline and the project's model in one process (alternating rounds); print JSON."""
    import argparse

    ap = argparse.ArgumentParser(description="Time the built-in-contact baseline against models.engines.exudyn_model.")
    ap.add_argument("--step", type=float, default=2e-6)
    ap.add_argument("--n-steps", type=int, default=5000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=2, help="alternating builtin/model rounds")
    ap.add_argument("--check-t-end", type=float, default=0.02, help="length of the checked run (0: none)")
    ap.add_argument("--no-model", action="store_true", help="skip timing models.engines.exudyn_model")
    a = ap.parse_args()
    res: dict[str, Any] = {"rounds": []}
    for _ in range(a.rounds):
        rnd: dict[str, Any] = {"builtin": time_builtin(step=a.step, n_steps=a.n_steps, repeats=a.repeats)}
        if not a.no_model:
            rnd["model"] = time_model(a.step, a.n_steps, a.repeats)
            rnd["ratio_model_over_builtin"] = rnd["model"]["ms_per_step"] / rnd["builtin"]["ms_per_step"]
        res["rounds"].append(rnd)
    res["builtin_ms_per_step_best"] = min(r["builtin"]["ms_per_step"] for r in res["rounds"])
    if not a.no_model:
        res["model_ms_per_step_best"] = min(r["model"]["ms_per_step"] for r in res["rounds"])
        res["ratio_model_over_builtin_best"] = res["model_ms_per_step_best"] / res["builtin_ms_per_step_best"]
    if a.check_t_end > 0:
        res["builtin_long_check"] = check_builtin(step=a.step, t_end=a.check_t_end)
    print(json.dumps(res, indent=2))


if __name__ == "__main__":  # pragma: no cover
    main()
