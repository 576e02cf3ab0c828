"""Orthogonal test design L16(4^2) and range analysis (the paper's section 3.4, Tables 4-6, Fig. 8).

The paper optimises the two wall angles of the V pocket, alpha and beta, each at the four levels of
Table 4 (40, 50, 60, 70 deg), with the orthogonal array L16(4^2).  With two four-level factors the
L16 array is simply the full 4 x 4 factorial: every (alpha, beta) pair once, 16 runs.  (The standard
L16(4^5) array holds up to five four-level factors; any two of its columns form the full factorial.)
The run order here is the paper's serial-number order of Tables 5 and 6: alpha slow, beta fast.

Range analysis (the usual "k / R" analysis of an orthogonal test): for each factor and each of its
levels, k_i is the mean response over the runs at that level; the range R = max k_i - min k_i ranks the
factors by influence (largest R first), and the optimal level is the one with the smallest k_i (the
response is a power loss, to be minimised).  Everything here is pure functions on lists / arrays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: Table 4 of the paper: levels 1..4 of both wall angles, deg.
PAPER_LEVELS_DEG: tuple[float, float, float, float] = (40.0, 50.0, 60.0, 70.0)

#: Level indices (0-based) of the 16 runs of L16(4^2), in the order of Tables 5/6 (first factor slow).
L16_4x2_INDEX: tuple[tuple[int, int], ...] = tuple((i, j) for i in range(4) for j in range(4))


def l16_design(levels_a: Sequence[float] = PAPER_LEVELS_DEG,
               levels_b: Sequence[float] = PAPER_LEVELS_DEG) -> list[tuple[float, float]]:
    """The 16 runs (a, b) of L16(4^2) for two four-level factors, in Table 5/6 order.

    With two four-level factors L16 is the full 4 x 4 factorial (see the module docstring).

    Parameters
    ----------
    levels_a, levels_b : sequence of float
        The four levels of each factor (the paper's wall angles / deg by default).

    Returns
    -------
    list of (float, float)
        The 16 runs, first factor varying slowest.

    Examples
    --------
    >>> runs = l16_design((1, 2, 3, 4), (10, 20, 30, 40))
    >>> runs[:5], len(runs), len(set(runs))
    ([(1, 10), (1, 20), (1, 30), (1, 40), (2, 10)], 16, 16)
    """
    la, lb = list(levels_a), list(levels_b)
    for name, lv in (("levels_a", la), ("levels_b", lb)):
        if len(lv) != 4:
            raise ValueError(f"{name} must hold 4 levels, got {len(lv)}")
        if len(set(lv)) != 4:
            raise ValueError(f"{name} must hold 4 distinct levels, got {lv}")
    return [(la[i], lb[j]) for i, j in L16_4x2_INDEX]


@dataclass(frozen=True)
class FactorRange:
    """Range analysis of one factor: k_i per level, range R, optimal level."""

    name: str
    levels: tuple[float, ...]
    k: tuple[float, ...]  # mean response at each level (k1..k4 of Tables 5/6)
    counts: tuple[int, ...]  # runs averaged in each k_i
    R: float  # max k - min k
    optimal_index: int  # index into levels of the best (min, or max if maximising) k
    optimal_level: float


@dataclass(frozen=True)
class RangeAnalysis:
    """Range analysis of an orthogonal test (one response)."""

    factors: tuple[FactorRange, ...]
    order: tuple[str, ...]  # factor names by decreasing R (most influential first)
    optimum: dict[str, float]  # optimal level of every factor
    best_run: int  # index of the run with the best single response
    best_value: float

    def factor(self, name: str) -> FactorRange:
        """The range analysis of one factor.

        Parameters
        ----------
        name : str
            The factor's name.

        Returns
        -------
        FactorRange
            Its levels, level means, counts, range R and optimal level.

        Raises
        ------
        KeyError
            If there is no factor of that name.
        """
        for f in self.factors:
            if f.name == name:
                return f
        raise KeyError(name)


def level_means(values: Sequence[float], response: Sequence[float], levels: Sequence[float] | None = None,
                skip_nan: bool = False) -> tuple[list[float], list[float], list[int]]:
    """(levels, k_i, counts): mean response at each level of one factor (Tables 5/6 analysis).

    ``values`` is the factor's level in each run.  ``levels`` fixes the level order (default: sorted
    distinct values).  NaN responses raise ValueError unless ``skip_nan``; a level left without any
    finite response then has k = NaN.

    Parameters
    ----------
    values : sequence of float
        The factor's level in each run (e.g. a wall angle / deg).
    response : sequence of float
        The response of each run (e.g. power loss / W).
    levels : sequence of float, optional
        Level order.
    skip_nan : bool
        Average the finite responses only.

    Returns
    -------
    levels : list of float
        The levels.
    k : list of float
        Mean response per level (unit of ``response``).
    counts : list of int
        Finite responses per level.

    Raises
    ------
    ValueError
        If the lengths differ, a value is not among ``levels``, or a response is not finite without ``skip_nan``.
    """
    x = list(values)
    y = np.asarray(response, dtype=float)
    if len(x) != len(y):
        raise ValueError(f"{len(x)} factor values but {len(y)} responses")
    if not skip_nan and not np.all(np.isfinite(y)):
        raise ValueError("response contains NaN / inf (failed runs); pass skip_nan=True to average the others")
    lv = sorted(set(x)) if levels is None else list(levels)
    unknown = set(x) - set(lv)
    if unknown:
        raise ValueError(f"factor values {sorted(unknown)} are not among the levels {lv}")
    k: list[float] = []
    counts: list[int] = []
    for level in lv:
        sel = np.array([xi == level for xi in x], dtype=bool) & np.isfinite(y)
        n = int(sel.sum())
        counts.append(n)
        k.append(float(np.mean(y[sel])) if n else math.nan)
    return lv, k, counts


def range_analysis(design: Sequence[Sequence[float]], response: Sequence[float],
                   names: Sequence[str] = ("alpha", "beta"), levels: Sequence[Sequence[float]] | None = None,
                   minimize: bool = True, skip_nan: bool = False) -> RangeAnalysis:
    """Range analysis of an orthogonal test, as applied to Tables 5 and 6.

    ``design``: one row per run, one column per factor (the factor's level value in that run);
    ``response``: one value per run (the power loss, W).  ``names`` labels the columns; ``levels``
    optionally fixes each factor's level order.  For each factor: k_i = mean response at level i,
    R = max k - min k, optimal level = argmin k (argmax if not ``minimize``).  Factors are ordered by
    decreasing R; ties keep the column order, and the first of equal k_i is taken as optimal.

    Parameters
    ----------
    design : sequence of sequence of float
        Factor levels per run (e.g. wall angles / deg).
    response : sequence of float
        Response per run (e.g. power loss / W).
    names : sequence of str
        Factor names.
    levels : sequence of sequence of float, optional
        Level order per factor.
    minimize : bool
        The best level has the smallest mean response.
    skip_nan : bool
        Average the finite responses only.

    Returns
    -------
    RangeAnalysis
        Per factor k_i and R (unit of ``response``), the order, the optimum and the best run.

    Raises
    ------
    ValueError
        If the design rows, levels or responses do not match, or a factor has no finite response.
    """
    rows = [list(r) for r in design]
    n_fac = len(names)
    if any(len(r) != n_fac for r in rows):
        raise ValueError(f"every design row must hold {n_fac} factor values ({list(names)})")
    if levels is not None and len(levels) != n_fac:
        raise ValueError(f"levels must give one level list per factor ({n_fac})")
    y = np.asarray(response, dtype=float)
    factors: list[FactorRange] = []
    for c, name in enumerate(names):
        lv, k, counts = level_means([r[c] for r in rows], y, None if levels is None else levels[c], skip_nan)
        ka = np.asarray(k, dtype=float)
        if np.all(np.isnan(ka)):
            raise ValueError(f"factor {name!r}: no finite response at any level")
        r_range = float(np.nanmax(ka) - np.nanmin(ka))
        best = int(np.nanargmin(ka) if minimize else np.nanargmax(ka))
        factors.append(FactorRange(name, tuple(lv), tuple(k), tuple(counts), r_range, best, lv[best]))
    order = tuple(f.name for f in sorted(factors, key=lambda f: -f.R))  # sorted() is stable
    finite = np.isfinite(y)
    idx = np.flatnonzero(finite)
    pick = idx[np.argmin(y[finite])] if minimize else idx[np.argmax(y[finite])]
    return RangeAnalysis(tuple(factors), order, {f.name: f.optimal_level for f in factors},
                         int(pick), float(y[pick]))
