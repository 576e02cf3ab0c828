"""Planted bugs in the statistics, the start, the thermal network, the root finder, analyses and checks.

The companion of ``scripts/mutation_score.py`` for code that does not change a dynamics run (the
stable-stage errors, the balanced start's search, the thermal network and its coupling, the
quasi-static start's root finder, the range analysis, the uncertainty summaries, eqs. 14-18 from
the sensors, the input and result checks): each bug of ``MUTATIONS`` is applied in a scratch clone
(never in the working tree), the test modules that cover its module are run without the tests added
to catch such bugs (``NEW_TESTS``, "before") and with them ("after"), and one CSV row per bug is
written.

Usage (a developer script, a few minutes)::

    python scripts/mutation_units.py --clone /some/scratch/dir --out docs/data/mutation_units.csv

The clone directory must not exist; the script creates it with ``git clone`` and its own virtual
environment, and removes nothing else.
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from pathlib import Path

from mutation_score import _apply, _sh, make_clone

SS, ST = "models/analysis/stable_stage.py", "models/run/steady_start.py"
TH, RF = "models/thermal/network.py", "models/start/root_finding.py"
OR, UQ, TC = "models/studies/orthogonal.py", "models/uncertainty/spec.py", "models/thermal/coupling.py"
SE, CH = "models/engines/sensors.py", "models/params/checks.py"
TESTS = {SS: "tests/test_stable_stage.py", ST: "tests/test_steady_start.py", TH: "tests/test_thermal.py",
         RF: "tests/test_root_finding.py", OR: "tests/test_study.py", UQ: "tests/test_uncertainty.py",
         TC: "tests/test_thermal.py", SE: "tests/test_sensors.py", CH: "tests/test_safety_inputs.py"}
# the tests written to catch these bugs: deselected for "before" (the root finder's module is new as a whole)
NEW_TESTS = ("tests/test_stable_stage.py::test_geyer_initial_monotone_sequence_by_hand",
             "tests/test_stable_stage.py::test_batch_means_se_by_hand",
             "tests/test_thermal.py::test_fin_conductance_by_hand_and_its_limits",
             "tests/test_thermal.py::test_hertz_half_width_against_the_peak_pressure",
             "tests/test_thermal.py::test_slowest_time_constant_of_two_nodes_by_hand",
             "tests/test_thermal.py::test_film_temperature_weights_the_films_by_their_powers",
             "tests/test_safety_inputs.py::test_the_documented_limits_themselves_are_accepted",
             "tests/test_root_finding.py")
# (id, bug, file, old, new); every ``old`` occurs exactly once in its file
MUTATIONS = [
    ("U1", "MSER: a minimiser at the half-way point taken as the end of the transient", SS,
     "return d * batch, d < half", "return d * batch, d <= half"),
    ("U2", "Geyer: +gamma_0 for -gamma_0 in the asymptotic variance", SS,
     "var_as = max(-g[0] + 2.0", "var_as = max(g[0] + 2.0"),
    ("U3", "batch means: the batch means' standard deviation with n for n - 1", SS,
     "np.std(z, ddof=1) / math.sqrt(n_batches)", "np.std(z, ddof=0) / math.sqrt(n_batches)"),
    ("U4", "Geyer: the initial positive sequence without its monotone clipping", SS,
     "    pairs = np.minimum.accumulate(pairs)  # initial monotone sequence\n", ""),
    ("U5", "guarded error: the smaller of Geyer and batch means", SS, "        se = max(se, bm)",
     "        se = min(se, bm)"),
    ("U6", "start: the inner ring's velocity scaled with the rollers and cage", ST,
     "    out[n + 3:2 * n] *= factor", "    out[n:2 * n] *= factor"),
    ("U7", "start: the implied speed error absolute (rad/s), not relative", ST,
     "    return abs(torque) / slope / speed", "    return abs(torque) / slope"),
    ("U8", "start: Illinois halves the fresh end's weight instead of the stale one's", ST,
     "                        lo = (0.5 * lo[0], lo[1], lo[2])\n                    side = -1",
     "                        hi = (0.5 * hi[0], hi[1], hi[2])\n                    side = -1"),
    ("U9", "start: the torque-speed slope with its sign reversed", ST,
     "slope = (lo[0] - hi[0]) / (hi[1] - lo[1])", "slope = (hi[0] - lo[0]) / (hi[1] - lo[1])"),
    ("U10", "moving band: 3/4 for 3/2 (the mean rise inverted)", TH,
     "    return 1.5 * length * conductivity", "    return 0.75 * length * conductivity"),
    ("U11", "Blok partition: the speeds without their square roots", TH,
     "    a = effusivity_1 * math.sqrt(max(speed_1, 0.0))", "    a = effusivity_1 * max(speed_1, 0.0)"),
    ("U12", "fin: the infinite fin's conductance (tanh mL dropped)", TH,
     "conductivity * area) * math.tanh(m * length)", "conductivity * area)"),
    ("U13", "Hertz half-width with 8 w R for 4 w R (E' mistaken for E*)", TH,
     "math.sqrt(4.0 * load / length * radius_x", "math.sqrt(8.0 * load / length * radius_x"),
    ("U14", "cylinder wall: pi k L for 2 pi k L", TH, "/ (2.0 * math.pi * conductivity * length)",
     "/ (math.pi * conductivity * length)"),
    ("U15", "Brent: the step-acceptance bound without its - tol", RF,
     "3.0 * abs(half_bracket) - half_tol", "3.0 * abs(half_bracket)"),
    ("U16", "Brent: a short interpolation step also replaces the step before", RF,
     "step_old, step = step, trial", "step_old = step = trial"),
    ("U17", "Brent: the far end kept when both ends are equally good", RF,
     "if abs(f_far) < abs(f_now):", "if abs(f_far) <= abs(f_now):"),
    ("U18", "Brent: the tolerance at the previous estimate", RF,
     "half_tol = 0.5 * (xtol + rtol * abs(x_now))", "half_tol = 0.5 * (xtol + rtol * abs(x_old))"),
    ("U19", "range analysis: the optimal level the largest k_i when minimising", OR,
     "best = int(np.nanargmin(ka) if minimize else np.nanargmax(ka))",
     "best = int(np.nanargmax(ka) if minimize else np.nanargmin(ka))"),
    ("U20", "range analysis: factors ordered by increasing range", OR,
     "sorted(factors, key=lambda f: -f.R)", "sorted(factors, key=lambda f: f.R)"),
    ("U21", "level means: failed runs (NaN) averaged in", OR,
     "sel = np.array([xi == level for xi in x], dtype=bool) & np.isfinite(y)",
     "sel = np.array([xi == level for xi in x], dtype=bool)"),
    ("U22", "uncertainty: a scale factor taken as the value itself", UQ,
     "value = float(v) * float(_field_value(base, t)) if p.kind == \"scale\" else float(v)", "value = float(v)"),
    ("U23", "optimum probability: a tie gives every tied pair a whole win", UQ,
     "wins[best] += 1.0 / best.sum()", "wins[best] += 1.0"),
    ("U24", "film temperature: the pocket and guide powers swapped as weights", TC,
     "return (w_p * t_pocket + w_g * t_guide) / (w_p + w_g)", "return (w_g * t_pocket + w_p * t_guide) / (w_p + w_g)"),
    ("U25", "thermal time constant: the fastest mode for the slowest", TC,
     "return float(1.0 / np.min(lam.real))", "return float(1.0 / np.max(lam.real))"),
    ("U26", "eq. 14 from the sensors with the roller diameter for its radius", SE,
     "    r = 0.5 * params.geometry.roller_diameter", "    r = params.geometry.roller_diameter"),
    ("U27", "eq. 17 from the sensors with the land at rest under inner guidance", SE,
     "w_land = v[:, 0, OMEGA] if params.guide.guidance == \"inner\" else 0.0", "w_land = 0.0"),
    ("U28", "eq. 15 outer from the sensors with the inner raceway's slip", SE,
     "np.abs(race_out[:, z:2 * z] * u[:, z:2 * z])", "np.abs(race_out[:, z:2 * z] * u[:, 0:z])"),
    ("U29", "sampling error: von Neumann's estimator without its factor 2", SE,
     "/ (2.0 * (n - 1)) / n", "/ (n - 1) / n"),
    ("U30", "input check: the step study's largest step itself refused", CH,
     "if step > ACCURATE_STEP and not", "if step >= ACCURATE_STEP and not"),
    ("U31", "result check: only a positive energy residual flagged", CH,
     "if abs(res) > MAX_ENERGY_RESIDUAL", "if res > MAX_ENERGY_RESIDUAL"),
    ("U32", "input check: the largest load itself refused", CH,
     "if op.radial_load > MAX_LOAD_N", "if op.radial_load >= MAX_LOAD_N"),
    ("U33", "input check: a recording period equal to the step refused", CH, "if rp < step:", "if rp <= step:"),
]


def _caught(r: subprocess.CompletedProcess) -> bool:
    """A failing test run; exit code 5 (nothing collected) is no test at all."""
    return r.returncode not in (0, 5)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--clone", type=Path, required=True, help="scratch directory to create (must not exist)")
    ap.add_argument("--out", type=Path, required=True, help="CSV file to write")
    a = ap.parse_args(argv)
    if a.clone.exists():
        print(f"--clone {a.clone} exists; give a new directory", file=sys.stderr)
        return 2
    py = make_clone(a.clone)
    pytest = [py, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
    deselect = [f"--deselect={t}" for t in NEW_TESTS]
    rows = []
    for mid, desc, path, old, new in MUTATIONS:
        _sh(["git", "checkout", "-q", "--", "."], a.clone)
        _apply(a.clone, [(path, old, new)])
        before = _sh([*pytest, "-x", *deselect, TESTS[path]], a.clone)
        after = _sh([*pytest, TESTS[path]], a.clone)
        failing = sorted({ln.split(" ")[1].split("[")[0] for ln in after.stdout.splitlines()
                          if ln.startswith("FAILED ")})
        rows.append({"id": mid, "module": path, "bug": desc, "caught_before": _caught(before),
                     "caught_after": _caught(after), "tests_failing": "; ".join(failing)})
        print(mid, "before:", "caught" if rows[-1]["caught_before"] else "not caught",
              "after:", "caught" if rows[-1]["caught_after"] else "not caught", flush=True)
    _sh(["git", "checkout", "-q", "--", "."], a.clone)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    with a.out.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"written {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
