#!/usr/bin/env python3
"""The thermal loop through the raceways: coupled runs (ODE engine + thermal network) with the rheological
raceway law at the contact temperatures (``traction_law = "eyring"``, ``contact_temperature = "flash"``),
V 40/50 pocket, 24 000 r/min (docs/thermal.md §7.3).

    python scripts/thermal_traction_study.py --workers 2 --lower   # run the cases not yet in the CSV (resumable)
    python scripts/thermal_traction_study.py --summarise        # only write the JSON from the CSV
    python scripts/thermal_traction_study.py --page [--check]   # docs/thermal.md §7.3 from the CSV and JSON

Per load (100, 300, 500, 700, 900 N) the oil flows are chosen one after the other: 1 L/min first; where the
inner ring exceeds the limit there, 2 and then 4 L/min until it does not; where it stays below, 0.5 L/min
(with --lower; where 0.5 L/min keeps it below too, the answer is "0.5 L/min or less"). The flow that keeps
the inner ring at the limit is interpolated linearly in 1/flow between the two flows that bracket it (the
oil's temperature rise over the bearing goes as power / flow). The first iteration of every
coupled run is the same law at the inlet temperature without feedback (bulk temperatures and viscosity at
the inlet's 40 degC): its powers and cage slip are kept beside the converged ones.

Rows go to --csv as the cases finish (docs/data/thermal_traction_study.csv); the summary with the feedback's
effect and the flows goes to --json (docs/data/thermal_traction_study.json).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

LOADS_N = (100.0, 300.0, 500.0, 700.0, 900.0)
FIRST_FLOW, LOWER_FLOW, HIGHER_FLOWS = 1.0, 0.5, (2.0, 4.0)
SPEED_RPM = 24000.0
LIMIT_C = 120.0
FEEDBACK_LOADS_N = (100.0, 900.0)
PARTS = ("pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide")
NODES_KEPT = ("inner_ring", "rollers", "cage", "outer_ring", "oil", "housing")
COLUMNS = (["load_N", "oil_flow_l_min"] + [f"T_{n}_C" for n in NODES_KEPT]
           + ["film_temperature_C", "power_W"] + [f"power_{c}_W" for c in PARTS] + ["cage_slip"]
           + ["inlet_power_W"] + [f"inlet_power_{c}_W" for c in PARTS] + ["inlet_cage_slip"]
           + ["inner_bulk_C", "inner_flash_K", "outer_bulk_C", "inner_lambda_min", "outer_lambda_min",
              "iterations", "converged", "wall_s"] + [f"T_{n}_se_K" for n in NODES_KEPT])


def base_params():
    """The default bearing with the rheological law at the flash temperature, at the study's speed."""
    from vpocket_crb.models.params.parameters import BearingParams

    return BearingParams().replace(raceway__traction_law="eyring", raceway__contact_temperature="flash",
                                   operating__inner_speed_rpm=SPEED_RPM, pocket__shape="v",
                                   pocket__alpha_deg=40.0, pocket__beta_deg=50.0)


def run_one(load: float, flow: float, step: float, t_end: float | None = None) -> dict[str, str]:
    """One coupled case as a CSV row (temperatures / degC, powers / W)."""
    from vpocket_crb.models.thermal.coupling import run_thermal_case
    from vpocket_crb.models.thermal.network import OilSupply

    t0 = time.perf_counter()
    p = base_params().replace(operating__radial_load=load)
    s, _, _, res = run_thermal_case(p, supply=OilSupply(flow_l_min=flow), engine="ode", step=step,
                                  t_end=t_end)
    first = res.iterations[0]
    diss = s["dissipated_power_W"]
    rt = s.get("raceway_traction") or {}
    film = s.get("raceway_film") or {}

    def lam(side: str) -> str:
        v = (film.get(side) or {}).get("lambda_min")
        return "" if v is None else f"{v:.3f}"

    inner = rt.get("inner") or {}
    most = inner.get("most_loaded") or {}
    row = {"load_N": f"{load:g}", "oil_flow_l_min": f"{flow:g}"}
    row.update({f"T_{n}_C": f"{s['temperatures_C'][n]:.3f}" for n in NODES_KEPT})
    row.update({"film_temperature_C": f"{s['viscosity']['film_temperature_C']:.3f}", "power_W": f"{diss['total']:.2f}"})
    row.update({f"power_{c}_W": f"{diss[c]:.2f}" for c in PARTS})
    row["cage_slip"] = f"{s['cage_slip']:.4f}"
    row["inlet_power_W"] = f"{first['dissipated_power_W']:.2f}"
    row.update({f"inlet_power_{c}_W": f"{first['dissipated_power_parts_W'][c]:.2f}" for c in PARTS})
    row["inlet_cage_slip"] = f"{first['cage_slip']:.4f}"
    row.update({"inner_bulk_C": f"{inner.get('bulk_temperature_C', float('nan')):.3f}",
                "inner_flash_K": f"{most.get('flash_temperature_K', float('nan')):.3f}",
                "outer_bulk_C": f"{(rt.get('outer') or {}).get('bulk_temperature_C', float('nan')):.3f}",
                "inner_lambda_min": lam("inner"), "outer_lambda_min": lam("outer"),
                "iterations": str(s["thermal_iterations"]), "converged": str(s["thermal_converged"]),
                "wall_s": f"{time.perf_counter() - t0:.1f}"})
    row.update({f"T_{n}_se_K": f"{s['temperatures_se_K'][n]:.4f}" for n in NODES_KEPT})
    return row


def next_flow(tried: dict[float, float], lower: bool = True) -> float | None:
    """The next oil flow / (L/min) of one load from the inner-ring temperatures / degC at the flows tried, or
    None when the limit is bracketed (or the flows are exhausted); ``lower``: try LOWER_FLOW below FIRST_FLOW."""
    if FIRST_FLOW not in tried:
        return FIRST_FLOW
    if tried[FIRST_FLOW] < LIMIT_C:
        return LOWER_FLOW if lower and LOWER_FLOW not in tried else None
    for q in HIGHER_FLOWS:
        if q not in tried:
            return q
        if tried[q] < LIMIT_C:
            return None
    return None


def run_load(load: float, done: dict[float, float], step: float, t_end: float | None, journal: Path,
             lower: bool = True) -> list[dict[str, str]]:
    """The flows of one load, one after the other (``next_flow``); ``done``: flows already run.  Each row is
    also appended to ``journal`` (one JSON line) as it finishes, so that a stopped study keeps it."""
    tried = dict(done)
    rows = []
    while (q := next_flow(tried, lower)) is not None:
        row = run_one(load, q, step, t_end)
        with open(journal, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(row) + "\n")
        rows.append(row)
        tried[q] = float(row["T_inner_ring_C"])
        sys.stderr.write(f"{load:g} N, {q:g} L/min: inner ring {row['T_inner_ring_C']} degC, "
                         f"{row['power_W']} W, {row['iterations']} iterations, {row['wall_s']} s\n")
    return rows


def read_rows(path: Path) -> list[dict[str, str]]:
    if not path.is_file():
        return []
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if rows and list(rows[0]) != COLUMNS:
        raise ValueError(f"{path}: not a table of this study (columns differ)")
    return rows


def write_rows(path: Path, rows: list[dict[str, str]]) -> None:
    """The study's table, ordered by load and flow, written in one rename (never half-written)."""
    from vpocket_crb.models.output.safe_io import atomic_write_text

    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=COLUMNS)
    w.writeheader()
    w.writerows(sorted(rows, key=lambda r: (float(r["load_N"]), float(r["oil_flow_l_min"]))))
    atomic_write_text(path, buf.getvalue())


def flow_at_limit(points: list[tuple[float, float]]) -> dict[str, Any]:
    """The flow / (L/min) at which the inner ring is at LIMIT_C, from (flow, T_inner) points of one load:
    linear in 1/flow between the bracketing flows; or the bound the swept flows give."""
    pts = sorted(points)
    below = [q for q, t in pts if t < LIMIT_C]
    above = [q for q, t in pts if t >= LIMIT_C]
    if not above:
        return {"flow_l_min": None, "bound": "below the limit at every flow run", "at_most_l_min": min(below)}
    if not below:
        return {"flow_l_min": None, "bound": "above the limit at every flow run", "at_least_l_min": max(above)}
    q_hi = min(q for q in below if q > max(above)) if any(q > max(above) for q in below) else min(below)
    q_lo = max(above)
    t = dict(pts)
    x_lo, x_hi = 1.0 / q_lo, 1.0 / q_hi
    x = x_hi + (LIMIT_C - t[q_hi]) * (x_lo - x_hi) / (t[q_lo] - t[q_hi])
    return {"flow_l_min": 1.0 / x, "bracket_l_min": [q_lo, q_hi]}


def summarise(rows: list[dict[str, str]]) -> dict[str, Any]:
    """Feedback at 100 and 900 N (1 L/min) and the flow at the limit for each load."""
    def f(r: dict[str, str], k: str) -> float:
        return float(r[k])

    out: dict[str, Any] = {"speed_rpm": SPEED_RPM, "limit_inner_ring_C": LIMIT_C, "feedback": {}, "flow_at_limit": {}}
    for load in FEEDBACK_LOADS_N:
        r = next((r for r in rows if f(r, "load_N") == load and f(r, "oil_flow_l_min") == FIRST_FLOW), None)
        if r is None:
            continue
        race = f(r, "power_raceway_inner_W") + f(r, "power_raceway_outer_W")
        race0 = f(r, "inlet_power_raceway_inner_W") + f(r, "inlet_power_raceway_outer_W")
        out["feedback"][f"{load:g}"] = {
            "power_W": f(r, "power_W"), "inlet_power_W": f(r, "inlet_power_W"),
            "power_change": f(r, "power_W") / f(r, "inlet_power_W") - 1.0,
            "raceway_share": race / f(r, "power_W"), "inlet_raceway_share": race0 / f(r, "inlet_power_W"),
            "cage_slip": f(r, "cage_slip"), "inlet_cage_slip": f(r, "inlet_cage_slip"),
            "T_inner_ring_C": f(r, "T_inner_ring_C"), "T_oil_C": f(r, "T_oil_C"),
            "T_inner_ring_se_K": f(r, "T_inner_ring_se_K"), "T_oil_se_K": f(r, "T_oil_se_K"),
            "inner_flash_K": f(r, "inner_flash_K"), "iterations": int(r["iterations"]),
            "converged": r["converged"] == "True"}
    for load in LOADS_N:
        pts = [(f(r, "oil_flow_l_min"), f(r, "T_inner_ring_C")) for r in rows if f(r, "load_N") == load]
        if pts:
            out["flow_at_limit"][f"{load:g}"] = flow_at_limit(pts)
    return out


PAGE = Path(__file__).resolve().parents[1] / "docs" / "thermal.md"
MARK = "thermal_traction"


def _fmt_flow(entry: dict[str, Any]) -> str:
    if entry.get("flow_l_min") is not None:
        lo, hi = entry["bracket_l_min"]
        return f"{entry['flow_l_min']:.2f} (between {lo:g} and {hi:g})"
    if "at_most_l_min" in entry:
        return f"{entry['at_most_l_min']:g} or less"
    return f"more than {entry['at_least_l_min']:g}"


BAND_NODES = ("inner_ring", "rollers", "cage", "outer_ring", "oil", "housing")


def band_name(load: float, flow: float) -> str:
    """The file under docs/data of the band of the study's row at ``load`` / N and ``flow`` / (L/min):
    ``band_thermal_eyring_24000rpm_<load>N[_<flow>Lmin].json`` (1 L/min without the flow)."""
    from vpocket_crb.models.thermal.band_files import band_file_stem

    return band_file_stem("eyring", SPEED_RPM, load, flow) + ".json"


def band_block(bands: dict[str, dict[str, Any]], rows: list[dict[str, str]]) -> list[str]:
    """The temperatures and the power of every study row with their band (``vpocket-crb band --thermal`` with
    the rheological law's specification; ``bands`` by :func:`band_name`): per cell the nominal with its
    statistical error and, in brackets, p05 - p50 - p95; a row without a band is listed as not run.  The
    nominal case is the row itself run again (a test checks it); a temperature's error is the row's (the
    earliest band files predate it), the power's the band's own."""
    from vpocket_crb.models.thermal.band_files import band_cell

    if not bands:
        return []
    head = ("| load / N | oil / (L/min) | " + " | ".join(f"{n.replace('_', ' ')} / °C" for n in BAND_NODES)
            + " | total dissipated / W | samples used (of run), seed |")
    out = ["", head, "|" + "---|" * (head.count("|") - 1)]

    for r in sorted(rows, key=lambda r: (float(r["load_N"]), float(r["oil_flow_l_min"]))):
        load, flow = float(r["load_N"]), float(r["oil_flow_l_min"])
        lead = f"| {load:g} | {flow:g} | "
        b = bands.get(band_name(load, flow))
        if b is None:
            out.append(lead + "not run |" + " |" * len(BAND_NODES) + " |")
            continue
        o = b["outputs"]
        cells = [band_cell(o[f"temperatures_C.{n}"], ".1f", float(r[f"T_{n}_se_K"]), ".2f") for n in BAND_NODES]
        cells.append(band_cell(o["dissipated_power_W.total"], ".0f", o["dissipated_power_W.total"]["se"], ".0f"))
        cells.append(f"{b['cases']['used']} of {b['cases']['samples']}, seed {b['design']['seed']}")
        out.append(lead + " | ".join(cells) + " |")
    return out


def page_block(rows: list[dict[str, str]], summary: dict[str, Any],
               bands: dict[str, dict[str, Any]] | None = None) -> str:
    """The generated part of docs/thermal.md §7.3: the feedback's effect, every case, the flows at the limit,
    and the bands of the temperatures where a band was run."""
    def f(r: dict[str, str], k: str) -> float:
        return float(r[k])

    out = ["| 1 L/min, 24 000 r/min | " + " | ".join(f"{w} N: inlet, no feedback | {w} N: coupled"
                                                    for w in summary["feedback"]) + " |",
           "|---|" + "---|---|" * len(summary["feedback"])]
    fb = summary["feedback"]

    def line(label: str, k0: str, k1: str, fmt: str, scale: float = 1.0) -> None:
        out.append(f"| {label} | " + " | ".join(f"{e[k0] * scale:{fmt}} | {e[k1] * scale:{fmt}}" for e in fb.values())
                   + " |")
    line("total dissipated / W", "inlet_power_W", "power_W", ".1f")
    line("raceway share / %", "inlet_raceway_share", "raceway_share", ".1f", 100.0)
    line("cage slip", "inlet_cage_slip", "cage_slip", ".3f")
    out.append("| change of the total by the feedback | " + " | ".join(f"| {e['power_change'] * 100:+.1f} %"
                                                                      for e in fb.values()) + " |")
    for label, node in (("inner ring", "inner_ring"), ("oil", "oil")):
        out.append(f"| {label} / °C (coupled) | " + " | ".join(
            f"| {e[f'T_{node}_C']:.1f} ± {e[f'T_{node}_se_K']:.2f}" for e in fb.values()) + " |")
    out.append("| flash, most loaded inner contact / K | " + " | ".join(f"| {e['inner_flash_K']:.1f}"
                                                                      for e in fb.values()) + " |")
    out.append("| thermal iterations (converged) | " + " | ".join(
        f"| {e['iterations']} ({'yes' if e['converged'] else 'no'})" for e in fb.values()) + " |")
    out += ["", "| load / N | oil / (L/min) | inner ring | rollers | outer ring | oil | housing | ± / K | power / W | "
                "raceway share / % | cage slip | inner bulk | inner flash / K | Λ min inner | Λ min outer | "
                "iterations |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (f(r, "load_N"), f(r, "oil_flow_l_min"))):
        share = (f(r, "power_raceway_inner_W") + f(r, "power_raceway_outer_W")) / f(r, "power_W") * 100.0
        lam = [r[k] and f"{float(r[k]):.2f}" or "–" for k in ("inner_lambda_min", "outer_lambda_min")]
        out.append(f"| {f(r, 'load_N'):g} | {f(r, 'oil_flow_l_min'):g} | {f(r, 'T_inner_ring_C'):.1f} | "
                   f"{f(r, 'T_rollers_C'):.1f} | {f(r, 'T_outer_ring_C'):.1f} | {f(r, 'T_oil_C'):.1f} | "
                   f"{f(r, 'T_housing_C'):.1f} | {max(f(r, f'T_{n}_se_K') for n in NODES_KEPT):.2f} | "
                   f"{f(r, 'power_W'):.0f} | {share:.1f} | {f(r, 'cage_slip'):.3f} | "
                   f"{f(r, 'inner_bulk_C'):.1f} | {f(r, 'inner_flash_K'):.1f} | {lam[0]} | {lam[1]} | "
                   f"{r['iterations']}{'' if r['converged'] == 'True' else ' (not converged)'} |")
    out += ["", f"| load / N | oil flow for an inner ring below {summary['limit_inner_ring_C']:g} °C / (L/min) |",
            "|---|---|"]
    for w, e in summary["flow_at_limit"].items():
        out.append(f"| {w} | {_fmt_flow(e)} |")
    out += band_block(bands or {}, rows)
    return "\n".join(out)


def update_page(csv_path: Path, json_path: Path, check: bool) -> int:
    """Rewrite (or with ``check`` compare) the block between the markers of docs/thermal.md."""
    from vpocket_crb.models.output.safe_io import update_generated_pages

    text = PAGE.read_text(encoding="utf-8")
    start, end = f"<!-- table:{MARK} -->\n", f"\n<!-- /table:{MARK} -->"
    if start not in text or end not in text:
        print(f"thermal_traction_study.py: error: {PAGE} has no {start.strip()} block", file=sys.stderr)
        return 2
    rows = read_rows(csv_path)
    names = [band_name(float(r["load_N"]), float(r["oil_flow_l_min"])) for r in rows]
    bands = {n: json.loads((json_path.parent / n).read_text(encoding="utf-8")) for n in names
             if (json_path.parent / n).is_file()}
    block = page_block(rows, json.loads(json_path.read_text(encoding="utf-8")), bands)
    i, j = text.index(start) + len(start), text.index(end)
    return update_generated_pages({PAGE: text[:i] + block + text[j:]}, check, "scripts/thermal_traction_study.py")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", type=Path, default=Path("docs/data/thermal_traction_study.csv"))
    ap.add_argument("--json", type=Path, default=Path("docs/data/thermal_traction_study.json"))
    ap.add_argument("--loads", type=float, nargs="+", default=list(LOADS_N), help="radial loads / N")
    ap.add_argument("--workers", type=int, default=1, help="parallel processes, one load each [1]")
    ap.add_argument("--step", type=float, default=2.0e-6, help="RK4 step / s [2e-6]")
    ap.add_argument("--lower", action="store_true", help=f"also run {LOWER_FLOW:g} L/min where {FIRST_FLOW:g} L/min "
                    "keeps the inner ring below the limit")
    ap.add_argument("--t-end", type=float, help="simulated time per iteration / s (default: until converged)")
    ap.add_argument("--summarise", action="store_true", help="only write --json from --csv")
    ap.add_argument("--page", action="store_true", help="only rewrite docs/thermal.md §7.3 from --csv and --json")
    ap.add_argument("--check", action="store_true", help="with --page: exit 1 if the page is not what they give")
    a = ap.parse_args(argv)
    if a.page:
        if not (a.csv.is_file() and a.json.is_file()):
            print(f"thermal_traction_study.py: error: {a.csv} and {a.json} are needed", file=sys.stderr)
            return 2
        return update_page(a.csv, a.json, a.check)
    if not 1 <= a.workers <= 2:
        print("thermal_traction_study.py: error: --workers must be 1 or 2 (two shared cores)", file=sys.stderr)
        return 2
    if not (0.0 < a.step <= 1e-5) or any(not 0.0 < w <= 1e4 for w in a.loads) or (a.t_end is not None
                                                                                    and not a.t_end > 0.0):
        print("thermal_traction_study.py: error: --step must lie in (0, 1e-5] s and loads in (0, 1e4] N",
              file=sys.stderr)
        return 2
    for path in (a.csv, a.json):
        if not path.parent.is_dir():
            print(f"thermal_traction_study.py: error: no folder {path.parent}", file=sys.stderr)
            return 2
    journal = a.csv.with_name(f".{a.csv.name}.journal")
    try:
        rows = read_rows(a.csv)
    except ValueError as exc:
        print(f"thermal_traction_study.py: error: {exc}", file=sys.stderr)
        return 2
    keys = {(r["load_N"], r["oil_flow_l_min"]) for r in rows}
    if journal.is_file():  # rows of a stopped study
        for line in journal.read_text(encoding="utf-8").splitlines():
            r = json.loads(line)
            if list(r) == COLUMNS and (r["load_N"], r["oil_flow_l_min"]) not in keys:
                rows.append(r)
                keys.add((r["load_N"], r["oil_flow_l_min"]))
        if rows:
            write_rows(a.csv, rows)
    if not a.summarise:
        done: dict[float, dict[float, float]] = {}
        for r in rows:
            done.setdefault(float(r["load_N"]), {})[float(r["oil_flow_l_min"])] = float(r["T_inner_ring_C"])
        with ProcessPoolExecutor(max_workers=a.workers) as ex:
            futs = [ex.submit(run_load, w, done.get(w, {}), a.step, a.t_end, journal, a.lower) for w in a.loads]
            for fut in as_completed(futs):
                rows += fut.result()
                write_rows(a.csv, rows)
    if not rows:
        print(f"thermal_traction_study.py: error: no rows in {a.csv}", file=sys.stderr)
        return 2
    tmp = a.json.with_name(f".{a.json.name}.tmp")
    tmp.write_text(json.dumps(summarise(rows), indent=1) + "\n", encoding="utf-8")
    os.replace(tmp, a.json)
    print(a.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
