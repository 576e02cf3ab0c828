"""Values recorded at accepted integration steps, and the failure a divergence flag reports, shared by
every engine (the Exudyn model, the ODE twin, the joint variant)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from vpocket_crb.contact_callbacks.kernel_layout import (
    CONTACT_NAMES,
    FLAG_BODY,
    FLAG_CODE,
    FLAG_CONTACT,
    FLAG_NOT_FINITE,
    FLAG_TIME,
    N_REC,
)

_SERIES = ("t", "q", "qd", "acc", "rec", "grec")


@dataclass
class Recording:
    """Time series recorded every ``record_every`` accepted steps (never at RK stages)."""

    t: list[float] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    qd: list[np.ndarray] = field(default_factory=list)
    acc: list[np.ndarray] = field(default_factory=list)
    rec: list[np.ndarray] = field(default_factory=list)
    grec: list[np.ndarray] = field(default_factory=list)

    def append(self, t: float, q: np.ndarray, qd: np.ndarray, acc: np.ndarray, rec: np.ndarray,
               grec: np.ndarray) -> None:
        """Record one sample (copies of the arrays; the per-roller record as float32).

        Parameters
        ----------
        t : float
            Time / s.
        q, qd : numpy.ndarray
            Body coordinates / (m, rad) and velocities / (m/s, rad/s), ``[x, y, phi]`` per node.
        acc : numpy.ndarray
            The energy accumulators / J.
        rec, grec : numpy.ndarray
            The kernel's per-roller and global records.
        """
        self.t.append(t)
        self.q.append(np.array(q, dtype=float))
        self.qd.append(np.array(qd, dtype=float))
        self.acc.append(np.array(acc, dtype=float))
        self.rec.append(rec.astype(np.float32))
        self.grec.append(np.array(grec, dtype=float))

    def truncate_after(self, t_fail: float) -> None:
        """Drop the samples after ``t_fail`` / s and from the first one whose state is not finite.

        Parameters
        ----------
        t_fail : float
            Time of the failure / s (``inf``: only non-finite samples are dropped).
        """
        keep = 0
        for i, (t, q, qd) in enumerate(zip(self.t, self.q, self.qd, strict=True)):
            if t > t_fail or not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
                break
            keep = i + 1
        for name in _SERIES:
            del getattr(self, name)[keep:]

    def arrays(self) -> dict[str, np.ndarray]:
        """The recording as arrays.

        Returns
        -------
        dict of str to ndarray
            ``t`` / s (n,), ``q`` (m, rad) and ``qd`` (m/s, rad/s) (n, 3 (z + 2)), ``acc`` / J (n, N_ACC),
            ``rec`` float32 (n, z, N_REC) and ``grec`` (n, N_GREC).
        """
        return {
            "t": np.asarray(self.t),
            "q": np.asarray(self.q),
            "qd": np.asarray(self.qd),
            "acc": np.asarray(self.acc),
            "rec": np.asarray(self.rec, dtype=np.float32) if self.rec else np.zeros((0, 0, N_REC)),
            "grec": np.asarray(self.grec),
        }


def failure_message(flag: np.ndarray, n_rollers: int, penetration_limit: float) -> str | None:
    """What a kernel's divergence flag ``[code, body, contact, time]`` reports, or None when it is clear.

    Parameters
    ----------
    flag : numpy.ndarray
        The flag the kernels set at the first failure (layout ``FLAG_*`` of
        :mod:`vpocket_crb.contact_callbacks.kernel_layout`).
    n_rollers : int
        Number of rollers Z (body indices 0..Z-1 are rollers, Z the cage).
    penetration_limit : float
        The interference limit / m the kernels compared with.

    Returns
    -------
    str or None
        The failure (time, body and contact), or None.
    """
    code = flag[FLAG_CODE]
    if code == 0.0:
        return None
    t = flag[FLAG_TIME]
    if code == FLAG_NOT_FINITE:
        return f"state is not finite (NaN/inf) at t = {t:.6g} s"
    body = int(flag[FLAG_BODY])
    who = "cage" if body >= n_rollers else f"roller {body + 1}"
    return (f"penetration beyond {penetration_limit * 1e6:.0f} um at t = {t:.6g} s: {who}, "
            f"{CONTACT_NAMES[int(flag[FLAG_CONTACT])]} contact")


def failure_time(flag: np.ndarray) -> float:
    """The time / s of the failure a flag reports, or infinity when it is clear.

    Parameters
    ----------
    flag : ndarray
        A kernel's divergence flag ``[code, body, contact, time]``.

    Returns
    -------
    float
        Time / s, or ``inf``.
    """
    return float(flag[FLAG_TIME]) if flag[FLAG_CODE] != 0.0 else math.inf
