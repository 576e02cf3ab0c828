#!/usr/bin/env python3
"""The sensors of models/engines/sensors.py on the default case: a PlotSensor figure drawn from the sensor
files, eqs. 14-18 from the sensor data against the accumulated values, and the cost of the sensors
(docs/model.md §9.1).

    python scripts/sensor_figure.py [--t-run 0.05] [--figure docs/figures/sensors.png]
                                    [--json docs/data/sensors_check.json]

From the torque-balanced start (models/run/steady_start.py) the default bearing runs --t-run seconds
at the default step with the sensors stored and written to files in a temporary folder; the figure
(four PlotSensor panels: raceway and pocket-wall normal forces of roller 1, cage and roller speeds,
the eqs. 14-18 power from the sensors) is drawn from those files. The JSON holds the window means
from the sensors, their sampling standard error and the accumulated means over the second half of
the run, and the cost: alternating rounds of --cost-steps steps from the same state with and without
the sensors, best of --rounds each (and, for comparison, with Exudyn SensorNode items on every body
in place of the body_speeds sensor).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import exudyn as exu  # noqa: E402
import exudyn.itemInterface as eii  # noqa: E402
import exudyn.plot as eplot  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from vpocket_crb.models.analysis.results import COMPONENTS, window_power_means  # noqa: E402
from vpocket_crb.models.engines.exudyn_model import ExudynBearing  # noqa: E402
from vpocket_crb.models.engines.sensors import (  # noqa: E402
    OMEGA,
    add_bearing_sensors,
    power_loss_from_sensors,
    power_loss_series_from_sensors,
    read_sensor_files,
    sampling_standard_error,
)
from vpocket_crb.models.params.parameters import BearingParams  # noqa: E402
from vpocket_crb.models.run.case import DEFAULT_RECORD_PERIOD, DEFAULT_STEP  # noqa: E402
from vpocket_crb.models.run.steady_start import balanced_start  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def cost(p: BearingParams, q0: np.ndarray, v0: np.ndarray, n_steps: int, rounds: int) -> dict:
    """ms per step with and without the sensors, alternating rounds in this process, best of each:
    wall time and the process's CPU time (which the other processes on a loaded machine disturb less;
    Exudyn and numba run on one thread here)."""
    kinds = ("without", "with", "node_speed_sensors")
    wall: dict[str, list[float]] = {k: [] for k in kinds}
    cpu: dict[str, list[float]] = {k: [] for k in kinds}
    for _ in range(rounds):
        for kind in kinds:
            m = ExudynBearing(p, step=DEFAULT_STEP, record_period=DEFAULT_RECORD_PERIOD, q0=q0, v0=v0, sensors=False)
            if kind == "with":
                add_bearing_sensors(m)
            elif kind == "node_speed_sensors":  # the alternative for the speeds: a SensorNode on every body
                for node in m.nodes:
                    m.mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                                   outputVariableType=exu.OutputVariableType.Coordinates_t))
                m.mbs.Assemble()
            c0 = time.process_time()
            w = m.run(n_steps * DEFAULT_STEP, stop=lambda _m: False)
            cpu[kind].append(1e3 * (time.process_time() - c0) / m.steps_done)
            wall[kind].append(1e3 * w / m.steps_done)
    best_wall = {k: min(v) for k, v in wall.items()}
    best_cpu = {k: min(v) for k, v in cpu.items()}
    return {"steps_per_round": n_steps, "rounds": rounds, "sensor_period_s": DEFAULT_RECORD_PERIOD,
            "ms_per_step_wall": best_wall, "ms_per_step_cpu": best_cpu, "wall_all": wall, "cpu_all": cpu,
            "ratio_with_to_without_wall": best_wall["with"] / best_wall["without"],
            "ratio_with_to_without_cpu": best_cpu["with"] / best_cpu["without"],
            "ratio_node_speed_sensors_to_without_cpu": best_cpu["node_speed_sensors"] / best_cpu["without"]}


def figure(folder: Path, z: int, power: np.ndarray, path: Path) -> None:
    f = {name: str(folder / f"{name}.txt") for name in ("inner_raceway", "outer_raceway", "pocket_normal",
                                                       "body_speeds")}

    common = {"sizeInches": [6.4, 3.6], "fontSize": 9}

    def panel(*args, **kwargs) -> None:
        _plt, fig, ax, _line = eplot.PlotSensor(None, *args, **kwargs, **common)
        for legend in list(fig.legends):  # PlotSensor puts one legend on the figure: one per panel instead
            legend.remove()
        ax.legend(fontsize=7, loc="upper right")

    panel([f["inner_raceway"], f["outer_raceway"]], components=[0, 0], closeAll=True,
          labels=["inner raceway", "outer raceway"], yLabel="roller 1: normal force / N",
          subPlot=[2, 2, 1], title="inner_raceway, outer_raceway (col. 1)")
    panel([f["pocket_normal"]] * 4, components=[0, z, 2 * z, 3 * z], newFigure=False,
          labels=[f"wall {w}" for w in "abcd"], yLabel="roller 1: normal force / N",
          subPlot=[2, 2, 2], title="pocket_normal (col. 1, 1+Z, 1+2Z, 1+3Z)")
    panel([f["body_speeds"]] * 2, components=[3 * (z + 1) + OMEGA, 3 + OMEGA], newFigure=False,
          labels=["cage", "roller 1"], yLabel="angular velocity / (rad/s)",
          subPlot=[2, 2, 3], title="body_speeds (col. 1+3(Z+1)+2, 1+3+2)")
    panel([power] * len(COMPONENTS), components=list(range(len(COMPONENTS))), newFigure=False,
          labels=list(COMPONENTS), yLabel="eqs. 14-17 / W", subPlot=[2, 2, 4],
          title="power_loss_series_from_sensors (from the files)")
    fig = plt.gcf()
    fig.suptitle("Exudyn sensors of the default bearing (24 000 r/min, 100 N), read from the sensor files",
                 fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--t-run", type=float, default=0.05, help="simulated time / s [0.05]")
    ap.add_argument("--figure", type=Path, default=ROOT / "docs" / "figures" / "sensors.png")
    ap.add_argument("--json", type=Path, default=ROOT / "docs" / "data" / "sensors_check.json")
    ap.add_argument("--cost-steps", type=int, default=10000, help="steps per cost round [10000]")
    ap.add_argument("--rounds", type=int, default=5, help="cost rounds of each variant [5]")
    a = ap.parse_args(argv)
    if not (a.t_run >= 40 * DEFAULT_RECORD_PERIOD and a.cost_steps >= 100 and a.rounds >= 1):
        print("sensor_figure.py: error: need --t-run >= 4e-3, --cost-steps >= 100, --rounds >= 1", file=sys.stderr)
        return 2
    p = BearingParams()
    start = balanced_start(p)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "sensors"
        m = ExudynBearing(p, step=DEFAULT_STEP, record_period=DEFAULT_RECORD_PERIOD, q0=start.q0, v0=start.v0,
                          sensors=False)
        sensors = add_bearing_sensors(m, directory=folder)
        m.run(a.t_run)
        data = read_sensor_files(folder)
        t, series = power_loss_series_from_sensors(data, p)
        figure(folder, m.z, np.column_stack([t] + [series[k] for k in COMPONENTS]), a.figure)
        stored = sensors.data()
    arr = m.recording.arrays()
    tr = arr["t"]
    i1 = len(tr) - 1
    i0 = int(np.searchsorted(tr, 0.5 * tr[-1] - 1e-12))
    window = (float(tr[i0]), float(tr[i1]))
    _, accumulated = window_power_means(tr, arr["acc"], i0, i1)
    from_files = power_loss_from_sensors(data, p, window)
    from_stored = power_loss_from_sensors(stored, p, window)
    se = sampling_standard_error(stored, p, window)
    result = {
        "case": "default bearing (26 rollers, 24000 r/min, 100 N, V pocket 40/50 deg), torque-balanced start",
        "step_s": DEFAULT_STEP, "sensor_period_s": DEFAULT_RECORD_PERIOD, "t_run_s": a.t_run, "window_s": window,
        "writes_in_window": int(i1 - i0 + 1),
        "power_loss_W_accumulated": accumulated, "power_loss_from_sensors_W": from_stored,
        "power_loss_from_sensor_files_W": from_files, "sampling_se_W": se,
        "difference_over_se": {k: (from_stored[k] - accumulated[k]) / se[k] for k in accumulated},
        "relative_difference": {k: from_stored[k] / accumulated[k] - 1.0 for k in accumulated},
        "cost": cost(p, start.q0, start.v0, a.cost_steps, a.rounds),
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                    "load_average_after": os.getloadavg()},
        "figure": str(a.figure.relative_to(ROOT)) if a.figure.is_relative_to(ROOT) else str(a.figure),
    }
    a.json.parent.mkdir(parents=True, exist_ok=True)
    a.json.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({k: result[k] for k in ("window_s", "difference_over_se", "relative_difference")}, indent=2))
    c = result["cost"]
    print(f"cost: wall {c['ms_per_step_wall']} ms/step, ratio {c['ratio_with_to_without_wall']:.3f}; "
          f"CPU {c['ms_per_step_cpu']} ms/step, ratio {c['ratio_with_to_without_cpu']:.3f}")
    print(f"written {a.figure} and {a.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
