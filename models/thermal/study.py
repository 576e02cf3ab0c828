"""Temperatures over speed, load and oil flow, optimised V pocket against the arc pocket (docs/thermal.md).

Every case is a coupled run (models.thermal.coupling.run_thermal_case) with the ODE engine; rows
are appended to one CSV as they finish, and a rerun skips the cases the CSV already holds.
"""

from __future__ import annotations

import csv
import io
import json
import sys
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.thermal.band_files import band_cell, band_file_stem
from vpocket_crb.models.thermal.coupling import run_thermal_case
from vpocket_crb.models.thermal.network import NODES, OilSupply

POCKETS = {"v": {"pocket__shape": "v", "pocket__alpha_deg": 40.0, "pocket__beta_deg": 50.0},
           "arc": {"pocket__shape": "arc"}}
SPEEDS_RPM = (12000.0, 18000.0, 24000.0)
LOADS_N = (100.0, 500.0, 900.0)
OIL_FLOWS_L_MIN = (0.5, 1.0, 2.0, 4.0)
DEFAULT_SPEED, DEFAULT_LOAD, DEFAULT_FLOW = 24000.0, 100.0, 1.0
COMPONENTS = ("pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide")
KEY = ("pocket", "speed_rpm", "load_N", "oil_flow_l_min")
COLUMNS = (["pocket", "speed_rpm", "load_N", "oil_flow_l_min"] + [f"T_{n}_C" for n in NODES]
           + ["film_temperature_C", "viscosity_Pa_s", "power_W"] + [f"power_{c}_W" for c in COMPONENTS]
           + ["power_at_inlet_viscosity_W", "iterations", "converged", "balance_residual", "cage_slip",
              "wall_s"] + [f"T_{n}_se_K" for n in NODES] + ["last_node_change_K"])


@dataclass(frozen=True)
class Case:
    pocket: str
    speed_rpm: float
    load_N: float
    oil_flow_l_min: float

    @property
    def key(self) -> tuple[str, str, str, str]:
        """The case's key in the study CSV: (pocket, speed / (r/min), load / N, oil flow / (L/min)) as text.
        """
        return (self.pocket, f"{self.speed_rpm:g}", f"{self.load_N:g}", f"{self.oil_flow_l_min:g}")


def cases(sweeps: Iterable[str]) -> list[Case]:
    """The cases of the sweeps, each once (the default point belongs to all three): speed and load
    for both pockets at the default oil flow, oil flow for the V pocket at the default point.

    Parameters
    ----------
    sweeps : iterable of str
        ``"speed"``, ``"load"`` and/or ``"oil"``.

    Returns
    -------
    list of Case
        The cases in sweep order.

    Raises
    ------
    ValueError
        For an unknown sweep.
    """
    out: list[Case] = []
    for sweep in sweeps:
        if sweep == "speed":
            new = [Case(pk, n, DEFAULT_LOAD, DEFAULT_FLOW) for pk in POCKETS for n in SPEEDS_RPM]
        elif sweep == "load":
            new = [Case(pk, DEFAULT_SPEED, w, DEFAULT_FLOW) for pk in POCKETS for w in LOADS_N]
        elif sweep == "oil":
            new = [Case("v", DEFAULT_SPEED, DEFAULT_LOAD, q) for q in OIL_FLOWS_L_MIN]
        else:
            raise ValueError(f"unknown sweep {sweep!r}; known: speed, load, oil")
        out += [c for c in new if c not in out]
    return out


def sweep_rows(rows: list[dict[str, str]], sweep: str) -> list[dict[str, str]]:
    """The rows that belong to a sweep (the others held at the default point).

    Parameters
    ----------
    rows : list of dict of str to str
        Rows of the study CSV.
    sweep : str
        ``"speed"``, ``"load"`` or ``"oil"`` (any other name is taken as ``"oil"``).

    Returns
    -------
    list of dict of str to str
        The rows of that sweep.
    """
    def at(r: dict[str, str], col: str, value: float) -> bool:
        return float(r[col]) == value
    if sweep == "speed":
        return [r for r in rows if at(r, "load_N", DEFAULT_LOAD) and at(r, "oil_flow_l_min", DEFAULT_FLOW)]
    if sweep == "load":
        return [r for r in rows if at(r, "speed_rpm", DEFAULT_SPEED) and at(r, "oil_flow_l_min", DEFAULT_FLOW)]
    return [r for r in rows
            if r["pocket"] == "v" and at(r, "speed_rpm", DEFAULT_SPEED) and at(r, "load_N", DEFAULT_LOAD)]


def run_one(case: Case, base: BearingParams, run: dict[str, Any]) -> dict[str, Any]:
    """Run one coupled case and return its CSV row.

    Parameters
    ----------
    case : Case
        Pocket, speed / (r/min), load / N and oil flow / (L/min).
    base : BearingParams
        Parameters the case's overrides are applied to (SI).
    run : dict of str to Any
        Keyword arguments of ``run_thermal_case`` (and through it of ``run_case``).

    Returns
    -------
    dict of str to Any
        The row, columns ``COLUMNS``: temperatures / degC, viscosity / (Pa s), powers / W, wall time / s.
    """
    p = base.replace(operating__inner_speed_rpm=case.speed_rpm, operating__radial_load=case.load_N,
                     **POCKETS[case.pocket])
    t0 = time.perf_counter()
    s, _, _, res = run_thermal_case(p, supply=OilSupply(flow_l_min=case.oil_flow_l_min), **run)
    row: dict[str, Any] = dict(zip(KEY, case.key, strict=True))
    row.update({f"T_{n}_C": f"{s['temperatures_C'][n]:.3f}" for n in NODES})
    diss = s["dissipated_power_W"]
    row.update({"film_temperature_C": f"{s['viscosity']['film_temperature_C']:.3f}",
                "viscosity_Pa_s": f"{s['viscosity']['viscosity_Pa_s']:.6g}", "power_W": f"{diss['total']:.2f}",
                "power_at_inlet_viscosity_W": f"{res.iterations[0]['dissipated_power_W']:.2f}",
                "iterations": s["thermal_iterations"], "converged": s["thermal_converged"],
                "balance_residual": f"{s['thermal_balance_residual']:.2e}", "cage_slip": f"{s['cage_slip']:.4f}",
                "wall_s": f"{time.perf_counter() - t0:.1f}"})
    row.update({f"power_{c}_W": f"{diss[c]:.2f}" for c in COMPONENTS})
    row.update({f"T_{n}_se_K": f"{s['temperatures_se_K'][n]:.4f}" for n in NODES})
    last = res.iterations[-1]["max_node_change_K"]
    row["last_node_change_K"] = "" if last is None else f"{last:.4f}"
    return row


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of a study CSV.

    Parameters
    ----------
    path : Path
        The CSV.

    Returns
    -------
    list of dict of str to str
        The rows as text; empty when the file does not exist.
    """
    if not path.is_file():
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _write_rows(path: Path, rows: list[dict[str, Any]]) -> None:
    """The study's table, written in one rename (never half-written)."""
    from vpocket_crb.models.output.safe_io import atomic_write_text

    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=COLUMNS)
    w.writeheader()
    w.writerows(rows)
    atomic_write_text(path, buf.getvalue())


def run_study(csv_path: Path, sweeps: Iterable[str], base: BearingParams, run: dict[str, Any],
              progress: bool = True) -> list[dict[str, str]]:
    """Run the cases not yet in ``csv_path`` and append their rows (rewritten atomically per case).

    Parameters
    ----------
    csv_path : Path
        The study CSV (created or extended).
    sweeps : iterable of str
        ``"speed"``, ``"load"`` and/or ``"oil"``.
    base : BearingParams
        Parameters the cases' overrides are applied to.
    run : dict of str to Any
        Keyword arguments of ``run_thermal_case``.
    progress : bool
        One line per case on stderr.

    Returns
    -------
    list of dict of str to str
        All rows of the CSV, the new ones included.
    """
    rows = read_rows(csv_path)
    done = {tuple(r[c] for c in KEY) for r in rows}
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    for case in cases(sweeps):
        if case.key in done:
            continue
        row = run_one(case, base, run)
        rows.append(row)
        _write_rows(csv_path, rows)
        if progress:
            sys.stderr.write(f"{case}: T_inner {row['T_inner_ring_C']} degC, oil {row['T_oil_C']} degC, "
                             f"{row['power_W']} W, {row['iterations']} iterations, {row['wall_s']} s\n")
    return read_rows(csv_path)


CASE_KEYS = ("temperatures_C", "temperatures_se_K", "heat_flow_W", "heat_sources_W", "thermal_conductance_W_K",
             "thermal_balance_residual", "thermal_iterations", "thermal_converged", "thermal_history",
             "thermal_cost_ratio", "viscosity", "oil_supply", "warm_up_time_to_95pct_s", "dissipated_power_W",
             "cage_slip", "engine", "raceway_film")


def record_case(run_folder: Path, json_out: Path, figures: Path) -> None:
    """Keep the thermal part of one case's summary.json (``json_out``) and, if the run drew them, its
    two thermal figures (copied into ``figures`` as <json name>_network.png, <json name>_warmup.png).

    Parameters
    ----------
    run_folder : Path
        A case's output folder (holds summary.json).
    json_out : Path
        The JSON file to write.
    figures : Path
        Folder of the copied figures.
    """
    import json
    import shutil

    s = json.loads((run_folder / "summary.json").read_text())
    json_out.parent.mkdir(parents=True, exist_ok=True)
    json_out.write_text(json.dumps({k: s[k] for k in CASE_KEYS}, indent=1) + "\n")
    for name in ("network", "warmup"):
        src = run_folder / f"thermal_{name}.png"
        if src.is_file():
            figures.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, figures / f"{json_out.stem}_{name}.png")


def markdown_table(rows: list[dict[str, str]]) -> str:
    """The CSV as the table of docs/thermal.md (temperatures in degC, powers in W).

    Parameters
    ----------
    rows : list of dict of str to str
        Rows of the study CSV.

    Returns
    -------
    str
        The Markdown table, sorted by pocket, oil flow, load and speed.
    """
    shown = ("inner_ring", "rollers", "cage", "outer_ring", "oil", "housing")

    def error(r: dict[str, str]) -> str:  # the largest statistical error of the row's temperatures
        se = [r.get(f"T_{n}_se_K") for n in shown]
        return f"{max(float(x) for x in se):.2f}" if all(se) else "–"

    head = ("| pocket | r/min | N | L/min | inner ring | rollers | cage | outer ring | oil | housing | ± / K | film "
            "| eta / mPa s | power | power at 40 °C | iterations |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in sorted(rows, key=lambda r: (r["pocket"], float(r["oil_flow_l_min"]), float(r["load_N"]),
                                         float(r["speed_rpm"]))):
        lines.append("| " + " | ".join([
            "V 40/50" if r["pocket"] == "v" else "arc", f"{float(r['speed_rpm']):.0f}", f"{float(r['load_N']):.0f}",
            f"{float(r['oil_flow_l_min']):g}"] + [f"{float(r[f'T_{n}_C']):.1f}" for n in shown]
            + [error(r), f"{float(r['film_temperature_C']):.1f}", f"{1e3 * float(r['viscosity_Pa_s']):.1f}",
               f"{float(r['power_W']):.0f}", f"{float(r['power_at_inlet_viscosity_W']):.0f}",
               f"{r['iterations']}{'' if r['converged'] == 'True' else ' (not converged)'}"]) + " |")
    return "\n".join(lines)


#: The nodes shown in the band table of docs/thermal.md §7.2 (with the dissipated power).
BAND_NODES = ("inner_ring", "rollers", "cage", "oil")


def band_stem(row: dict[str, str]) -> str:
    """The file stem under docs/data of the band of a study row (``vpocket-crb band --thermal``):
    :func:`models.thermal.band_files.band_file_stem`, ``band_thermal_<speed>rpm_<load>N`` for the V 40/50
    pocket at 1 L/min (the name of the default case's band, docs/thermal.md §7.1), with ``_arc`` after
    ``band_thermal`` for the arc pocket and ``_<flow>Lmin`` appended for another oil flow.

    Parameters
    ----------
    row : dict of str to str
        A row of the study CSV (pocket, speed / (r/min), load / N, oil flow / (L/min)).

    Returns
    -------
    str
        The stem, without ``.json`` or ``.csv``.
    """
    variant = "" if row["pocket"] == "v" else row["pocket"]
    return band_file_stem(variant, float(row["speed_rpm"]), float(row["load_N"]), float(row["oil_flow_l_min"]))


def band_table(rows: list[dict[str, str]], bands: dict[str, dict[str, Any]]) -> str:
    """The band of every study row that has one: nominal (p05 - p50 - p95) of the temperatures / degC and of
    the dissipated power / W, and the samples used.

    Parameters
    ----------
    rows : list of dict of str to str
        Rows of the study CSV.
    bands : dict of str to dict
        ``band.json`` contents by :func:`band_stem` of their row; rows without one are listed as not run.

    Returns
    -------
    str
        The Markdown table, in the order of :func:`markdown_table`.
    """
    head = ("| pocket | r/min | N | L/min | " + " | ".join(f"{n.replace('_', ' ')} / °C" for n in BAND_NODES)
            + " | power / W | samples used |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in sorted(rows, key=lambda r: (r["pocket"], float(r["oil_flow_l_min"]), float(r["load_N"]),
                                         float(r["speed_rpm"]))):
        lead = ["V 40/50" if r["pocket"] == "v" else "arc", f"{float(r['speed_rpm']):.0f}",
                f"{float(r['load_N']):.0f}", f"{float(r['oil_flow_l_min']):g}"]
        b = bands.get(band_stem(r))
        if b is None:
            lines.append("| " + " | ".join(lead + ["not run"] + [""] * (len(BAND_NODES) + 1)) + " |")
            continue
        out = b["outputs"]
        cells = [band_cell(out[f"temperatures_C.{n}"], ".1f") for n in BAND_NODES]
        cells.append(band_cell(out["dissipated_power_W.total"], ".0f"))
        cells.append(f"{b['cases']['used']} of {b['cases']['samples']}")
        lines.append("| " + " | ".join(lead + cells) + " |")
    return "\n".join(lines)


def read_bands(rows: list[dict[str, str]], data: Path) -> dict[str, dict[str, Any]]:
    """The committed bands (``<data>/<stem>.json``) of the study rows that have one, by :func:`band_stem`."""
    found = {}
    for r in rows:
        path = data / f"{band_stem(r)}.json"
        if path.is_file():
            found[band_stem(r)] = json.loads(path.read_text(encoding="utf-8"))
    return found


def study_figures(rows: list[dict[str, str]], folder: Path) -> list[Path]:
    """One figure per sweep: node temperatures of the V and the arc pocket over the swept variable, and
    the dissipated power, coupled and at the inlet viscosity; a case whose iteration did not converge is
    drawn hollow.

    Parameters
    ----------
    rows : list of dict of str to str
        Rows of the study CSV.
    folder : Path
        Where the figures go.

    Returns
    -------
    list of Path
        The figures written.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    x_of = {"speed": ("speed_rpm", "inner ring speed / (r/min)"), "load": ("load_N", "radial load / N"),
            "oil": ("oil_flow_l_min", "oil flow / (L/min)")}
    shown = ("inner_ring", "rollers", "cage", "outer_ring", "oil")
    written = []
    for sweep, (col, label) in x_of.items():
        sub = sweep_rows(rows, sweep)
        if not sub:
            continue
        fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.3))
        for pocket, style in (("v", "-o"), ("arc", "--s")):
            pr = sorted((r for r in sub if r["pocket"] == pocket), key=lambda r: float(r[col]))
            if not pr:
                continue
            x = [float(r[col]) for r in pr]
            for k, n in enumerate(shown):
                ax.plot(x, [float(r[f"T_{n}_C"]) for r in pr], style, color=f"C{k}", ms=4,
                        label=f"{n} ({'V 40/50' if pocket == 'v' else 'arc'})")
            ax2.plot(x, [float(r["power_W"]) for r in pr], style, color="k", ms=4,
                     label=f"coupled ({'V 40/50' if pocket == 'v' else 'arc'})")
            for xi, r in zip(x, pr, strict=True):  # not converged within the iteration bound: hollow
                if r["converged"] != "True":
                    for n in shown:
                        ax.plot([xi], [float(r[f"T_{n}_C"])], style[-1], mfc="white", mec="k", ms=7)
                    ax2.plot([xi], [float(r["power_W"])], style[-1], mfc="white", mec="k", ms=7)
            ax2.plot(x, [float(r["power_at_inlet_viscosity_W"]) for r in pr], style, color="grey", ms=4,
                     label=f"at the inlet viscosity ({'V' if pocket == 'v' else 'arc'})")
        ax.set_xlabel(label)
        ax.set_ylabel("steady temperature / °C")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6.5, ncol=2)
        ax2.set_xlabel(label)
        ax2.set_ylabel("dissipated power / W")
        ax2.grid(alpha=0.3)
        ax2.legend(fontsize=7)
        fig.suptitle(f"thermal study over {sweep} (ODE engine, coupled viscosity)", fontsize=10)
        fig.tight_layout()
        path = folder / f"thermal_{sweep}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)
    return written


#: The constants of the cavity convection the sources quote (docs/thermal.md §2): the mean laminar
#: flat-plate 0.664, the local 0.332 and 0.0332.
CONVECTION_CONSTANTS = (0.664, 0.332, 0.0332)


def convection_constant_rows(summary: dict[str, Any]) -> list[dict[str, float]]:
    """Steady temperatures of the network at one thermal run's last operating state (its powers, speeds
    and roller loads, its parameters and viscosity law) for each of ``CONVECTION_CONSTANTS``.

    The dynamics are not rerun: the powers stay those of the run, so the rows show what the constant does
    to the temperatures at fixed sources (the viscosity feedback on the powers is left out).

    Parameters
    ----------
    summary : dict of str to Any
        A ``--thermal`` case's summary.json (``inputs``, ``oil_supply``, ``thermal_parameters``,
        ``coupling``, the operating state).

    Returns
    -------
    list of dict of str to float
        ``convection_constant`` / - and ``T_<node>_C`` / degC per node of ``NODES``.
    """
    import dataclasses

    from vpocket_crb.models.params.derived import derive
    from vpocket_crb.models.thermal.coupling import Coupling, viscosity_law
    from vpocket_crb.models.thermal.network import OperatingState, ThermalParams, bearing_network, steady_state

    p = BearingParams.from_dict(summary["inputs"])
    supply = OilSupply(**summary["oil_supply"])
    tp0 = ThermalParams(**summary["thermal_parameters"])
    eta = viscosity_law(p, Coupling(**summary["coupling"]))
    st = OperatingState.from_summary(summary)
    rows = []
    for c in CONVECTION_CONSTANTS:
        ss = steady_state(bearing_network(p, derive(p), dataclasses.replace(tp0, convection_constant=c), supply,
                                          st, viscosity=eta))
        rows.append({"convection_constant": c, **{f"T_{n}_C": ss.temperatures_C[n] for n in NODES}})
    return rows


def write_convection_constant_csv(summary_path: Path, csv_path: Path) -> None:
    """Write :func:`convection_constant_rows` of a run's summary.json as a CSV (atomically).

    Parameters
    ----------
    summary_path : Path
        The run's summary.json.
    csv_path : Path
        The CSV to write.
    """
    import io
    import json

    from vpocket_crb.models.output.safe_io import atomic_write_text

    rows = convection_constant_rows(json.loads(summary_path.read_text(encoding="utf-8")))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: f"{v:.6g}" for k, v in r.items()})
    atomic_write_text(csv_path, buf.getvalue())
