"""The examples in the docstrings of the public API run as tests (``python -m pytest`` runs them).

The modules are imported under their installed names (``vpocket_crb.models...``) and their doctests run
with :mod:`doctest`; pytest's ``--doctest-modules`` would import the source folders ``models/`` and
``contact_callbacks/`` a second time under their folder names.
"""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = (
    "vpocket_crb.contact_callbacks.laws",
    "vpocket_crb.models.params.checks",
    "vpocket_crb.models.params.defaults",
    "vpocket_crb.models.params.derived",
    "vpocket_crb.models.studies.orthogonal",
    "vpocket_crb.models.run.provenance",
    "vpocket_crb.models.studies.study",
)


def _examples():
    finder = doctest.DocTestFinder()
    for name in MODULES:
        for test in finder.find(importlib.import_module(name)):
            if test.examples:
                yield pytest.param(test, id=test.name)


@pytest.mark.parametrize("test", list(_examples()))
def test_docstring_examples(test):
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{test.name}: {result.failed} of {result.attempted} examples failed"


def test_every_listed_module_has_examples():
    have = {t.values[0].name.rsplit(".", 1)[0] for t in _examples()}
    for name in MODULES:
        assert any(h == name or h.startswith(name + ".") for h in have), name
