"""The committed bands of the thermal studies (``vpocket-crb band --thermal``): their file names under docs/data
and the cell in which the pages show one output of a band (docs/thermal.md §7.2, §7.3).  Light on purpose: no
dynamics or network is imported, so the page scripts can use it."""

from __future__ import annotations

from typing import Any

#: The oil flow / (L/min) that a band's file name leaves out.
NAMED_WITHOUT_FLOW = 1.0


def band_file_stem(variant: str, speed_rpm: float, load_N: float, flow_l_min: float) -> str:
    """``band_thermal[_<variant>]_<speed>rpm_<load>N[_<flow>Lmin]``: the stem of a band's ``.json`` and ``.csv``.

    Parameters
    ----------
    variant : str
        What sets the band apart from the V 40/50 pocket with the traction curve: ``""``, ``"arc"`` (the arc
        pocket) or ``"eyring"`` (the rheological traction law).
    speed_rpm : float
        Inner ring speed / (r/min).
    load_N : float
        Radial load / N.
    flow_l_min : float
        Oil flow / (L/min); 1 L/min (:data:`NAMED_WITHOUT_FLOW`) is not written.

    Returns
    -------
    str
        The stem, e.g. ``band_thermal_24000rpm_100N`` or ``band_thermal_eyring_24000rpm_700N_0.5Lmin``.
    """
    head = "band_thermal" + (f"_{variant}" if variant else "")
    tail = "" if flow_l_min == NAMED_WITHOUT_FLOW else f"_{flow_l_min:g}Lmin"
    return f"{head}_{speed_rpm:.0f}rpm_{load_N:.0f}N{tail}"


def band_cell(output: dict[str, Any], fmt: str, se: float | None = None, se_fmt: str = ".2f") -> str:
    """One output of a band as the pages show it: ``nominal [± se] (p05 – p50 – p95)``.

    Parameters
    ----------
    output : dict
        The output's entry in ``band.json`` (``nominal``, ``p05``, ``p50``, ``p95``).
    fmt : str
        Format of the values, e.g. ``".1f"``.
    se : float, optional
        The nominal's statistical error, shown after it when given.
    se_fmt : str
        Format of the error.

    Returns
    -------
    str
        The cell's text.
    """
    nominal = f"{output['nominal']:{fmt}}" + ("" if se is None else f" ± {se:{se_fmt}}")
    return f"{nominal} ({output['p05']:{fmt}} – {output['p50']:{fmt}} – {output['p95']:{fmt}})"
