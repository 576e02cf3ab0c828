"""Ctrl-C and SIGTERM for the commands: a clean stop, never inside a compiled callback.

An interrupt raised while Exudyn runs a Python user function is caught by Exudyn, which
prints an error of its own and leaves its solver in an undefined state.  The commands
therefore install :func:`install`: SIGINT and SIGTERM raise :class:`Interrupted` at once,
except inside :func:`deferred` (around a solver run), where they are only recorded and
raised by :func:`check`, which the run calls between its chunks of integration.
Library use without :func:`install` keeps Python's default behaviour.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from typing import Any

_state: dict[str, Any] = {"installed": False, "defer": 0, "pending": None}


class Interrupted(KeyboardInterrupt):
    """The user interrupted the run (Ctrl-C, SIGTERM); ``exit_code`` is 128 + the signal number."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.exit_code = 128 + signum


def _handler(signum: int, frame: object) -> None:  # noqa: ARG001 - signal handler signature
    if _state["defer"]:
        _state["pending"] = signum
        return
    raise Interrupted(signum)


def install() -> None:
    """Handle SIGINT and SIGTERM as described in the module docstring (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        return
    signal.signal(signal.SIGINT, _handler)
    signal.signal(signal.SIGTERM, _handler)
    _state["installed"] = True


def check() -> None:
    """Raise :class:`Interrupted` if an interrupt arrived inside :func:`deferred`."""
    signum = _state["pending"]
    if signum is not None:
        _state["pending"] = None
        raise Interrupted(signum)


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """Record interrupts instead of raising them (for code that may run inside a solver); raise a
    recorded one on leaving.

    Yields
    ------
    None
        Nothing; the context runs with interrupts deferred (nested contexts raise on leaving the outermost).

    Raises
    ------
    Interrupted
        On leaving the outermost context, if an interrupt arrived inside it.
    """
    _state["defer"] += 1
    try:
        yield
    finally:
        _state["defer"] -= 1
    if not _state["defer"]:
        check()
