"""Units and sources live beside each parameter (field metadata); docs/parameters.md is generated from them
and the committed file is the generated one."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

from vpocket_crb.models.params.derived import Derived
from vpocket_crb.models.params.parameters import _GROUPS, Material

ROOT = Path(__file__).resolve().parents[1]


def test_every_parameter_field_has_unit_and_source():
    for cls in (*_GROUPS.values(), Material):
        for f in dataclasses.fields(cls):
            if dataclasses.is_dataclass(f.type) or f.name in ("rings", "rollers", "cage"):
                assert f.metadata.get("source"), f"{cls.__name__}.{f.name}"
                continue
            assert f.metadata.get("unit") and f.metadata.get("source"), f"{cls.__name__}.{f.name}"
    for f in dataclasses.fields(Derived):
        assert f.metadata.get("unit") and f.metadata.get("formula"), f"Derived.{f.name}"


def test_committed_table_is_the_generated_one():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "parameter_table.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr + r.stdout
