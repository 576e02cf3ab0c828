"""Where an evaluation of the hand-written ODE twin's right-hand side spends its time (docs/model.md §10.4).

Each part of :func:`models.engines.ode_model._rhs` is an inlined function of
:mod:`models.engines.ode_contacts`; here each is compiled into a loop of its own and timed on one state of
the default case after 20 ms of integration (the parts read what the earlier parts of the same evaluation
wrote into the workspace, which holds it from one full evaluation before the timings).  Loop A2, the raceways'
laws with the library's ``pow`` and ``exp``, is timed on its own as well; loop B only where the pocket has a
flat wall (as in an evaluation).  Best of several rounds, CPU time of this process; the shares are of the
whole evaluation in the same run.

    python scripts/benchmark.py --kernel-parts --out out/kernel_parts   # then copy kernel_parts.json to docs/data
"""

from __future__ import annotations

import json
import os
import platform
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
import numpy as np
from vpocket_crb.contact_callbacks import kernel_layout as kl
from vpocket_crb.models.engines import ode_contacts as oc
from vpocket_crb.models.engines import ode_model as om
from vpocket_crb.models.output.safe_io import atomic_write_text
from vpocket_crb.models.params.parameters import BearingParams

SETTLE_STEPS = 10_000  # 20 ms at the default step: contacts as in the stable stage
EVALUATIONS = 20_000  # per round
ROUNDS = 5
#: The parts in the order of an evaluation, with what each holds.
PARTS = {
    "raceways": "loop A: both raceways of every roller and the pocket kinematics (A0-A3)",
    "raceways_states": "A0: the rollers' states and pocket frames into the workspace",
    "raceways_laws_library": "A2: Hertz force and traction curve of 2 Z contacts, library pow and exp",
    "flat_walls_open": "loop B: film and forces of the open flat walls, 4 Z",
    "pockets_and_drag": "loop C: the walls and the churning drag per roller, in the original order",
    "guide_land": "the cage's guide land",
    "newton_euler": "the accelerations of the Z + 2 bodies",
}
#: The parts that make up an evaluation (loop A's sub-parts are within the first).
TOP_PARTS = ("raceways", "flat_walls_open", "pockets_and_drag", "guide_land", "newton_euler")


@numba.njit(cache=True)
def _loop_rhs(n, y, par, dy, G, W, rec, grec, flag):
    for _ in range(n):
        om._rhs(0.0, y, par, dy, G, W, rec, grec, flag, False)


@numba.njit(cache=True)
def _loop_raceways(n, y, par, G, rec, W, Z):
    s = 0.0
    for _ in range(n):
        s += oc._raceways(y, par, G, rec, W, Z, False)[0]
    return s


@numba.njit(cache=True)
def _loop_states(n, y, W, Z):
    for _ in range(n):
        oc._roller_states(y, W, Z)


def _laws_loop(law: Callable) -> Callable:
    """Loop A2 of ``ode_contacts._raceways`` with the raceway law ``law``, compiled on its own."""
    @numba.njit
    def loop(n, par, W, Z):
        race = (par[kl.Q_KR], par[kl.Q_CR], par[kl.Q_TA], par[kl.Q_TB], par[kl.Q_TC], par[kl.Q_TD], par[kl.Q_VREG],
                par[kl.Q_TSCALE], par[kl.Q_TLAW])
        for _ in range(n):
            for j in range(Z):
                oc._store_law(W, oc._I, j, law(W[oc._K_D_IN + j], W[oc._I + oc._C_DDOT + j],
                                               W[oc._I + oc._C_SLIP + j], race))
                oc._store_law(W, oc._E, j, law(W[oc._K_D_OUT + j], W[oc._E + oc._C_DDOT + j],
                                               W[oc._E + oc._C_SLIP + j], race))
    return loop


@numba.njit(cache=True)
def _loop_flat(n, par, W, Z):
    for _ in range(n):
        oc._flat_walls_open(par, W, Z)


@numba.njit(cache=True)
def _loop_pockets(n, y, par, G, rec, flag, W, Z):
    s = 0.0
    for _ in range(n):
        s += oc._pockets_and_drag(0.0, y, par, G, rec, flag, W, Z, False)[0]
    return s


@numba.njit(cache=True)
def _loop_guide(n, y, par, G, flag, Z):
    s = 0.0
    for _ in range(n):
        s += oc._guide_land(0.0, y, par, G, flag, Z, 0.0, False)[0]
    return s


@numba.njit(cache=True)
def _loop_newton_euler(n, y, par, G, dy, Z):
    for _ in range(n):
        oc._newton_euler(y, par, G, dy, Z)


def _best_us(loop: Callable, args: tuple, evaluations: int, rounds: int) -> float:
    """Best CPU time / us of one call of ``loop``'s body over ``rounds`` rounds of ``evaluations`` calls."""
    loop(2, *args)  # compile
    best = float("inf")
    for _ in range(rounds):
        c0 = time.process_time()
        loop(evaluations, *args)
        best = min(best, time.process_time() - c0)
    return 1e6 * best / evaluations


def kernel_parts(pocket: str = "v", evaluations: int = EVALUATIONS, rounds: int = ROUNDS) -> dict[str, Any]:
    """The cost of each part of one right-hand-side evaluation of the ODE twin at the default case.

    Parameters
    ----------
    pocket : {"v", "arc"}
        Pocket shape of the default bearing (V 40/50 or the arc pocket).
    evaluations : int
        Calls per timed round.
    rounds : int
        Rounds; the best is kept.

    Returns
    -------
    dict
        ``us_per_evaluation`` (CPU / us) of the whole evaluation and of every part of :data:`PARTS` that it
        runs, ``share`` of each part in the whole, and ``loaded_contacts`` (inner, outer raceway).
    """
    p = BearingParams() if pocket == "v" else BearingParams().replace(pocket__shape=pocket)
    m = om.OdeBearing(p)
    om._rk4_steps(0.0, m.y, m.step, SETTLE_STEPS, m.par, m.flag)
    y, par = m.y.copy(), m.par
    z = int(par[kl.Q_Z])
    G = np.zeros((z + 2, 3))
    rec = np.zeros((z, om.N_REC))
    grec = np.zeros(om.N_GREC)
    W = np.empty(oc.WS_ROWS * oc.WS_STRIDE)
    dy = np.zeros_like(y)
    flag = np.zeros(4)
    om._rhs(0.0, y, par, dy, G, W, rec, grec, flag, True)  # the workspace of this state
    loops: dict[str, tuple[Callable, tuple]] = {
        "evaluation": (_loop_rhs, (y, par, dy, G, W, rec, grec, flag)),
        "raceways": (_loop_raceways, (y, par, G, rec, W, z)),
        "raceways_states": (_loop_states, (y, W, z)),
        "raceways_laws_library": (_laws_loop(oc._raceway_law_library), (par, W, z)),
        "flat_walls_open": (_loop_flat, (par, W, z)),
        "pockets_and_drag": (_loop_pockets, (y, par, G, rec, flag, W, z)),
        "guide_land": (_loop_guide, (y, par, G, flag, z)),
        "newton_euler": (_loop_newton_euler, (y, par, G, dy, z)),
    }
    if not oc._any_flat(par):  # no flat wall: an evaluation skips loop B
        del loops["flat_walls_open"]
    us = {name: _best_us(loop, args, evaluations, rounds) for name, (loop, args) in loops.items()}
    om._rhs(0.0, y, par, dy, G, W, rec, grec, flag, True)
    loaded = {"inner": int(np.count_nonzero(rec[:, om.R_FN_IN] > 0.0)),
              "outer": int(np.count_nonzero(rec[:, om.R_FN_OUT] > 0.0))}
    return {"pocket": pocket, "rollers": z, "us_per_evaluation": us,
            "share": {k: v / us["evaluation"] for k, v in us.items() if k != "evaluation"},
            "loaded_contacts": loaded}


def run(out: Path, evaluations: int = EVALUATIONS, rounds: int = ROUNDS) -> dict[str, Any]:
    """Both pockets' parts into ``out`` (JSON), with the machine's load and the method."""
    result = {"method": __doc__.split("\n\n")[1].replace("\n", " "), "parts": PARTS,
              "evaluations_per_round": evaluations, "rounds": rounds,
              "machine": {"cpu_count": os.cpu_count(), "load_average": list(os.getloadavg()),
                          "python": platform.python_version(), "numba": numba.__version__},
              "pockets": {pk: kernel_parts(pk, evaluations, rounds) for pk in ("v", "arc")}}
    atomic_write_text(out, json.dumps(result, indent=1) + "\n")
    return result
