#!/usr/bin/env python3
"""Draw docs/figures/architecture.png: the package's rooms as boxes in layers, from the bottom up, with
an arrow for every room that imports from another, as the syntax tree of the sources gives them (every
import statement, at module level or inside a function).

    python scripts/architecture_figure.py            # write the figure
    python scripts/architecture_figure.py --check    # exit 1 if the rooms or their imports changed
                                                     # since the figure's record was written

The figure's record, docs/data/architecture.json, holds the rooms, their layers and the imports drawn.
"""
from __future__ import annotations

import argparse
import ast
import json
import sys
from pathlib import Path

from vpocket_crb.models.output.safe_io import atomic_write_text

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = {"contact_callbacks": "contact_callbacks", "models": "models", "benchmarks": "benchmarks",
           "vpocket_crb": "vpocket_crb"}
FIGURE = ROOT / "docs" / "figures" / "architecture.png"
RECORD = ROOT / "docs" / "data" / "architecture.json"


def room_of(folder: str, rel: tuple[str, ...]) -> str:
    """The room of a source file: a subpackage of models/, a top-level module of models/, or the folder."""
    if folder == "models" and len(rel) > 1:
        return f"models/{rel[0]}"
    if folder == "models" and rel[0] != "__init__.py":
        return f"models/{Path(rel[0]).stem}"
    if folder == "vpocket_crb" and len(rel) > 1:
        return f"vpocket_crb/{rel[0]}"
    return folder


def package_room(dotted: str) -> str | None:
    """The room of an imported ``vpocket_crb...`` module name."""
    parts = dotted.split(".")
    if parts[0] != "vpocket_crb":
        return None
    if len(parts) == 1:
        return "vpocket_crb"
    if parts[1] == "models":
        return f"models/{parts[2]}" if len(parts) > 2 else "models"
    if parts[1] in ("contact_callbacks", "benchmarks"):
        return parts[1]
    if parts[1] == "commands":
        return "vpocket_crb/commands"
    return "vpocket_crb"


def room_graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {}
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*.py")):
            rel = path.relative_to(ROOT / folder).parts
            room = room_of(folder, rel)
            graph.setdefault(room, set())
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                names = []
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
                    names = [node.module + "." + a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level:
                    continue  # a relative import stays inside its room
                for n in names:
                    target = package_room(n)
                    if target and target != room and target != "vpocket_crb":
                        graph[room].add(target)
    graph.pop("models", None)
    graph.pop("vpocket_crb", None)  # the package's __init__: its version only
    for deps in graph.values():
        deps.discard("models")
    return graph


def layers(graph: dict[str, set[str]]) -> dict[str, int]:
    """Longest-path layering: a room sits one layer above the highest room it imports from."""
    level: dict[str, int] = {}

    def depth(r: str, seen: tuple[str, ...] = ()) -> int:
        if r in level:
            return level[r]
        if r in seen:
            raise SystemExit(f"architecture_figure.py: the rooms import each other in a cycle: {seen + (r,)}")
        level[r] = 1 + max((depth(d, seen + (r,)) for d in graph.get(r, ())), default=-1)
        return level[r]

    for r in graph:
        depth(r)
    return level


def draw(graph: dict[str, set[str]], level: dict[str, int], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyBboxPatch

    rows: dict[int, list[str]] = {}
    for r, lv in sorted(level.items(), key=lambda kv: (kv[1], kv[0])):
        rows.setdefault(lv, []).append(r)
    n_rows = max(rows) + 1
    width = max(len(v) for v in rows.values())
    fig, ax = plt.subplots(figsize=(2.3 * width + 2, 0.75 * n_rows + 0.9))
    pos = {}
    for lv, rooms in rows.items():
        for k, r in enumerate(rooms):
            x = (k - (len(rooms) - 1) / 2) * 2.3 + 0.4
            pos[r] = (x, lv * 1.05)
    half = 1.15 * width + 1.0
    for lv in rows:
        ax.add_patch(FancyBboxPatch((-half, lv * 1.05 - 0.4), 2 * half, 0.8, boxstyle="square,pad=0",
                                    fc="0.96" if lv % 2 else "1.0", ec="none", zorder=0))
        ax.text(-half + 0.05, lv * 1.05, f"layer {lv}", ha="left", va="center", fontsize=7.5, color="0.45")
    for r, (x, y) in pos.items():
        colour = "#dbe8f5" if r.startswith("models/") else "#f3e3c9" if r == "contact_callbacks" else "#e4efd9"
        ax.add_patch(FancyBboxPatch((x - 1.0, y - 0.22), 2.0, 0.44, boxstyle="round,pad=0.02", fc=colour,
                                    ec="0.3", lw=0.8, zorder=2))
        ax.text(x, y, r, ha="center", va="center", fontsize=8.5, zorder=3)
    ax.set_xlim(-half - 0.1, half + 0.1)
    ax.set_ylim(-0.5, n_rows * 1.05 - 0.4)
    ax.axis("off")
    ax.set_title("the rooms of the package in layers, bottom up: a room imports only from lower layers\n"
                 "(its imports: docs/data/architecture.json; the rule: tests/test_architecture.py)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="architecture_figure.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="exit 1 if the record differs from the sources")
    a = ap.parse_args(argv)
    graph = room_graph()
    level = layers(graph)
    record = {"layers": dict(sorted(level.items())), "imports": {k: sorted(v) for k, v in sorted(graph.items())}}
    text = json.dumps(record, indent=2) + "\n"
    if a.check:
        ok = RECORD.is_file() and RECORD.read_text(encoding="utf-8") == text and FIGURE.is_file()
        if not ok:
            print("architecture_figure.py: docs/data/architecture.json is not what the sources give: run "
                  "scripts/architecture_figure.py", file=sys.stderr)
        return 0 if ok else 1
    draw(graph, level, FIGURE)
    atomic_write_text(RECORD, text)
    print(f"written {FIGURE.relative_to(ROOT)} and {RECORD.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
