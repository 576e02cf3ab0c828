#!/usr/bin/env python3
"""Operating characteristics of the stable stage's stationarity test on signals with a known answer.

    python scripts/stationarity_check.py --out docs/data/stationarity_check.json

Synthetic records at the default recording period (100 us), seeded, about a minute:

* false alarms: the fraction of stationary AR(1) windows (several phi and lengths, 1000 each) whose
  linear trend exceeds ``Z_TREND`` standard errors (models.analysis.stable_stage.window_mean), and the ratio of the
  drift-covering error to the stationary one;
* power of the engine comparison: the median |z| of the difference of two independent stationary
  windows scaled by their combined drift-covering errors (0.674 for exact errors);
* a slow exponential drift: both signals relax by 10 % with T = 0.1 s under AR(1) noise, checked every
  5 ms as the run loop does; per seed the first accepted window and its exact window-mean error, for the
  criterion and for the former rule (MSER-5 window, stationary standard errors within the tolerance, no
  trend test, no continuation).

The output file must not exist unless ``--force`` is given.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
from scipy.signal import lfilter

DT = 1.0e-4  # s, the default recording period
AR1_CASES = ((0.5, 1000), (0.9, 2000), (0.9, 10000), (0.99, 5000))  # (phi, observations)
TRIALS = 1000
DRIFT_T, DRIFT_AMP, TOL = 0.1, 0.1, 0.01  # s, relative amplitude, convergence tolerance
CHECK = 50  # observations between checks (5 ms)


def ar1(n: int, phi: float, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Stationary AR(1) series with marginal standard deviation sigma."""
    e = rng.normal(0.0, sigma * math.sqrt(1.0 - phi * phi), n)
    x, _ = lfilter([1.0], [1.0, -phi], e, zi=[phi * rng.normal(0.0, sigma)])
    return x


def accumulate(power: np.ndarray, cage: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sample times, accumulators and cage angle whose interval means are ``power`` and ``cage``."""
    n = len(power)
    t = DT * np.arange(n + 1)
    acc = np.zeros((n + 1, 10))
    acc[1:, 1] = np.cumsum(power) * DT
    return t, acc, np.concatenate([[0.0], np.cumsum(cage) * DT])


def window_error(t0: float, t1: float) -> float:
    """Exact relative error of the window mean of 1 - A e^(-t/T) against its limit."""
    return DRIFT_AMP * DRIFT_T * (math.exp(-t0 / DRIFT_T) - math.exp(-t1 / DRIFT_T)) / (t1 - t0)


def main(argv: list[str] | None = None) -> int:
    from vpocket_crb.models.analysis import stable_stage as ss
    from vpocket_crb.models.output.safe_io import atomic_write_text, strict_json
    from vpocket_crb.models.run.provenance import provenance

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="JSON file to write")
    ap.add_argument("--force", action="store_true", help="replace an existing --out")
    a = ap.parse_args(argv)
    if a.out.exists() and not a.force:
        print(f"stationarity_check: {a.out} exists (use --force to replace it)", file=sys.stderr)
        return 2
    if not a.out.parent.is_dir():
        print(f"stationarity_check: folder {a.out.parent} does not exist", file=sys.stderr)
        return 2
    rng = np.random.default_rng(2026)
    alarms = []
    for phi, n in AR1_CASES:
        w = [ss.window_mean(ar1(n, phi, 1.0, rng)) for _ in range(TRIALS)]
        z = np.array([x.z_trend for x in w])
        ratio = np.array([x.se / x.se_stationary for x in w])
        alarms.append({"phi": phi, "observations": n, "false_alarm": float(np.mean(np.abs(z) > ss.Z_TREND)),
                       "sd_z": float(np.std(z)), "median_se_ratio": float(np.median(ratio)),
                       "rms_se_ratio": float(np.sqrt(np.mean(ratio ** 2)))})
    zs, zs_exact = [], []
    for _ in range(TRIALS):
        x, y = ss.window_mean(ar1(2000, 0.9, 1.0, rng)), ss.window_mean(ar1(2000, 0.9, 1.0, rng))
        zs.append(abs(x.mean - y.mean) / math.hypot(x.se, y.se))
        zs_exact.append(abs(x.mean - y.mean) / math.hypot(x.se_stationary, y.se_stationary))
    drift = []
    for seed in range(5):
        r = np.random.default_rng(seed)
        n = 10_000
        tk = DT * (np.arange(n) + 0.5)
        decay = 1.0 - DRIFT_AMP * np.exp(-tk / DRIFT_T)
        power, cage = 500.0 * decay + ar1(n, 0.8, 60.0, r), 120.0 * decay + ar1(n, 0.95, 0.5, r)
        t, acc, theta = accumulate(power, cage)
        new = former = None
        for m in range(int(ss.MIN_WINDOW / DT), n + 1, CHECK):
            s = ss.analyse(t[:m + 1], acc[:m + 1], theta[:m + 1], tol=TOL)
            if new is None and s.converged:
                new = s
            if former is None and (s.transient_end_seen and s.t1 - s.t0 >= ss.MIN_WINDOW
                                   and ss.guarded_se(power[s.i0:m])[1] <= TOL * 500.0
                                   and ss.guarded_se(cage[s.i0:m])[1] <= TOL * 120.0):
                former = s
        drift.append({"seed": seed,
                      "criterion": None if new is None else {"window_s": [new.t0, new.t1],
                                                             "mean_error": window_error(new.t0, new.t1)},
                      "former_rule": None if former is None else {"window_s": [former.t0, former.t1],
                                                                  "mean_error": window_error(former.t0, former.t1)}})
    out = {"command": "python scripts/stationarity_check.py " + " ".join(argv or sys.argv[1:]),
           "z_trend_limit": ss.Z_TREND, "trials": TRIALS, "false_alarms": alarms,
           "engine_comparison_null": {"phi": 0.9, "observations": 2000,
                                      "median_abs_z_covering_se": float(np.median(zs)),
                                      "median_abs_z_stationary_se": float(np.median(zs_exact)),
                                      "fraction_beyond_3": float(np.mean(np.array(zs) > 3.0))},
           "exponential_drift": {"T_s": DRIFT_T, "amplitude": DRIFT_AMP, "tol": TOL, "runs": drift},
           "provenance": provenance({})}
    atomic_write_text(a.out, strict_json(out) + "\n")
    print(strict_json({k: out[k] for k in ("false_alarms", "engine_comparison_null")}), file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
