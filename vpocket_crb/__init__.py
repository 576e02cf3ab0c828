"""vpocket-crb: planar multibody model (Exudyn) of a high-speed cylindrical roller bearing with V-shaped
cage pockets.

The entry points a script uses are importable from the package itself (each loads its module on first
use, so ``import vpocket_crb`` stays cheap)::

    import vpocket_crb as vc

    params = vc.BearingParams().replace(operating__inner_speed_rpm=18000.0, operating__radial_load=500.0)
    summary, arrays, model = vc.run_case(params, engine="ode")
    print(summary["power_loss_W"]["total"], summary["cage_slip"])

=========================  =====================================================================
name                       what it is
=========================  =====================================================================
``BearingParams``          the parameter set (SI units), ``load_toml`` reads one from a file
``derive``                 the quantities derived from a parameter set (masses, stiffnesses, ...)
``run_case``               one operating point to its stable stage: summary, recording, model
``write_outputs``          a case's summary, time series and figures into an output folder
``ExudynBearing``          the Exudyn multibody model of the bearing
``OdeBearing``             the independent hand-written ODE twin
``JointVariantBearing``    the bearing with 3-D bodies held in the plane by Exudyn joints
``add_bearing``            the bearing's items added into a caller's Exudyn system (a larger model)
``balanced_start``         the torque-balanced start state
``make_spec``              a study case from parameter overrides
``speed_sweep``, ...       the paper's studies (``load_sweep``, ``orthogonal``, ``v_vs_arc``)
``run_study``              run study cases, resumable, in parallel processes or on Dask
``UncertaintyStudy``       Morris screening, bands and robustness over the uncertainty specification
``load_spec``              the uncertainty specification (``uncertainty.toml``)
``run_thermal_case``       a case coupled to the thermal network (viscosity at the film temperatures)
``ParameterError``         bad input (the message names it); ``RunFailure``, ``DivergenceError``: a run that diverged
=========================  =====================================================================

Subpackages: ``vpocket_crb.models`` (the model, in rooms by concern; its ``__init__`` lists them),
``vpocket_crb.contact_callbacks`` (the contact laws and compiled kernels), ``vpocket_crb.commands``
(the command line ``vpocket-crb``).
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version
from typing import Any

try:
    __version__ = version("vpocket-crb")
except PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"

# public name -> the module that defines it
_EXPORTS = {
    "BearingParams": "vpocket_crb.models.params.parameters",
    "load_toml": "vpocket_crb.models.params.parameters",
    "derive": "vpocket_crb.models.params.derived",
    "run_case": "vpocket_crb.models.run.case",
    "write_outputs": "vpocket_crb.models.run.case",
    "balanced_start": "vpocket_crb.models.run.steady_start",
    "ExudynBearing": "vpocket_crb.models.engines.exudyn_model",
    "OdeBearing": "vpocket_crb.models.engines.ode_model",
    "JointVariantBearing": "vpocket_crb.models.engines.joint_variant",
    "add_bearing": "vpocket_crb.models.engines.assembly",
    "make_spec": "vpocket_crb.models.studies.study",
    "speed_sweep": "vpocket_crb.models.studies.study",
    "load_sweep": "vpocket_crb.models.studies.study",
    "orthogonal": "vpocket_crb.models.studies.study",
    "v_vs_arc": "vpocket_crb.models.studies.study",
    "run_study": "vpocket_crb.models.studies.study",
    "UncertaintyStudy": "vpocket_crb.models.uncertainty.study",
    "load_spec": "vpocket_crb.models.uncertainty.spec",
    "run_thermal_case": "vpocket_crb.models.thermal.coupling",
    "ParameterError": "vpocket_crb.models.errors",
    "RunFailure": "vpocket_crb.models.errors",
    "DivergenceError": "vpocket_crb.models.errors",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str) -> Any:
    """Load a public name's module on first use (PEP 562)."""
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'vpocket_crb' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
