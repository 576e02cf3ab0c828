#!/usr/bin/env python3
"""Short runs at the edges of the accepted ranges (docs/input_checks.md, models/params/checks.py).

    python scripts/range_probe.py --out docs/data/range_probe.csv

Each probe runs ``models.run.case.run_case`` directly (the command-line range checks are bypassed,
that is the point) and records whether it finished, the energy residual and the result guard's
verdict, or the error.  The ODE engine and 4 ms of simulated time keep the whole set to a few
minutes; the step probes use the default case with the Exudyn engine, as the step study does.
"""

from __future__ import annotations

import argparse
import csv
import io
import sys
import time
from pathlib import Path

from vpocket_crb.models.output.safe_io import atomic_write_text
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.run.case import run_case

T_END = 4.0e-3
# (name, parameter overrides, run options)
PROBES: list[tuple[str, dict, dict]] = [
    ("rollers 2", {"geometry__n_rollers": 2}, {}),
    ("rollers 3", {"geometry__n_rollers": 3}, {}),
    ("speed 100000 r/min", {"operating__inner_speed_rpm": 100000.0}, {"start": "epicyclic"}),
    ("speed 160000 r/min", {"operating__inner_speed_rpm": 160000.0}, {"start": "epicyclic"}),
    ("load 10000 N", {"operating__radial_load": 10000.0}, {}),
    ("load 10000 N, 6 rollers, epicyclic", {"operating__radial_load": 10000.0, "geometry__n_rollers": 6},
     {"start": "epicyclic"}),
    ("load 100000 N, 6 rollers, epicyclic", {"operating__radial_load": 100000.0, "geometry__n_rollers": 6},
     {"start": "epicyclic"}),
    ("speed fraction 3, 6 rollers", {"geometry__n_rollers": 6}, {"start": "epicyclic", "speed_fraction": 3.0}),
    ("speed fraction 1e9, 6 rollers", {"geometry__n_rollers": 6}, {"start": "epicyclic", "speed_fraction": 1e9}),
    ("step 4e-6 s, Exudyn, 20 ms epicyclic", {}, {"engine": "exudyn", "start": "epicyclic", "step": 4e-6,
                                                  "t_end": 0.02}),
    ("step 1e-5 s, Exudyn, 20 ms epicyclic", {}, {"engine": "exudyn", "start": "epicyclic", "step": 1e-5,
                                                  "t_end": 0.02}),
    ("step 1.1e-5 s, Exudyn, 20 ms epicyclic", {}, {"engine": "exudyn", "start": "epicyclic", "step": 1.1e-5,
                                                    "t_end": 0.02}),
]
FIELDS = ("probe", "outcome", "simulated_s", "energy_residual", "total_dissipated_W", "failed", "error", "wall_s")


def probe(name: str, overrides: dict, opts: dict) -> dict:
    row: dict = dict.fromkeys(FIELDS, "")
    row["probe"] = name
    t0 = time.perf_counter()
    try:
        p = BearingParams().replace(**overrides)
        summary, _, _ = run_case(p, **{"engine": "ode", "t_end": T_END, **opts})
    except Exception as exc:  # noqa: BLE001 - recording the failure is the purpose
        row.update(outcome="error", error=f"{type(exc).__name__}: {exc}".replace("\n", " ")[:200])
    else:
        row.update(outcome="failed" if summary["failed"] else "ran", simulated_s=f"{summary['simulated_s']:.6g}",
                   energy_residual=f"{summary['energy_residual']:.3g}",
                   total_dissipated_W=f"{summary['dissipated_power_W']['total']:.6g}", failed=summary["failed"] or "")
    row["wall_s"] = f"{time.perf_counter() - t0:.1f}"
    print(f"{name}: {row['outcome']} {row['energy_residual']} {row['error']}", file=sys.stderr)
    return row


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="CSV file to write")
    a = ap.parse_args(argv)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=FIELDS, lineterminator="\n")
    w.writeheader()
    for name, ov, opts in PROBES:
        w.writerow(probe(name, ov, opts))
    atomic_write_text(a.out, buf.getvalue())
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
