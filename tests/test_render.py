"""scripts/render.py: Exudyn's own renderer draws the bearing (the graphics data of models/engines/graphics.py)
and saves PNG frames.  Headless: when no display is set, the test runs the script under xvfb-run
(Debian packages xvfb and libgl1-mesa-dri, installed by .ci/run)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "render.py"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _render(out: Path, *extra: str) -> subprocess.CompletedProcess:
    cmd = [sys.executable, str(SCRIPT), "--out", str(out), *extra]
    if not os.environ.get("DISPLAY"):
        assert shutil.which("xvfb-run") and shutil.which("xauth"), (
            "no display and no virtual X server: the renderer's test needs Debian's xvfb, xauth and "
            "libgl1-mesa-dri (apt-get install -y xvfb xauth libgl1-mesa-dri; README.md, 'Set-up')")
        cmd = ["xvfb-run", "-a", *cmd]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=ROOT)


def test_render_writes_frames_of_a_short_run(tmp_path: Path) -> None:
    out = tmp_path / "frames"
    proc = _render(out, "--size", "400", "400")
    assert proc.returncode == 0, proc.stderr
    frames = sorted(out.glob("frame_*.png"))
    assert [f.name for f in frames] == [f"frame_{i:03d}.png" for i in range(4)]
    images = []
    for f in frames:
        assert f.read_bytes()[:8] == PNG_MAGIC
        img = mpimg.imread(f)[..., :3]
        assert img.shape[:2] == (400, 400)
        images.append(img)
    first = images[0]
    # the bearing is drawn: a large share of the pixels is not background white
    drawn = np.mean(np.any(first < 0.9, axis=-1))
    assert drawn > 0.15
    # the cage's bronze (red > green > blue by a margin) and the rollers' blue are both there
    r, g, b = first[..., 0], first[..., 1], first[..., 2]
    assert np.mean((r > g + 0.1) & (g > b + 0.1)) > 0.002
    assert np.mean((b > r + 0.15) & (b > 0.5)) > 0.02
    # the bodies turn between frames: the images differ
    assert np.mean(np.any(np.abs(images[-1] - first) > 0.2, axis=-1)) > 0.002
    # the script refuses to overwrite its own earlier frames, with exit code 2 and a message
    again = _render(out, "--size", "400", "400")
    assert again.returncode == 2 and "already holds frame_000.png" in again.stderr


def test_render_rejects_bad_options(tmp_path: Path) -> None:
    proc = subprocess.run([sys.executable, str(SCRIPT), "--out", str(tmp_path / "x"), "--frames", "0"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "--frames" in proc.stderr
    assert not (tmp_path / "x").exists()
