"""Benchmark floors of the Exudyn model: what a step costs before any contact is evaluated.

Two variants of :class:`vpocket_crb.models.engines.exudyn_model.ExudynBearing` with the same bodies, initial
state, solver settings and chunked :meth:`~vpocket_crb.models.engines.exudyn_model.ExudynBearing.run` (the
run loop is inherited, so nothing but the force evaluation differs):

``bodies_only``
    the Z + 2 planar rigid bodies alone: no ``ObjectGenericODE2``, no user function (they move
    freely at their initial velocities);
``empty_callback``
    the bodies plus the ``ObjectGenericODE2`` over all nodes and the accumulator node, with a Python
    force user function that returns a prebuilt list of zeros: the cost of Exudyn calling into
    Python four times per RK4 step, with nothing computed.

``crossing``
    the same with the model's own crossing of the arrays and nothing else: the callback packs q and
    q_t into bytes and returns the unpacked force vector, as models/engines/exudyn_model.py does around its
    compiled kernel, but calls no kernel (the force vector stays zero).

The full model's cost per step divided by ``empty_callback``'s is the price of the physics plus
the crossing of its arrays; ``crossing`` over ``empty_callback`` is the part no faster kernel can
remove; ``empty_callback`` minus ``bodies_only`` is what the generic object and the Python calls
cost by themselves.
"""

from __future__ import annotations

import struct

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.engines.assembly import add_accumulators, add_bodies
from vpocket_crb.models.engines.exudyn_model import ExudynBearing
from vpocket_crb.models.params.parameters import BearingParams

VARIANTS = ("bodies_only", "empty_callback", "crossing")


class _FloorBearing(ExudynBearing):
    """ExudynBearing with the force object replaced by nothing or by an empty callback."""

    variant = "bodies_only"

    def _build(self, sensors: bool) -> None:  # noqa: ARG002 - no sensors in a floor measurement
        self.SC = exu.SystemContainer()
        mbs = self.mbs = self.SC.AddSystem()
        self.nodes, _ = add_bodies(mbs, self.derived, self.z, self.q0, self.v0)
        self._calls = {"n": 0, "step0": 0, "last": 0}
        if self.variant in ("empty_callback", "crossing"):
            acc, mass = add_accumulators(mbs, self.n_nodes)
            n_q = 3 * self.n_nodes + bf.N_ACC
            zeros = [0.0] * n_q
            layout = struct.Struct(f"{n_q}d")
            pack, unpack, F = layout.pack, layout.unpack_from, np.zeros(n_q)

            def empty(mbs_, t, item_number, q, q_t):  # noqa: ARG001 - Exudyn's signature
                return zeros

            def crossing(mbs_, t, item_number, q, q_t):  # noqa: ARG001 - Exudyn's signature
                pack(*q)
                pack(*q_t)
                return unpack(F)

            self._force_callback = empty if self.variant == "empty_callback" else crossing
            mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=self.nodes + [acc], massMatrix=mass,
                                                forceUserFunction=self._force_callback))
        mbs.Assemble()

    def _record(self, t: float, q: np.ndarray, qd: np.ndarray) -> None:  # noqa: ARG002
        """No records: the floors evaluate no contacts."""

    def _failure(self) -> str | None:
        return None


def make_floor(variant: str, step: float, record_period: float = 1e-4,
               params: BearingParams | None = None) -> ExudynBearing:
    """A floor model (``VARIANTS``) of the bearing ``params`` (default: the paper's default case)
    at RK4 step ``step`` / s; ``run`` it like an :class:`ExudynBearing`."""
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    cls = type(f"_Floor_{variant}", (_FloorBearing,), {"variant": variant})
    return cls(params or BearingParams(), step=step, record_period=record_period, sensors=False)


def time_floor(variant: str, n_steps: int, step: float, record_period: float = 1e-4,
               params: BearingParams | None = None) -> float:
    """Milliseconds per RK4 step of one floor variant (``VARIANTS``) over ``n_steps`` steps.

    Parameters
    ----------
    variant : str
        ``"bodies_only"``, ``"empty_callback"`` or ``"crossing"``.
    n_steps : int
        Number of steps timed.
    step : float
        RK4 step / s.
    record_period : float
        Period / s of the run loop's record hook (a no-op here; kept for the same chunking).
    params : BearingParams, optional
        The bearing (default: the paper's default case).

    Returns
    -------
    float
        Wall time per step / ms.
    """
    m = make_floor(variant, step, record_period, params)
    wall = m.run(n_steps * step, stop=lambda _m: False)
    return 1e3 * wall / m.steps_done
