"""Figures and tables of a thermal run: the network with its temperatures and heat flows, the warm-up."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

from vpocket_crb.models.thermal.network import NODES, Network, SteadyState

# schematic positions: a radial section, ambient side up, shaft down, oil to the left
LAYOUT = {"ambient": (1.6, 6.0), "housing": (0.0, 5.0), "outer_ring": (0.0, 4.0), "rollers": (0.0, 3.0),
          "cage": (-1.3, 4.6), "inner_ring": (0.0, 2.0), "shaft": (0.0, 1.0), "oil": (-2.6, 3.0),
          "oil_inlet": (-2.6, 5.6)}
SHAFT_AMBIENT = (2.6, 1.0)  # the ambient boundary drawn a second time beside the shaft


def network_figure(path: Path, net: Network, ss: SteadyState, title: str = "") -> None:
    """The network: nodes with their temperatures, edges with their heat flows (arrow = direction)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.5, 7.0))
    temps = {**ss.temperatures_C, **net.boundaries}
    used = set()
    for e in net.edges:
        (xa, ya) = LAYOUT[e.a]
        (xb, yb) = SHAFT_AMBIENT if e.name == "shaft-ambient" else LAYOUT[e.b]
        q = ss.heat_flow_W[e.name]
        if q < 0:
            (xa, ya), (xb, yb) = (xb, yb), (xa, ya)
        key = (e.a, e.b)
        off = 0.35 if key in used else 0.0  # the two housing-ambient paths side by side
        used.add(key)
        ax.annotate("", xy=(xb + off, yb), xytext=(xa + off, ya),
                    arrowprops={"arrowstyle": "-|>", "color": "tab:red", "lw": 1.0 + 2.0 * min(abs(q) / 200.0, 1.5),
                                "shrinkA": 22, "shrinkB": 22})
        label = {"housing-ambient_convection": "conv.", "housing-ambient_radiation": "rad.",
                 "oil-oil_stream": "oil stream"}.get(e.name, "")
        frac = 0.5 if not e.name.startswith("housing") else (0.35 if off else 0.65)
        ax.text(xa + frac * (xb - xa) + off + 0.08, ya + frac * (yb - ya), f"{abs(q):.1f} W {label}".strip(),
                fontsize=8, color="tab:red")
    x, y = SHAFT_AMBIENT
    ax.text(x, y, f"ambient\n{net.boundaries['ambient']:.1f} °C", ha="center", va="center", fontsize=9,
            bbox={"boxstyle": "round", "fc": "lightgrey", "ec": "k"})
    for name, (x, y) in LAYOUT.items():
        src = ss.sources_W.get(name, 0.0)
        boundary = name not in NODES
        text = f"{name}\n{temps[name]:.1f} °C" + (f"\n+{src:.0f} W" if src > 0 else "")
        ax.text(x, y, text, ha="center", va="center", fontsize=9,
                bbox={"boxstyle": "round", "fc": "lightgrey" if boundary else "lightyellow", "ec": "k"})
    ax.set_xlim(-3.6, 3.6)
    ax.set_ylim(0.3, 6.6)
    ax.axis("off")
    ax.set_title(title or f"thermal network: steady temperatures and heat flows "
                          f"(balance residual {ss.balance_residual:.1e})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def warm_up_figure(path: Path, t: Any, T: Any, title: str = "warm-up from ambient at constant heat sources") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for i, name in enumerate(NODES):
        ax.plot(t / 60.0, T[:, i], label=name)
    ax.set_xlabel("time / min")
    ax.set_ylabel("temperature / °C")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_thermal_outputs(out: str | Path, res: Any, plots: bool = True) -> None:
    """thermal_warmup.csv and, with ``plots``, thermal_network.png and thermal_warmup.png in ``out``."""
    out = Path(out)
    with open(out / "thermal_warmup.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t_s"] + [f"T_{n}_C" for n in NODES])
        for k, tk in enumerate(res.warm_up_t):
            w.writerow([f"{tk:.6g}"] + [f"{v:.6g}" for v in res.warm_up_T[k]])
    if plots:
        network_figure(out / "thermal_network.png", res.network, res.steady)
        warm_up_figure(out / "thermal_warmup.png", res.warm_up_t, res.warm_up_T)
