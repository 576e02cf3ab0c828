"""scripts/animate.py on a tiny run (6 rollers, 1 ms, written by scripts/run_case.py)."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def _animate() -> ModuleType:
    return importlib.import_module("vpocket_crb.commands.animate")


def _drawing() -> ModuleType:
    return importlib.import_module("vpocket_crb.models.plotting.animation")


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("anim") / "run"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "run_case.py"), "--rollers", "6", "--t-end", "0.001",
                        "--out", str(out), "--no-plots", "--quiet"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 3, r.stderr  # written, but 1 ms is no converged stable stage: exit 3
    assert (out / "timeseries.npz").is_file() and (out / "summary.json").is_file()
    return out


def test_gif_has_the_requested_frames(tiny_run: Path, tmp_path: Path) -> None:
    gif = tmp_path / "sub" / "bearing.gif"
    rc = _animate().main(["--run", str(tiny_run), "--out", str(gif), "--frames", "5", "--fps", "10", "--dpi", "40"])
    assert rc == 0
    assert gif.is_file() and gif.stat().st_size > 1000
    with Image.open(gif) as im:
        assert im.format == "GIF"
        assert im.n_frames == 5
    assert not list(gif.parent.glob(".tmp_anim_*"))  # no temporary file left behind


def test_more_frames_than_samples_uses_every_sample(tiny_run: Path, tmp_path: Path) -> None:
    t = np.load(tiny_run / "timeseries.npz")["t"]
    n = int(np.sum((t >= 2e-4 - 1e-12) & (t <= 4e-4 + 1e-12)))
    assert 2 <= n < 50
    gif = tmp_path / "window.gif"
    rc = _animate().main(["--run", str(tiny_run), "--out", str(gif), "--frames", "50", "--t0", "2e-4", "--t1", "4e-4",
                          "--dpi", "30"])
    assert rc == 0
    with Image.open(gif) as im:
        assert im.n_frames == n


def test_still_and_window(tiny_run: Path, tmp_path: Path) -> None:
    png = tmp_path / "still.png"
    rc = _animate().main(["--run", str(tiny_run), "--still", str(png), "--t0", "2e-4", "--t1", "6e-4",
                          "--frames", "3", "--exaggerate", "1"])
    assert rc == 0
    with Image.open(png) as im:
        assert im.format == "PNG" and im.size[0] > 500
    assert not (tiny_run / "animation.gif").exists()  # only the still was asked for


def test_frame_positions_and_arrows(tiny_run: Path) -> None:
    """Drawn positions: true at K = 1, radial offsets from the pitch circle times K otherwise;
    arrow vectors are the recorded forces along the contact normals."""
    an = _drawing()
    summary, arr, geo = an.load_run(tiny_run)
    i = len(arr["t"]) - 1
    true = an.frame_state(geo, arr, i, 1.0)
    xy = arr["q"][i].reshape(geo.z + 2, 3)[1:geo.z + 1, :2]
    assert np.allclose(true.rollers, xy * 1e3, rtol=0, atol=1e-12)
    k = 25.0
    big = an.frame_state(geo, arr, i, k)
    rho, rho_k = np.hypot(*xy.T), np.hypot(*(big.rollers / 1e3).T)
    assert np.allclose(rho_k - geo.rm, k * (rho - geo.rm), rtol=1e-9, atol=1e-15)
    assert np.allclose(np.arctan2(big.rollers[:, 1], big.rollers[:, 0]), np.arctan2(xy[:, 1], xy[:, 0]))
    assert np.allclose(big.ring_c, k * arr["q"][i, :2] * 1e3)
    cols = [str(c) for c in arr["rec_columns"]]
    rec = arr["rec"][i].astype(float)
    _, vec = true.arrows["raceway"]
    mag = np.hypot(vec[:, 0], vec[:, 1])
    assert np.allclose(mag[:geo.z], rec[:, cols.index("Fn_in")])
    assert np.allclose(mag[geo.z:], rec[:, cols.index("Fn_out")])
    _, vec = true.arrows["pocket"]
    walls = np.hypot(vec[:, 0], vec[:, 1]).reshape(4, geo.z)
    for w, name in enumerate(("Fn_a", "Fn_b", "Fn_c", "Fn_d")):
        assert np.allclose(walls[w], rec[:, cols.index(name)])
    assert summary["inputs"]["geometry"]["n_rollers"] == geo.z == 6


def test_bad_input_exits_2_and_writes_nothing(tiny_run: Path, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    an = _animate()
    gif = tmp_path / "x.gif"
    assert an.main(["--run", str(tmp_path / "nope"), "--out", str(gif)]) == 2
    assert "no such run folder" in capsys.readouterr().err
    incomplete = tmp_path / "incomplete"
    incomplete.mkdir()
    shutil.copy(tiny_run / "summary.json", incomplete / "summary.json")
    assert an.main(["--run", str(incomplete), "--out", str(gif)]) == 2
    assert "missing timeseries.npz" in capsys.readouterr().err
    broken = tmp_path / "broken"
    broken.mkdir()
    shutil.copy(tiny_run / "summary.json", broken / "summary.json")
    (broken / "timeseries.npz").write_bytes(b"not a zip file")
    assert an.main(["--run", str(broken), "--out", str(gif)]) == 2
    assert an.main(["--run", str(tiny_run), "--out", str(gif), "--frames", "0"]) == 2
    assert an.main(["--run", str(tiny_run), "--out", str(gif), "--t0", "1.0"]) == 2
    assert an.main(["--run", str(tiny_run), "--out", str(tmp_path / "x.avi")]) == 2
    assert an.main(["--run", str(tiny_run), "--out", str(gif), "--fps", "0"]) == 2
    import matplotlib.animation as manimation

    if not manimation.writers.is_available("ffmpeg"):
        assert an.main(["--run", str(tiny_run), "--out", str(tmp_path / "x.mp4")]) == 2
        assert "ffmpeg" in capsys.readouterr().err
    assert not gif.exists() and not (tmp_path / "x.mp4").exists() and not (tmp_path / "x.avi").exists()
    assert not list(tmp_path.rglob("*.gif"))
