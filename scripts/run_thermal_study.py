#!/usr/bin/env python3
"""Temperature over speed, load and oil flow for the optimised V pocket (alpha 40, beta 50) and the arc pocket.

    python scripts/run_thermal_study.py --sweep speed            # one sweep (resumable)
    python scripts/run_thermal_study.py --sweep all              # speed, load and oil flow
    python scripts/run_thermal_study.py --plot-only              # redraw the figures from the CSV
    python scripts/run_thermal_study.py --page [--check]         # docs/thermal.md §7.2's tables from the data
    python scripts/run_thermal_study.py --record-case out/thermal  # keep a --thermal case's results for the docs
    python scripts/run_thermal_study.py --record-case out/thermal --convection-constants  # and the constants' table

Each case is a coupled run of the ODE engine and the thermal network (docs/thermal.md); rows go to
--csv as they finish, and cases already there are skipped.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from vpocket_crb.models.params.parameters import BearingParams, ParameterError
from vpocket_crb.models.thermal.study import (
    band_table,
    markdown_table,
    read_bands,
    read_rows,
    record_case,
    run_study,
    study_figures,
    write_convection_constant_csv,
)

PAGE = Path(__file__).resolve().parents[1] / "docs" / "thermal.md"
MARKS = ("thermal_study", "thermal_study_bands")


def update_page(csv_path: Path, check: bool) -> int:
    """Rewrite (or with ``check`` compare) the two generated tables of docs/thermal.md §7.2: the study's rows
    and the bands of the rows that have one (``<csv folder>/band_thermal_*.json``)."""
    from vpocket_crb.models.output.safe_io import update_generated_pages

    rows = read_rows(csv_path)
    text = PAGE.read_text(encoding="utf-8")
    blocks = {MARKS[0]: markdown_table(rows), MARKS[1]: band_table(rows, read_bands(rows, csv_path.parent))}
    for mark, block in blocks.items():
        start, end = f"<!-- table:{mark} -->\n", f"\n<!-- /table:{mark} -->"
        if start not in text or end not in text:
            print(f"run_thermal_study.py: error: {PAGE} has no {start.strip()} block", file=sys.stderr)
            return 2
        i, j = text.index(start) + len(start), text.index(end)
        text = text[:i] + block + text[j:]
    return update_generated_pages({PAGE: text}, check, "scripts/run_thermal_study.py --page")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweep", choices=["speed", "load", "oil", "all"], default="all")
    ap.add_argument("--csv", type=Path, default=Path("docs/data/thermal_study.csv"), help="result table")
    ap.add_argument("--figures", type=Path, default=Path("docs/figures/thermal"), help="figure folder")
    ap.add_argument("--rollers", type=int, help="number of rollers [26]")
    ap.add_argument("--step", type=float, default=2.0e-6, help="RK4 step / s [2e-6]")
    ap.add_argument("--t-end", type=float, help="simulated time per iteration / s (default: until converged)")
    ap.add_argument("--plot-only", action="store_true", help="only redraw the figures from --csv")
    ap.add_argument("--page", action="store_true",
                    help="only rewrite docs/thermal.md §7.2's tables from --csv and the bands beside it")
    ap.add_argument("--check", action="store_true", help="with --page: only compare, exit 1 if out of date")
    ap.add_argument("--record-case", type=Path, metavar="RUN_FOLDER",
                    help="copy the thermal keys of RUN_FOLDER/summary.json to docs/data/NAME.json and its "
                         "two thermal figures (if drawn) to --figures, then stop")
    ap.add_argument("--record-as", default="thermal_default", metavar="NAME", help="with --record-case [%(default)s]")
    ap.add_argument("--convection-constants", action="store_true",
                    help="with --record-case: also write docs/data/<NAME>_convection_constant.csv, the network's "
                         "temperatures at the case's operating state for each quoted convection constant")
    a = ap.parse_args(argv)
    if a.check and not a.page:
        ap.error("--check goes with --page")
    if a.page:
        if not read_rows(a.csv):
            print(f"run_thermal_study.py: error: no rows in {a.csv}", file=sys.stderr)
            return 2
        return update_page(a.csv, a.check)
    if a.record_case is not None:
        summary = a.record_case / "summary.json"
        if not (summary.is_file() and '"temperatures_C"' in summary.read_text()):
            print(f"run_thermal_study.py: error: {a.record_case} holds no thermal run", file=sys.stderr)
            return 2
        if not a.record_as.replace("_", "").replace("-", "").isalnum():
            print(f"run_thermal_study.py: error: --record-as {a.record_as!r}: letters, digits, _ and - only",
                  file=sys.stderr)
            return 2
        record_case(a.record_case, Path("docs/data") / f"{a.record_as}.json", a.figures)
        if a.convection_constants:
            write_convection_constant_csv(summary, Path("docs/data") / f"{a.record_as}_convection_constant.csv")
        return 0
    if a.plot_only:
        rows = read_rows(a.csv)
        if not rows:
            print(f"run_thermal_study.py: error: no rows in {a.csv}", file=sys.stderr)
            return 2
    else:
        try:
            base = BearingParams() if a.rollers is None else BearingParams().replace(geometry__n_rollers=a.rollers)
            if not (0.0 < a.step <= 2e-5) or (a.t_end is not None and a.t_end <= 0):
                raise ParameterError("--step must lie in (0, 2e-5] s and --t-end be > 0")
        except ParameterError as exc:
            print(f"run_thermal_study.py: error: {exc}", file=sys.stderr)
            return 2
        sweeps = ["speed", "load", "oil"] if a.sweep == "all" else [a.sweep]
        rows = run_study(a.csv, sweeps, base, {"engine": "ode", "step": a.step, "t_end": a.t_end})
    for path in study_figures(rows, a.figures):
        print(path, file=sys.stderr)
    print(markdown_table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
