"""Progress bars (tqdm) of a run: simulated time against the run's end, on stderr."""

from __future__ import annotations

import sys

from tqdm import tqdm

# what a run's bar says when its stop test ended it before its time limit
STOPPED_EARLY = "stopped: stable stage converged"


def simulation_bar(t_end: float, enabled: bool, t_start: float = 0.0, desc: str = "simulated") -> tqdm:
    """A bar over simulated time in ms; ``bar.update(dt_ms)`` advances it, ``bar.close()`` ends the line.

    Parameters
    ----------
    t_end : float
        Simulated time at the end of the run / s.
    enabled : bool
        False gives a disabled bar (its methods do nothing), so callers need no branches.
    t_start : float
        Simulated time at which the run starts / s.
    desc : str
        Label in front of the bar.

    Returns
    -------
    tqdm
        The bar, in ms of simulated time.
    """
    return tqdm(total=round(t_end * 1e3, 6), initial=round(t_start * 1e3, 6), unit="ms", unit_scale=False,
                desc=desc, disable=not enabled, file=sys.stderr, mininterval=0.5, dynamic_ncols=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.1f} ms [{elapsed}<{remaining}]")


def finish_bar(bar: tqdm, reason: str) -> None:
    """End ``bar`` where the run ended: its total becomes the simulated time reached (100 %), and
    ``reason`` (e.g. "stable stage converged") follows the label, so that a run stopped early by its
    stable-stage criterion does not read as one that died part way.

    Parameters
    ----------
    bar : tqdm
        A bar of :func:`simulation_bar` (a disabled bar is left alone).
    reason : str
        Why the run ended before the bar's total.
    """
    if bar.disable:
        return
    bar.total = bar.n
    bar.set_description_str(f"{bar.desc}, {reason}", refresh=False)
    bar.refresh()
