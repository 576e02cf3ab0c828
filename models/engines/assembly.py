"""The bearing as an assembly added into an Exudyn system: :func:`add_bearing`.

As Exudyn's own builders do (``exudyn.robotics``, the ball-bearing helpers of its examples), the
function adds the bearing's items into the caller's ``MainSystem`` and returns their indices, so that
the bearing can sit inside a larger model -- a shaft, a housing, a rotor -- that the caller builds,
assembles and solves. :class:`~vpocket_crb.models.engines.exudyn_model.ExudynBearing` is the bearing
alone, built on the same function.

Items added (docs/model.md §9):

* one ``NodeRigidBody2D`` + ``ObjectRigidBody2D`` each for the inner ring, the Z rollers and the cage,
  in this order, with absolute coordinates (reference coordinates zero); the outer ring is ground;
* one ``NodeGenericODE2`` of ``N_ACC`` energy accumulators (their velocities integrate the drive work
  and the dissipation of every component, their accelerations are the powers / W);
* one ``ObjectGenericODE2`` over all of these nodes, whose force user function evaluates every contact
  of the bearing in one compiled call (``contact_callbacks.bearing_forces``). Its mass matrix is zero
  on the bodies' coordinates (their mass is in the rigid bodies) and unity on the accumulators.

The force function also applies the radial load ``operating.radial_load`` to the inner ring (towards
-y) and the drive torque that holds the inner ring's spin at ``operating.inner_speed_rpm`` against the
bearing's own moments; forces that other items apply to the inner ring through its centre (a shaft's
spring, say) move it, a moment from another item changes its spin.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.engines.kernel_checks import check_force_buffers
from vpocket_crb.models.engines.recording import Recording
from vpocket_crb.models.params import defaults
from vpocket_crb.models.params.derived import Derived, derive
from vpocket_crb.models.params.kernel_parameters import pack_parameters
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.initial_state import quasi_static_state


@dataclass
class RecordHook:
    """Recording from inside the force function under Exudyn's RK44 (which calls it exactly 4 times per
    step, the first time with the accepted state of the step's start): that first call records every
    ``record_every`` steps, so the recording costs no extra crossing into Python.

    ``calls`` holds ``n`` (calls since the current solve began), ``step0`` (steps done before it) and
    ``last`` (the last step recorded); the run loop resets ``n`` and sets ``step0`` before each solve.
    """

    calls: dict[str, int]
    record_every: int
    recording: Recording


@dataclass
class BearingItems:
    """What :func:`add_bearing` put into the system.

    Attributes
    ----------
    nodes : list of int
        ``NodeRigidBody2D`` numbers: the inner ring, rollers 1..Z, the cage.
    bodies : list of int
        The matching ``ObjectRigidBody2D`` numbers.
    accumulator_node : int
        The ``NodeGenericODE2`` of the energy accumulators / J (names ``kernel_layout.ACC_NAMES``).
    force_object : int
        The ``ObjectGenericODE2`` that carries every contact force.
    force_callback : callable
        Its force user function.
    workspace : tuple of numpy.ndarray
        The kernel's workspace and its views ``(ws, par, F, rec, grec, flag)``; ``flag`` is set at the
        first contact beyond the penetration limit (``kernel_layout.FLAG_*``).
    """

    nodes: list[int]
    bodies: list[int]
    accumulator_node: int
    force_object: int
    force_callback: Callable[..., Any]
    workspace: tuple[np.ndarray, ...]
    q0: np.ndarray = field(repr=False)
    v0: np.ndarray = field(repr=False)

    @property
    def inner_ring_node(self) -> int:
        """The inner ring's node."""
        return self.nodes[0]

    @property
    def cage_node(self) -> int:
        """The cage's node."""
        return self.nodes[-1]

    @property
    def roller_nodes(self) -> list[int]:
        """The rollers' nodes, roller 1 first."""
        return self.nodes[1:-1]

    def warm_up(self) -> None:
        """Call both compiled forms of the kernel once at the initial state (compiling them, or loading
        them from numba's cache), then clear what the calls wrote. Call it after ``mbs.Assemble()``."""
        ws, par, F, rec, grec, flag = self.workspace
        n_acc = np.zeros(bf.N_ACC)
        q_w, qd_w = np.concatenate([self.q0, n_acc]), np.concatenate([self.v0, n_acc])
        check_force_buffers(q_w, qd_w, par, F, rec, grec, flag)  # the callback's arrays have these lengths
        F[:] = 0.0
        bf.evaluate_forces(0.0, q_w, qd_w, par, F, rec, grec, flag, True)
        bf.callback_forces(0.0, q_w.tobytes(), qd_w.tobytes(), ws, False)
        flag[:] = 0.0


def _force_function(workspace: tuple[np.ndarray, ...], n_nodes: int, record: RecordHook | None
                    ) -> Callable[..., Any]:
    """The force user function over the kernel's workspace (with the recording of ``record``, if any)."""
    ws, par, F, rec, grec, flag = workspace
    nb = 3 * n_nodes
    n_q = nb + bf.N_ACC
    # Exudyn hands q and q_t over as Python lists and converts a returned ndarray element by element:
    # packing a list into bytes (read as an array inside the kernel) and unpacking F into a tuple are the
    # cheapest crossings measured (docs/model.md §10.1)
    layout = struct.Struct(f"{n_q}d")
    pack = layout.pack
    unpack = layout.unpack_from
    callback_kernel = bf.callback_forces

    if record is None:
        def force_callback(mbs_, t, item_number, q, q_t):  # noqa: ARG001 - Exudyn's signature
            callback_kernel(t, pack(*q), pack(*q_t), ws, False)
            return unpack(F)
        return force_callback

    kernel = bf.evaluate_forces
    calls, record_every, recording = record.calls, record.record_every, record.recording
    fromiter = np.fromiter
    f64 = np.float64

    def recording_callback(mbs_, t, item_number, q, q_t):  # noqa: ARG001 - Exudyn's signature
        c = calls["n"]
        calls["n"] = c + 1
        if c & 3 == 0:
            n = calls["step0"] + (c >> 2)
            if n % record_every == 0 and n > calls["last"]:
                calls["last"] = n
                qa = fromiter(q, f64, n_q)
                qda = fromiter(q_t, f64, n_q)
                rec[:] = 0.0  # the arc pocket writes walls a and c only
                kernel(t, qa, qda, par, F, rec, grec, flag, True)
                recording.append(t, qa[:nb], qda[:nb], qda[nb:], rec, grec)
                return unpack(F)
        callback_kernel(t, pack(*q), pack(*q_t), ws, False)
        return unpack(F)
    return recording_callback


def add_bodies(mbs: Any, d: Derived, n_rollers: int, q0: np.ndarray, v0: np.ndarray) -> tuple[list[int], list[int]]:
    """The inner ring, the rollers and the cage as ``NodeRigidBody2D`` + ``ObjectRigidBody2D``, in this order.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to.
    d : Derived
        Masses / kg and inertias / (kg m^2) of the bodies.
    n_rollers : int
        Number of rollers Z.
    q0, v0 : numpy.ndarray
        Initial coordinates / (m, rad) and velocities / (m/s, rad/s), ``[x, y, phi]`` per body, absolute.

    Returns
    -------
    tuple of list of int
        The node numbers and the body (object) numbers.
    """
    masses = [(d.inner_ring_mass_kg, d.inner_ring_inertia_kg_m2)]
    masses += [(d.roller_mass_kg, d.roller_inertia_kg_m2)] * n_rollers
    masses += [(d.cage_mass_kg, d.cage_inertia_kg_m2)]
    nodes, bodies = [], []
    for i, (m, inertia) in enumerate(masses):
        k = 3 * i
        node = mbs.AddNode(eii.NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0],
                                               initialCoordinates=list(q0[k:k + 3]),
                                               initialVelocities=list(v0[k:k + 3])))
        bodies.append(mbs.AddObject(eii.ObjectRigidBody2D(nodeNumber=node, mass=m, inertia=inertia)))
        nodes.append(node)
    return nodes, bodies


def add_accumulators(mbs: Any, n_nodes: int) -> tuple[int, Any]:
    """The energy-accumulator node and the mass matrix of the force object over ``n_nodes`` planar bodies
    and the accumulators: zero on the bodies (their mass is in ``ObjectRigidBody2D``), unity on the
    accumulators, so that their accelerations are powers / W and their velocities energies / J.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add the node to.
    n_nodes : int
        Number of planar bodies (inner ring, rollers, cage).

    Returns
    -------
    tuple
        The ``NodeGenericODE2`` number and the ``exudyn.MatrixContainer``.
    """
    acc_node = mbs.AddNode(eii.NodeGenericODE2(
        referenceCoordinates=[0.0] * bf.N_ACC, initialCoordinates=[0.0] * bf.N_ACC,
        initialCoordinates_t=[0.0] * bf.N_ACC, numberOfODE2Coordinates=bf.N_ACC))
    nb = 3 * n_nodes
    n_q = nb + bf.N_ACC
    mass = exu.MatrixContainer()
    mass.SetWithSparseMatrix(np.array([[nb + k, nb + k, 1.0] for k in range(bf.N_ACC)]),
                             numberOfRows=n_q, numberOfColumns=n_q, useDenseMatrix=False)
    return acc_node, mass


def rk44_settings(t_end: float, step: float = defaults.STEP) -> Any:
    """Exudyn settings of a fixed-step RK44 solve from 0 to ``t_end`` / s at ``step`` / s, as the
    bearing alone is run: no solution file, the sparse solver for its block-diagonal mass matrix, no
    accelerations at the step ends (the force function records what it needs).

    Parameters
    ----------
    t_end : float
        End time / s (rounded to a whole number of steps).
    step : float
        Fixed step / s.

    Returns
    -------
    exudyn.SimulationSettings
        For ``mbs.SolveDynamic(settings, solverType=exudyn.DynamicSolverType.RK44)``.
    """
    s = exu.SimulationSettings()
    n = int(round(t_end / step))
    s.timeIntegration.numberOfSteps = n
    s.timeIntegration.endTime = n * step
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.explicit.computeEndOfStepAccelerations = False
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.solution.file.write = False
    return s


def add_bearing(mbs: Any, params: BearingParams, *, q0: np.ndarray | None = None, v0: np.ndarray | None = None,
                speed_fraction: float = 1.0, penetration_limit: float = defaults.PENETRATION_LIMIT,
                derived: Derived | None = None, workspace: tuple[np.ndarray, ...] | None = None,
                record: RecordHook | None = None) -> BearingItems:
    """Add the bearing into an Exudyn system and return its items.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to (not yet assembled); the caller assembles and solves it. The items'
        graphics are not added (``models.engines.graphics`` draws them).
    params : BearingParams
        The bearing and its operating point (SI units).
    q0, v0 : numpy.ndarray, optional
        Initial coordinates / (m, rad) and velocities / (m/s, rad/s), ``[x, y, phi]`` per body (inner ring,
        rollers, cage), absolute; default the quasi-static state
        (:func:`vpocket_crb.models.start.initial_state.quasi_static_state`) with rollers and cage at
        ``speed_fraction`` / - of their epicyclic speeds.
    speed_fraction : float
        See ``q0``.
    penetration_limit : float
        Interference / m beyond which the kernel sets its divergence flag.
    derived : Derived, optional
        ``derive(params)``, when the caller has it already.
    workspace : tuple of numpy.ndarray, optional
        The kernel's workspace ``bf.make_workspace(...)``, when the caller keeps it (default a new one).
    record : RecordHook, optional
        Record the kernel's outputs from inside the force function (valid under RK44 only).

    Returns
    -------
    BearingItems
        The node and object numbers, the force function and the kernel's workspace.

    Examples
    --------
    The bearing inside a larger system; the caller assembles and solves it:

    >>> import exudyn as exu
    >>> from vpocket_crb.models.params.parameters import BearingParams
    >>> SC = exu.SystemContainer(); mbs = SC.AddSystem()
    >>> items = add_bearing(mbs, BearingParams())
    >>> len(items.nodes), items.inner_ring_node, items.cage_node
    (28, 0, 27)
    """
    d = derive(params) if derived is None else derived
    z = params.geometry.n_rollers
    if workspace is None:
        workspace = bf.make_workspace(pack_parameters(params, d, penetration_limit), z)
    if q0 is None or v0 is None:
        q0, v0, _ = quasi_static_state(params, d, speed_fraction)
    q0 = np.asarray(q0, float)
    v0 = np.asarray(v0, float)
    n_nodes = z + 2
    if q0.shape != (3 * n_nodes,) or v0.shape != (3 * n_nodes,):
        raise ValueError(f"q0 and v0 must hold 3 x {n_nodes} values (inner ring, {z} rollers, cage), "
                         f"got {q0.shape} and {v0.shape}")
    nodes, bodies = add_bodies(mbs, d, z, q0, v0)
    acc_node, mass = add_accumulators(mbs, n_nodes)
    callback = _force_function(workspace, n_nodes, record)
    force_object = mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=nodes + [acc_node], massMatrix=mass,
                                                       forceUserFunction=callback))
    return BearingItems(nodes=nodes, bodies=bodies, accumulator_node=acc_node, force_object=force_object,
                        force_callback=callback, workspace=workspace, q0=q0, v0=v0)
