#!/usr/bin/env python3
"""Render docs/model.md §10.4 (the cost table and the figures its prose quotes) and the figures
README.md quotes from the committed benchmark files.

    python scripts/benchmark.py --out out/benchmark
    cp out/benchmark/benchmark.json docs/data/benchmark.json   # the earlier one to benchmark_before.json
    python scripts/benchmark.py --kernel-parts --out out/kernel_parts  # kernel_parts.json likewise
    python scripts/cost_doc.py            # rewrite the section
    python scripts/cost_doc.py --check    # exit 1 if a page is not what the files give
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from vpocket_crb.benchmarks.cost_doc import render_bench_values, render_cost_doc
from vpocket_crb.models.output.safe_io import update_generated_pages


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", type=Path, default=Path("docs/data"))
    ap.add_argument("--page", type=Path, default=Path("docs/model.md"))
    ap.add_argument("--readme", type=Path, default=Path("README.md"))
    ap.add_argument("--check", action="store_true", help="exit 1 if a page is not current")
    a = ap.parse_args(argv)
    files = [a.data / "benchmark_before.json", a.data / "benchmark.json", a.data / "kernel_parts.json", a.page,
             a.readme]
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        print(f"cost_doc.py: error: missing {', '.join(missing)}", file=sys.stderr)
        return 2
    before, after, parts = (json.loads(f.read_text(encoding="utf-8")) for f in files[:3])
    page, readme = (p.read_text(encoding="utf-8") for p in (a.page, a.readme))
    return update_generated_pages({a.page: render_cost_doc(page, before, after, parts),
                                   a.readme: render_bench_values(readme, after)}, a.check, "scripts/cost_doc.py")


if __name__ == "__main__":
    sys.exit(main())
