#!/usr/bin/env python3
"""When do the two engines' trajectories part?  The time after which the engine comparison's windows begin.

    python scripts/engine_decorrelation.py --out docs/data/engine_decorrelation.json

For each case (the default case, the optimised V pocket at 900 N, the arc pocket at 12 000 r/min) one
balanced start, then the Exudyn model and the ODE twin from that same state for ``--t-end`` (0.25 s) at the
default step.  The observations are the interval means of the total dissipated power and of the cage
speed (100 us records).  Their difference d between the engines is cut into blocks of ``BLOCK_S`` (5 ms);
the trajectories count as decorrelated from the first block whose root-mean-square difference reaches
the signals' scatter s = sqrt((var_ode + var_exudyn) / 2) over the second half of the run (for two
independent signals the r.m.s. difference is sqrt(2) s).  The JSON records that time per case and
signal, and the largest over all, against which
:data:`vpocket_crb.models.analysis.engine_agreement.DECORRELATION_TIME` is chosen.  The output file must not exist
unless ``--force`` is given (it is then replaced in one rename).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

BLOCK_S = 5.0e-3  # s, block of the r.m.s. difference
CASES = {"default_v40_50_n24000_W100": {},
         "v40_50_n24000_W900": {"operating__radial_load": 900.0},
         "arc_n12000_W100": {"pocket__shape": "arc", "operating__inner_speed_rpm": 12000.0}}


def parting_time(t: np.ndarray, a: np.ndarray, b: np.ndarray, block: float = BLOCK_S) -> tuple[float, float]:
    """(first block start / s whose r.m.s. of a - b reaches the scatter s, s) of two signals sampled at
    the interval midpoints t (s); NaN when they never part."""
    half = len(a) // 2
    s = math.sqrt(0.5 * (float(np.var(a[half:])) + float(np.var(b[half:]))))
    dt = float(t[1] - t[0])
    size = max(1, round(block / dt))
    d = a - b
    for k in range(0, len(d) - size + 1, size):
        if math.sqrt(float(np.mean(d[k:k + size] ** 2))) >= s:
            return float(t[k] - 0.5 * dt), s
    return math.nan, s


def main(argv: list[str] | None = None) -> int:
    from vpocket_crb.models.analysis.stable_stage import DISSIPATION, interval_rates
    from vpocket_crb.models.output.safe_io import atomic_write_text, strict_json
    from vpocket_crb.models.params.parameters import BearingParams
    from vpocket_crb.models.run.case import run_case
    from vpocket_crb.models.run.provenance import provenance
    from vpocket_crb.models.run.steady_start import balanced_start

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="JSON file to write")
    ap.add_argument("--t-end", type=float, default=0.25, help="simulated time per engine / s [0.25]")
    ap.add_argument("--force", action="store_true", help="replace an existing --out")
    a = ap.parse_args(argv)
    if a.out.exists() and not a.force:
        print(f"engine_decorrelation: {a.out} exists (use --force to replace it)", file=sys.stderr)
        return 2
    if not a.out.parent.is_dir():
        print(f"engine_decorrelation: folder {a.out.parent} does not exist", file=sys.stderr)
        return 2
    if not (math.isfinite(a.t_end) and 4 * BLOCK_S <= a.t_end <= 5.0):
        print(f"engine_decorrelation: --t-end must lie in [{4 * BLOCK_S:g}, 5] s, got {a.t_end!r}", file=sys.stderr)
        return 2
    out: dict[str, object] = {"command": "python scripts/engine_decorrelation.py " + " ".join(argv or sys.argv[1:]),
                              "block_s": BLOCK_S, "t_end_s": a.t_end, "cases": {}}
    for name, overrides in CASES.items():
        p = BearingParams().replace(**overrides)
        start = balanced_start(p)
        sig = {}
        for engine in ("ode", "exudyn"):
            _, arr, _ = run_case(p, engine=engine, t_end=a.t_end, state=(start.q0, start.v0), sensors=False)
            t = arr["t"]
            sig[engine] = (0.5 * (t[1:] + t[:-1]), interval_rates(t, arr["acc"][:, DISSIPATION].sum(axis=1)),
                           interval_rates(t, arr["q"][:, -1]))
        tm = sig["ode"][0]
        case = {}
        for k, label in ((1, "dissipated_total"), (2, "cage_speed")):
            t_part, s = parting_time(tm, sig["ode"][k], sig["exudyn"][k])
            case[label] = {"parting_time_s": t_part, "scatter": s}
        out["cases"][name] = case
        print(name, case, file=sys.stderr)
    times = [v["parting_time_s"] for c in out["cases"].values() for v in c.values()]
    out["largest_parting_time_s"] = max(times) if all(math.isfinite(x) for x in times) else math.nan
    out["provenance"] = provenance({"t_end": a.t_end}, BearingParams())
    atomic_write_text(a.out, strict_json(out) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
