"""The cost table of docs/model.md §10.4 and the benchmark figures quoted in the prose (``<!-- bench:NAME -->``
markers of docs/model.md and README.md), rendered from benchmark.json files (``python scripts/cost_doc.py``).
"""

from __future__ import annotations

import math
import re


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
        ("**model / empty callback** (CPU, one run)", *both(".2f", "ratio_model_to_empty_callback"), "≤ 2.0"),
        ("  crossing alone / empty callback: the floor of that ratio (CPU, one run)",
         *both(".2f", "ratio_crossing_to_empty_callback"), ""),
        ("model with the contact-force sensors / without (CPU, one run)", *both(".3f", "ratio_sensors_to_model"), ""),
        ("built-in contact baseline, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "builtin"), ""),
        ("hand-written ODE, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "ode"), ""),
        ("Exudyn model, arc pocket, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "model_arc"), ""),
        ("hand-written ODE, arc pocket, ms per step (CPU)", *both(".4f", "cpu_ms_per_step", "ode_arc"), ""),
        ("model / built-in (CPU, one run)", *both(".2f", "ratio_model_to_builtin"), ""),
        ("**ODE / built-in** (CPU, one run)", *both(".3f", "ratio_ode_to_builtin"), "≤ 0.06"),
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
        ("**band at the default case, 64 samples, s wall** (2 workers)", *both(".0f", "band_wall_s"), "≤ 60"),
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


def parts_table(result: dict) -> str:
    """The table of docs/model.md §10.4 from a ``kernel_parts.json`` (``vpocket_crb.benchmarks.kernel_parts``):
    CPU us per evaluation of the ODE twin's right-hand side and each part's share, V and arc pocket."""
    from vpocket_crb.benchmarks.kernel_parts import PARTS, TOP_PARTS

    v, arc = result["pockets"]["v"], result["pockets"]["arc"]
    lines = ["| part of an evaluation | V 40/50: µs | share | arc: µs | share |", "|---|---|---|---|---|",
             f"| whole evaluation | {v['us_per_evaluation']['evaluation']:.2f} | 1 | "
             f"{arc['us_per_evaluation']['evaluation']:.2f} | 1 |"]
    def cells(r: dict, name: str) -> str:
        if name not in r["us_per_evaluation"]:
            return "not run | —"
        return f"{r['us_per_evaluation'][name]:.2f} | {r['share'][name]:.2f}"
    for name, what in PARTS.items():
        lines.append(f"| {what} | {cells(v, name)} | {cells(arc, name)} |")

    def total(r: dict) -> str:
        us = r["us_per_evaluation"]
        s = sum(us[k] for k in TOP_PARTS if k in us)
        return f"{s:.2f} | {s / us['evaluation']:.2f}"
    lines.append(f"| sum of the top-level parts (A, B, C, guide land, accelerations), timed apart | {total(v)} | "
                 f"{total(arc)} |")
    return "\n".join(lines)


def _fill(doc: str, mark: str, block: str) -> str:
    head, rest = doc.split(f"<!-- {mark} begin -->\n", 1)
    _, tail = rest.split(f"<!-- {mark} end -->", 1)
    return head + f"<!-- {mark} begin -->\n" + block + f"<!-- {mark} end -->" + tail


def render_cost_doc(doc: str, before: dict, after: dict, parts: dict) -> str:
    """docs/model.md with §10.4's tables and quoted values rendered from the two benchmark files and the
    kernel's parts (``kernel_parts.json``)."""
    doc = _fill(_fill(doc, "cost-table", cost_table(before, after)), "kernel-parts", parts_table(parts) + "\n")
    return render_bench_values(doc, after)

