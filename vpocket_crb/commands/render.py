"""Draw frames of a run with Exudyn's own renderer and save them as PNG files.

Runs a short case of the package's model (``ExudynBearing``, the bodies carrying the graphics
data of ``models.engines.graphics``: rings, rollers with their spin marks, the cage with its V or arc
pockets), then puts the recorded states one by one into Exudyn's visualization state, as
``mbs.SolutionViewer()`` does, and saves each view as ``frame_NNN.png`` into ``--out`` (without
``--out``: a folder named after the inputs, ``out/render_24000rpm_v40-50`` for the defaults).

The renderer needs an OpenGL display.  Without a screen, run it under a virtual X server
(Debian: ``apt-get install -y xvfb libgl1-mesa-dri``)::

    xvfb-run -a vpocket-crb render
    xvfb-run -a vpocket-crb render --out out/render_arc --pocket arc --frames 8 --t-end 2e-3

Exit code 2 with a message, and nothing written, for bad options, existing frame files in
``--out`` or no display.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from vpocket_crb.commands import prog, traceback_wanted, unexpected_failure
from vpocket_crb.models.params.parameters import POCKET_SHAPES

PROG = prog("render")


def default_out(pocket: str, speed_rpm: float | None) -> Path:
    """The frames' folder without ``--out``, named after the inputs: ``out/render_<speed>rpm_<pocket>``,
    the pocket as in :func:`vpocket_crb.models.params.defaults.pocket_label`."""
    from vpocket_crb.models.params.defaults import OUT_ROOT, pocket_label
    from vpocket_crb.models.params.parameters import BearingParams

    p = BearingParams().replace(pocket__shape=pocket)
    speed = p.operating.inner_speed_rpm if speed_rpm is None else speed_rpm
    return OUT_ROOT / f"render_{speed:g}rpm_{pocket_label(p)}"


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, help="folder for the frames (created; existing frames are never replaced) "
                                             "[out/render_<speed>rpm_<pocket>, e.g. out/render_24000rpm_v40-50]")
    ap.add_argument("--t-end", type=float, default=5.0e-4, help="simulated time / s [default 5e-4]")
    ap.add_argument("--frames", type=int, default=4, help="number of frames, evenly over the run [default 4]")
    ap.add_argument("--pocket", choices=POCKET_SHAPES, default="v", help="pocket shape [default v]")
    ap.add_argument("--speed", type=float, default=None, help="inner-ring speed / (r/min) [default: the model's]")
    ap.add_argument("--size", type=int, nargs=2, default=(800, 800), metavar=("W", "H"),
                    help="image size in pixels [default 800 800]")
    a = ap.parse_args(argv)
    if a.out is None:
        a.out = default_out(a.pocket, a.speed)
    return a


def fail(message: str) -> int:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    a = parse_args(argv)
    if not (a.t_end > 0.0 and np.isfinite(a.t_end)):
        return fail(f"--t-end must be a positive time in s, got {a.t_end!r}")
    if not 1 <= a.frames <= 1000:
        return fail(f"--frames must be between 1 and 1000, got {a.frames}")
    if min(a.size) < 64 or max(a.size) > 4096:
        return fail(f"--size must be between 64 and 4096 pixels, got {a.size[0]} {a.size[1]}")
    if a.t_end > MAX_T_END:
        return fail(f"--t-end must be at most {MAX_T_END:g} s ({MAX_T_END / STEP:.0f} steps of {STEP:g} s), "
                    f"got {a.t_end!r}")
    from vpocket_crb.models.output.safe_io import FolderLock, check_output_folder, write_manifest
    from vpocket_crb.models.params.checks import check_run_range
    from vpocket_crb.models.params.parameters import BearingParams, ParameterError

    frames = [a.out / f"frame_{i:03d}.png" for i in range(a.frames)]
    try:
        p = BearingParams().replace(pocket__shape=a.pocket)
        if a.speed is not None:
            p = p.replace(operating__inner_speed_rpm=a.speed)
        check_run_range(p)  # the case command's admissibility and run range
        out = check_output_folder(a.out, option="--out", kind="render", replace=False)
        existing = [f for f in frames if f.exists()]
        if existing:  # frames are never overwritten, not even this program's own
            raise ParameterError(f"--out {a.out} already holds {existing[0].name}; choose another folder")
    except ParameterError as exc:
        return fail(str(exc))
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        return fail("Exudyn's renderer needs a display; without one run: xvfb-run -a vpocket-crb render ...")
    try:
        out.mkdir(parents=True, exist_ok=True)
        with FolderLock(out):
            written = _render(a, p, frames)
            write_manifest(out, "render")
    except ParameterError as exc:  # the folder in use by another render
        return fail(str(exc))
    except Exception as exc:  # noqa: BLE001 - a message, never a traceback (VPOCKET_CRB_TRACEBACK=1 shows it)
        if traceback_wanted():
            raise
        return unexpected_failure(PROG, "rendering failed", exc, suffix="")
    for f in written:
        print(f)
    return 0


#: RK4 step of the rendered run / s, and its longest simulated time / s.
STEP = 1.0e-6
MAX_T_END = 0.1


def _render(a: argparse.Namespace, p: object, frames: list[Path]) -> list[Path]:
    from vpocket_crb.contact_callbacks import bearing_forces as bf
    from vpocket_crb.models.engines import graphics
    from vpocket_crb.models.engines.exudyn_model import ExudynBearing

    step = STEP
    n_steps = int(round(a.t_end / step))
    every = max(1, n_steps // max(1, a.frames - 1)) if a.frames > 1 else n_steps
    model = ExudynBearing(p, step=step, record_period=every * step, sensors=False)
    graphics.add_bearing_graphics(model)
    model.run(n_steps * step)
    arr = model.recording.arrays()
    picks = np.unique(np.linspace(0, len(arr["t"]) - 1, a.frames).round().astype(int))

    SC = model.SC
    graphics.set_view(SC, size=tuple(a.size))
    vs = SC.visualizationSettings
    vs.exportImages.saveImageSingleFile = True
    vs.exportImages.saveImageFormat = "PNG"
    SC.renderer.Start()
    written = []
    try:
        for n, i in enumerate(picks):
            q = np.concatenate([arr["q"][i], np.zeros(bf.N_ACC)])
            graphics.show_state(model.mbs, q, float(arr["t"][i]))
            vs.exportImages.saveImageFileName = str(frames[n].with_suffix(""))
            SC.renderer.RedrawAndSaveImage()
            written.append(frames[n])
    finally:
        SC.renderer.Stop()
    return written


if __name__ == "__main__":
    sys.exit(main())
