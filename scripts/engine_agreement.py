#!/usr/bin/env python3
"""Compare the stable-stage means of a study run on the ODE twin with the same study on the Exudyn model.

    python scripts/run_study.py all --out out/study                       # the ODE twin (the default)
    python scripts/run_study.py all --out out/study_exudyn --engine exudyn
    python scripts/engine_agreement.py --ode out/study --exudyn out/study_exudyn --out docs/data

Reads ``<study>.csv`` of both folders (speed, load, orthogonal_100N, orthogonal_900N, v_vs_arc), pairs
the cases and writes into ``--out``:

* ``engine_agreement.csv``: per case both means, the relative difference and z, the difference in units
  of the combined standard error (models/analysis/engine_agreement.py), of the total power (eqs. 14-18), the
  audited dissipation, each component and the cage speed;
* ``engine_agreement.json``: per quantity the number of cases both engines call converged, the largest
  |z|, the fractions within 2 and within 3, and the largest relative difference;
* ``../figures/engine_agreement.png``: z of the total power and of the cage speed, case by case;
* ``exudyn_study/<study>.csv``: the Exudyn rows themselves (the ODE rows are the study tables in
  ``--out``).

``--out`` must hold the ODE study's tables already (copied there after the study run); nothing is
written when a CSV is missing or a case's engine is not the one expected.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

STUDIES = ("speed", "load", "orthogonal_100N", "orthogonal_900N", "v_vs_arc")


def main(argv: list[str] | None = None) -> int:
    from vpocket_crb.models.analysis import engine_agreement as ea
    from vpocket_crb.models.output.safe_io import atomic_write_text, strict_json
    from vpocket_crb.models.params.parameters import ParameterError
    from vpocket_crb.models.studies.study import read_csv, rows_to_csv

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ode", type=Path, required=True, help="study folder run with --engine ode")
    ap.add_argument("--exudyn", type=Path, required=True, help="study folder run with --engine exudyn")
    ap.add_argument("--out", type=Path, default=Path("docs/data"), help="data folder of the docs [docs/data]")
    a = ap.parse_args(argv)
    missing = [str(p) for d in (a.ode, a.exudyn) for p in (d / f"{s}.csv" for s in STUDIES) if not p.is_file()]
    if missing:
        print(f"engine_agreement: missing study tables: {', '.join(missing)}", file=sys.stderr)
        return 2
    if not a.out.is_dir():
        print(f"engine_agreement: --out {a.out} is not a folder (the data folder of the docs)", file=sys.stderr)
        return 2
    try:  # everything is read and compared before anything is written
        ode = [r for s in STUDIES for r in read_csv(a.ode / f"{s}.csv")]
        exu = [r for s in STUDIES for r in read_csv(a.exudyn / f"{s}.csv")]
        rows = ea.compare_rows(ode, exu)
    except (ValueError, ParameterError) as err:
        print(f"engine_agreement: {err}", file=sys.stderr)
        return 2
    if not rows:
        print("engine_agreement: the two studies have no case in common", file=sys.stderr)
        return 2
    # each case once (the v_vs_arc cases repeat some of the sweeps' cases)
    unique = list({r["case_id"]: r for r in rows}.values())
    summary = {"cases_paired": len(unique),
               "converged_both": sum(bool(r["converged_ode"] and r["converged_exudyn"]) for r in unique),
               "z_limit": ea.Z_LIMIT, "quantities": ea.agreement_summary(unique)}
    fields = list(unique[0])
    lines = [",".join(fields)] + [",".join(_cell(r[f]) for f in fields) for r in unique]
    atomic_write_text(a.out / "engine_agreement.csv", "\n".join(lines) + "\n")
    atomic_write_text(a.out / "engine_agreement.json", strict_json(summary) + "\n")
    (a.out / "exudyn_study").mkdir(exist_ok=True)
    for s in STUDIES:
        atomic_write_text(a.out / "exudyn_study" / f"{s}.csv", rows_to_csv(read_csv(a.exudyn / f"{s}.csv")))
        prov = a.exudyn / f"{s}.provenance.json"
        if prov.is_file():
            shutil.copyfile(prov, a.out / "exudyn_study" / prov.name)
    _figure(unique, a.out.parent / "figures" / "engine_agreement.png")
    print(json.dumps(summary["quantities"]["total_power"]), file=sys.stderr)
    print(f"engine_agreement: {len(unique)} cases, {summary['converged_both']} converged in both engines; "
          f"wrote {a.out / 'engine_agreement.csv'}", file=sys.stderr)
    return 0


def _cell(v: object) -> str:
    if isinstance(v, float):
        return "" if v != v else f"{v:.6g}"
    return str(v)


def _figure(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    studies = sorted({r["study"] for r in rows})
    for ax, name, label in ((axes[0], "total_power", "total power loss (eqs. 14-18)"),
                            (axes[1], "cage_speed", "cage speed")):
        for k, s in enumerate(studies):
            idx = [i for i, r in enumerate(rows) if r["study"] == s]
            for converged, marker in ((True, {"color": f"C{k}", "label": s}),
                                      (False, {"facecolors": "none", "edgecolors": f"C{k}"})):
                pick = [i for i in idx if bool(rows[i]["converged_ode"] and rows[i]["converged_exudyn"]) == converged]
                ax.scatter(pick, [rows[i][f"{name}_z"] for i in pick], s=12 if converged else 30, **marker)
        for y, style in ((2, ":"), (3, "--")):
            ax.axhline(y, color="0.5", ls=style, lw=0.8)
            ax.axhline(-y, color="0.5", ls=style, lw=0.8)
        ax.set_ylabel(f"z, {label}")
    axes[0].legend(fontsize=7, ncol=len(studies), loc="upper center")
    axes[1].set_xlabel("case (open: not converged in one engine)")
    fig.suptitle("ODE twin minus Exudyn model, in combined standard errors", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
