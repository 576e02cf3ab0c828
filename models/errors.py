"""The errors of the package, in one hierarchy.

Every error the package raises on purpose derives from :class:`VpocketCrbError`. Two families:

* :class:`ParameterError` (also a ``ValueError``): an input that cannot be used -- a parameter, a
  run option, an output path, a study folder, a scheduler address. The commands report it with
  exit code 2 before any work; ``key`` names the offending input where one is known.
* :class:`RunFailure` (also a ``RuntimeError``): a run of admissible inputs that left the physical
  range. ``time``, ``body`` and ``contact`` say where, where known; the message names them too.
"""

from __future__ import annotations


class VpocketCrbError(Exception):
    """Base of every error the package raises on purpose."""


class ParameterError(VpocketCrbError, ValueError):
    """An input is outside its allowed range or cannot be used (the message names it).

    Parameters
    ----------
    message : str
        What is wrong and what is admissible.
    key : str, optional
        The offending input (a parameter key such as ``"geometry.cage_width"`` or an option such as
        ``"--out"``), where one is known.
    """

    def __init__(self, message: str = "", key: str | None = None) -> None:
        super().__init__(message)
        self.key = key


class RunOptionError(ParameterError):
    """A run option is unknown or out of range (the message names it and where it came from)."""


class OutputPathError(ParameterError):
    """An output path this program must not write to (the message names the option and why)."""


class FolderLockedError(OutputPathError):
    """Another live process holds the folder's lock."""


class StudyConflictError(ParameterError):
    """The output folder holds a finished case computed with other options (the message names them)."""


class SchedulerError(ParameterError):
    """The Dask scheduler given could not be reached."""


class RunFolderError(ParameterError):
    """A saved run folder (or a window of it) that cannot be drawn: missing, incomplete or unreadable
    files, arrays of the wrong shape, or an empty time window."""


class RunFailure(VpocketCrbError, RuntimeError):
    """A run left the physical range.

    Parameters
    ----------
    message : str
        What happened, naming time, body and contact where known.
    time : float, optional
        Simulated time / s of the failure.
    body : str, optional
        The body where it showed (``"roller 3"``, ``"cage"``).
    contact : str, optional
        The contact where it showed (``"pocket wall"``, ...).
    """

    def __init__(self, message: str = "", time: float | None = None, body: str | None = None,
                 contact: str | None = None) -> None:
        super().__init__(message)
        self.time = time
        self.body = body
        self.contact = contact


class DivergenceError(RunFailure):
    """The Exudyn model's state left the physical range; the message names time, body and contact."""


class OdeDivergenceError(DivergenceError):
    """The ODE twin's state left the physical range; the message names time, body and contact."""
