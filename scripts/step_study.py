#!/usr/bin/env python3
"""Step-size study of the default case (docs/model.md §10.3).

    python scripts/step_study.py --out docs/data/step_study.csv [--steps 1e-6 2e-6 4e-6] [--t-end 0.02]

From one start state (the epicyclic start: a deterministic transient with large powers,
the hardest test of the step), the Exudyn model runs --t-end at each step; the table gives
the means over the run of the dissipated power per component (energy accumulators), the
cage speed at the end, the energy-audit residual and the cost per step, and the relative
difference of each against the smallest step.  Writes a CSV and prints it.
"""

from __future__ import annotations

import argparse
import csv
import io
import sys
from pathlib import Path

from vpocket_crb.models.output.safe_io import atomic_write_text
from vpocket_crb.models.params.defaults import MAX_STEP
from vpocket_crb.models.params.parameters import BearingParams


def run(step: float, t_end: float) -> dict[str, float]:
    from vpocket_crb.models.analysis.results import COMPONENTS, energy_audit
    from vpocket_crb.models.engines.exudyn_model import ExudynBearing

    p = BearingParams()
    m = ExudynBearing(p, step=step, record_period=1e-4, sensors=False)
    wall = m.run(t_end)
    arr = m.recording.arrays()
    i1 = len(arr["t"]) - 1
    dt = arr["t"][i1] - arr["t"][0]
    row = {"step_s": step, "t_end_s": float(arr["t"][i1]), "ms_per_step": 1e3 * wall / m.steps_done}
    for k, c in enumerate(COMPONENTS):
        row[f"{c}_W"] = float((arr["acc"][i1, k + 1] - arr["acc"][0, k + 1]) / dt)
    row["total_W"] = sum(row[f"{c}_W"] for c in COMPONENTS)
    row["cage_speed_end_rad_s"] = float(arr["qd"][i1, -1])
    row["energy_residual"] = energy_audit(arr, p, m.derived, 0, i1)["relative_residual"]
    return row


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("docs/data/step_study.csv"))
    ap.add_argument("--steps", type=float, nargs="+", default=[1e-6, 2e-6, 4e-6])
    ap.add_argument("--t-end", type=float, default=0.02)
    a = ap.parse_args(argv)
    if any(not (0 < h <= MAX_STEP) for h in a.steps) or not a.t_end > 0:
        print(f"step_study.py: error: steps must be in (0, {MAX_STEP:g}] s and --t-end > 0", file=sys.stderr)
        return 2
    rows = [run(h, a.t_end) for h in sorted(a.steps)]
    ref = rows[0]
    for r in rows:
        for key in ("total_W", "pocket_W", "raceway_inner_W", "cage_speed_end_rad_s"):
            r[f"rel_diff_{key}"] = r[key] / ref[key] - 1.0
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]))
    w.writeheader()
    for r in rows:
        w.writerow({k: f"{v:.8g}" for k, v in r.items()})
    atomic_write_text(a.out, buf.getvalue())
    for r in rows:
        print(f"h = {r['step_s'] * 1e6:4.1f} us: total {r['total_W']:9.2f} W ({100 * r['rel_diff_total_W']:+.3f} %), "
              f"pocket {r['pocket_W']:8.2f} W ({100 * r['rel_diff_pocket_W']:+.3f} %), cage "
              f"{r['cage_speed_end_rad_s']:8.3f} rad/s ({100 * r['rel_diff_cage_speed_end_rad_s']:+.4f} %), "
              f"residual {r['energy_residual']:.1e}, {r['ms_per_step']:.3f} ms/step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
