"""The bearing as an Exudyn multibody system (docs/model.md §9).

Bodies: inner ring, Z rollers and the cage are ``NodeRigidBody2D`` + ``ObjectRigidBody2D``
(the planar constraint of the user's "rigid bodies with planar joints" is built into the
planar node: x, y and the rotation about z are its only coordinates).  The outer ring is
ground.  One ``ObjectGenericODE2`` over all nodes carries the contact forces: its force
user function (:mod:`contact_callbacks.bearing_forces`) evaluates every contact in one
compiled call.  Its mass matrix is zero on the bodies' coordinates (their mass is in the
rigid bodies) and unity on an extra ``NodeGenericODE2`` whose accelerations are the
powers, so its velocities integrate drive work and dissipation with the same RK4 stages.

The inner ring's speed is prescribed by the drive torque that cancels all other moments
on it (computed in the callback), so its angular acceleration is exactly zero; this is the
explicit form of the velocity constraint that Exudyn's explicit solvers would drop.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from contact_callbacks import bearing_forces as bf

from .derived import Derived, derive
from .initial_state import quasi_static_state
from .parameters import BearingParams
from .recording import Recording


class DivergenceError(RuntimeError):
    """The state left the physical range; the message names time, body and contact."""


class ExudynBearing:
    """Build and run the Exudyn model of one bearing at one operating point."""

    def __init__(self, params: BearingParams, step: float = 1.0e-6, record_period: float = 2.0e-5,
                 speed_fraction: float = 1.0, q0: np.ndarray | None = None,
                 v0: np.ndarray | None = None, sensors: bool = True, penetration_limit: float = 50e-6) -> None:
        if not (step > 0 and math.isfinite(step)):
            raise ValueError(f"step must be > 0, got {step!r}")
        self.params = params
        self.derived: Derived = derive(params)
        self.step = step
        self.record_every = max(1, int(round(record_period / step)))
        self.z = params.geometry.n_rollers
        self.n_nodes = self.z + 2
        self.par = bf.pack_parameters(params, self.derived, penetration_limit)
        self.F, self.rec_buf, self.grec_buf, self.flag = bf.make_buffers(self.z)
        if q0 is None or v0 is None:
            q0, v0, _ = quasi_static_state(params, self.derived, speed_fraction)
        self.q0 = np.asarray(q0, float)
        self.v0 = np.asarray(v0, float)
        self.recording = Recording()
        self.sensor_numbers: dict[str, int] = {}
        self._build(sensors)

    # ------------------------------------------------------------------ build
    def _build(self, sensors: bool) -> None:
        d = self.derived
        self.SC = exu.SystemContainer()
        mbs = self.SC.AddSystem()
        self.mbs = mbs
        masses = [(d.inner_ring_mass_kg, d.inner_ring_inertia_kg_m2)]
        masses += [(d.roller_mass_kg, d.roller_inertia_kg_m2)] * self.z
        masses += [(d.cage_mass_kg, d.cage_inertia_kg_m2)]
        self.nodes = []
        for i, (m, inertia) in enumerate(masses):
            k = 3 * i
            node = mbs.AddNode(eii.NodeRigidBody2D(
                referenceCoordinates=[0.0, 0.0, 0.0],
                initialCoordinates=list(self.q0[k:k + 3]),
                initialVelocities=list(self.v0[k:k + 3])))
            mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=m, inertia=inertia))
            self.nodes.append(node)
        self.acc_node = mbs.AddNode(eii.NodeGenericODE2(
            referenceCoordinates=[0.0] * bf.N_ACC, initialCoordinates=[0.0] * bf.N_ACC,
            initialCoordinates_t=[0.0] * bf.N_ACC, numberOfODE2Coordinates=bf.N_ACC))
        n_q = 3 * self.n_nodes + bf.N_ACC
        mass = exu.MatrixContainer()
        mass.SetWithSparseMatrix(np.array([[3 * self.n_nodes + k, 3 * self.n_nodes + k, 1.0]
                                           for k in range(bf.N_ACC)]),
                                 numberOfRows=n_q, numberOfColumns=n_q, useDenseMatrix=False)
        kernel = bf.bearing_forces
        par, F, rec, grec, flag = self.par, self.F, self.rec_buf, self.grec_buf, self.flag

        def force_callback(mbs_, t, item_number, q, q_t):  # noqa: ARG001 - Exudyn's signature
            kernel(t, np.asarray(q), np.asarray(q_t), par, F, rec, grec, flag, False)
            return F

        self._force_callback = force_callback
        mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=self.nodes + [self.acc_node], massMatrix=mass,
                                            forceUserFunction=force_callback))
        if sensors:
            ovt = exu.OutputVariableType
            for name, node in (("inner_ring", self.nodes[0]), ("cage", self.nodes[-1])):
                self.sensor_numbers[f"{name}_angular_velocity"] = mbs.AddSensor(eii.SensorNode(
                    nodeNumber=node, storeInternal=True, writeToFile=False,
                    outputVariableType=ovt.AngularVelocity))
            self.sensor_numbers["roller1_angular_velocity"] = mbs.AddSensor(eii.SensorNode(
                nodeNumber=self.nodes[1], storeInternal=True, writeToFile=False,
                outputVariableType=ovt.AngularVelocity))
        mbs.Assemble()
        # warm-up call (compiles the kernel once, from numba's cache when present)
        self.F[:] = 0.0
        kernel(0.0, np.concatenate([self.q0, np.zeros(bf.N_ACC)]),
               np.concatenate([self.v0, np.zeros(bf.N_ACC)]), par, F, rec, grec, flag, True)
        self.flag[:] = 0.0

    # ------------------------------------------------------------------ run
    def evaluate(self, q: np.ndarray, qd: np.ndarray, t: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Forces, per-roller and global records for a state (full q incl. accumulators)."""
        F = np.zeros_like(self.F)
        rec = np.zeros_like(self.rec_buf)
        grec = np.zeros_like(self.grec_buf)
        flag = np.zeros(4)
        bf.bearing_forces(t, np.asarray(q, float), np.asarray(qd, float), self.par, F, rec, grec, flag, True)
        return F, rec, grec

    def _record(self, t: float, q: np.ndarray, qd: np.ndarray) -> None:
        F = np.zeros_like(self.F)
        rec = np.zeros_like(self.rec_buf)  # the arc pocket writes walls a and c only
        grec = np.zeros_like(self.grec_buf)
        flag = np.zeros(4)
        bf.bearing_forces(t, q, qd, self.par, F, rec, grec, flag, True)
        nb = 3 * self.n_nodes
        r = self.recording
        r.t.append(t)
        r.q.append(q[:nb].copy())
        r.qd.append(qd[:nb].copy())
        r.acc.append(qd[nb:].copy())
        r.rec.append(rec.astype(np.float32))
        r.grec.append(grec.copy())

    def run(self, t_end: float, stop: Callable[[ExudynBearing], bool] | None = None,
            check_every: float = 5.0e-3, progress: bool = False, t_max: float | None = None) -> float:
        """Integrate with RK4 at the fixed step until t_end (or until ``stop`` returns True
        at a check).  Returns the wall time.  Raises DivergenceError (recording kept)."""
        mbs = self.mbs
        s = exu.SimulationSettings()
        n_steps = int(round(t_end / self.step))
        s.timeIntegration.numberOfSteps = n_steps
        s.timeIntegration.endTime = n_steps * self.step
        s.timeIntegration.verboseMode = 0
        s.timeIntegration.explicit.computeEndOfStepAccelerations = False
        s.solution.file.write = False
        s.solution.sensors.writePeriod = self.record_every * self.step
        s.show.statistics = False
        s.show.computationTime = False
        state = {"step": 0, "next_check": check_every, "failure": None, "last_print": 0.0}
        sysdata = mbs.systemData
        cfg = exu.ConfigurationType.Current
        record_every = self.record_every
        t_wall0 = time.perf_counter()
        t_final = s.timeIntegration.endTime
        start_time = 0.0

        def post_step(mbs_, t):
            if t <= start_time:  # Exudyn calls it once before the first step
                return True
            state["step"] += 1
            if state["step"] % record_every:
                return True
            q = np.asarray(sysdata.GetODE2Coordinates(configuration=cfg))
            qd = np.asarray(sysdata.GetODE2Coordinates_t(configuration=cfg))
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
                state["failure"] = f"state is not finite (NaN/inf) at t = {t:.6g} s"
                return False
            if self.flag[0] != 0.0:
                body = int(self.flag[1])
                contact = bf.FLAG_CONTACT_NAMES[int(self.flag[2])]
                who = "cage" if body >= self.z else f"roller {body + 1}"
                state["failure"] = (f"penetration beyond {self.par[bf.P['pen_limit']] * 1e6:.0f} um at "
                                    f"t = {self.flag[3]:.6g} s: {who}, {contact} contact")
                return False
            self._record(t, q, qd)
            now = time.perf_counter()
            if progress and now - state["last_print"] > 0.5:
                state["last_print"] = now
                el = now - t_wall0
                frac = t / t_final
                eta = el * (1.0 - frac) / max(frac, 1e-9)
                bar = "#" * int(30 * frac)
                sys.stderr.write(f"\r[{bar:<30}] t = {t * 1e3:8.2f} ms of {t_final * 1e3:.1f} ms"
                                 f"  wall {el:6.1f} s  left <= {eta:6.1f} s ")
                sys.stderr.flush()
            if stop is not None and t >= state["next_check"]:
                state["next_check"] = t + check_every
                if stop(self):
                    return False
            return True

        mbs.SetPostStepUserFunction(post_step)
        if not self.recording.t:
            q = np.asarray(sysdata.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial))
            qd = np.asarray(sysdata.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Initial))
            self._record(0.0, q, qd)
        mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44)
        wall = time.perf_counter() - t_wall0
        self.steps_done = state["step"]
        if progress:
            sys.stderr.write("\n")
        if state["failure"]:
            raise DivergenceError(state["failure"])
        return wall

    def sensor_data(self, name: str) -> np.ndarray:
        return np.asarray(self.mbs.GetSensorStoredData(self.sensor_numbers[name]))
