"""The command-line programs; each module has ``main(argv) -> int`` (0 a good result, 1 a run that failed,
2 bad input, 3 a result that is not good: docs/input_checks.md).

This package's own module holds what every subcommand shares: its name (:func:`prog`), the options a user
gave (:func:`given`) and the report of a case's status (:func:`report_status`).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any


def prog(name: str) -> str:
    """The name a subcommand gives itself in its usage, examples and messages: ``vpocket-crb NAME``,
    whether it runs as ``vpocket-crb NAME``, ``python -m vpocket_crb NAME`` or ``python scripts/...``."""
    return f"vpocket-crb {name}"


def given(a: argparse.Namespace, targets: Mapping[str, str]) -> dict[str, Any]:
    """The options the user gave, under the names they set: ``{target: value}`` for every ``option ->
    target`` of ``targets`` whose value in ``a`` is not None (an explicit zero is kept), in the order of
    ``targets``. The one builder of parameter overrides and run options from the command line."""
    return {target: getattr(a, option) for option, target in targets.items() if getattr(a, option) is not None}


#: Set this environment variable to see the traceback of an unexpected failure instead of its message.
TRACEBACK_ENV = "VPOCKET_CRB_TRACEBACK"


def traceback_wanted() -> bool:
    """True when the user asked for tracebacks (``VPOCKET_CRB_TRACEBACK`` set): re-raise, do not report."""
    import os

    return bool(os.environ.get(TRACEBACK_ENV))


def unexpected_failure(name: str, what: str, exc: BaseException,
                       suffix: str = f" (set {TRACEBACK_ENV}=1 for details)") -> int:
    """Report a failure no input check foresaw as one line on stderr, never a traceback; return exit code 1.

    Parameters
    ----------
    name : str
        The subcommand's name as :func:`prog` gives it.
    what : str
        What failed (e.g. ``"the benchmark failed"``).
    exc : BaseException
        The exception, named with its type.
    suffix : str
        Appended to the message (the hint on tracebacks by default).
    """
    print(f"{name}: {what}: {type(exc).__name__}: {exc}{suffix}", file=sys.stderr)
    return 1


def report_status(summary: dict, out: Path, name: str = "case") -> int:
    """Print the summary's warnings on stderr (as subcommand ``name``) and return the exit code of its
    ``status``: 0 for a good result, 3 for one that is not."""
    PROG = prog(name)
    from vpocket_crb.models.params.checks import EXIT_GOOD, EXIT_WARNING, STATUS_GOOD

    for w in summary["warnings"]:
        print(f"{PROG}: warning: {w}", file=sys.stderr)
    if summary["status"] == STATUS_GOOD:
        return EXIT_GOOD
    print(f"{PROG}: the result in {out} is NOT a good result (\"status\": \"{summary['status']}\" in its "
          f"summary.json; exit code {EXIT_WARNING})", file=sys.stderr)
    return EXIT_WARNING
