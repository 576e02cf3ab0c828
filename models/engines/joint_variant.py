"""The bearing with 3-D rigid bodies held in the radial plane by Exudyn joints.

The default model (:mod:`models.engines.exudyn_model`, docs/model.md §9) gives every body a
``NodeRigidBody2D``: the planar constraint is built into the node.  This variant builds
"rigid bodies with planar joints" literally: the inner ring, every roller and the cage are 3-D rigid bodies
(``NodeRigidBodyRxyz`` + ``ObjectRigidBody`` with the full inertia of a cylinder, ring or
cage, roller axis along z), and each is held in the x-y plane by a joint to ground:

* ``constraint="generic_joint"`` (default): an ``ObjectJointGeneric`` between a ground marker
  and the body's ``MarkerNodeRigid`` with ``constrainedAxes = [0, 0, 1, 1, 1, 0]`` - z
  translation and the tilts about x and y locked, x, y and the rotation about z free; this is
  Exudyn's planar joint.  Its constraint equations are algebraic (Lagrange multipliers), so
  it needs an implicit solver (generalized-alpha or TrapezoidalIndex2); Exudyn's explicit
  solvers abort on it.
* ``constraint="coordinate"``: three ``CoordinateConstraint`` objects per body tie z, rx and
  ry to a ground coordinate.  These are the only constraints Exudyn's explicit solvers
  accept (they eliminate them), so this form also runs with RK44.

The contact forces come from the same compiled kernel as the planar model
(:func:`contact_callbacks.bearing_forces.bearing_forces`): one ``ObjectGenericODE2`` over the
3-D nodes (and the energy-accumulator node) gathers each node's (x, y, rz) and their rates
into the kernel's planar vectors and scatters [Fx, Fy, Mz] back onto the x, y, rz
coordinates.  For ``NodeRigidBodyRxyz`` (Tait-Bryan angles x-y-z) held at rx = ry = 0 the
rotation about z *is* rz, the angular velocity is d(rz)/dt and the generalized force of rz
is Mz, so the mapping is exact.  Under implicit solvers the object's Jacobian comes from
:func:`planar_jacobian` (finite differences of the kernel inside numba, one Python call)
instead of Exudyn's numerical differentiation through Python (2 n Python calls).

``bodies="planar"`` builds the default ``NodeRigidBody2D`` layout with the same solver
choices, so that the joint formulation can be compared with the planar nodes under the
same integrator.  The recording (:class:`models.engines.recording.Recording`) is in the planar
layout ([x, y, phi] per body), so :mod:`models.analysis.results` applies unchanged.
See docs/planar_joint_variant.md.
"""

from __future__ import annotations

import math
import time
from typing import Literal

import exudyn as exu
import exudyn.itemInterface as eii
import numba
import numpy as np
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.contact_callbacks import laws, pocket_geometry
from vpocket_crb.contact_callbacks.jit_cache import invalidate_stale_cache
from vpocket_crb.models.engines.kernel_checks import check_force_buffers
from vpocket_crb.models.engines.recording import Recording, failure_message
from vpocket_crb.models.errors import DivergenceError
from vpocket_crb.models.params import defaults
from vpocket_crb.models.params.derived import Derived, derive
from vpocket_crb.models.params.kernel_parameters import pack_parameters
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.initial_state import quasi_static_state

invalidate_stale_cache(__file__, [bf.__file__, laws.__file__, pocket_geometry.__file__])

Bodies = Literal["rigid3d", "planar"]
Constraint = Literal["generic_joint", "coordinate"]
Solver = Literal["generalized_alpha", "trapezoidal_index2", "rk44"]
JacobianMode = Literal["kernel", "exudyn"]
LinearSolver = Literal["sparse", "dense"]

#: index of x, y and the rotation about z in a NodeRigidBodyRxyz's [x, y, z, rx, ry, rz]
RXYZ_PLANAR = (0, 1, 5)
#: the out-of-plane coordinates the joints hold at zero
RXYZ_OUT_OF_PLANE = (2, 3, 4)

_kernel = bf.bearing_forces
_N_REC = bf.N_REC
_N_GREC = bf.N_GREC
_P_Z = bf.P_Z

_SOLVERS = {
    "generalized_alpha": exu.DynamicSolverType.GeneralizedAlpha,
    "trapezoidal_index2": exu.DynamicSolverType.TrapezoidalIndex2,
    "rk44": exu.DynamicSolverType.RK44,
}


def body_inertias(p: BearingParams, d: Derived) -> list[tuple[float, tuple[float, float, float]]]:
    """Mass and principal inertias (Jxx, Jyy, Jzz) about the centre of the inner ring, each
    roller and the cage, axis of symmetry z.

    Jzz is the planar model's inertia (:func:`models.params.derived.derive`).  The transverse
    inertias: roller (solid cylinder) m (3 r^2 + l^2) / 12; inner ring (hollow cylinder of
    the ring width) m (3 (ro^2 + ri^2) + w^2) / 12; cage (axisymmetric for Z >= 3, so
    ∫x^2 dm = Jzz / 2) Jzz / 2 + ∫z^2 dm of the ring of the cage width less the pockets of
    the roller length.  With the tilts locked by the joints they only enter the reaction
    torques, not the motion; they must be positive for a regular mass matrix.

    Parameters
    ----------
    p : BearingParams
        The bearing (SI).
    d : Derived
        Its derived data (masses / kg, planar inertias / (kg m^2)).

    Returns
    -------
    list of (float, (float, float, float))
        Per body (inner ring, z rollers, cage): mass / kg and (Jxx, Jyy, Jzz) / (kg m^2).
    """
    g = p.geometry
    r = d.roller_radius_m
    m_r = d.roller_mass_kg
    j_roller = m_r * (3.0 * r**2 + g.roller_length**2) / 12.0
    ro, ri = 0.5 * d.inner_raceway_diameter_m, 0.5 * g.bore_diameter
    m_i = d.inner_ring_mass_kg
    j_ring = m_i * (3.0 * (ro**2 + ri**2) + g.width**2) / 12.0
    rho_c = p.materials.cage.density
    co, ci = 0.5 * g.cage_outer_diameter, 0.5 * g.cage_inner_diameter
    pocket_volume = (g.roller_diameter + 2.0 * p.pocket.clearance) * (co - ci) * g.roller_length
    z2 = rho_c * (math.pi * (co**2 - ci**2) * g.cage_width**3
                  - g.n_rollers * pocket_volume * g.roller_length**2) / 12.0
    j_cage = 0.5 * d.cage_inertia_kg_m2 + z2
    out = [(m_i, (j_ring, j_ring, d.inner_ring_inertia_kg_m2))]
    out += [(m_r, (j_roller, j_roller, d.roller_inertia_kg_m2))] * g.n_rollers
    out += [(d.cage_mass_kg, (j_cage, j_cage, d.cage_inertia_kg_m2))]
    return out


@numba.njit(cache=True)
def planar_jacobian(t: float, q: np.ndarray, qd: np.ndarray, par: np.ndarray, n_body: int,
                    f_q: float, f_v: float, J: np.ndarray) -> None:
    """J[:, j] = -(f_q dF/dq_j + f_v dF/dqd_j) for the kernel's planar layout, j < n_body.

    Forward differences with Exudyn's default step (1e-7 relative, at least 1e-9 absolute);
    the accumulator coordinates (j >= n_body) do not enter the forces.  Writes J in place
    (rows: all kernel outputs, including the accumulator powers).

    Parameters
    ----------
    t : float
        Time / s.
    q, qd : ndarray
        Coordinates (m, rad; accumulators / J) and their rates in the kernel's planar layout.
    par : ndarray
        The force kernel's parameter vector.
    n_body : int
        Number of body coordinates, 3 (z + 2).
    f_q, f_v : float
        Exudyn's factors on the position and velocity derivatives.
    J : ndarray
        Output, shape (len(q), n_body); overwritten.
    """
    n = J.shape[0]
    z = int(par[_P_Z])
    F0 = np.zeros(n)
    F1 = np.zeros(n)
    rec = np.zeros((z, _N_REC))
    grec = np.zeros(_N_GREC)
    flag = np.zeros(4)
    qq = q.copy()
    vv = qd.copy()
    _kernel(t, qq, vv, par, F0, rec, grec, flag, False)
    for j in range(n_body):
        eps = 1e-7 * max(abs(q[j]), 1e-2)
        qq[j] = q[j] + eps
        _kernel(t, qq, vv, par, F1, rec, grec, flag, False)
        qq[j] = q[j]
        for i in range(n):
            J[i, j] = -f_q * (F1[i] - F0[i]) / eps
        eps = 1e-7 * max(abs(qd[j]), 1e-2)
        vv[j] = qd[j] + eps
        _kernel(t, qq, vv, par, F1, rec, grec, flag, False)
        vv[j] = qd[j]
        for i in range(n):
            J[i, j] -= f_v * (F1[i] - F0[i]) / eps


class JointVariantBearing:
    """Build and run the joint variant of the bearing at one operating point.

    Same inputs, initial state, contact kernel and recording as
    :class:`models.engines.exudyn_model.ExudynBearing` (``params``, ``step``, ``record_period`` rounded
    to whole steps, ``speed_fraction``, ``q0``/``v0`` in the planar layout,
    ``penetration_limit``).  The formulation:

    * ``bodies``: ``"rigid3d"`` (NodeRigidBodyRxyz + ObjectRigidBody, held by joints) or
      ``"planar"`` (NodeRigidBody2D, no joints; the reference under the same solver).
    * ``constraint``: ``"generic_joint"`` (ObjectJointGeneric, constrainedAxes [0,0,1,1,1,0])
      or ``"coordinate"`` (CoordinateConstraint on z, rx, ry).
    * ``solver``: ``"generalized_alpha"`` (index 3), ``"trapezoidal_index2"`` or ``"rk44"``
      (not with ``"generic_joint"``: Exudyn's explicit solvers cannot solve joints).
    * ``jacobian``: ``"kernel"`` (:func:`planar_jacobian` as the ObjectGenericODE2's
      jacobianUserFunction) or ``"exudyn"`` (Exudyn's numerical differentiation, one Python
      force call per perturbed coordinate).
    * ``spectral_radius`` (generalized-alpha), ``newton_tolerance`` (relative),
      ``linear_solver`` (``"sparse"`` = EigenSparse, ``"dense"`` = EXUdense).
    * ``out_of_plane_load``: constant (Fz, Mx, My) on every 3-D body, to load the joints.

    After :meth:`run`: ``recording`` (planar layout), ``out_of_plane`` (per record the
    largest |z|, |rx|, |ry|, |dz/dt|, |drx/dt|, |dry/dt| over all bodies), ``solver_stats``
    (steps, wall and CPU time per step, force and Jacobian calls, Newton iterations)."""

    def __init__(self, params: BearingParams, step: float = defaults.STEP,
                 record_period: float = defaults.MODEL_RECORD_PERIOD,
                 speed_fraction: float = 1.0, q0: np.ndarray | None = None, v0: np.ndarray | None = None,
                 bodies: Bodies = "rigid3d", constraint: Constraint = "generic_joint",
                 solver: Solver = "generalized_alpha", jacobian: JacobianMode = "kernel",
                 spectral_radius: float = 0.9, newton_tolerance: float = 1.0e-8, linear_solver: LinearSolver = "sparse",
                 out_of_plane_load: tuple[float, float, float] = (0.0, 0.0, 0.0),
                 penetration_limit: float = defaults.PENETRATION_LIMIT) -> None:
        if not (step > 0 and math.isfinite(step)):
            raise ValueError(f"step must be > 0, got {step!r}")
        if bodies not in ("rigid3d", "planar"):
            raise ValueError(f"bodies must be 'rigid3d' or 'planar', got {bodies!r}")
        if constraint not in ("generic_joint", "coordinate"):
            raise ValueError(f"constraint must be 'generic_joint' or 'coordinate', got {constraint!r}")
        if solver not in _SOLVERS:
            raise ValueError(f"solver must be one of {sorted(_SOLVERS)}, got {solver!r}")
        if jacobian not in ("kernel", "exudyn"):
            raise ValueError(f"jacobian must be 'kernel' or 'exudyn', got {jacobian!r}")
        if linear_solver not in ("sparse", "dense"):
            raise ValueError(f"linear_solver must be 'sparse' or 'dense', got {linear_solver!r}")
        if solver == "rk44" and bodies == "rigid3d" and constraint == "generic_joint":
            raise ValueError("Exudyn's explicit solvers cannot solve the ObjectJointGeneric constraints (they abort, "
                             "or ignore them with eliminateConstraints=False); use an implicit solver or "
                             "constraint='coordinate'")
        self.params = params
        self.derived: Derived = derive(params)
        self.step = step
        self.record_every = max(1, int(round(record_period / step)))
        self.bodies = bodies
        self.constraint = constraint
        self.solver = solver
        self.jacobian = jacobian
        self.spectral_radius = spectral_radius
        self.newton_tolerance = newton_tolerance
        self.linear_solver = linear_solver
        self.out_of_plane_load = tuple(float(v) for v in out_of_plane_load)
        if bodies == "planar" and any(self.out_of_plane_load):
            raise ValueError("out_of_plane_load needs bodies='rigid3d' (a planar node has no z, rx, ry)")
        self.z = params.geometry.n_rollers
        self.n_nodes = self.z + 2
        self.par = pack_parameters(params, self.derived, penetration_limit)
        self.F, self.rec_buf, self.grec_buf, self.flag = bf.make_buffers(self.z)
        if q0 is None or v0 is None:
            q0, v0, _ = quasi_static_state(params, self.derived, speed_fraction)
        self.q0 = np.asarray(q0, float)
        self.v0 = np.asarray(v0, float)
        self.recording = Recording()
        self.out_of_plane: list[np.ndarray] = []
        self.solver_stats: dict[str, float] = {}
        self.steps_done = 0
        self._build()

    # ------------------------------------------------------------------ build
    def _build(self) -> None:
        self.SC = exu.SystemContainer()
        mbs = self.SC.AddSystem()
        self.mbs = mbs
        rigid3d = self.bodies == "rigid3d"
        nc = 6 if rigid3d else 3  # coordinates per body node
        self.coords_per_node = nc
        inertias = body_inertias(self.params, self.derived)
        self.nodes: list[int] = []
        self.joints: list[int] = []
        if rigid3d:
            ground = mbs.AddObject(eii.ObjectGround())
            ground_marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
            if self.constraint == "coordinate":
                ground_node = mbs.AddNode(eii.NodePointGround())
                ground_coord = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
        for i, (m, (jx, jy, jz)) in enumerate(inertias):
            k = 3 * i
            x, y, phi = self.q0[k:k + 3]
            vx, vy, w = self.v0[k:k + 3]
            if not rigid3d:
                node = mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0],
                                                       initialCoordinates=[x, y, phi], initialVelocities=[vx, vy, w]))
                mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=m, inertia=jz))
                self.nodes.append(node)
                continue
            node = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6,
                                                     initialCoordinates=[x, y, 0.0, 0.0, 0.0, phi],
                                                     initialVelocities=[vx, vy, 0.0, 0.0, 0.0, w]))
            mbs.AddObject(eii.ObjectRigidBody(nodeNumber=node, mass=m, inertia=[jx, jy, jz, 0.0, 0.0, 0.0]))
            self.nodes.append(node)
            marker = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=node))
            fz, mx, my = self.out_of_plane_load
            if fz:
                mbs.AddLoad(eii.LoadForceVector(markerNumber=marker, loadVector=[0.0, 0.0, fz]))
            if mx or my:
                mbs.AddLoad(eii.LoadTorqueVector(markerNumber=marker, loadVector=[mx, my, 0.0]))
            if self.constraint == "generic_joint":
                self.joints.append(mbs.AddObject(eii.ObjectJointGeneric(
                    markerNumbers=[ground_marker, marker], constrainedAxes=[0, 0, 1, 1, 1, 0])))
            else:
                for c in RXYZ_OUT_OF_PLANE:
                    coord = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=c))
                    self.joints.append(mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[ground_coord, coord])))
        self.acc_node = mbs.AddNode(eii.NodeGenericODE2(
            referenceCoordinates=[0.0] * bf.N_ACC, initialCoordinates=[0.0] * bf.N_ACC,
            initialCoordinates_t=[0.0] * bf.N_ACC, numberOfODE2Coordinates=bf.N_ACC))
        nb = nc * self.n_nodes
        n_q = nb + bf.N_ACC
        self.n_body_planar = 3 * self.n_nodes
        # planar kernel index -> object coordinate index (rigid3d: x, y, rz of every node)
        per_node = RXYZ_PLANAR if rigid3d else (0, 1, 2)
        idx = [nc * i + c for i in range(self.n_nodes) for c in per_node] + [nb + k for k in range(bf.N_ACC)]
        self.planar_index = np.array(idx, dtype=np.int64)
        mass = exu.MatrixContainer()
        mass.SetWithSparseMatrix(np.array([[nb + k, nb + k, 1.0] for k in range(bf.N_ACC)]),
                                 numberOfRows=n_q, numberOfColumns=n_q, useDenseMatrix=False)
        kernel = bf.evaluate_forces
        par, F, rec, grec, flag = self.par, self.F, self.rec_buf, self.grec_buf, self.flag
        pidx = self.planar_index
        F_obj = np.zeros(n_q)
        n_body = self.n_body_planar
        J_planar = np.zeros((len(pidx), n_body))
        J_obj = np.zeros((n_q, n_q))
        jac_block = np.ix_(pidx, pidx[:n_body])
        self.counts = {"force_calls": 0, "jacobian_calls": 0}
        counts = self.counts

        def force_callback(mbs_, t, item_number, q, q_t):  # noqa: ARG001 - Exudyn's signature
            counts["force_calls"] += 1
            kernel(t, np.asarray(q)[pidx], np.asarray(q_t)[pidx], par, F, rec, grec, flag, False)
            F_obj[pidx] = F
            return F_obj

        def jacobian_callback(mbs_, t, item_number, q, q_t, f_ode2, f_ode2_t):  # noqa: ARG001
            counts["jacobian_calls"] += 1
            planar_jacobian(t, np.asarray(q)[pidx], np.asarray(q_t)[pidx], par, n_body, f_ode2, f_ode2_t, J_planar)
            J_obj[jac_block] = J_planar
            return J_obj

        self._force_callback = force_callback
        self._jacobian_callback = jacobian_callback
        kw = {}
        if self.jacobian == "kernel" and self.solver != "rk44":
            kw["jacobianUserFunction"] = jacobian_callback
        self.generic_object = mbs.AddObject(eii.ObjectGenericODE2(
            nodeNumbers=self.nodes + [self.acc_node], massMatrix=mass, forceUserFunction=force_callback, **kw))
        mbs.Assemble()
        ltg = [mbs.GetNodeODE2Index(n) for n in self.nodes]
        # global ODE2 index of every planar quantity (for the recording) and of the out-of-plane ones
        self.global_planar = np.array([ltg[i] + c for i in range(self.n_nodes) for c in per_node], dtype=np.int64)
        self.global_acc = mbs.GetNodeODE2Index(self.acc_node) + np.arange(bf.N_ACC)
        self.global_out = (np.array([ltg[i] + c for i in range(self.n_nodes) for c in RXYZ_OUT_OF_PLANE],
                                    dtype=np.int64) if rigid3d else np.zeros(0, dtype=np.int64))
        # warm-up calls (compile, or load numba's cache)
        q = np.concatenate([self.q0, np.zeros(bf.N_ACC)])
        qd = np.concatenate([self.v0, np.zeros(bf.N_ACC)])
        check_force_buffers(q, qd, par, F, rec, grec, flag)
        if J_planar.shape != (len(q), n_body):
            raise ValueError(f"planar Jacobian buffer has shape {J_planar.shape}, the kernel needs {(len(q), n_body)}")
        kernel(0.0, q, qd, par, F, rec, grec, flag, True)
        planar_jacobian(0.0, q, qd, par, n_body, 1.0, 0.0, J_planar)
        self.flag[:] = 0.0

    # ------------------------------------------------------------------ state access
    def planar_state(self, configuration: exu.ConfigurationType = exu.ConfigurationType.Current
                     ) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) in the planar kernel layout: [x, y, phi] per body, then the accumulators.

        Parameters
        ----------
        configuration : exudyn.ConfigurationType
            Which of Exudyn's configurations to read (default the current one).

        Returns
        -------
        q : ndarray
            Coordinates (m, rad), then the accumulators / J.
        qd : ndarray
            Velocities (m/s, rad/s), then the powers / W.
        """
        sd = self.mbs.systemData
        q = np.asarray(sd.GetODE2Coordinates(configuration=configuration))
        qd = np.asarray(sd.GetODE2Coordinates_t(configuration=configuration))
        sel = np.concatenate([self.global_planar, self.global_acc])
        return q[sel], qd[sel]

    def out_of_plane_state(self, configuration: exu.ConfigurationType = exu.ConfigurationType.Current
                           ) -> np.ndarray:
        """Largest |z|, |rx|, |ry|, |vz|, |wx|, |wy| over all bodies (zeros for planar nodes).

        Parameters
        ----------
        configuration : exudyn.ConfigurationType
            Which of Exudyn's configurations to read (default the current one).

        Returns
        -------
        ndarray
            Shape (6,): |z| / m, |rx|, |ry| / rad, |vz| / (m/s), |wx|, |wy| / (rad/s).
        """
        if not len(self.global_out):
            return np.zeros(6)
        sd = self.mbs.systemData
        q = np.abs(np.asarray(sd.GetODE2Coordinates(configuration=configuration))[self.global_out]).reshape(-1, 3)
        qd = np.abs(np.asarray(sd.GetODE2Coordinates_t(configuration=configuration))[self.global_out]).reshape(-1, 3)
        return np.concatenate([q.max(axis=0), qd.max(axis=0)])

    def joint_reactions(self) -> np.ndarray:
        """Current joint reactions, one row per body (ring, rollers, cage).

        generic_joint: Exudyn's ForceLocal and TorqueLocal of each ObjectJointGeneric,
        [Fx, Fy, Fz, Mx, My, Mz]; the free axes (x, y, rotation about z) carry exactly zero.
        Fz is the multiplier of the z constraint (= the axial load on the body); Mx, My are
        the multipliers of the two tilt constraints, which are the applied tilting moment in
        the body-fixed axes (measured: (-M_y', M_x')), so |(Mx, My)| is the reaction moment.
        coordinate: the three CoordinateConstraint forces on z, rx, ry (zero under RK44,
        which eliminates the constraints instead of solving for them).

        Returns
        -------
        ndarray
            Shape (z + 2, 6) for generic joints (forces / N, moments / (N m)), (z + 2, 3) for coordinate
            constraints (N on z, N m on rx, ry), (z + 2, 0) for planar bodies.
        """
        ovt = exu.OutputVariableType
        if self.bodies != "rigid3d":
            return np.zeros((self.n_nodes, 0))
        if self.constraint == "generic_joint":
            return np.array([np.concatenate([self.mbs.GetObjectOutput(j, ovt.ForceLocal),
                                             self.mbs.GetObjectOutput(j, ovt.TorqueLocal)]) for j in self.joints])
        return np.array([float(self.mbs.GetObjectOutput(j, ovt.Force)) for j in self.joints]).reshape(-1, 3)

    def _record(self, t: float, q: np.ndarray, qd: np.ndarray, configuration: exu.ConfigurationType) -> None:
        F = np.zeros_like(self.F)
        rec = np.zeros_like(self.rec_buf)
        grec = np.zeros_like(self.grec_buf)
        flag = np.zeros(4)
        check_force_buffers(q, qd, self.par, F, rec, grec, flag)
        bf.evaluate_forces(t, q, qd, self.par, F, rec, grec, flag, True)
        nb = self.n_body_planar
        self.recording.append(t, q[:nb], qd[:nb], qd[nb:], rec, grec)
        self.out_of_plane.append(self.out_of_plane_state(configuration))

    # ------------------------------------------------------------------ run
    def simulation_settings(self, t_end: float) -> exu.SimulationSettings:
        """The solver settings used by :meth:`run` (fixed step, no solution file).

        Parameters
        ----------
        t_end : float
            End time / s (rounded to a whole number of steps).

        Returns
        -------
        exudyn.SimulationSettings
            The settings.
        """
        s = exu.SimulationSettings()
        n_steps = int(round(t_end / self.step))
        ti = s.timeIntegration
        ti.numberOfSteps = n_steps
        ti.endTime = n_steps * self.step
        ti.verboseMode = 0
        ti.adaptiveStep = False
        ti.explicit.computeEndOfStepAccelerations = False
        ti.generalizedAlpha.spectralRadius = self.spectral_radius
        ti.newton.relativeTolerance = self.newton_tolerance
        s.linearSolver.solverType = (exu.LinearSolverType.EigenSparse if self.linear_solver == "sparse"
                                     else exu.LinearSolverType.EXUdense)
        s.solution.file.write = False
        s.show.statistics = False
        s.show.computationTime = False
        return s

    def run(self, t_end: float) -> float:
        """Integrate at the fixed step until t_end; returns the wall time in seconds.

        Raises DivergenceError (recording kept) on a non-finite state, an interference beyond
        the penetration limit or a solver failure (e.g. Newton not converging).

        Parameters
        ----------
        t_end : float
            End time / s.

        Returns
        -------
        float
            Wall-clock time / s.

        Raises
        ------
        DivergenceError
            On a non-finite state, an interference beyond the penetration limit or a solver failure.
        """
        mbs = self.mbs
        s = self.simulation_settings(t_end)
        cfg = exu.ConfigurationType.Current
        state = {"step": 0, "failure": None}
        record_every = self.record_every
        start_time = 0.0

        def post_step(mbs_, t):
            if t <= start_time:
                return True
            state["step"] += 1
            if state["step"] % record_every:
                return True
            q, qd = self.planar_state(cfg)
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
                state["failure"] = f"state is not finite (NaN/inf) at t = {t:.6g} s"
                return False
            failure = failure_message(self.flag, self.z, self.par[bf.P_PEN_LIMIT])
            if failure:
                state["failure"] = failure
                return False
            self._record(t, q, qd, cfg)
            return True

        mbs.SetPostStepUserFunction(post_step)
        if not self.recording.t:
            q, qd = self.planar_state(exu.ConfigurationType.Initial)
            self._record(0.0, q, qd, exu.ConfigurationType.Initial)
        calls0 = dict(self.counts)
        t0 = time.perf_counter()
        c0 = time.process_time()
        try:
            ok = mbs.SolveDynamic(s, solverType=_SOLVERS[self.solver])
        except (RuntimeError, ValueError) as err:  # Exudyn raises on Newton failure with a fixed step
            ok = False
            state["failure"] = state["failure"] or f"solver failed: {err}"
        wall = time.perf_counter() - t0
        cpu = time.process_time() - c0
        self.steps_done = state["step"]
        stats = {"steps": float(state["step"]), "wall_s": wall, "cpu_s": cpu,
                 "ms_per_step": 1e3 * wall / max(state["step"], 1),
                 "cpu_ms_per_step": 1e3 * cpu / max(state["step"], 1),
                 "force_calls": float(self.counts["force_calls"] - calls0["force_calls"]),
                 "jacobian_calls": float(self.counts["jacobian_calls"] - calls0["jacobian_calls"])}
        solver = mbs.sys.get("dynamicSolver") if hasattr(mbs, "sys") else None
        if solver is not None and hasattr(solver, "it"):
            stats["newton_iterations"] = float(solver.it.newtonStepsCount)
            stats["jacobian_updates"] = float(solver.it.newtonJacobiCount)
        self.solver_stats = stats
        if state["failure"]:
            raise DivergenceError(state["failure"])
        if not ok:
            t_last = self.recording.t[-1]
            raise DivergenceError(f"Exudyn's {self.solver} solver stopped early (last record t = {t_last:.6g} s)")
        return wall
