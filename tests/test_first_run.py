"""scripts/first_run.py: README's first-run figures are those of the committed measurement, and the
renderer fills exactly its markers."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _module():
    spec = importlib.util.spec_from_file_location("first_run", ROOT / "scripts" / "first_run.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_readme_quotes_the_committed_measurement():
    assert _module().main(["--check"]) == 0, "run python scripts/first_run.py --render"


def test_markers_are_filled_from_the_data():
    fr = _module()
    data = {"first": {"wall_s": 21.46, "cpu_s": 30.2}, "warm_best_wall_s": 9.04}
    text = ("a <!-- first:first_s -->old<!-- /first --> b <!-- first:first_cpu_s -->x<!-- /first --> "
            "c <!-- first:warm_s -->—<!-- /first -->")
    assert fr.render(text, data) == ("a <!-- first:first_s -->21<!-- /first --> b <!-- first:first_cpu_s -->30"
                                     "<!-- /first --> c <!-- first:warm_s -->9.0<!-- /first -->")
