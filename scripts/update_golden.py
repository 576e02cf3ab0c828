#!/usr/bin/env python3
"""Regenerate the stored numbers of the golden regression test (tests/data/golden_<engine>.json).

The golden run is short and deterministic: 6 rollers, the default bearing at 24 000 r/min and 100 N,
started from the quasi-static state with rollers and cage at 90 % of their epicyclic speeds (so that
every contact slips and every law acts), 3 ms at the default step.  Its key numbers (final state of
the inner ring, roller 1 and the cage, the energy accumulators at the end, the largest value of each
global record) are compared tightly by tests/test_golden.py.  Run this script only when a change of the
results is intended, and say why in the commit:

    python scripts/update_golden.py            # both engines
    python scripts/update_golden.py --engine ode
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
ENGINES = ("exudyn", "ode")
N_ROLLERS = 6
T_END = 3.0e-3  # s
SPEED_FRACTION = 0.9
RECORD_PERIOD = 1.0e-4  # s
BODIES = {"inner_ring": 0, "roller_1": 1, "cage": N_ROLLERS + 1}  # node index in q / qd


def golden_numbers(engine: str) -> dict[str, Any]:
    """Run the golden case with ``engine`` and return its key numbers (SI; energies in J)."""
    from vpocket_crb.contact_callbacks import bearing_forces as bf
    from vpocket_crb.models.params import defaults
    from vpocket_crb.models.params.parameters import BearingParams
    from vpocket_crb.models.run.case import make_model

    params = BearingParams().replace(geometry__n_rollers=N_ROLLERS)
    model = make_model(params, engine, defaults.STEP, RECORD_PERIOD, speed_fraction=SPEED_FRACTION)
    model.run(T_END)
    arr = model.recording.arrays()
    n = len(arr["t"])
    q = arr["q"].reshape(n, -1, 3)[-1]
    qd = arr["qd"].reshape(n, -1, 3)[-1]
    acc = arr["acc"][-1]
    acc_names = list(bf.ACC_NAMES) + [f"acc_{k}" for k in range(len(bf.ACC_NAMES), len(acc))]
    out: dict[str, Any] = {
        "case": {"engine": engine, "n_rollers": N_ROLLERS, "t_end_s": T_END, "step_s": defaults.STEP,
                 "speed_fraction": SPEED_FRACTION, "record_period_s": RECORD_PERIOD},
        "t_end": float(arr["t"][-1]),
        "steps": int(model.steps_done),
    }
    for body, i in BODIES.items():
        out[f"{body}_q"] = [float(x) for x in q[i]]
        out[f"{body}_qd"] = [float(x) for x in qd[i]]
    out["energy_J"] = {name: float(v) for name, v in zip(acc_names, acc, strict=True)}
    out["grec_abs_max"] = {name: float(v) for name, v in
                           zip(bf.GREC_NAMES, np.max(np.abs(arr["grec"]), axis=0), strict=True)}
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", choices=ENGINES, action="append", help="engine(s) to regenerate [both]")
    a = ap.parse_args(argv)
    DATA.mkdir(parents=True, exist_ok=True)
    for engine in a.engine or ENGINES:
        path = DATA / f"golden_{engine}.json"
        path.write_text(json.dumps(golden_numbers(engine), indent=1) + "\n")
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
