"""Where a result came from: the ``provenance`` record stored in summary.json, beside every study CSV
and in benchmark.json."""

from __future__ import annotations

import dataclasses
import platform
import subprocess
from collections.abc import Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

_LIBRARIES = ("exudyn", "numba", "numpy", "scipy")
_SOURCE_ROOT = Path(__file__).resolve().parents[2]  # the checkout, for an editable or source-tree run


def provenance(run_options: Mapping[str, Any] | None = None, params: Any = None) -> dict[str, Any]:
    """A JSON-ready record of the software and inputs behind a result.

    Parameters
    ----------
    run_options : mapping, optional
        The run options (step / s, t_end / s, engine, ...) as resolved for the run.
    params : BearingParams, optional
        The full resolved parameter set (SI); stored with :meth:`BearingParams.to_dict`.

    Returns
    -------
    dict
        ``package`` (name, version), ``git`` (``commit`` and ``dirty`` when the package runs from a git
        checkout and git is on the path, else ``None``), ``python`` and ``platform``, ``libraries``
        (versions of Exudyn, numba, numpy, scipy; ``None`` for one not installed), ``run_options`` and
        ``parameters``.

    Examples
    --------
    >>> rec = provenance({"step": 2e-6})
    >>> rec["package"]["name"], rec["run_options"], rec["parameters"]
    ('vpocket-crb', {'step': 2e-06}, None)
    >>> sorted(rec["libraries"])
    ['exudyn', 'numba', 'numpy', 'scipy']
    """
    from vpocket_crb import __version__

    if params is not None and dataclasses.is_dataclass(params):
        params = params.to_dict() if hasattr(params, "to_dict") else dataclasses.asdict(params)
    return {
        "package": {"name": "vpocket-crb", "version": __version__},
        "git": _git_state(_SOURCE_ROOT),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "libraries": {name: _version(name) for name in _LIBRARIES},
        "run_options": _plain(dict(run_options)) if run_options is not None else None,
        "parameters": _plain(params),
    }


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def _git_state(root: Path) -> dict[str, Any] | None:
    """Commit and dirty flag of the checkout holding ``root``; None outside a checkout or without git."""
    if not (root / ".git").exists():  # an installed wheel: no checkout to describe
        return None
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=10, check=True).stdout.strip()
        status = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                                capture_output=True, text=True, timeout=10, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": commit, "dirty": bool(status.strip())}


def _plain(obj: Any) -> Any:
    """Plain JSON types (tuples -> lists, numpy scalars -> Python numbers)."""
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return obj.item()
    return obj
