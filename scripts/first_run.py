#!/usr/bin/env python3
"""Measure the default case as a new user first runs it: an empty numba cache and no Python bytecode
cache (as in a fresh clone), then the same command again on the warm caches.

    python scripts/first_run.py --out out/first_run              # measure, write first_run.json there
    cp out/first_run/first_run.json docs/data/first_run.json
    python scripts/first_run.py --render                          # README's first-run figures from it
    python scripts/first_run.py --check                           # exit 1 if README is not what it gives

Each run is the README's command (``python scripts/run_case.py``) in a child process with
``NUMBA_CACHE_DIR`` and ``PYTHONPYCACHEPREFIX`` set to new empty folders for the first run and kept for
the warm runs; the file holds each run's wall and CPU time, the case's own split of its wall time
(``wall_parts_s`` of summary.json) and the machine's load average before each run.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from vpocket_crb.models.output.safe_io import atomic_write_text, update_generated_pages

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "first_run.json"
README = ROOT / "README.md"
MARKER = re.compile(r"<!-- first:([a-z_]+) -->.*?<!-- /first -->", re.S)


def one_run(out: Path, caches: Path) -> dict:
    """The README's default-case command once, with the numba and bytecode caches in ``caches``."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(caches / "numba"), PYTHONPYCACHEPREFIX=str(caches / "pyc"))
    load = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "run_case.py"), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, cwd=ROOT, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise RuntimeError(f"run_case exited {r.returncode}: {r.stderr[-2000:]}")
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    return {"wall_s": wall, "cpu_s": (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime),
            "load_average_1min_before": load, "case_wall_s": s["wall_s"], "case_wall_parts_s": s["wall_parts_s"],
            "balanced_start_wall_s": s["start"]["wall_s"]}


def measure(out: Path, warm_runs: int) -> dict:
    """A first run on empty caches, then ``warm_runs`` runs on the caches it filled."""
    with tempfile.TemporaryDirectory(prefix="first-run-caches-") as caches:
        first = one_run(out / "first", Path(caches))
        warm = [one_run(out / f"warm_{k + 1}", Path(caches)) for k in range(warm_runs)]
    return {"command": "python scripts/run_case.py", "machine": {"cpus": os.cpu_count(),
                                                                 "python": platform.python_version()},
            "first": first, "warm": warm, "warm_best_wall_s": min(w["wall_s"] for w in warm)}


def render(readme: str, data: dict) -> str:
    """README with every ``<!-- first:NAME -->…<!-- /first -->`` marker filled from ``data``."""
    vals = {"first_s": f"{data['first']['wall_s']:.0f}",
            "first_cpu_s": f"{data['first']['cpu_s']:.0f}",
            "warm_s": f"{data['warm_best_wall_s']:.1f}"}

    def rep(m: re.Match[str]) -> str:
        if m.group(1) not in vals:
            raise KeyError(f"no first-run value {m.group(1)!r} for a first marker")
        return f"<!-- first:{m.group(1)} -->{vals[m.group(1)]}<!-- /first -->"
    return MARKER.sub(rep, readme)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="first_run.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--out", type=Path, help="measure; a new folder for the runs and first_run.json")
    mode.add_argument("--render", action="store_true", help="rewrite README's first-run figures from the data")
    mode.add_argument("--check", action="store_true", help="exit 1 if README is not what the data give")
    ap.add_argument("--warm-runs", type=int, default=2, help="warm runs after the first [2]")
    ap.add_argument("--data", type=Path, default=DATA, help="the committed measurement [docs/data/first_run.json]")
    a = ap.parse_args(argv)
    if a.out is not None:
        if a.warm_runs < 1:
            ap.error("--warm-runs must be at least 1")
        if a.out.exists():
            ap.error(f"--out {a.out} exists: give a new folder")
        a.out.mkdir(parents=True)
        try:
            result = measure(a.out, a.warm_runs)
        except (RuntimeError, OSError) as exc:
            shutil.rmtree(a.out)  # the folder this run created, with its partial runs: nothing half-written
            print(f"first_run.py: error: {exc}", file=sys.stderr)
            return 1
        atomic_write_text(a.out / "first_run.json", json.dumps(result, indent=2) + "\n")
        print(f"first run {result['first']['wall_s']:.1f} s wall ({result['first']['cpu_s']:.1f} s CPU), "
              f"warm {result['warm_best_wall_s']:.1f} s; written {a.out / 'first_run.json'}")
        return 0
    if not a.data.is_file():
        print(f"first_run.py: error: missing {a.data}", file=sys.stderr)
        return 2
    data = json.loads(a.data.read_text(encoding="utf-8"))
    return update_generated_pages({README: render(README.read_text(encoding="utf-8"), data)}, a.check,
                                  "scripts/first_run.py --render")


if __name__ == "__main__":
    sys.exit(main())
