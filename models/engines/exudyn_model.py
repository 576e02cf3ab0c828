"""The bearing as an Exudyn multibody system (docs/model.md §9).

Bodies: inner ring, Z rollers and the cage are ``NodeRigidBody2D`` + ``ObjectRigidBody2D``
(the planar constraint of "rigid bodies with planar joints" is built into the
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
import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.engines.assembly import RecordHook, add_bearing
from vpocket_crb.models.engines.kernel_checks import check_force_buffers
from vpocket_crb.models.engines.progress import STOPPED_EARLY, finish_bar, simulation_bar
from vpocket_crb.models.engines.recording import Recording, failure_message, failure_time
from vpocket_crb.models.errors import DivergenceError
from vpocket_crb.models.params import defaults
from vpocket_crb.models.params.derived import Derived, derive
from vpocket_crb.models.params.kernel_parameters import pack_parameters
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.initial_state import quasi_static_state

# the compiled forms a case of this engine calls: the force callback and, for recording, the kernel itself
_CASE_KERNELS = (bf.callback_forces, bf.bearing_forces)


def kernels_cached() -> bool:
    """True when numba's on-disk cache holds a current compiled form of every kernel a case calls.

    Reads numba's cache index (a private interface of numba's ``FunctionCache``); where that
    interface is missing, answers True, so that nothing extra is started.

    Returns
    -------
    bool
        Whether numba's cache holds every kernel (True also where the cache index cannot be read).
    """
    try:
        return all(bool(k._cache._cache_file._load_index()) for k in _CASE_KERNELS)
    except (AttributeError, OSError):  # another numba: nothing extra
        return True


def cache_writable() -> bool:
    """True when numba can write this engine's kernels into its on-disk cache (a second process's compiled
    kernels then reach the case); False, too, where numba's cache interface cannot be read.

    Returns
    -------
    bool
        Whether the cache folder (or the nearest existing parent it would be created in) is writable.
    """
    try:
        folder = Path(bf.callback_forces._cache._cache_path)
    except AttributeError:
        return False
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    return os.access(folder, os.W_OK)


def compile_kernels() -> None:
    """Compile this engine's kernels into numba's on-disk cache (or load them from it): builds the
    default bearing, whose construction calls both compiled forms once."""
    ExudynBearing(BearingParams(), sensors=False)


def start_kernel_compile() -> subprocess.Popen | None:
    """On a first run (an empty numba cache), compile this engine's kernels in a second process.

    A balanced start compiles and runs the ODE twin's kernel first; meanwhile a second process,
    on the second core, compiles the Exudyn kernel into numba's on-disk cache, from which the case
    then loads it (numba writes its cache files atomically). On a warm cache nothing is started.

    Returns
    -------
    subprocess.Popen or None
        The compiling process (wait for it before building a model), or None.
    """
    if kernels_cached() or not cache_writable():
        return None  # nothing to compile, or a cache it could not write (each process compiles in memory)
    return subprocess.Popen([sys.executable, "-c", f"import {__name__} as m; m.compile_kernels()"],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)



class ExudynBearing:
    """Build and run the Exudyn model of one bearing at one operating point.

    Parameters
    ----------
    params : BearingParams
        The bearing and its operating point (SI).
    step : float
        Fixed RK44 step / s.
    record_period : float
        Recording period / s (rounded to a whole number of steps).
    speed_fraction : float
        Without ``q0``/``v0``: roller and cage speeds as a fraction / - of the epicyclic ones in the
        quasi-static initial state.
    q0, v0 : ndarray, optional
        Initial coordinates / (m, rad) and velocities / (m/s, rad/s), ``[x, y, phi]`` per node
        (inner ring, rollers, cage), e.g. from :func:`vpocket_crb.models.run.steady_start.balanced_start`.
    sensors : bool
        Add Exudyn node sensors of the angular velocities of the inner ring, the cage and roller 1.
    penetration_limit : float
        Interference / m above which :meth:`run` stops with a DivergenceError.

    Attributes
    ----------
    derived : Derived
        Quantities derived from ``params``.
    recording : Recording
        The recorded time series after :meth:`run`.
    steps_done : int
        Steps integrated so far.
    """

    def __init__(self, params: BearingParams, step: float = defaults.STEP,
                 record_period: float = defaults.MODEL_RECORD_PERIOD,
                 speed_fraction: float = 1.0, q0: np.ndarray | None = None,
                 v0: np.ndarray | None = None, sensors: bool = True,
                 penetration_limit: float = defaults.PENETRATION_LIMIT) -> None:
        if not (step > 0 and math.isfinite(step)):
            raise ValueError(f"step must be > 0, got {step!r}")
        self.params = params
        self.derived: Derived = derive(params)
        self.step = step
        self.record_every = max(1, int(round(record_period / step)))
        self.z = params.geometry.n_rollers
        self.n_nodes = self.z + 2
        self._buffers = bf.make_workspace(pack_parameters(params, self.derived, penetration_limit), self.z)
        self.ws, self.par, self.F, self.rec_buf, self.grec_buf, self.flag = self._buffers
        if q0 is None or v0 is None:
            q0, v0, _ = quasi_static_state(params, self.derived, speed_fraction)
        self.q0 = np.asarray(q0, float)
        self.v0 = np.asarray(v0, float)
        self.recording = Recording()
        self.steps_done = 0
        self.sensor_numbers: dict[str, int] = {}
        self._build(sensors)

    # ------------------------------------------------------------------ build
    def _build(self, sensors: bool) -> None:
        self.SC = exu.SystemContainer()
        mbs = self.mbs = self.SC.AddSystem()
        # RK44 calls the user function exactly 4 times per step (t, t+h/2, t+h/2, t+h), the first with
        # the accepted state of the step start: that call also records (every record_every steps)
        self._calls = {"n": 0, "step0": 0, "last": -1}
        items = add_bearing(mbs, self.params, q0=self.q0, v0=self.v0, derived=self.derived, workspace=self._buffers,
                            record=RecordHook(self._calls, self.record_every, self.recording))
        self.items = items
        self.nodes, self.acc_node = items.nodes, items.accumulator_node
        self._force_callback = items.force_callback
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
        items.warm_up()

    # ------------------------------------------------------------------ run
    def evaluate(self, q: np.ndarray, qd: np.ndarray, t: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Forces, per-roller and global records for a state (full q incl. accumulators).

        Parameters
        ----------
        q, qd : ndarray
            Coordinates (m, rad; then the accumulators / J) and their rates, shape (3 (z + 2) + N_ACC,).
        t : float
            Time / s.

        Returns
        -------
        F : ndarray
            Generalised forces of the force object, shape of ``q`` (N on x, y; N m on the rotations; powers / W
            on the accumulators).
        rec : ndarray
            Per-roller record, shape (z, N_REC) (columns ``REC_NAMES`` of ``contact_callbacks.kernel_layout``:
            forces / N, speeds / (m/s), powers / W).
        grec : ndarray
            Global record, shape (N_GREC,) (columns ``GREC_NAMES``: torque / (N m), energy / J, forces / N, ...).

        Raises
        ------
        ValueError
            If an array has the wrong shape or dtype for the kernel.
        """
        F = np.zeros_like(self.F)
        rec = np.zeros_like(self.rec_buf)
        grec = np.zeros_like(self.grec_buf)
        flag = np.zeros(4)
        q, qd = np.asarray(q, float), np.asarray(qd, float)
        check_force_buffers(q, qd, self.par, F, rec, grec, flag)
        bf.evaluate_forces(t, q, qd, self.par, F, rec, grec, flag, True)
        return F, rec, grec

    def _record(self, t: float, q: np.ndarray, qd: np.ndarray) -> None:
        F = np.zeros_like(self.F)
        rec = np.zeros_like(self.rec_buf)
        grec = np.zeros_like(self.grec_buf)
        flag = np.zeros(4)
        check_force_buffers(q, qd, self.par, F, rec, grec, flag)
        bf.evaluate_forces(t, q, qd, self.par, F, rec, grec, flag, True)
        nb = 3 * self.n_nodes
        self.recording.append(t, q[:nb], qd[:nb], qd[nb:], rec, grec)

    def _failure(self) -> str | None:
        return failure_message(self.flag, self.z, self.par[bf.P_PEN_LIMIT])

    def _truncate_after_failure(self) -> None:
        """Drop records taken after the first non-finite state or the first over-limit contact."""
        self.recording.truncate_after(failure_time(self.flag))

    def run(self, t_end: float, stop: Callable[[ExudynBearing], bool] | None = None,
            check_every: float = defaults.CHECK_EVERY, progress: bool = False) -> float:
        """Integrate with RK4 at the fixed step from the current time to t_end (or until
        ``stop`` returns True at a check).  Returns the wall time.  Raises DivergenceError
        (recording kept up to the failure).

        Exudyn integrates chunks of ``check_every`` simulated seconds; between chunks the
        state is handed on as the next chunk's initial state, and divergence, progress and
        ``stop`` are checked, so no Python runs per step besides the force callback.

        Parameters
        ----------
        t_end : float
            Simulated time / s to integrate to (from time 0 of the run; steps already done count).
        stop : callable, optional
            ``stop(model) -> bool``, checked every ``check_every``; True ends the run early.
        check_every : float
            Simulated time / s between the checks.
        progress : bool
            Progress bar on stderr.

        Returns
        -------
        float
            Wall-clock time of the run / s.

        Raises
        ------
        DivergenceError
            If the state becomes non-finite or an interference exceeds the penetration limit.
        """
        mbs = self.mbs
        sysdata = mbs.systemData
        s = exu.SimulationSettings()
        h = self.step
        n_total = int(round(t_end / h))
        chunk = max(1, int(round(check_every / h)))
        s.timeIntegration.verboseMode = 0
        s.timeIntegration.explicit.computeEndOfStepAccelerations = False
        # the system mass matrix is block diagonal (rigid bodies, unit accumulator block): sparse LU,
        # not the dense 94 x 94 factorisation (same solution up to rounding)
        s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        s.solution.file.write = False
        s.solution.sensors.writePeriod = self.record_every * h
        s.show.statistics = False
        s.show.computationTime = False
        t_wall0 = time.perf_counter()
        bar = simulation_bar(n_total * h, progress, self.steps_done * h)
        failure = None
        while self.steps_done < n_total:
            n = min(chunk, n_total - self.steps_done)
            t0 = self.steps_done * h
            if self.steps_done > 0:  # continue from the current state
                state = sysdata.GetSystemState(configuration=exu.ConfigurationType.Current)
                sysdata.SetSystemState(systemStateList=state, configuration=exu.ConfigurationType.Initial)
                # stored sensor data and sensor files continue over the chunks (sensor_data drops the
                # row each chunk repeats at its start)
                s.solution.sensors.append = True
                s.solution.sensors.writeHeader = False
            s.timeIntegration.startTime = t0
            s.timeIntegration.endTime = t0 + n * h
            s.timeIntegration.numberOfSteps = n
            self._calls["n"] = 0
            self._calls["step0"] = self.steps_done
            mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44)
            self.steps_done += n
            t = self.steps_done * h
            q = np.asarray(sysdata.GetODE2Coordinates(configuration=exu.ConfigurationType.Current))
            qd = np.asarray(sysdata.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Current))
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
                failure = f"state is not finite (NaN/inf) by t = {t:.6g} s"
            failure = self._failure() or failure
            if failure:
                self._truncate_after_failure()
                break
            if self.steps_done % self.record_every == 0 and self._calls["last"] < self.steps_done:
                self._calls["last"] = self.steps_done
                self._record(t, q, qd)
            bar.update(t * 1e3 - bar.n)
            if stop is not None and stop(self):
                finish_bar(bar, STOPPED_EARLY)
                break
        wall = time.perf_counter() - t_wall0
        bar.close()
        if failure:
            raise DivergenceError(failure)
        return wall

    def sensor_data(self, name: str) -> np.ndarray:
        """A sensor's rows [t, values...] over all chunks run so far.

        Parameters
        ----------
        name : str
            Key of ``sensor_numbers``, e.g. ``"cage_angular_velocity"``.

        Returns
        -------
        ndarray
            Rows [t / s, values...] (angular velocities / (rad/s)).

        Raises
        ------
        KeyError
            If no sensor of that name was added.
        """
        from vpocket_crb.models.engines.sensors import drop_repeated_rows
        return drop_repeated_rows(self.mbs.GetSensorStoredData(self.sensor_numbers[name]))
