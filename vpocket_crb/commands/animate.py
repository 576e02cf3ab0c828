#!/usr/bin/env python3
"""Animate a run from its saved time series (the folder written by ``vpocket-crb case``).

    vpocket-crb case --t-end 0.005 --out out/anim --no-plots
    vpocket-crb animate --run out/anim --out out/anim/bearing.gif --frames 60
    vpocket-crb animate --run out/anim --still docs/figures/bearing_still.png
    vpocket-crb animate      # the default case of `vpocket-crb case`: out/case_24000rpm_100N_v40-50_exudyn

Drawn per frame: the fixed outer ring, the inner ring (with a spoke that shows its rotation),
every roller (with a spoke that shows its spin), the cage with its V pockets (or arc pockets,
from the run's summary.json) and the contact forces on the rollers as arrows whose length is
proportional to the force: raceway normal forces (rec columns Fn_in, Fn_out) on one scale,
pocket wall normal forces (Fn_a .. Fn_d) on another; an inset shows the cage centre in the guide
clearance (true scale, micrometres).

Scale.  The radial raceway gaps are micrometres.  ``--exaggerate K`` multiplies the inner ring's
centre displacement, every roller's radial offset from the pitch circle and the raceway
clearance by K (a contact interference d is drawn as an overlap K d; the raceways are drawn
where a roller drawn at its exaggerated radius touches them).  Angles (roller orbit positions,
spin, ring and cage rotation) are true.  The cage ring is drawn at its true centre, and every
pocket around its roller with the roller's true offset in the pocket (the pocket clearance,
0.15 mm, is true to scale, so the wall arrows sit where the contacts are); with a large K the
pockets therefore shift radially against the cage ring by up to K x the roller's radial
offset (12.5 um seated: 0.25 mm at the default K = 20).  ``--exaggerate 1`` draws every
position at true scale.

Output: GIF via matplotlib's PillowWriter; MP4 (FFMpegWriter) only where ffmpeg is installed.
A missing or incomplete run folder, or bad options: a message and exit code 2, nothing written.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
from pathlib import Path

import matplotlib.animation as manimation
from matplotlib.backend_bases import FigureCanvasBase

from vpocket_crb.commands import prog, traceback_wanted, unexpected_failure
from vpocket_crb.models.errors import ParameterError
from vpocket_crb.models.output.safe_io import OutputPathError, check_output_file, output_lock
from vpocket_crb.models.plotting.animation import load_run, render, window_indices

PROG = prog("animate")


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    from vpocket_crb.models.params.defaults import case_folder
    from vpocket_crb.models.params.parameters import BearingParams

    default_run = case_folder(BearingParams())  # where ``vpocket-crb case`` writes the default case
    ap.add_argument("--run", type=Path, default=default_run,
                    help=f"run folder with timeseries.npz and summary.json [{default_run.as_posix()}, the "
                         "default case of vpocket-crb case]")
    ap.add_argument("--out", type=Path, help="animation file, .gif (or .mp4 where ffmpeg exists) "
                    "[RUN/animation.gif unless only --still is given]")
    ap.add_argument("--frames", type=int, default=60, help="number of frames [60]")
    ap.add_argument("--fps", type=float, default=15.0, help="frames per second [15]")
    ap.add_argument("--still", type=Path, help="also (or only) write the last frame of the window as an image")
    ap.add_argument("--t0", type=float, help="window start / s [first sample]")
    ap.add_argument("--t1", type=float, help="window end / s [last sample]")
    ap.add_argument("--exaggerate", type=float, default=20.0,
                    help="factor on ring/roller radial displacements and raceway clearance [20]")
    ap.add_argument("--raceway-scale", type=float, help="raceway force arrows / (mm per N) [auto: max = 12 mm]")
    ap.add_argument("--pocket-scale", type=float, help="pocket force arrows / (mm per N) [auto: max = 10 mm]")
    ap.add_argument("--dpi", type=int, default=90, help="resolution of animation frames [90]")
    return ap.parse_args(argv)



#: Upper ends of the drawing options: frames of one animation, frames per second, resolution (a 600 dpi
#: frame of the 7.5 in figure is 4500 pixels wide), exaggeration of the radial gaps (1000 x 25 um
#: is 25 mm, as large as the rollers).
MAX_FRAMES, MAX_FPS, MAX_DPI, MAX_EXAGGERATE = 10_000, 100.0, 600, 1000.0


def check_options(a: argparse.Namespace) -> None:
    if not 1 <= a.frames <= MAX_FRAMES:
        raise ParameterError(f"--frames must lie in [1, {MAX_FRAMES}], got {a.frames}")
    if not (math.isfinite(a.fps) and 0 < a.fps <= MAX_FPS):
        raise ParameterError(f"--fps must lie in (0, {MAX_FPS:g}], got {a.fps}")
    if not (math.isfinite(a.exaggerate) and 1.0 <= a.exaggerate <= MAX_EXAGGERATE):
        raise ParameterError(f"--exaggerate must lie in [1, {MAX_EXAGGERATE:g}], got {a.exaggerate}")
    if a.dpi > MAX_DPI:
        raise ParameterError(f"--dpi must be at most {MAX_DPI}, got {a.dpi}")
    for name in ("raceway_scale", "pocket_scale"):
        v = getattr(a, name)
        if v is not None and not (v > 0 and math.isfinite(v)):
            raise ParameterError(f"--{name.replace('_', '-')} must be > 0, got {v}")
    if a.dpi < 20:
        raise ParameterError(f"--dpi must be >= 20, got {a.dpi}")
    if a.out is not None:
        suffix = a.out.suffix.lower()
        if suffix not in (".gif", ".mp4"):
            raise ParameterError(f"--out must end in .gif or .mp4, got {a.out}")
        if suffix == ".mp4" and not manimation.writers.is_available("ffmpeg"):
            raise ParameterError("--out .mp4 needs ffmpeg, which is not installed here; write a .gif instead")
    if a.still is not None:
        fmts = FigureCanvasBase.get_supported_filetypes()
        if a.still.suffix.lower().lstrip(".") not in fmts:
            raise ParameterError(f"--still: unsupported image type {a.still.suffix!r} (use .png)")


def main(argv: list[str] | None = None) -> int:
    a = parse(argv)
    try:
        check_options(a)
        summary, arr, geo = load_run(a.run)
        if a.out is None and a.still is None:
            a.out = a.run / "animation.gif"
        idx = window_indices(arr["t"], a.t0, a.t1)  # window errors before anything is written
        check_outputs(a)
    except ParameterError as exc:  # a bad option, an unusable run folder or output path
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    bad = summary.get("failed") or summary.get("diverged")
    if bad:
        print(f"{PROG}: warning: the run in {a.run} failed ({bad}); the drawing shows what was computed up to "
              "the failure, not a good result", file=sys.stderr)
    try:
        with contextlib.ExitStack() as stack:
            for target, option in ((a.out, "--out"), (a.still, "--still")):
                if target is not None:
                    stack.enter_context(output_lock(target, option))
            if a.out is not None and a.frames > len(idx):
                print(f"{PROG}: note: the window holds {len(idx)} samples, so {len(idx)} frames instead of "
                      f"{a.frames}", file=sys.stderr)
            written = render(summary, arr, geo, out=a.out, still=a.still, frames=a.frames, fps=a.fps, dpi=a.dpi,
                             exaggerate=a.exaggerate, t0=a.t0, t1=a.t1, raceway_scale=a.raceway_scale,
                             pocket_scale=a.pocket_scale)
    except OutputPathError as exc:  # another animate writing the same file
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - a message, never a traceback (VPOCKET_CRB_TRACEBACK=1 shows it)
        if traceback_wanted():
            raise
        return unexpected_failure(PROG, "drawing failed", exc, suffix="; nothing was written")
    for path in written:
        print(f"wrote {path}", file=sys.stderr)
    return 0


def check_outputs(a: argparse.Namespace) -> None:
    """--out and --still: new files, or files an output manifest lists (an earlier animation of a run
    folder); never the same file twice, never a file of the run."""
    targets = [(t, o) for t, o in ((a.out, "--out"), (a.still, "--still")) if t is not None]
    if len(targets) == 2 and targets[0][0].resolve() == targets[1][0].resolve():
        raise ParameterError("--out and --still name the same file")
    for target, option in targets:
        if target.resolve() in {(a.run / f).resolve() for f in ("summary.json", "timeseries.npz")}:
            raise ParameterError(f"{option} {target} is a file of the run itself")
        check_output_file(target, option)


if __name__ == "__main__":
    sys.exit(main())
