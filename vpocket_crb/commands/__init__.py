"""The command-line programs; each module has ``main(argv) -> int`` (0 a good result, 1 a run that failed,
2 bad input, 3 a result that is not good: docs/input_checks.md).

This package's own module holds what every subcommand shares: its name (:func:`prog`) and the report of
a case's status (:func:`report_status`).
"""

from __future__ import annotations

import sys
from pathlib import Path


def prog(name: str) -> str:
    """The name a subcommand gives itself in its usage, examples and messages: ``vpocket-crb NAME``,
    whether it runs as ``vpocket-crb NAME``, ``python -m vpocket_crb NAME`` or ``python scripts/...``."""
    return f"vpocket-crb {name}"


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
