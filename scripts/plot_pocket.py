"""Draw the cage pocket geometry from the model's own code (docs/model.md §3).

Three panels, all in the pocket frame (t along the circumference in the sense of
rotation, r radially outwards, origin at the pocket centre on the pitch circle):

1. the V pocket: walls a, b, c, d from ``v_pocket_outline`` (solid inside the cage
   ring's radial extent, dashed where the model's unbounded plane lies outside the ring),
   their normals from ``v_wall_normals``, the centred roller, the pitch line and the cage
   ring from ``models.params.derived``;
2. the ordinary arc pocket: the arcs traced by ``arc_wall`` itself (closest points for
   probe directions), clipped at ``derive(p).arc_limit_outer_rad`` / ``arc_limit_inner_rad``;
3. the gap to every wall against the circumferential roller offset (``flat_wall_gap``,
   ``arc_wall``), with the pocket clearance and the film threshold.

    python scripts/plot_pocket.py [--alpha 40] [--beta 50] [--out docs/figures/pocket_geometry.png]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from vpocket_crb.contact_callbacks.pocket_geometry import (
    WALLS,
    arc_wall,
    flat_wall_gap,
    v_pocket_outline,
    v_wall_normals,
)
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams

ROOT = Path(__file__).resolve().parents[1]

MM = 1.0e3  # m -> mm for plotting
WALL_COLOURS = {"a": "tab:red", "b": "tab:blue", "c": "tab:orange", "d": "tab:green"}


def _cage_band(ax, r_in_rel: float, r_out_rel: float, xlim: float) -> None:
    ax.axhspan(r_in_rel * MM, r_out_rel * MM, color="0.85", zorder=0,
               label=f"cage ring ({r_in_rel * MM:+.2f} .. {r_out_rel * MM:+.2f} mm)")
    ax.axhline(0.0, color="k", lw=0.8, ls="-.", label="pitch line (d_m/2)")


def _roller(ax, radius: float) -> None:
    th = np.linspace(0.0, 2.0 * math.pi, 361)
    ax.plot(radius * np.cos(th) * MM, radius * np.sin(th) * MM, color="k", lw=1.5, label="roller (centred)")
    ax.plot([0.0], [0.0], "k+", ms=8)


def _split_inside(pts: np.ndarray, normals, big_r: float, r_lo: float, r_hi: float
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Sample a wall segment finely and keep the part that bounds the pocket (on the
    roller's side of every other wall plane, i.e. up to the V's apex); return the kept
    samples (NaN elsewhere) and a mask of those inside the cage ring."""
    s = np.linspace(0.0, 1.0, 800)[:, None]
    line = pts[0] + s * (pts[1] - pts[0])
    keep = np.ones(len(line), bool)
    for nt, nr in normals:
        keep &= line[:, 0] * nt + line[:, 1] * nr <= big_r * (1.0 + 1e-9)
    line = np.where(keep[:, None], line, np.nan)
    inside = keep & (line[:, 1] >= r_lo) & (line[:, 1] <= r_hi)
    return line, inside


def plot(alpha_deg: float, beta_deg: float, out: Path) -> Path:
    p = BearingParams().replace(pocket__alpha_deg=alpha_deg, pocket__beta_deg=beta_deg)
    d = derive(p)
    r = d.roller_radius_m
    sigma = p.pocket.clearance
    rm = 0.5 * d.pitch_diameter_m
    r_out_rel = 0.5 * p.geometry.cage_outer_diameter - rm
    r_in_rel = 0.5 * p.geometry.cage_inner_diameter - rm
    alpha, beta = math.radians(alpha_deg), math.radians(beta_deg)
    normals = v_wall_normals(alpha, beta)

    fig, axes = plt.subplots(1, 3, figsize=(19.5, 8.0), gridspec_kw={"width_ratios": [1.0, 1.0, 1.15]})
    lim_t, lim_r = 9.5, 7.0

    # ---------------- panel 1: V pocket ----------------
    ax = axes[0]
    _cage_band(ax, r_in_rel, r_out_rel, lim_t)
    _roller(ax, r)
    segs = v_pocket_outline(alpha, beta, r, sigma, 6.0e-3)
    for name, seg, (nt, nr) in zip(WALLS, segs, normals, strict=True):
        col = WALL_COLOURS[name]
        line, inside = _split_inside(seg, normals, r + sigma, r_in_rel, r_out_rel)
        ax.plot(line[:, 0] * MM, line[:, 1] * MM, color=col, lw=1.0, ls="--")
        masked = np.where(inside, line[:, 1], np.nan)
        ang = alpha_deg if name in "ac" else beta_deg
        ax.plot(line[:, 0] * MM, masked * MM, color=col, lw=3.0,
                label=f"wall {name} ({'alpha' if name in 'ac' else 'beta'} = {ang:g} deg)")
        tp = np.array([nt, nr]) * (r + sigma)
        ax.annotate("", xy=(tp[0] * MM, tp[1] * MM), xytext=(0.0, 0.0),
                    arrowprops={"arrowstyle": "-|>", "color": col, "lw": 1.4})
        ax.plot([tp[0] * MM], [tp[1] * MM], "o", color=col, ms=4)
        lab = np.array([nt, nr]) * (r + sigma + 1.3e-3)
        ax.text(lab[0] * MM, lab[1] * MM, name, color=col, fontsize=15, fontweight="bold",
                ha="center", va="center")
        off = 0.6e-3 * np.array([-nr, nt]) * (1.0 if nt * nr > 0 else -1.0)
        ax.text((0.5 * tp[0] + off[0]) * MM, (0.5 * tp[1] + off[1]) * MM, f"n_{name}", color=col,
                fontsize=9, ha="center", va="center",
                bbox={"fc": "white", "ec": "none", "alpha": 0.7, "pad": 0.5})
    ax.annotate("", xy=(2.5, -6.5), xytext=(-2.5, -6.5),
                arrowprops={"arrowstyle": "->", "color": "0.3"})
    ax.text(0.0, -6.3, "leading side / sense of rotation (+t)", ha="center", va="bottom", fontsize=8,
            color="0.3")
    ax.set_title(f"V pocket, alpha = {alpha_deg:g} deg, beta = {beta_deg:g} deg, sigma = {sigma * MM:g} mm\n"
                 "walls: solid inside the cage ring, dashed = model's unbounded plane", fontsize=10)
    ax.set_xlim(-lim_t, lim_t)
    ax.set_ylim(-lim_r, lim_r)
    ax.set_aspect("equal")
    ax.set_xlabel("circumferential coordinate t (mm)")
    ax.set_ylabel("radial coordinate r, from the pitch circle (mm)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), fontsize=8, ncol=2)

    # ---------------- panel 2: arc pocket ----------------
    ax = axes[1]
    _cage_band(ax, r_in_rel, r_out_rel, lim_t)
    _roller(ax, r)
    lim_out, lim_in = d.arc_limit_outer_rad, d.arc_limit_inner_rad
    probe = 1.0e-9
    for side, name, col in ((1.0, "leading arc (slot a)", "tab:red"), (-1.0, "trailing arc (slot c)", "tab:orange")):
        th = np.linspace(-lim_in, lim_out, 200)
        st = side * probe * np.cos(th)
        sr = probe * np.sin(th)
        gap, n_t, n_r = arc_wall(st, sr, side, r, sigma, lim_out, lim_in)
        et = st + (gap + r) * n_t  # the arc point the code finds closest
        er = sr + (gap + r) * n_r
        ax.plot(et * MM, er * MM, color=col, lw=3.0, label=name)
        # beyond the span the code's closest point is the arc's edge
        th_all = np.linspace(-math.pi / 2, math.pi / 2, 7)
        g2, nt2, nr2 = arc_wall(side * probe * np.cos(th_all), probe * np.sin(th_all), side, r, sigma,
                                lim_out, lim_in)
        for k in range(th_all.size):
            tip = np.array([nt2[k], nr2[k]]) * (g2[k] + r)
            ax.annotate("", xy=(tip[0] * MM, tip[1] * MM), xytext=(0.0, 0.0),
                        arrowprops={"arrowstyle": "-|>", "color": col, "lw": 0.8, "alpha": 0.7})
        for lim, sgn in ((lim_out, 1.0), (lim_in, -1.0)):
            ax.plot([side * (r + sigma) * math.cos(lim) * MM], [sgn * (r + sigma) * math.sin(lim) * MM],
                    "s", color=col, ms=5)
    ax.plot([], [], color="0.4", lw=0.8, label="normals n (arc_wall) for probe directions")
    ax.text(0.0, -6.9, f"arcs: radius r + sigma = {(r + sigma) * MM:.2f} mm, span "
            f"-{math.degrees(lim_in):.1f} .. +{math.degrees(lim_out):.1f} deg\n"
            "(clipped at the cage ring; squares = arc edges)", ha="center", fontsize=8)
    ax.set_title("ordinary arc pocket (shape = 'arc')", fontsize=10)
    ax.set_xlim(-lim_t, lim_t)
    ax.set_ylim(-lim_r, lim_r)
    ax.set_aspect("equal")
    ax.set_xlabel("circumferential coordinate t (mm)")
    ax.set_ylabel("radial coordinate r, from the pitch circle (mm)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), fontsize=8, ncol=2)

    # ---------------- panel 3: gap vs circumferential offset ----------------
    ax = axes[2]
    s_t = np.linspace(-0.3e-3, 0.3e-3, 601)
    s_r = np.zeros_like(s_t)
    for name, (nt, nr) in zip(WALLS, normals, strict=True):
        gap = flat_wall_gap(s_t, s_r, nt, nr, sigma)
        ax.plot(s_t * MM, gap * 1e6, color=WALL_COLOURS[name], lw=2.0, label=f"V wall {name}")
    for side, name, col in ((1.0, "arc, leading", "k"), (-1.0, "arc, trailing", "0.45")):
        gap, _, _ = arc_wall(s_t, s_r, side, r, sigma, lim_out, lim_in)
        ax.plot(s_t * MM, gap * 1e6, color=col, lw=1.4, ls="--", label=name)
    ax.axhline(sigma * 1e6, color="0.5", lw=0.8, ls=":")
    ax.text(-0.295, sigma * 1e6 + 4, f"sigma = {sigma * 1e6:.0f} um", fontsize=8, color="0.3")
    ax.axhline(p.pocket.film_threshold * 1e6, color="tab:purple", lw=1.0, ls="-.",
               label=f"film threshold Delta_cl = {p.pocket.film_threshold * 1e6:g} um")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlim(s_t[0] * MM, s_t[-1] * MM)
    ax.set_ylim(-60.0, 400.0)
    ax.set_xlabel("circumferential roller offset s_t (mm)   (s_r = 0)")
    ax.set_ylabel("gap h to the wall (um)")
    ax.set_title("gap to each wall vs circumferential offset\n"
                 "V: h = sigma - s_t sin(phi);  arc: h = sigma - |s_t| (towards it)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), fontsize=8, ncol=3)

    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--alpha", type=float, default=40.0, help="inclination of walls a, c (deg)")
    ap.add_argument("--beta", type=float, default=50.0, help="inclination of walls b, d (deg)")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "figures" / "pocket_geometry.png")
    args = ap.parse_args(argv)
    path = plot(args.alpha, args.beta, args.out)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
