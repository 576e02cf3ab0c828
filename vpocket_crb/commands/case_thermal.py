"""The ``--thermal`` options of the case command: a coupled run of dynamics and thermal network."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from vpocket_crb.commands import prog
from vpocket_crb.models.params.parameters import BearingParams, ParameterError

PROG = prog("case")


def add_thermal_arguments(ap: argparse.ArgumentParser) -> None:
    th = ap.add_argument_group("thermal network (docs/thermal.md)")
    th.add_argument("--thermal", action="store_true",
                    help="couple the viscosity to the temperatures of a thermal network of bearing and oil supply")
    th.add_argument("--oil-flow", type=float, help="oil flow / (L/min) [1.0]")
    th.add_argument("--oil-inlet-temp", type=float, help="oil inlet temperature / degC [40]")
    th.add_argument("--ambient-temp", type=float, help="ambient temperature / degC [20]")
    th.add_argument("--oil-supply", choices=["jet", "oil-air"], help="supply mode [jet]")
    th.add_argument("--viscosity-law", choices=["reynolds", "vogel"],
                    help="viscosity-temperature law, with --thermal [reynolds]")


#: The ``[thermal]`` key each thermal option sets.
THERMAL_OPTIONS = {"oil_flow": "thermal.flow_l_min", "oil_inlet_temp": "thermal.inlet_temperature_C",
                   "ambient_temp": "thermal.ambient_temperature_C", "oil_supply": "thermal.mode",
                   "viscosity_law": "thermal.viscosity_law"}


def thermal_option_keys(a: argparse.Namespace) -> dict[str, str]:
    """The thermal keys set on the command line, each with its option."""
    return {key: "--" + opt.replace("_", "-") for opt, key in THERMAL_OPTIONS.items() if getattr(a, opt) is not None}


def thermal_inputs(a: argparse.Namespace, params: BearingParams) -> tuple | None:
    """(ThermalParams, OilSupply, Coupling) from --params [thermal] and the options, checked against the
    admissible domain for ``params`` before any dynamics, or None without --thermal (the case command
    refuses thermal inputs without --thermal)."""
    if not a.thermal:
        given = list(thermal_option_keys(a).values())
        if given:
            raise ParameterError(f"{', '.join(given)} ha{'ve' if len(given) > 1 else 's'} no effect without "
                                 "--thermal (thermal inputs act in a coupled thermal run only)")
        return None
    from vpocket_crb.models.thermal.coupling import Coupling, check_thermal_admissible
    from vpocket_crb.models.thermal.network import OilSupply, ThermalParams, load_thermal_toml

    tp, supply = load_thermal_toml(a.params) if a.params else (ThermalParams(), OilSupply())
    upd = {k: v for k, v in (("flow_l_min", a.oil_flow), ("inlet_temperature_C", a.oil_inlet_temp),
                             ("ambient_temperature_C", a.ambient_temp), ("mode", a.oil_supply)) if v is not None}
    supply = dataclasses.replace(supply, **upd)
    coupling = Coupling(law=a.viscosity_law or "reynolds")
    check_thermal_admissible(params, tp, supply, coupling)
    return tp, supply, coupling


def run_thermal(a: argparse.Namespace, params: BearingParams, out: Path, tp: object, supply: object,
                coupling: object, inputs: dict | None = None) -> int:
    """The coupled run; its outputs go into ``out`` (checked by the case command) in one atomic folder
    swap, and a run that failed a self-check is reported as failed (exit 1) without replacing anything;
    a result that is not good (``status`` "warning") is written and reported with exit 3.  ``inputs``:
    the case's inputs, stored as summary.json's ``case_inputs``."""
    from vpocket_crb.commands import report_status
    from vpocket_crb.models.output.safe_io import strict_json
    from vpocket_crb.models.params.admissibility import explain_failure
    from vpocket_crb.models.params.checks import with_status
    from vpocket_crb.models.run.case import write_outputs
    from vpocket_crb.models.thermal.coupling import run_thermal_case
    from vpocket_crb.models.thermal.plots import write_thermal_outputs

    try:
        summary, arr, _, res = run_thermal_case(
            params, tp, supply, coupling, log=None if a.quiet else (lambda m: print(m, file=sys.stderr)),
            engine=a.engine, step=a.step, t_end=a.t_end, t_max=a.t_max, record_period=a.record_period,
            speed_fraction=a.speed_fraction, tol=a.tol, progress=not a.quiet, start=a.start)
    except (RuntimeError, ValueError, ArithmeticError) as err:
        print(f"{PROG}: {explain_failure(params, f'the thermal run failed: {err}')}", file=sys.stderr)
        return 1
    if summary.get("failed"):
        print(f"{PROG}: {explain_failure(params, 'the thermal run failed a self-check: ' + summary['failed'])}; "
              "nothing was written", file=sys.stderr)
        return 1
    summary = with_status({**summary, "case_inputs": inputs})
    write_outputs(out, summary, arr, res.params, plots=not a.no_plots,
                  extra=lambda folder: write_thermal_outputs(folder, res, plots=not a.no_plots))
    print(strict_json({k: summary[k] for k in ("status", "temperatures_C", "thermal_balance_residual",
                                               "thermal_iterations", "thermal_converged", "viscosity",
                                               "dissipated_power_W")}))
    print(f"results in {out}/", file=sys.stderr)
    return report_status(summary, out)


