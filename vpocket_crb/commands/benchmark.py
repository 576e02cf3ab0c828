#!/usr/bin/env python3
"""Speed benchmark: cost per step of the full model, its floors, the built-in-contact baseline
and the hand-written ODE, the end-to-end default case against the long reference, and the
full paper study (measured in the non-quick mode, estimated from per-case costs in both).

    vpocket-crb benchmark --out out/benchmark            # per-step rounds, default case, full study
    vpocket-crb benchmark --out out/benchmark --no-study # the same without the study run
    vpocket-crb benchmark --out out/benchmark --quick    # fewer, shorter rounds; no study run
    vpocket-crb benchmark --kernel-parts --out out/kernel_parts   # only the parts of an ODE evaluation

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
With --kernel-parts only the cost of each part of one evaluation of the ODE twin's right-hand side,
V and arc pocket, each part compiled into a loop of its own (benchmarks/kernel_parts.py; --steps
evaluations per round, best of --rounds [5]): DIR/kernel_parts.json and its table.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from vpocket_crb.benchmarks import suite
from vpocket_crb.commands import prog, traceback_wanted, unexpected_failure
from vpocket_crb.models.output.safe_io import LOCK_NAME
from vpocket_crb.models.params.parameters import ParameterError
from vpocket_crb.models.run.case import DEFAULT_STEP

PROG = prog("benchmark")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("out/benchmark"))
    ap.add_argument("--quick", action="store_true", help="fewer and shorter rounds, no study run")
    ap.add_argument("--no-study", action="store_true", help="do not run the full study (it is still estimated)")
    ap.add_argument("--steps", type=int, help="steps per round [20000, quick 5000]")
    ap.add_argument("--rounds", type=int, help="rounds of each variant [3, quick 2]")
    ap.add_argument("--step", type=float, default=DEFAULT_STEP)
    ap.add_argument("--kernel-parts", action="store_true",
                    help="only time the parts of an ODE evaluation (kernel_parts.json)")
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
        if traceback_wanted():
            raise
        return unexpected_failure(PROG, "the benchmark failed", exc)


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
    rounds = a.rounds if a.rounds is not None else (2 if a.quick else 5 if a.kernel_parts else 3)
    if not 100 <= n <= MAX_STEPS_PER_ROUND:
        raise ParameterError(f"--steps {n}: steps per round must lie in [100, {MAX_STEPS_PER_ROUND}]")
    if not 1 <= rounds <= MAX_ROUNDS:
        raise ParameterError(f"--rounds {rounds}: must lie in [1, {MAX_ROUNDS}]")
    check_run_options({"step": a.step, "t_end": 200 * a.step, "record_period": a.step, "start": "epicyclic",
                       "allow_coarse_step": True}, {"step": "--step", "t_end": "--step", "record_period": "--step"})
    out = check_output_folder(a.out, option="--out", kind="benchmark", replace=False)
    check_own_files(out, ["kernel_parts.json" if a.kernel_parts else "benchmark.json"])
    return n, rounds, out


def _run(a: argparse.Namespace, n: int, rounds: int) -> int:
    """The benchmark into the checked, locked folder ``a.out``; its table on stdout."""
    if a.kernel_parts:
        from vpocket_crb.benchmarks import cost_doc, kernel_parts

        print(cost_doc.parts_table(kernel_parts.run(a.out / "kernel_parts.json", n, rounds)))
        print(f"written {a.out / 'kernel_parts.json'}")
        return 0
    result = suite.run_benchmark(a.out, a.step, n, rounds, quick=a.quick, no_study=a.no_study)
    print(suite.report(result, a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
