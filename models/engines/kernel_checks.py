"""Array-length checks at the entry points of the compiled kernels.

numba does not check indices (unless ``NUMBA_BOUNDSCHECK=1``): a state vector or buffer one
entry too short is silently read and written out of bounds.  Every Python entry point that
hands arrays to a compiled kernel (the contact kernel
``contact_callbacks.bearing_forces.bearing_forces``, the ODE twin's ``_rhs`` and
``_rk4_steps``) calls one of these first, once per call from Python (never inside a hot
loop).  Each raises ``ValueError`` naming the array, its length and the length the kernel
needs for the roller count held in ``par``.
"""

from __future__ import annotations

import math

import numpy as np
from vpocket_crb.contact_callbacks.kernel_layout import MAX_ROLLERS, N_ACC, N_FLAG, N_GREC, N_PAR, N_REC, P_Z, Q_Z

FLAG_LEN = N_FLAG  # [code, body, contact, t]


def _rollers(par: np.ndarray, index: int = 0) -> int:
    par = np.asarray(par)
    if par.ndim != 1 or par.shape[0] <= index:
        raise ValueError(f"kernel parameter vector has shape {par.shape}; it must be 1-D with the roller count at "
                         f"index {index}")
    z = float(par[index])
    if not (math.isfinite(z) and z == int(z) and z >= 1):
        raise ValueError(f"kernel parameter vector: roller count par[{index}] = {z!r} is not an integer >= 1")
    return int(z)


def _need(name: str, a: np.ndarray, shape: tuple[int, ...]) -> None:
    if not isinstance(a, np.ndarray) or a.shape != shape or a.dtype != np.float64:
        got = f"{a.shape} {a.dtype}" if isinstance(a, np.ndarray) else type(a).__name__
        raise ValueError(f"{name} must be a float64 array of shape {shape} for this kernel, got {got}")


def check_ode_state(y: np.ndarray, par: np.ndarray, flag: np.ndarray | None = None) -> None:
    """Before ``models.engines.ode_model._rk4_steps`` / ``_rhs``: y = [q (3N), v (3N), E (N_ACC)], N = z + 2.

    Parameters
    ----------
    y : ndarray
        ODE state [q (m, rad), v (m/s, rad/s), E / J].
    par : ndarray
        The ODE kernel's parameter vector (roller count at ``Q_Z``).
    flag : ndarray, optional
        Divergence flag, length 4.

    Raises
    ------
    ValueError
        If the roller count is not an integer in [1, MAX_ROLLERS] or an array is not float64 of the
        needed shape.
    """
    z = _rollers(par, Q_Z)
    if z > MAX_ROLLERS:
        raise ValueError(f"the ODE kernel takes at most {MAX_ROLLERS} rollers (its wall workspace), got {z}")
    _need("ODE state y", y, (2 * 3 * (z + 2) + N_ACC,))
    if flag is not None:
        _need("divergence flag", flag, (FLAG_LEN,))


def check_force_buffers(q: np.ndarray, qd: np.ndarray, par: np.ndarray, F: np.ndarray | None = None,
                        rec: np.ndarray | None = None, grec: np.ndarray | None = None,
                        flag: np.ndarray | None = None) -> None:
    """Before ``bearing_forces(t, q, qd, par, F, rec, grec, flag, do_rec)``: q, qd, F hold 3 (z + 2)
    body coordinates and N_ACC accumulators; rec is z x N_REC, grec N_GREC, flag 4.

    Parameters
    ----------
    q, qd : ndarray
        Coordinates (m, rad; accumulators / J) and their rates.
    par : ndarray
        The force kernel's parameter vector (roller count at ``P_Z``), length N_PAR.
    F, rec, grec, flag : ndarray, optional
        Force vector, per-roller record, global record and divergence flag.

    Raises
    ------
    ValueError
        If the roller count is not an integer in [1, MAX_ROLLERS], ``par`` has another length than
        N_PAR, or an array is not float64 of the needed shape.
    """
    z = _rollers(par, P_Z)
    if z > MAX_ROLLERS:
        raise ValueError(f"the force kernel takes at most {MAX_ROLLERS} rollers (its wall workspace), got {z}")
    if np.asarray(par).shape[0] != N_PAR:
        raise ValueError(f"kernel parameter vector has {np.asarray(par).shape[0]} entries, the kernel reads {N_PAR}")
    n = 3 * (z + 2) + N_ACC
    _need("q", q, (n,))
    _need("qd", qd, (n,))
    for name, a, shape in (("F", F, (n,)), ("rec", rec, (z, N_REC)), ("grec", grec, (N_GREC,)),
                           ("flag", flag, (FLAG_LEN,))):
        if a is not None:
            _need(name, a, shape)
