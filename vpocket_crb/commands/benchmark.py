#!/usr/bin/env python3
"""Speed benchmark: cost per step of the full model, its floors, the built-in-contact baseline
and the hand-written ODE, the end-to-end default case against the long reference, and the
full paper study (measured in the non-quick mode, estimated from per-case costs in both).

    vpocket-crb benchmark --out out/benchmark            # per-step rounds, default case, full study
    vpocket-crb benchmark --out out/benchmark --no-study # the same without the study run
    vpocket-crb benchmark --out out/benchmark --quick    # fewer, shorter rounds; no study run

Per-step costs are measured in alternating rounds in this one process (the machines are
noisy: ratios from one run, best round of each), on the default bearing (26 rollers,
24 000 r/min, 100 N) at the default step, from the same quasi-static epicyclic state, both
as wall time and as the process's CPU time (on a shared machine the CPU time is the steadier
of the two; the ratios ``ratio_*`` are formed from it):
  1. our Exudyn model with all the physics (compiled force callback, recording at the
     default period, chunked runs with convergence checks as run_case uses them);
     1b. the same with the contact-force and speed sensors (models/engines/sensors.py) at the default
     period (ratio_sensors_to_model);
  2. its floors (benchmarks/callback_overhead.py): the same bodies alone, with the
     generic ODE2 object and an empty Python force callback, and with the callback's crossing of
     the arrays but no kernel;
  3. benchmarks/builtin_contact.py: the same bodies, solver and step with Exudyn's built-in
     ObjectContactSphereSphere at the raceways and no Python per step;
  4. the hand-written ODE (models/engines/ode_model.py);
  5. model and ODE on the arc pocket (for the study estimate).
Then the default case end to end, as a user types it (the README's `scripts/run_case.py`), in
a subprocess, three times (the fastest reported, all kept): its wall time, its peak resident
memory and its stable-stage powers against docs/data/reference_default.json (two 5 s runs from
above and below, scripts/reference_run.py).
The full-study estimate adds, over the cases of the committed study tables (docs/data/*.csv,
each case once), the default case's balanced-start simulated time at the ODE's cost and the
case's own measured window at the cost of the engine its row names, per pocket shape, divided by
two workers.
Writes DIR/benchmark.json and prints a table.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import platform
import re
import resource
import subprocess
import sys
import time
from pathlib import Path

from vpocket_crb.commands import prog
from vpocket_crb.models.output.safe_io import LOCK_NAME, atomic_write_text
from vpocket_crb.models.params.parameters import BearingParams, ParameterError
from vpocket_crb.models.run.case import DEFAULT_RECORD_PERIOD, DEFAULT_STEP

PROG = prog("benchmark")
ROOT = Path(__file__).resolve().parents[2]

REFERENCE = ROOT / "docs" / "data" / "reference_default.json"


def _timed(run) -> tuple[float, float, int]:
    """(wall ms, CPU ms, steps) of ``run()``, which returns the number of steps it did."""
    w0, c0 = time.perf_counter(), time.process_time()
    n = run()
    return 1e3 * (time.perf_counter() - w0), 1e3 * (time.process_time() - c0), n


def time_model(n_steps: int, step: float, params: BearingParams | None = None) -> tuple[float, float]:
    """(wall, CPU) ms per step of the full Exudyn model (fresh model, n_steps from the epicyclic start)."""
    from vpocket_crb.models.engines.exudyn_model import ExudynBearing

    m = ExudynBearing(params or BearingParams(), step=step, record_period=DEFAULT_RECORD_PERIOD, sensors=False)

    def run() -> int:
        m.run(n_steps * step, stop=lambda _m: False)
        return m.steps_done
    w, c, n = _timed(run)
    return w / n, c / n


def time_model_sensors(n_steps: int, step: float) -> tuple[float, float]:
    """(wall, CPU) ms per step of the same model with the contact-force and speed sensors of
    models/engines/sensors.py, stored in memory at the default period (what run_case adds)."""
    from vpocket_crb.models.engines.exudyn_model import ExudynBearing
    from vpocket_crb.models.engines.sensors import add_bearing_sensors

    m = ExudynBearing(BearingParams(), step=step, record_period=DEFAULT_RECORD_PERIOD, sensors=False)
    add_bearing_sensors(m)

    def run() -> int:
        m.run(n_steps * step, stop=lambda _m: False)
        return m.steps_done
    w, c, n = _timed(run)
    return w / n, c / n


def time_ode(n_steps: int, step: float, params: BearingParams | None = None) -> tuple[float, float]:
    from vpocket_crb.models.engines.ode_model import OdeBearing

    m = OdeBearing(params or BearingParams(), step=step, record_period=DEFAULT_RECORD_PERIOD)

    def run() -> int:
        m.run(n_steps * step, stop=lambda _m: False)
        return m.steps_done
    w, c, n = _timed(run)
    return w / n, c / n


def time_builtin(n_steps: int, step: float) -> tuple[float, float]:
    from vpocket_crb.benchmarks.builtin_contact import MIN_SENSOR_PERIOD, build_builtin_bearing

    m = build_builtin_bearing(BearingParams(), step, sensor_period=MIN_SENSOR_PERIOD)
    w, c, n = _timed(lambda: (m.run(n_steps), n_steps)[1])
    return w / n, c / n


def _floor(variant: str):
    def f(n_steps: int, step: float) -> tuple[float, float]:
        from vpocket_crb.benchmarks.callback_overhead import make_floor

        m = make_floor(variant, step, DEFAULT_RECORD_PERIOD)

        def run() -> int:
            m.run(n_steps * step, stop=lambda _m: False)
            return m.steps_done
        w, c, n = _timed(run)
        return w / n, c / n
    return f


ARC = BearingParams().replace(pocket__shape="arc")
E2E_RUNS = 3  # runs of the default case end to end; the fastest is reported
STUDY_TABLES = ("speed.csv", "load.csv", "orthogonal_100N.csv", "orthogonal_900N.csv", "v_vs_arc.csv")


def study_estimate(cpu_ms: dict[str, float], step: float, start_simulated_s: float, workers: int = 2) -> dict:
    """Wall time of the full study on ``workers`` idle cores, from per-step costs (module docstring)."""
    cases: dict[str, dict] = {}
    for name in STUDY_TABLES:
        path = ROOT / "docs" / "data" / name
        if path.is_file():
            with open(path, newline="") as fh:
                for row in csv.DictReader(fh):
                    cases.setdefault(row["case_id"], row)
    start_step = 4.0e-6  # models.run.steady_start.balanced_start's default
    total = 0.0
    for row in cases.values():
        arc = row["pocket"] == "arc"
        ode = cpu_ms["ode_arc" if arc else "ode"]
        window = ode if row.get("engine") == "ode" else cpu_ms["model_arc" if arc else "model"]  # the row's engine
        total += start_simulated_s / start_step * ode * 1e-3 + float(row["simulated_s"]) / step * window * 1e-3
    return {"cases": len(cases), "tables": list(STUDY_TABLES), "workers": workers,
            "start_simulated_s_per_case": start_simulated_s, "cpu_s_all_cases": total,
            "estimated_wall_s": total / workers,
            "note": "estimate: sum of per-case CPU costs / workers; window lengths from the committed tables"}


def full_study(out: Path, workers: int = 2) -> dict:
    """The full paper study as a user types it (with its figures), in a child process (long)."""
    cmd = [sys.executable, str(ROOT / "scripts" / "run_study.py"), "all", "--out", str(out),
           "--workers", str(workers), "--quiet"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    from vpocket_crb.models.studies.study import DEFAULT_RUN_OPTIONS

    wall = time.perf_counter() - t0
    return {"command": " ".join(["python", "scripts/run_study.py"] + cmd[2:]), "wall_s": wall,
            "returncode": r.returncode, "engine": DEFAULT_RUN_OPTIONS["engine"], "per_case": _study_split(out)}


def _start_phases() -> dict[float, str]:
    """The phase of a balanced start's burst by its duration / s: the defaults of
    :func:`~vpocket_crb.models.run.steady_start.balanced_start` (bracketing, refinement, acceptance)."""
    import inspect

    from vpocket_crb.models.run.steady_start import balanced_start

    d = {k: v.default for k, v in inspect.signature(balanced_start).parameters.items()}
    return {d["bracket_burst"]: "bracket", d["burst"]: "refine", d["accept_burst"]: "accept"}


def _study_split(out: Path) -> dict:
    """Wall seconds the study's cases spent in their balanced starts and in their stable-stage runs,
    V and arc pocket apart (from the case files; their sum over the workers is the study's CPU), and the
    simulated seconds of the starts by phase (``start_simulated_s``: bracketing, refinement and
    acceptance bursts, and the settling runs, the rest)."""
    split: dict = {f"{part}_{shape}_s": 0.0 for part in ("start", "window") for shape in ("v", "arc")}
    split.update(cases_v=0, cases_arc=0)
    phases = _start_phases()
    sim = dict.fromkeys((*phases.values(), "settle"), 0.0)
    for path in sorted((out / "cases").glob("*.json")):
        doc = json.loads(path.read_text(encoding="utf-8"))
        summary = doc.get("summary") or {}
        start = summary.get("start") or {}
        shape = "arc" if (doc.get("row") or {}).get("pocket") == "arc" else "v"
        split[f"cases_{shape}"] += 1
        split[f"window_{shape}_s"] += float((doc.get("row") or {}).get("wall_s") or 0.0)
        split[f"start_{shape}_s"] += float(start.get("wall_s") or 0.0)
        bursts = 0.0
        for it in start.get("iterations") or []:
            phase = phases.get(it["burst_s"], "other")  # a burst length other than the defaults
            sim[phase] = sim.get(phase, 0.0) + it["burst_s"]
            bursts += it["burst_s"]
        sim["settle"] += float(start.get("simulated_s") or 0.0) - bursts
    split["start_simulated_s"] = sim
    return split


def end_to_end(out: Path) -> dict:
    """The default case as the README's command runs it, in a child process."""
    cmd = [sys.executable, str(ROOT / "scripts" / "run_case.py"), "--out", str(out), "--quiet"]
    t0 = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"run_case failed ({r.returncode}): {r.stderr[-2000:]}")
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (usage.ru_utime + usage.ru_stime) - (before.ru_utime + before.ru_stime)
    rss_kb = usage.ru_maxrss
    s = json.loads((out / "summary.json").read_text())
    res = {"command": "python scripts/run_case.py", "wall_s": wall, "cpu_s": cpu, "peak_rss_mb": rss_kb / 1024.0,
           "stable_converged": s["stable_converged"], "stable_window_s": s["stable_window_s"],
           "dissipated_total_W": s["dissipated_power_W"]["total"], "power_loss_total_W": s["power_loss_W"]["total"],
           "cage_speed_rad_s": s["cage_speed_rad_s"], "simulated_s": s["simulated_s"],
           "balanced_start_wall_s": s["start"].get("wall_s"),
           "balanced_start_simulated_s": s["start"].get("simulated_s"),
           "balanced_start_accepted": s["start"].get("accepted"),
           "balanced_start_bursts": len(s["start"].get("iterations") or []),
           "balanced_cage_speed_rad_s": s["start"].get("balanced_cage_speed_rad_s"),
           "final_run_wall_s": s["wall_s"], "final_run_ms_per_step": s["ms_per_step"]}
    # what is neither the balanced start nor the Exudyn run: imports, model set-up, figures, files
    res["rest_wall_s"] = wall - (res["balanced_start_wall_s"] or 0.0) - res["final_run_wall_s"]
    if REFERENCE.is_file():
        ref = json.loads(REFERENCE.read_text())
        runs = ref["runs"].values()

        def mean(get):
            vals = [get(v) for v in runs]
            return sum(vals) / len(vals)

        ref_d = mean(lambda v: v["dissipated_power_W"]["total"])
        ref_p = mean(lambda v: v["power_loss_W"]["total"])
        ref_w = mean(lambda v: v["cage_speed_rad_s"])
        res["reference"] = {"file": str(REFERENCE.relative_to(ROOT)), "engine": ref["engine"],
                            "t_end_s": ref["t_end_s"], "windows_s": [v["window_s"] for v in runs],
                            "dissipated_total_W": ref_d, "power_loss_total_W": ref_p, "cage_speed_rad_s": ref_w}
        res["rel_error_dissipated_total"] = res["dissipated_total_W"] / ref_d - 1.0
        res["rel_error_power_loss_total"] = res["power_loss_total_W"] / ref_p - 1.0
        res["rel_error_cage_speed"] = res["cage_speed_rad_s"] / ref_w - 1.0
        res["within_1pct_of_reference"] = bool(abs(res["rel_error_dissipated_total"]) <= 0.01
                                               and abs(res["rel_error_power_loss_total"]) <= 0.01)
    return res


# what a case imports (the modules of ``python scripts/run_case.py``), and what it no longer imports
CASE_MODULES = ("vpocket_crb.commands.case", "vpocket_crb.models.run.case", "vpocket_crb.models.run.steady_start",
                "vpocket_crb.models.engines.exudyn_model", "vpocket_crb.models.engines.ode_model",
                "vpocket_crb.models.plotting.case_plots")
LEFT_OUT_MODULES = ("scipy.optimize",)


def import_times(runs: int = 3) -> dict:
    """Import times / s in fresh interpreters, best of ``runs``: the case's modules together
    (``case_modules``), and each module of ``LEFT_OUT_MODULES`` imported after them (what it would
    add to a case)."""
    code = ("import importlib, sys, time\n"
            "t0 = time.perf_counter()\n"
            "for m in sys.argv[1].split(','): importlib.import_module(m)\n"
            "t1 = time.perf_counter()\n"
            "if sys.argv[2]: importlib.import_module(sys.argv[2])\n"
            "print(t1 - t0, time.perf_counter() - t1)\n")
    res: dict[str, float] = {}
    for extra in ("", *LEFT_OUT_MODULES):
        times = []
        for _ in range(runs):
            r = subprocess.run([sys.executable, "-c", code, ",".join(CASE_MODULES), extra], capture_output=True,
                               text=True, cwd=ROOT, check=True)
            times.append([float(x) for x in r.stdout.split()])
        if extra:  # the best of the extra module's own import times
            res[f"{extra}_after_case_s"] = min(t[1] for t in times)
        else:
            res["case_modules_s"] = min(t[0] for t in times)
    return res


def _num(v: float | None, fmt: str) -> str:
    return "—" if v is None else format(v, fmt)


def cost_table(before: dict, after: dict) -> str:
    """The before/after table of docs/model.md §10.4 from two benchmark.json files (markdown), with the
    speed targets where there is one."""
    def get(d: dict, *keys: str) -> float | None:
        for k in keys:
            if not isinstance(d, dict) or k not in d:
                return None
            d = d[k]
        return None if d is None else float(d)

    def both(fmt: str, *keys: str) -> tuple[str, str]:
        return _num(get(before, *keys), fmt), _num(get(after, *keys), fmt)

    def pct(d: dict, key: str) -> str:
        v = get(d, "default_case", key)
        return "—" if v is None else f"{100 * v:+.2f} %"

    def study_engine(d: dict) -> str:
        e = d.get("full_study", {}).get("engine") if isinstance(d.get("full_study"), dict) else None
        return f" ({e})" if e else ""

    rows = [
        ("load average of the 2 cores during the run", _num(before["machine"]["load_average"][0], ".1f"),
         _num(after["machine"]["load_average"][0], ".1f"), ""),
        ("Exudyn model, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "model"), ""),
        ("  same bodies alone, ms per step (CPU)", *both(".4f", "bodies_only_ms_per_step"), ""),
        ("  same system, empty Python callback, ms per step (CPU)", *both(".4f", "empty_callback_ms_per_step"), ""),
        ("  same system, the callback's crossing of the arrays without the kernel, ms per step (CPU)",
         *both(".4f", "crossing_ms_per_step"), ""),
        ("**model / empty callback** (CPU, one run)", *both(".2f", "ratio_model_to_empty_callback"), "≤ 1.5"),
        ("  crossing alone / empty callback: the floor of that ratio (CPU, one run)",
         *both(".2f", "ratio_crossing_to_empty_callback"), ""),
        ("model with the contact-force sensors / without (CPU, one run)", *both(".3f", "ratio_sensors_to_model"), ""),
        ("built-in contact baseline, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "builtin"), ""),
        ("hand-written ODE, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "ode"), ""),
        ("Exudyn model, arc pocket, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "model_arc"), ""),
        ("hand-written ODE, arc pocket, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "ode_arc"), ""),
        ("model / built-in (CPU, one run)", *both(".2f", "ratio_model_to_builtin"), ""),
        ("**ODE / built-in** (CPU, one run)", *both(".3f", "ratio_ode_to_builtin"), "≤ 0.15"),
        ("**default case end to end, s wall**", *both(".1f", "default_case_wall_s"), "≤ 4"),
        ("  of which the balanced start, s wall", *both(".2f", "default_case", "balanced_start_wall_s"), ""),
        ("  balanced start, simulated s (ODE at 4 µs)", *both(".3f", "default_case", "balanced_start_simulated_s"),
         ""),
        ("  stable window simulated, s (Exudyn at 2 µs)", *both(".3f", "default_case", "simulated_s"), ""),
        ("dissipated power against the reference", pct(before, "rel_error_dissipated_total"),
         pct(after, "rel_error_dissipated_total"), ""),
        ("eqs. 14-18 against the reference", pct(before, "rel_error_power_loss_total"),
         pct(after, "rel_error_power_loss_total"), ""),
        ("cage speed against the reference", pct(before, "rel_error_cage_speed"), pct(after, "rel_error_cage_speed"),
         ""),
        (f"**full paper study, measured, s wall**{study_engine(after)}", *both(".0f", "full_study_wall_s"), "≤ 180"),
        ("full paper study, estimated from per-case CPU costs, s", *both(".0f", "full_study_estimate",
                                                                        "estimated_wall_s"), ""),
    ]
    lines = ["| | before ([data/benchmark_before.json](data/benchmark_before.json)) "
             "| after ([data/benchmark.json](data/benchmark.json)) | target |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {t} |" for a, b, c, t in rows]
    return "\n".join(lines) + "\n"


def cost_values(after: dict) -> dict[str, str]:
    """The numbers the prose of docs/model.md §10.4 and README.md quotes (``<!-- bench:NAME -->``
    markers), from a benchmark.json; "—" where the run did not measure them."""
    cpu = after.get("cpu_ms_per_step", {})
    case = after.get("default_case", {})
    steps = float(case.get("simulated_s", math.nan)) / float(after.get("step_s", math.nan))
    split = (after.get("full_study") or {}).get("per_case") or {}
    vals = {"crossing_ratio": _num(after.get("ratio_crossing_to_empty_callback"), ".2f"),
            "window_s": _num(steps * cpu["model"] * 1e-3 if "model" in cpu else None, ".1f"),
            "window_floor_s": _num(steps * after["crossing_ms_per_step"] * 1e-3
                                   if "crossing_ms_per_step" in after else None, ".1f"),
            "arc_over_v": _num(cpu["ode_arc"] / cpu["ode"] if "ode" in cpu and "ode_arc" in cpu else None, ".1f"),
            "default_case_s": _num(case.get("wall_s"), ".1f"),
            "default_rest_s": _num(case.get("rest_wall_s"), ".1f"),
            "default_start_s": _num(case.get("balanced_start_wall_s"), ".1f"),
            "default_run_s": _num(case.get("final_run_wall_s"), ".1f"),
            "default_window_ms": _num(1e3 * case["simulated_s"] if "simulated_s" in case else None, ".0f"),
            "case_imports_s": _num(after.get("imports", {}).get("case_modules_s"), ".2f"),
            "scipy_optimize_s": _num(after.get("imports", {}).get("scipy.optimize_after_case_s"), ".2f")}
    # the default case with the Exudyn kernel at no cost: the window at the crossing's cost per step,
    # the balanced start and the rest as measured
    parts = (steps * after.get("crossing_ms_per_step", math.nan) * 1e-3, case.get("balanced_start_wall_s"),
             case.get("rest_wall_s"))
    vals["default_floor_s"] = _num(sum(parts) if None not in parts and math.isfinite(sum(parts)) else None, ".1f")
    total = sum(split.get(f"{a}_{b}_s", 0.0) for a in ("start", "window") for b in ("v", "arc"))
    phases = split.get("start_simulated_s") or {}
    sim_total = sum(phases.values())
    vals.update(dict.fromkeys(("study_start_share", "study_arc_share", "start_search_share", "start_accept_share",
                               "start_settle_share", "study_perfect_hint_s"), "—"))
    if total > 0.0:
        start = split["start_v_s"] + split["start_arc_s"]
        arc = split["start_arc_s"] + split["window_arc_s"]
        vals.update(study_start_share=f"{100 * start / total:.0f} %", study_arc_share=f"{100 * arc / total:.0f} %")
        if sim_total > 0.0 and "full_study_wall_s" in after:
            # the bracketing and the refinement find the root; a start that knew it would skip them
            # (its wall time taken as proportional to its simulated time: one model, one step)
            search = (phases["bracket"] + phases["refine"]) / sim_total
            vals.update(start_search_share=f"{100 * search:.0f} %",
                        start_accept_share=f"{100 * phases['accept'] / sim_total:.0f} %",
                        start_settle_share=f"{100 * phases['settle'] / sim_total:.0f} %",
                        study_perfect_hint_s=f"{after['full_study_wall_s'] * (1.0 - search * start / total):.0f}")
    return vals


def render_bench_values(doc: str, after: dict) -> str:
    """``doc`` with every ``<!-- bench:NAME -->…<!-- /bench -->`` marker filled from ``cost_values(after)``."""
    vals = cost_values(after)

    def rep(m: re.Match[str]) -> str:
        if m.group(1) not in vals:
            raise KeyError(f"no benchmark value {m.group(1)!r} for a bench marker")
        return f"<!-- bench:{m.group(1)} -->{vals[m.group(1)]}<!-- /bench -->"
    return re.sub(r"<!-- bench:([a-z_]+) -->.*?<!-- /bench -->", rep, doc, flags=re.S)


def render_cost_doc(doc: str, before: dict, after: dict) -> str:
    """docs/model.md with §10.4's table and quoted values rendered from the two benchmark files."""
    head, rest = doc.split("<!-- cost-table begin -->\n", 1)
    _, tail = rest.split("<!-- cost-table end -->", 1)
    doc = head + "<!-- cost-table begin -->\n" + cost_table(before, after) + "<!-- cost-table end -->" + tail
    return render_bench_values(doc, after)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("out/benchmark"))
    ap.add_argument("--quick", action="store_true", help="fewer and shorter rounds, no study run")
    ap.add_argument("--no-study", action="store_true", help="do not run the full study (it is still estimated)")
    ap.add_argument("--steps", type=int, help="steps per round [20000, quick 5000]")
    ap.add_argument("--rounds", type=int, help="rounds of each variant [3, quick 2]")
    ap.add_argument("--step", type=float, default=DEFAULT_STEP)
    a = ap.parse_args(argv)
    try:
        n, rounds, out = check_inputs(a)
        from vpocket_crb.models.output.safe_io import FolderLock, write_manifest

        created = not out.exists()
        out.mkdir(parents=True, exist_ok=True)
        try:
            with FolderLock(out):
                try:
                    return _run(a, n, rounds)
                finally:  # list what was written, also of a run that failed part way
                    if any(p.name != LOCK_NAME for p in out.iterdir()):
                        write_manifest(out, "benchmark")
        finally:
            if created and not any(out.iterdir()):
                out.rmdir()
    except ParameterError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - a message, never a traceback (VPOCKET_CRB_TRACEBACK=1 shows it)
        if os.environ.get("VPOCKET_CRB_TRACEBACK"):
            raise
        print(f"{PROG}: the benchmark failed: {type(exc).__name__}: {exc} (set VPOCKET_CRB_TRACEBACK=1 for "
              "details)", file=sys.stderr)
        return 1


#: Most steps per round accepted (a round of the default model at 10 million steps takes hours).
MAX_STEPS_PER_ROUND = 10_000_000
#: Most rounds of each variant accepted.
MAX_ROUNDS = 100


def check_inputs(a: argparse.Namespace) -> tuple[int, int, Path]:
    """(steps per round, rounds, output folder), checked before any work; ParameterError naming the option.
    An explicit value is kept as given (``--steps 0`` is refused, never replaced by the default)."""
    from vpocket_crb.models.output.safe_io import check_output_folder, check_own_files
    from vpocket_crb.models.params.checks import check_run_options

    n = a.steps if a.steps is not None else (5000 if a.quick else 20000)
    rounds = a.rounds if a.rounds is not None else (2 if a.quick else 3)
    if not 100 <= n <= MAX_STEPS_PER_ROUND:
        raise ParameterError(f"--steps {n}: steps per round must lie in [100, {MAX_STEPS_PER_ROUND}]")
    if not 1 <= rounds <= MAX_ROUNDS:
        raise ParameterError(f"--rounds {rounds}: must lie in [1, {MAX_ROUNDS}]")
    check_run_options({"step": a.step, "t_end": 200 * a.step, "record_period": a.step, "start": "epicyclic",
                       "allow_coarse_step": True}, {"step": "--step", "t_end": "--step", "record_period": "--step"})
    out = check_output_folder(a.out, option="--out", kind="benchmark", replace=False)
    check_own_files(out, ["benchmark.json"])
    return n, rounds, out


def _run(a: argparse.Namespace, n: int, rounds: int) -> int:
    funcs = {"model": time_model, "model_sensors": time_model_sensors, "bodies_only": _floor("bodies_only"),
             "empty_callback": _floor("empty_callback"), "crossing": _floor("crossing"),
             "builtin": time_builtin, "ode": time_ode,
             "model_arc": lambda k, h: time_model(k, h, ARC), "ode_arc": lambda k, h: time_ode(k, h, ARC)}
    wall: dict[str, list[float]] = {k: [] for k in funcs}
    cpu: dict[str, list[float]] = {k: [] for k in funcs}
    for f in funcs.values():  # warm-up: compilation and caches out of the timings
        f(200, a.step)
    for k in range(rounds):
        for name, f in funcs.items():
            w, c = f(n // 2 if name.endswith("_arc") else n, a.step)
            wall[name].append(w)
            cpu[name].append(c)
            print(f"round {k + 1}/{rounds} {name:15s} {w:.4f} ms/step wall, {c:.4f} CPU", file=sys.stderr)
    best = {k: min(v) for k, v in wall.items()}
    best_cpu = {k: min(v) for k, v in cpu.items()}
    print("default case end to end ...", file=sys.stderr)
    # the best of E2E_RUNS runs, as for the per-step rounds (the shared cores slow single runs by up
    # to 30 %); every run's wall time is kept
    runs = [end_to_end(a.out / "default_case") for _ in range(1 if a.quick else E2E_RUNS)]
    e2e = min(runs, key=lambda r: r["wall_s"])
    e2e["wall_s_all_runs"] = [r["wall_s"] for r in runs]
    print("import times ...", file=sys.stderr)
    imports = import_times(1 if a.quick else 3)
    estimate = study_estimate(best_cpu, a.step, e2e["balanced_start_simulated_s"] or 0.0)
    result = {
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(), "load_average": os.getloadavg()},
        "case": "26 rollers, 24000 r/min, 100 N, V pocket 40/50 deg, RK44",
        "step_s": a.step, "steps_per_round": n, "rounds": rounds, "quick": a.quick,
        "ratio_basis": "CPU time of this process (best round of each)",
        "ms_per_step": best, "cpu_ms_per_step": best_cpu, "ms_per_step_all": wall, "cpu_ms_per_step_all": cpu,
        "ms_per_simulated_ms": {k: v * 1e-3 / a.step for k, v in best_cpu.items()},
        "bodies_only_ms_per_step": best_cpu["bodies_only"],
        "empty_callback_ms_per_step": best_cpu["empty_callback"],
        "ratio_model_to_empty_callback": best_cpu["model"] / best_cpu["empty_callback"],
        "crossing_ms_per_step": best_cpu["crossing"],
        "ratio_crossing_to_empty_callback": best_cpu["crossing"] / best_cpu["empty_callback"],
        "ratio_model_to_builtin": best_cpu["model"] / best_cpu["builtin"],
        "ratio_ode_to_builtin": best_cpu["ode"] / best_cpu["builtin"],
        "ratio_model_to_ode": best_cpu["model"] / best_cpu["ode"],
        "ratio_sensors_to_model": best_cpu["model_sensors"] / best_cpu["model"],
        "wall_ratios": {"model_to_empty_callback": best["model"] / best["empty_callback"],
                        "ode_to_builtin": best["ode"] / best["builtin"]},
        "default_case_wall_s": e2e["wall_s"], "default_case_cpu_s": e2e["cpu_s"], "peak_rss_mb": e2e["peak_rss_mb"],
        "default_case": e2e, "imports": imports, "full_study_estimate": estimate,
    }
    if not (a.quick or a.no_study):
        print("full study ...", file=sys.stderr)
        result["full_study"] = full_study(a.out / "study")
        result["full_study_wall_s"] = result["full_study"]["wall_s"]
    from vpocket_crb.models.run.provenance import provenance

    result["provenance"] = provenance({"step": a.step, "steps_per_round": n, "rounds": rounds, "quick": a.quick,
                                       "no_study": a.no_study}, BearingParams())
    atomic_write_text(a.out / "benchmark.json", json.dumps(result, indent=2))
    print(f"\n{'':30s}{'CPU ms/step':>12s}{'wall ms/step':>14s}")
    for k, label in (("model", "Exudyn model, all physics"), ("empty_callback", "  its empty-callback floor"),
                     ("bodies_only", "  its bodies alone"), ("builtin", "Exudyn built-in contact"),
                     ("ode", "hand-written ODE"), ("model_arc", "Exudyn model, arc pocket"),
                     ("ode_arc", "hand-written ODE, arc pocket")):
        print(f"{label:30s}{best_cpu[k]:12.4f}{best[k]:14.4f}")
    print(f"with the sensors of models/engines/sensors.py at the default period: "
          f"{best_cpu['model_sensors']:.4f} ms/step, "
          f"{result['ratio_sensors_to_model']:.3f} x the model without (CPU time)")
    print(f"model / empty callback {result['ratio_model_to_empty_callback']:.2f}, "
          f"ODE / built-in {result['ratio_ode_to_builtin']:.3f} (CPU time)")
    print(f"default case end to end: {e2e['wall_s']:.1f} s wall ({e2e['cpu_s']:.1f} s CPU), peak RSS "
          f"{e2e['peak_rss_mb']:.0f} MB, converged {e2e['stable_converged']}, dissipated "
          f"{e2e['dissipated_total_W']:.1f} W, eqs 14-18 {e2e['power_loss_total_W']:.1f} W")
    if "reference" in e2e:
        print(f"  vs reference ({e2e['reference']['t_end_s']:g} s runs): dissipated "
              f"{100 * e2e['rel_error_dissipated_total']:+.2f} %, "
              f"eqs 14-18 {100 * e2e['rel_error_power_loss_total']:+.2f} %, "
              f"cage speed {100 * e2e['rel_error_cage_speed']:+.2f} %")
    print(f"full study, estimated: {estimate['estimated_wall_s']:.0f} s on {estimate['workers']} idle cores "
          f"({estimate['cases']} cases)")
    if "full_study" in result:
        print(f"full study, measured: {result['full_study_wall_s']:.0f} s (exit {result['full_study']['returncode']})")
    print(f"written {a.out / 'benchmark.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
