"""The package's own namespace: the entry points a script uses, each the object its module defines,
loaded on first use (``import vpocket_crb`` alone loads neither Exudyn nor numba)."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

import vpocket_crb


@pytest.mark.parametrize("name", [n for n in vpocket_crb.__all__ if n != "__version__"])
def test_each_export_is_its_modules_object(name):
    module = importlib.import_module(vpocket_crb._EXPORTS[name])
    assert getattr(vpocket_crb, name) is getattr(module, name)
    assert name in dir(vpocket_crb)


def test_docstring_table_lists_every_export():
    doc = vpocket_crb.__doc__
    missing = [n for n in vpocket_crb._EXPORTS if f"``{n}``" not in doc and n not in doc]
    assert not missing, missing


def test_unknown_name_raises_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'run_cases'"):
        vpocket_crb.run_cases  # noqa: B018


def test_import_is_cheap():
    code = "import sys, vpocket_crb; print(sorted(m for m in ('exudyn', 'numba', 'scipy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60)
    assert out.stdout.strip() == "[]"
