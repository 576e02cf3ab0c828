"""Figures of one run (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.params.parameters import BearingParams


def _shade(ax: Any, summary: dict[str, Any]) -> None:
    t0, t1 = summary["stable_window_s"]
    label = "stable-stage window" if summary["stable_converged"] else "last window (not converged)"
    ax.axvspan(t0 * 1e3, t1 * 1e3, color="tab:green", alpha=0.12, label=label)


def _block_mean(t: np.ndarray, y: np.ndarray, n: int = 50) -> tuple[np.ndarray, np.ndarray]:
    k = max(1, len(t) // n)
    m = (len(t) // k) * k
    return t[:m].reshape(-1, k).mean(axis=1), y[:m].reshape(-1, k).mean(axis=1)


def case_figures(out: Path, summary: dict[str, Any], arr: dict[str, np.ndarray], params: BearingParams,
                 paper: dict[str, np.ndarray]) -> None:
    t = arr["t"]
    tm = t * 1e3
    z = params.geometry.n_rollers
    rec = arr["rec"].astype(float)
    title = (f"{params.operating.inner_speed_rpm:.0f} r/min, {params.operating.radial_load:.0f} N, "
             + (f"V pocket a={params.pocket.alpha_deg:g} deg, b={params.pocket.beta_deg:g} deg"
                if params.pocket.shape == "v" else "arc pocket"))

    # Fig. 5 of the paper: pocket heat generation over time
    fig, ax = plt.subplots(figsize=(8, 4.5))
    p_diss = rec[:, :, bf.R_P_POCKET].sum(axis=1)
    ax.plot(tm, paper["pocket"], lw=0.5, color="tab:blue", alpha=0.5, label="eq. (14), instantaneous")
    ax.plot(*_block_mean(tm, paper["pocket"]), color="tab:blue", lw=2, label="eq. (14), block mean")
    ax.plot(*_block_mean(tm, p_diss), color="tab:red", lw=2, label="dissipated (F u + damping), block mean")
    _shade(ax, summary)
    ax.set_xlabel("time / ms")
    ax.set_ylabel("pocket frictional power / W")
    ax.set_title("Pocket heat generation  (" + title + ")")
    ax.legend()
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.12, top=0.92)  # fixed margins: tight_layout costs a draw
    fig.savefig(out / "pocket_power.png", dpi=120)
    plt.close(fig)

    # speeds
    qd = arr["qd"].reshape(len(t), z + 2, 3)
    w_epi = summary["epicyclic_cage_speed_rad_s"]
    w_r_epi = summary["derived"]["epicyclic_roller_speed_rad_s"]
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(tm, qd[:, -1, 2] / w_epi, label="cage")
    ax[0].plot(tm, np.mean(qd[:, 1:z + 1, 2], axis=1) / w_r_epi, label="rollers' mean spin")
    ax[0].axhline(1.0, color="k", lw=0.8, ls="--", label="epicyclic (pure rolling)")
    ax[0].set_ylabel("speed / epicyclic speed")
    ax[0].legend()
    _shade(ax[0], summary)
    ax[1].plot(tm, qd[:, -1, 2], label="cage")
    ax[1].plot(tm, qd[:, 0, 2] / 2, label="inner ring / 2")
    ax[1].set_ylabel("angular speed / (rad/s)")
    ax[1].set_xlabel("time / ms")
    ax[1].legend()
    ax[0].set_title("Speeds  (" + title + ")")
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.09, top=0.94, hspace=0.08)
    fig.savefig(out / "speeds.png", dpi=120)
    plt.close(fig)

    # pocket wall forces
    fig, ax = plt.subplots(figsize=(8, 4.5))
    names = "abcd" if params.pocket.shape == "v" else ["leading arc", "", "trailing arc", ""]
    for k in range(4):
        if not names[k]:
            continue
        ax.plot(tm, rec[:, :, bf.R_FN_WALL + k].max(axis=1), lw=0.7, label=f"wall {names[k]} (max over rollers)")
    _shade(ax, summary)
    ax.set_xlabel("time / ms")
    ax.set_ylabel("pocket normal force / N")
    ax.set_title("Pocket wall forces  (" + title + ")")
    ax.legend()
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.12, top=0.92)
    fig.savefig(out / "pocket_forces.png", dpi=120)
    plt.close(fig)

    # power breakdown
    fig, ax = plt.subplots(figsize=(7, 4))
    comps = ["pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide"]
    x = np.arange(len(comps))
    ax.bar(x - 0.2, [summary["power_loss_W"][c] for c in comps], 0.4, label="eqs. (14)-(17)")
    ax.bar(x + 0.2, [summary["dissipated_power_W"][c] for c in comps], 0.4, label="dissipated in the model")
    ax.set_xticks(x, comps, rotation=15)
    ax.set_ylabel("mean power over the stable window / W")
    ax.set_title("Frictional power loss per component")
    ax.legend()
    fig.subplots_adjust(left=0.11, right=0.98, bottom=0.2, top=0.92)
    fig.savefig(out / "power_breakdown.png", dpi=120)
    plt.close(fig)
