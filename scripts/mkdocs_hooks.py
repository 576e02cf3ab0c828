"""MkDocs hook (mkdocs.yml): the API reference, without copies of the sources under docs/.

(The tutorial's notebooks are docs/notebooks/*.ipynb, executed with their outputs by
``scripts/tutorial/make_notebooks.py --execute``; mkdocs-jupyter renders them.)

API reference: the package installs its top-level folders models/, contact_callbacks/ and
benchmarks/ under the one namespace vpocket_crb (pyproject.toml, package-dir).  mkdocstrings
reads the sources without importing them, so it needs that layout on disk: a tree of links,
``vpocket_crb/`` with the root package's files and the three folders, is its search path.

It lives in a temporary folder of links, removed when MkDocs shuts down.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from mkdocs.plugins import event_priority

ROOT = Path(__file__).resolve().parents[1]
SUBPACKAGES = ("models", "contact_callbacks", "benchmarks")
_trees: list[Path] = []


def _links() -> Path:
    """The temporary folder: vpocket_crb/ (the installed layout)."""
    if _trees:
        return _trees[-1]
    top = Path(tempfile.mkdtemp(prefix="vpocket_crb_site_"))
    pkg = top / "vpocket_crb"
    pkg.mkdir()
    for entry in (ROOT / "vpocket_crb").iterdir():
        if entry.name != "__pycache__":
            (pkg / entry.name).symlink_to(entry)
    for name in SUBPACKAGES:
        (pkg / name).symlink_to(ROOT / name)
    _trees.append(top)
    return top


@event_priority(100)
def on_config(config):  # noqa: ANN001, ANN201 - MkDocs' hook signature
    plugin = config.plugins.get("mkdocstrings")
    if plugin is not None:
        plugin.config.setdefault("handlers", {}).setdefault("python", {})["paths"] = [str(_links())]
    return config


def on_shutdown():  # noqa: ANN201
    while _trees:
        shutil.rmtree(_trees.pop(), ignore_errors=True)
