#!/usr/bin/env python3
"""Write the tables of docs/uncertainty.md from models/uncertainty/uncertainty.toml and the analysis CSVs
(no simulation).

    python scripts/uncertainty_tables.py [--data docs/data] [--page docs/uncertainty.md]
                                         [--results-page docs/results.md] [--check]

Each table sits between ``<!-- table:NAME -->`` and ``<!-- /table:NAME -->``; only what is between the
markers is replaced.  A table whose CSV does not exist yet says so.  ``--check`` exits 1 when the page is
not up to date (used by the tests).
"""

from __future__ import annotations

import argparse
import csv
import math
import re
import sys
from pathlib import Path

from vpocket_crb.models.output.safe_io import update_generated_pages
from vpocket_crb.models.uncertainty import spec as uq

ROOT = Path(__file__).resolve().parents[1]


def _rows(path: Path) -> list[dict[str, str]] | None:
    if not path.is_file():
        return None
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _f(s: str | None) -> float:
    try:
        return float(s) if s not in (None, "") else math.nan
    except ValueError:
        return math.nan


def _num(x: float, unit: str) -> str:
    if unit == "m":
        return f"{x * 1e6:g} µm"
    return f"{x:g}"


def spec_table() -> str:
    out = ["| parameter | sets | kind | range | distribution | as chosen | source of the range |",
           "|---|---|---|---|---|---|---|"]
    for p in uq.load_spec(thermal=True):
        unit = "" if p.unit in ("-", "m") else f" {p.unit}"
        rng = f"{_num(p.low, p.unit)} – {_num(p.high, p.unit)}{unit}"
        out.append(f"| `{p.name}` | {', '.join(f'`{t}`' for t in p.targets)} | {p.kind} | {rng} | {p.distribution} "
                   f"| {_num(p.nominal, p.unit)}{unit} | {p.source} |")
    return "\n".join(out)


#: The folder under the data folder that holds the analyses run with bounded walls (``--walls bounded``).
BOUNDED_WALLS_DIR = "bounded_walls"


def _missing(name: str) -> str:
    return f"(not computed yet: `{name}` is written by `vpocket-crb sensitivity`)"


def bands_table(data: Path, point: str) -> str:
    rows = _rows(data / f"bands_{point}.csv")
    if rows is None:
        return _missing(f"bands_{point}.csv")
    out = ["| output | as chosen | 5 % | median | 95 % | runs used / samples |", "|---|---|---|---|---|---|"]
    for r in rows:
        fmt = ".3f" if r["output"] == "cage_slip" else ".1f"
        out.append(f"| {r['output']} | {_f(r['nominal']):{fmt}} | {_f(r['p05']):{fmt}} | {_f(r['p50']):{fmt}} | "
                   f"{_f(r['p95']):{fmt}} | {r['n']} / {r['n_samples']} |")
    return "\n".join(out)


def morris_table(data: Path, point: str, top: int = 6) -> str:
    rows = _rows(data / f"sensitivity_{point}.csv")
    if rows is None:
        return _missing(f"sensitivity_{point}.csv")
    mu = [r for r in rows if r["method"] == "morris" and r["index"] == "mu_star"]
    if not mu:
        return "(no Morris rows)"
    outputs = list(dict.fromkeys(r["output"] for r in mu))
    out = ["| output | most influential parameters, Morris μ* (± 95 % interval), in the output's unit |",
           "|---|---|"]
    for o in outputs:
        rr = sorted((r for r in mu if r["output"] == o and math.isfinite(_f(r["value"]))),
                    key=lambda r: -_f(r["value"]))[:top]
        fmt = ".3f" if o == "cage_slip" else ".1f"
        cells = ", ".join(f"`{r['parameter']}` {_f(r['value']):{fmt}} (± {_f(r['conf']):{fmt}})" for r in rr)
        out.append(f"| {o} | {cells} |")
    n = mu[0]["n_runs"]
    counts = [_f(r["value"]) for r in rows if r["method"] == "morris" and r["index"] == "n_effects"]
    per = f"; {min(counts):g}–{max(counts):g} elementary effects per parameter and output" if counts else ""
    out.append(f"\n{n} runs with a finite output{per}.")
    return "\n".join(out)


def _ranks(values: list[float]) -> list[float]:
    """Ranks from 0, ties given their average rank."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks = [0.0] * len(values)
    start = 0
    while start < len(order):
        end = start
        while end + 1 < len(order) and values[order[end + 1]] == values[order[start]]:
            end += 1
        for pos in range(start, end + 1):
            ranks[order[pos]] = (start + end) / 2.0
        start = end + 1
    return ranks


def _spearman(a: list[float], b: list[float]) -> float:
    ra, rb = _ranks(a), _ranks(b)
    n = len(ra)
    ma, mb = sum(ra) / n, sum(rb) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(ra, rb, strict=True))
    va = sum((x - ma) ** 2 for x in ra) ** 0.5
    vb = sum((y - mb) ** 2 for y in rb) ** 0.5
    return cov / (va * vb) if va and vb else math.nan


def convergence_table(data: Path) -> str:
    """Morris mu* of two independent halves of the trajectories (``morris_half_a``, ``morris_half_b``): rank
    correlation (Spearman, ties at their average rank, over the parameters with a non-zero mu*) and the top
    three; for a file of an earlier run, its first half against all the trajectories
    (``morris_half``, a nested comparison that overstates the agreement, marked so)."""
    out = ["| point | output | Spearman rank correlation of μ* between the halves | first of each half "
           "| same first | same top three | halves |", "|---|---|---|---|---|---|---|"]
    found = False
    for point in uq.OPERATING_POINTS:
        rows = _rows(data / f"sensitivity_{point}.csv") or []
        methods = {r["method"] for r in rows}
        a, b, how = (("morris_half_a", "morris_half_b", "independent") if "morris_half_a" in methods
                     else ("morris", "morris_half", "nested: first half against all"))
        for o in dict.fromkeys(r["output"] for r in rows):
            first = {r["parameter"]: _f(r["value"]) for r in rows
                     if r["method"] == a and r["index"] == "mu_star" and r["output"] == o}
            second = {r["parameter"]: _f(r["value"]) for r in rows
                      if r["method"] == b and r["index"] == "mu_star" and r["output"] == o}
            # the parameters that act: one with mu* = 0 in both halves (the roughnesses act on no output of the
            # dynamics) would add a tie that agrees by construction
            names = [n for n in first if n in second and math.isfinite(first[n]) and math.isfinite(second[n])
                     and (first[n] != 0.0 or second[n] != 0.0)]
            if len(names) < 3:
                continue
            found = True
            order_f = sorted(names, key=lambda n: -first[n])
            order_h = sorted(names, key=lambda n: -second[n])
            rho = _spearman([first[n] for n in names], [second[n] for n in names])
            firsts = f"`{order_f[0]}`" if order_f[0] == order_h[0] else f"`{order_f[0]}` / `{order_h[0]}`"
            out.append(f"| {point} | {o} | {rho:.2f} | {firsts} | {'yes' if order_f[0] == order_h[0] else 'no'} "
                       f"| {'yes' if set(order_f[:3]) == set(order_h[:3]) else 'no'} | {how} |")
    return "\n".join(out) if found else _missing("sensitivity_<point>.csv with morris_half_a/_b rows")


def rbd_table(data: Path, point: str, top: int = 5) -> str:
    rows = _rows(data / f"sensitivity_{point}.csv")
    if rows is None:
        return _missing(f"sensitivity_{point}.csv")
    s1 = [r for r in rows if r["method"] == "rbd_fast"]
    if not s1:
        return "(no RBD-FAST rows)"
    out = ["| output | largest first-order indices S1 (± 95 % interval) | sum of S1 |", "|---|---|---|"]
    for o in dict.fromkeys(r["output"] for r in s1):
        rr = sorted((r for r in s1 if r["output"] == o), key=lambda r: -_f(r["value"]))
        cells = ", ".join(f"`{r['parameter']}` {_f(r['value']):.2f} (± {_f(r['conf']):.2f})" for r in rr[:top])
        out.append(f"| {o} | {cells} | {sum(_f(r['value']) for r in rr):.2f} |")
    out.append(f"\n{s1[0]['n_runs']} runs.")
    return "\n".join(out)


def optimum_rows(data: Path, load: str) -> list[dict[str, object]] | None:
    """The rows of ``optimum_robustness_<load>.csv``, most often best first, each with its 95 % interval
    and its decision by the rule of :func:`vpocket_crb.models.uncertainty.study.optimum_decision`, applied
    to the file's probabilities and usable samples (also for a file written before the rule)."""
    from vpocket_crb.models.uncertainty import study as us

    rows = _rows(data / f"optimum_robustness_{load}.csv")
    if rows is None:
        return None
    n = int(rows[0]["n_samples"])
    key = [(_f(r["alpha_deg"]), _f(r["beta_deg"])) for r in rows]
    decision = us.optimum_decision({k: _f(r["p_optimal"]) for k, r in zip(key, rows, strict=True)}, n)
    out = [{**r, "p_low": decision[k][0], "p_high": decision[k][1], "decision": decision[k][2]}
           for k, r in zip(key, rows, strict=True)]
    return sorted(out, key=lambda r: -_f(r["p_optimal"]))


def optimum_answer(rows: list[dict[str, object]]) -> str:
    """The sentence a page states for a load: the robust optimum by name, or the pockets not separable."""
    from vpocket_crb.models.uncertainty import study as us

    def name(r: dict[str, object]) -> str:
        return f"α = {_f(r['alpha_deg']):g}°, β = {_f(r['beta_deg']):g}°"

    robust = [r for r in rows if r["decision"] == us.ROBUST_OPTIMUM]
    if robust:
        return f"the robust optimum is {name(robust[0])}"
    tied = [r for r in rows if r["decision"] == us.NOT_SEPARABLE]
    return f"the optimum is not separable ({len(tied)} of {len(rows)} pockets)"


def _drawn(r: dict[str, object]) -> str:
    drawn = r.get("n_drawn")
    return f"{r['n_samples']} of {drawn}" if drawn not in (None, "") else f"{r['n_samples']}"


def optimum_table(data: Path, load: str) -> str:
    rows = optimum_rows(data, load)
    if rows is None:
        return _missing(f"optimum_robustness_{load}.csv")
    out = ["| α / ° | β / ° | P(lowest pocket loss) | 95 % interval (Wilson) | decision "
           "| pocket loss eq. 14, 5 % / median / 95 % / W |", "|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {_f(r['alpha_deg']):g} | {_f(r['beta_deg']):g} | {_f(r['p_optimal']):.2f} | "
                   f"{r['p_low']:.2f}–{r['p_high']:.2f} | {r['decision']} | "
                   f"{_f(r['pocket_power_p05_W']):.1f} / {_f(r['pocket_power_p50_W']):.1f} / "
                   f"{_f(r['pocket_power_p95_W']):.1f} |")
    out.append(f"\n{_drawn(rows[0])} parameter samples in which all 16 pockets converged: "
               f"{optimum_answer(rows)}.")
    return "\n".join(out)


def conclusions_table(data: Path, name: str = "conclusions") -> str:
    """The verdicts of ``<name>.csv`` (``conclusions`` or ``conclusions_bounded_walls``)."""
    rows = _rows(data / f"{name}.csv")
    if rows is None:
        return _missing(f"{name}.csv")
    out = ["| the paper's conclusion | holds in this fraction of the samples | 95 % interval (Wilson) | samples "
           "| verdict |", "|---|---|---|---|---|"]
    out += [f"| {r['conclusion']} | {_f(r['p_holds']):.2f} | {_f(r['p_low']):.2f}–{_f(r['p_high']):.2f} "
            f"| {r['n_samples']} | **{r['verdict']}** |" for r in rows]
    return "\n".join(out)


def bounded_walls_table(data: Path) -> str:
    """conclusions_bounded_walls.csv side by side: per point and quantity, "V below arc" with bounded walls and
    with the paper's planes on the same samples, and whether the bounded walls raise the V pocket's value."""
    rows = _rows(data / "conclusions_bounded_walls.csv")
    if rows is None:
        return _missing("conclusions_bounded_walls.csv")
    by = {r["conclusion"]: r for r in rows}

    def cell(text: str) -> str:
        r = by.get(text)
        if r is None:
            return "—"
        return (f"{_f(r['p_holds']):.2f} ({_f(r['p_low']):.2f}–{_f(r['p_high']):.2f}, n = {r['n_samples']}) "
                f"**{r['verdict']}**")

    out = ["| point | V below arc in | bounded walls | the paper's planes, same samples | bounded walls raise the V "
           "pocket's |", "|---|---|---|---|---|"]
    planes = "With the paper's planes"
    for point in dict.fromkeys(r["conclusion"].rsplit(" at ", 1)[1] for r in rows):
        for what in ("total loss (eq. 18)", "dissipated power", "pocket loss (eq. 14)", "cage slip"):
            out.append(f"| {point} | {what} | {cell(f'With bounded walls, V {what} below arc at {point}')} "
                       f"| {cell(f'{planes}, V {what} below arc at {point}')} "
                       f"| {cell(f'Bounded walls raise the V {what} at {point}')} |")
    return "\n".join(out)


def regime_table(data: Path) -> str:
    rows = _rows(data / "regime_map.csv")
    if rows is None:
        return _missing("regime_map.csv")
    from vpocket_crb.models.uncertainty import study as us

    out = ["| speed / (r/min) | load / N | slip as chosen | slip 5 % | median | 95 % | P(skids) | 95 % interval "
           "(Wilson) | the median bearing | samples used |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    out += [f"| {_f(r['speed_rpm']):g} | {_f(r['load_N']):g} | {_f(r['slip_nominal']):.3f} | {_f(r['slip_p05']):.3f} "
            f"| {_f(r['slip_p50']):.3f} | {_f(r['slip_p95']):.3f} | {_f(r['p_skid']):.2f} "
            f"| {_f(r['p_low']):.2f}–{_f(r['p_high']):.2f} | {r['regime']} | {r['n']} / {r['n_samples']} |"
            for r in rows]
    below = [_f(r["slip_max_rolling"]) for r in rows if math.isfinite(_f(r["slip_max_rolling"]))]
    above = [_f(r["slip_min_skidding"]) for r in rows if math.isfinite(_f(r["slip_min_skidding"]))]
    largest = f"{max(below):.3f}" if below else "none"  # a map whose samples all skid (or all roll) has none
    smallest = f"{min(above):.3f}" if above else "none"
    out.append(f"\nA bearing skids when its cage slip exceeds {us.SKID_SLIP:g}: over the map's samples the largest "
               f"slip at or below it is {largest} and the smallest above it {smallest}. The verdict is "
               "the conclusions' rule against one half.")
    return "\n".join(out)


def regime_summary(data: Path) -> str:
    """The regime map's statement in the page's summary: at each speed, the loads at which the median bearing
    skids, rolls, or the samples cannot tell (the CSV's verdicts)."""
    rows = _rows(data / "regime_map.csv")
    if rows is None:
        return _missing("regime_map.csv")
    out = []
    for speed in sorted({_f(r["speed_rpm"]) for r in rows}):
        at = [r for r in rows if _f(r["speed_rpm"]) == speed]
        parts = []
        for word in ("skids", "rolls", "undecidable"):
            loads = [r for r in at if r["regime"] == word]
            if not loads:
                continue
            where = ", ".join(f"{_f(r['load_N']):g} N ({_f(r['p_skid']):.2f}, {r['n']} samples)" for r in loads)
            parts.append({"skids": "the median bearing **skids** at ", "rolls": "it **rolls** at ",
                          "undecidable": "the samples **cannot tell** at "}[word] + where)
        out.append(f"- At {speed:,.0f} r/min ".replace(",", " ") + "; ".join(parts) + ".")
    return ("Over the plausible parameters (P(skids) and the samples used in brackets; the map's table):\n"
            + "\n".join(out))


def cost_table(data: Path) -> str:
    rows = _rows(data / "uncertainty_cost.csv")
    if rows is None:
        return _missing("uncertainty_cost.csv")
    out = ["| analysis | points | sample size | cases | failed | not converged | simulated / s "
           "| wall time of the stable-stage runs / h (without the balanced starts) | engine |",
           "|---|---|---|---|---|---|---|---|---|"]
    out += [f"| {r['analysis']} | {r.get('points', '')} | {r.get('sizes', '')} | {r['cases']} | {r['failed']} "
            f"| {r['not_converged']} | {_f(r['simulated_s']):.1f} | {_f(r['wall_s']) / 3600:.2f} | {r['engine']} |"
            for r in rows]
    out.append("\nTimes are summed over the cases (one core each; a case shared by two analyses counts in both);"
               " the balanced start of each case, about as long again, is not in them.")
    return "\n".join(out)


#: The committed bands (``vpocket-crb band``'s band.json): the default case and 18 000 r/min, 500 N.
BAND_DEFAULT = "band_24000rpm_100N.json"
BAND_POINTS = (BAND_DEFAULT, "band_18000rpm_500N.json")


def band_table(data: Path, name: str = BAND_DEFAULT) -> str:
    """A committed band: every headline output with its nominal value and statistical error, its 5-95 %
    band and the parameters that decide it."""
    import json

    path = data / name
    if not path.is_file():
        return f"(not computed yet: `{name}` is band.json of `vpocket-crb band`)"
    b = json.loads(path.read_text(encoding="utf-8"))
    c, cost = b["cases"], b["cost"]

    def g(v: float | None) -> str:
        return "–" if v is None else f"{v:.3g}" if abs(v) < 10 else f"{v:.0f}"

    out = ["| output | as chosen ± SE | 5 % | median | 95 % | R² | largest shares |", "|---|---|---|---|---|---|---|"]
    for key, o in b["outputs"].items():
        unit = "" if o["unit"] == "-" else f" / {o['unit']}"
        name = f"**{key}**" if key == b["the_power_loss"] else key
        top = ", ".join(f"`{t['parameter']}` {t['share']:.2f}" for t in o["top"])
        se = "" if o["se"] is None else f" ± {g(o['se'])}"
        r2 = "–" if o["r2"] is None else f"{o['r2']:.2f}"
        out.append(f"| {name}{unit} | {g(o['nominal'])}{se} | {g(o['p05'])} | {g(o['p50'])} | {g(o['p95'])} | {r2} "
                   f"| {top} |")
    out.append(f"\n{c['used']} of {c['samples']} samples used ({c['failed']} failed, {c['not_converged']} not "
               f"converged by the time bound); {cost['cases']} cases, {cost['simulated_s']:.1f} s simulated, "
               f"{cost['wall_s']:.0f} s of case wall time summed over the workers, engine {cost['engine']}.")
    run = cost.get("this_run") or {}
    if run:
        la = run["load_average_1min"]
        busy = max(la) > run["cpu_count"]
        workers = run["workers"] or run["cpu_count"]
        out[-1] += (f" The band took {run['elapsed_s'] / 60:.1f} min of wall time for {run['cases_run']} cases on "
                    f"{workers} workers of {run['cpu_count']} cores; the 1-minute load average "
                    f"was {la[0]:.1f} at its start and {la[1]:.1f} at its end"
                    + (", so the cores were shared with other work (on idle cores it is shorter)." if busy else "."))
    return "\n".join(out)


def _wins(p: float, n: int) -> str:
    """Samples won, ``p n``: a whole number, or with one decimal when ties shared a win."""
    k = p * n
    return f"{round(k)}" if abs(k - round(k)) < 1e-6 else f"{k:.1f}"


def _expected(r: dict[str, object]) -> str:
    """The expected loss cell: mean / W and, when the row is not the lowest, its paired excess ± SE."""
    mean, excess, se = (_f(r.get(k)) for k in ("pocket_power_mean_W", "excess_over_lowest_mean_W",
                                                  "excess_over_lowest_se_W"))
    return f"{mean:.1f}" if excess == 0.0 else f"{mean:.1f} (+{excess:.1f} ± {se:.1f})"


#: Paired excesses within this many standard errors of zero do not separate a pocket from the lowest.
EXCESS_Z = 2.0


def expectation_sentence(rows: list[dict[str, object]]) -> str:
    """The pocket of the lowest expected loss over the plausible parameters, the pockets whose paired excess
    over it lies within :data:`EXCESS_Z` standard errors, and the excess of the pocket most often best."""
    lowest = [r for r in rows if _f(r.get("excess_over_lowest_mean_W")) == 0.0]
    if not lowest:
        return ""
    low = lowest[0]
    close = [r for r in rows if r is not low and _within(r)]
    lead = rows[0]
    beyond = sorted((r for r in rows if r is not low and not any(r is c for c in close)),
                    key=lambda r: (_f(r["alpha_deg"]), _f(r["beta_deg"])))
    text = (f"The lowest expected pocket loss is that of α = {_f(low['alpha_deg']):g}°, β = {_f(low['beta_deg']):g}°, "
            f"{_f(low['pocket_power_mean_W']):.1f} W; {len(close)} of the other 15 pockets "
            f"{'lies' if len(close) == 1 else 'lie'} within {EXCESS_Z:g} standard errors of it (paired over the "
            f"{low['n_samples']} usable samples)")
    if 0 < len(beyond) <= 6:
        names = [f"{_f(r['alpha_deg']):g}/{_f(r['beta_deg']):g}" for r in beyond]
        text += (f"; more than {EXCESS_Z:g} standard errors above it: "
                 + (", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else names[0]))
    leaders = [r for r in rows if abs(_f(r["p_optimal"]) - _f(lead["p_optimal"])) < 1e-9 and r is not low]
    if len(leaders) == 1 and lead is not low:
        text += (f"; the pocket most often best, α = {_f(lead['alpha_deg']):g}°, β = {_f(lead['beta_deg']):g}°, "
                 f"is expected to lose {_f(lead['excess_over_lowest_mean_W']):.1f} ± "
                 f"{_f(lead['excess_over_lowest_se_W']):.1f} W more")
    elif len(leaders) > 1:
        names = [f"{_f(r['alpha_deg']):g}/{_f(r['beta_deg']):g}" for r in leaders]
        excess = [f"{_f(r['excess_over_lowest_mean_W']):.1f} ± {_f(r['excess_over_lowest_se_W']):.1f}" for r in leaders]
        text += (f"; the pockets most often best, equally, {', '.join(names[:-1])} and {names[-1]}, are expected to "
                 f"lose {', '.join(excess[:-1])} and {excess[-1]} W more")
    return text + "."


def _within(r: dict[str, object]) -> bool:
    """Whether a pocket's paired excess over the lowest expected loss lies within :data:`EXCESS_Z` errors."""
    excess, se = _f(r.get("excess_over_lowest_mean_W")), _f(r.get("excess_over_lowest_se_W"))
    return excess == 0.0 or abs(excess) <= EXCESS_Z * se


def combined_choice(rows: list[dict[str, object]]) -> str:
    """Both criteria together where the pockets are not separable but an angle is decided: of the pockets
    with the decided angle(s), those within :data:`EXCESS_Z` standard errors of the lowest expected loss,
    and the one of them most often best ("" when there is a robust optimum, no decided angle or no
    expected losses)."""
    from vpocket_crb.models.uncertainty import study as us

    n = int(rows[0]["n_samples"])
    if n < 1 or any(r["decision"] == us.ROBUST_OPTIMUM for r in rows) or not all(
            math.isfinite(_f(r.get("excess_over_lowest_mean_W"))) for r in rows):
        return ""
    p = {(_f(r["alpha_deg"]), _f(r["beta_deg"])): _f(r["p_optimal"]) for r in rows}
    fixed = {}
    for name, index in (("α", 0), ("β", 1)):
        lv, (*_, word) = next(iter(us.level_decision(p, n, index).items()))
        if word == us.ROBUST_OPTIMUM:
            fixed[index] = (name, lv)
    if not fixed:
        return ""
    with_level = [r for r in rows if all(_f(r[("alpha_deg", "beta_deg")[i]]) == lv for i, (_, lv) in fixed.items())]
    near = sorted((r for r in with_level if _within(r)),
                  key=lambda r: (-_f(r["p_optimal"]), _f(r["pocket_power_mean_W"])))
    levels = " and ".join(f"{name} = {lv:g}°" for name, lv in fixed.values())
    if not near:
        return (f"No pocket with {levels} lies within {EXCESS_Z:g} standard errors of the lowest expected loss: the "
                "two criteria disagree.")
    names = [f"{_f(r['alpha_deg']):g}/{_f(r['beta_deg']):g}" for r in near]
    best = near[0]
    listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
    return (f"Both criteria together: of the pockets with {levels}, {listed} "
            f"{'lies' if len(names) == 1 else 'lie'} within {EXCESS_Z:g} standard errors of the lowest expected "
            f"loss, and {names[0]} is {'the one' if len(names) == 1 else 'the most often best of them'} "
            f"(P = {_f(best['p_optimal']):.2f}): **choose α = {_f(best['alpha_deg']):g}°, "
            f"β = {_f(best['beta_deg']):g}°** at this load.")


def pocket_recommendation(rows: list[dict[str, object]]) -> str:
    """What a page recommends at one load from the rows of :func:`optimum_rows`: the robust optimum when
    there is one; otherwise each angle whose level is decided by the same rule applied to that angle alone
    (:func:`vpocket_crb.models.uncertainty.study.level_decision`), and the most frequent level of an angle
    that is not decided."""
    from vpocket_crb.models.uncertainty import study as us

    n = int(rows[0]["n_samples"])
    if n < 1:
        return "No parameter sample had all 16 pockets converged: nothing is recommended."
    robust = [r for r in rows if r["decision"] == us.ROBUST_OPTIMUM]
    if robust:
        r = robust[0]
        return (f"**Choose α = {_f(r['alpha_deg']):g}°, β = {_f(r['beta_deg']):g}°**: the robust optimum, best in "
                f"{_wins(_f(r['p_optimal']), n)} of the {n} usable samples ({r['p_low']:.2f}–{r['p_high']:.2f}).")
    p = {(_f(r["alpha_deg"]), _f(r["beta_deg"])): _f(r["p_optimal"]) for r in rows}
    decided, open_ = [], []
    for name, index in (("α", 0), ("β", 1)):
        levels = us.level_decision(p, n, index)
        lv, (pl, lo, hi, word) = next(iter(levels.items()))
        if word == us.ROBUST_OPTIMUM:
            decided.append(f"**choose {name} = {lv:g}°** (the best pocket has it in {_wins(pl, n)} of the {n} "
                           f"usable samples, {lo:.2f}–{hi:.2f}, above every other {name})")
        else:
            tied = sum(w == us.NOT_SEPARABLE for *_, w in levels.values())
            first = [f"{v:g}°" for v, (pv, *_) in levels.items() if abs(pv - pl) < 1e-9]
            who = (f"{name} = {first[0]} is" if len(first) == 1
                   else f"{name} = {', '.join(first[:-1])} and {first[-1]} are, equally,")
            open_.append(f"{who} most often the best pocket's {name} ({_wins(pl, n)} of the {n} usable "
                         f"samples{' each' if len(first) > 1 else ''}, {lo:.2f}–{hi:.2f}; {tied} of its "
                         f"{len(levels)} levels not separable)")
    if decided:
        text = "No pocket is the robust optimum, but " + " and ".join(decided) + "."
        return text + (" The other angle is not decided: " + "; ".join(open_) + "." if open_ else "")
    return "**No pocket and no angle is decided.** " + "; ".join(open_) + "."


def choose_pocket_table(data: Path, load: str) -> str:
    """Which pocket to choose at ``load`` ("100N", "900N"): the lowest pocket loss with the chosen parameters
    (the L16 study, ± its standard error) and, over the plausible parameters, the four pockets most often
    best with the probability of the lowest pocket loss, its 95 % Wilson interval (a tie counts half), the
    decision and the band of the loss, and the answer for all 16 (:func:`optimum_answer`)."""
    rob, l16 = optimum_rows(data, load), _rows(data / f"orthogonal_{load}.csv")
    if rob is None or l16 is None:
        return _missing(f"optimum_robustness_{load}.csv")
    best = min((r for r in l16 if r["converged"] == "True"), key=lambda r: _f(r["pocket_power_W"]))
    out = [f"With the chosen parameters the lowest pocket loss (eq. 14) is that of α = {_f(best['alpha_deg']):g}°, "
           f"β = {_f(best['beta_deg']):g}°: {_f(best['pocket_power_W']):.1f} ± {_f(best['pocket_power_se_W']):.1f} W "
           "(the L16 study above, ± its standard error). Over the plausible parameters:", "",
           "| α / ° | β / ° | P(lowest pocket loss) | 95 % interval (Wilson) | expected pocket loss "
           "(above the lowest, ± SE) / W "
           "| pocket loss 5 % / median / 95 % / W | decision |", "|---|---|---|---|---|---|---|"]
    shown = rob[:4]
    for r in shown:
        out.append(f"| {_f(r['alpha_deg']):g} | {_f(r['beta_deg']):g} | {_f(r['p_optimal']):.2f} "
                   f"| {r['p_low']:.2f}–{r['p_high']:.2f} | {_expected(r)} "
                   f"| {_f(r['pocket_power_p05_W']):.1f} / "
                   f"{_f(r['pocket_power_p50_W']):.1f} / {_f(r['pocket_power_p95_W']):.1f} | {r['decision']} |")
    out.append(f"\nThe four pockets most often best, of the 16, over {_drawn(rob[0])} parameter samples: "
               f"{optimum_answer(rob)}. The expected loss is the mean over the usable samples (all 16 pockets "
               "converged), with the paired difference to the pocket of the lowest expected loss and its "
               "standard error; the band is over every sample in which the pocket converged.\n")
    out.append(" ".join(t for t in (pocket_recommendation(rob), expectation_sentence(rob), combined_choice(rob)) if t))
    return "\n".join(out)


def optimum_summary(data: Path) -> str:
    """The optimum at both loads in the page's summary: the decision of the pockets by name, the samples
    behind it and the recommendation (:func:`pocket_recommendation`)."""
    from vpocket_crb.models.uncertainty import study as us

    out = []
    for load in ("100N", "900N"):
        rows = optimum_rows(data, load)
        if rows is None:
            return _missing(f"optimum_robustness_{load}.csv")
        robust = [r for r in rows if r["decision"] == us.ROBUST_OPTIMUM]
        head = (f"**At {load[:-1]} N the robust optimum is α = {_f(robust[0]['alpha_deg']):g}°, "
                f"β = {_f(robust[0]['beta_deg']):g}°**" if robust
                else f"**At {load[:-1]} N the optimum is not separable**")
        out.append(f"- {head} ({_drawn(rows[0])} nested Sobol' samples usable, all 16 pockets converged). "
                   + " ".join(t for t in (pocket_recommendation(rows), combined_choice(rows)) if t))
    return "\n".join(out)


def bounded_optimum_table(data: Path, load: str) -> str:
    """The optimum with bounded walls at ``load`` ("100N", "900N"): the four pockets most often best over the
    parameter samples of ``bounded_walls/optimum_robustness_<load>.csv`` (``sensitivity optimum --walls
    bounded``), and the answer for all 16 (:func:`optimum_answer`)."""
    rob = optimum_rows(data / BOUNDED_WALLS_DIR, load)
    if rob is None:
        return _missing(f"{BOUNDED_WALLS_DIR}/optimum_robustness_{load}.csv")
    out = ["| α / ° | β / ° | P(lowest pocket loss) | 95 % interval (Wilson) | pocket loss 5 % / median / 95 % / W "
           "| decision |", "|---|---|---|---|---|---|"]
    for r in rob[:4]:
        out.append(f"| {_f(r['alpha_deg']):g} | {_f(r['beta_deg']):g} | {_f(r['p_optimal']):.2f} "
                   f"| {r['p_low']:.2f}–{r['p_high']:.2f} | {_f(r['pocket_power_p05_W']):.1f} / "
                   f"{_f(r['pocket_power_p50_W']):.1f} / {_f(r['pocket_power_p95_W']):.1f} | {r['decision']} |")
    out.append(f"\nThe four pockets most often best, of the 16, over {_drawn(rob[0])} parameter samples with bounded "
               f"walls: {optimum_answer(rob)}.")
    return "\n".join(out)


def tables(data: Path) -> dict[str, str]:
    t = {"spec": spec_table(), "cost": cost_table(data), "conclusions": conclusions_table(data),
         "conclusions_bounded_walls": bounded_walls_table(data),
         "regime": regime_table(data), "optimum_100N": optimum_table(data, "100N"),
         "optimum_900N": optimum_table(data, "900N"), "convergence": convergence_table(data),
         "band_default": band_table(data), "band_18000rpm_500N": band_table(data, BAND_POINTS[1]),
         "choose_100N": choose_pocket_table(data, "100N"),
         "choose_900N": choose_pocket_table(data, "900N"), "optimum_summary": optimum_summary(data),
         "regime_summary": regime_summary(data),
         "optimum_bounded_100N": bounded_optimum_table(data, "100N"),
         "optimum_bounded_900N": bounded_optimum_table(data, "900N")}
    for p in uq.OPERATING_POINTS:
        t[f"bands_{p}"] = bands_table(data, p)
        t[f"morris_{p}"] = morris_table(data, p)
        t[f"rbd_{p}"] = rbd_table(data, p)
    return t


def fill(page: str, tabs: dict[str, str]) -> str:
    for name, body in tabs.items():
        pat = re.compile(rf"(<!-- table:{re.escape(name)} -->\n)(?:.*?\n)?(<!-- /table:{re.escape(name)} -->)", re.S)
        page = pat.sub(lambda m, body=body: m.group(1) + body + "\n" + m.group(2), page)
    return page


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", type=Path, default=ROOT / "docs" / "data")
    ap.add_argument("--page", type=Path, default=ROOT / "docs" / "uncertainty.md")
    ap.add_argument("--check", action="store_true", help="exit 1 if the page is not up to date")
    ap.add_argument("--results-page", type=Path, default=ROOT / "docs" / "results.md",
                    help="the page that shows the conclusions' verdicts too")
    a = ap.parse_args(argv)
    tabs = tables(a.data)
    pages = {a.page: fill(a.page.read_text(encoding="utf-8"), tabs),
             a.results_page: fill(a.results_page.read_text(encoding="utf-8"),
                                  {k: tabs[k] for k in ("conclusions", "conclusions_bounded_walls", "choose_100N",
                                                        "choose_900N", "optimum_bounded_100N",
                                                        "optimum_bounded_900N")})}
    return update_generated_pages(pages, a.check, "scripts/uncertainty_tables.py")


if __name__ == "__main__":
    sys.exit(main())
