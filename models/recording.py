"""Values recorded at accepted integration steps, shared by both engines."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

N_REC = 24  # per-roller columns, see contact_callbacks.bearing_forces.REC_NAMES


@dataclass
class Recording:
    """Time series recorded every ``record_every`` accepted steps (never at RK stages)."""

    t: list[float] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    qd: list[np.ndarray] = field(default_factory=list)
    acc: list[np.ndarray] = field(default_factory=list)
    rec: list[np.ndarray] = field(default_factory=list)
    grec: list[np.ndarray] = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "t": np.asarray(self.t),
            "q": np.asarray(self.q),
            "qd": np.asarray(self.qd),
            "acc": np.asarray(self.acc),
            "rec": np.asarray(self.rec, dtype=np.float32) if self.rec else np.zeros((0, 0, N_REC)),
            "grec": np.asarray(self.grec),
        }
