"""The tutorial steps (docs/tutorial.md, scripts/tutorial/) in --short mode: each writes its figure,
and its headline number agrees with a value computed here by hand.

All six steps run in this one process (imported, ``main(argv)``), so Exudyn, numba and matplotlib
are imported once; together they take about 15-20 s on the 2-core machine.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[1]
TUTORIAL = ROOT / "scripts" / "tutorial"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# by hand (Table 1, docs/model.md §1): raceways 109.975 / 130.025 mm, roller 10 x 7 mm, steel 7850 kg/m^3
R_IN = 0.5 * 109.975e-3
R_OUT = 0.5 * 130.025e-3
R = 5.0e-3
M_ROLLER = 7850.0 * math.pi * R**2 * 7.0e-3
M_RING = 7850.0 * math.pi * (R_IN**2 - 0.05**2) * 0.020  # bore 100 mm to raceway, width 20 mm
W_24000 = 24000.0 * 2.0 * math.pi / 60.0


def _load(name: str) -> ModuleType:
    if str(TUTORIAL) not in sys.path:
        sys.path.insert(0, str(TUTORIAL))
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, TUTORIAL / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def out_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("tutorial_figures")


def _run(name: str, out: Path) -> dict:
    res = _load(name).main(["--short", "--out", str(out)])
    fig = Path(res["figure"])
    assert fig.parent == out and fig.name == f"{name}.png"
    assert fig.stat().st_size > 10_000
    assert fig.read_bytes()[:8] == PNG_MAGIC
    return res


def test_step1_outer_force_is_centrifugal(out_dir: Path) -> None:
    res = _run("step1_one_roller", out_dir)
    # the roller orbits at the epicyclic cage speed w_i/2 (1 - D/d_m) and sits on the outer raceway
    w_orbit = 0.5 * W_24000 * (1.0 - 10.0 / 120.0)
    f_cf = M_ROLLER * w_orbit**2 * (R_OUT - R)
    assert f_cf == pytest.approx(343.6, rel=1e-3)
    assert res["outer_force_N"] == pytest.approx(f_cf, rel=3e-3)
    assert res["outer_force_N"] == pytest.approx(res["centrifugal_force_N"], rel=1e-3)
    assert res["inner_force_max_N"] == 0.0  # the clearance never closes
    assert res["roller_spin_max_rad_s"] == 0.0  # normal forces pass through the centre: no spin
    assert res["ring_speed_rad_s"] == pytest.approx(W_24000, rel=1e-12)


def test_step2_roller_reaches_pure_rolling(out_dir: Path) -> None:
    res = _run("step2_traction", out_dir)
    w_i = 1500.0 * 2.0 * math.pi / 60.0
    # rolling on both raceways: the centre moves at half the ring's surface speed w_i R_i
    assert res["orbit_speed_rad_s"] == pytest.approx(w_i * 0.055 / 0.120, rel=2e-3)
    assert res["spin_rad_s"] == pytest.approx(-w_i * 0.055 / (2.0 * R), rel=2e-3)
    assert abs(res["slip_in_end_m_s"]) < 0.01 and abs(res["slip_out_end_m_s"]) < 0.01
    assert res["ring_speed_rad_s"] == pytest.approx(w_i, rel=1e-12)


def test_step3_load_distribution(out_dir: Path) -> None:
    res = _run("step3_all_rollers", out_dir)
    # the Python-load model and the compiled callback integrate the same motion
    assert res["python_vs_compiled_max_dq_m"] < 1e-12
    load = 900.0 + M_RING * 9.81
    assert res["ring_load_N"] == pytest.approx(load, rel=1e-3)
    assert res["inner_forces_vertical_N"] == pytest.approx(load, rel=0.02)  # the rollers carry the ring
    assert res["ring_drop_um"] == pytest.approx(res["ring_drop_quasi_static_um"], rel=0.02)
    assert res["max_inner_force_N"] == pytest.approx(res["max_inner_force_quasi_static_N"], rel=0.12)
    assert res["centrifugal_force_N"] == pytest.approx(343.6, rel=0.01)


def test_step4_pocket_gaps(out_dir: Path) -> None:
    res = _run("step4_cage_pockets", out_dir)
    for shape in ("v", "arc"):
        # the kernel's smallest gap equals the one recomputed here from the node coordinates
        assert res[f"{shape}_gap_recomputed_max_err_m"] < 1e-9
        assert res[f"{shape}_min_gap_um"] > 0.0
        assert res[f"{shape}_max_wall_force_N"] > 0.0
        assert res[f"{shape}_pocket_power_W"] > 0.0


def test_step5_guide_eccentricity(out_dir: Path) -> None:
    res = _run("step5_guide_land", out_dir)
    for guidance in ("inner", "outer"):
        assert res[f"{guidance}_eps_recomputed_max_err"] < 1e-9
        assert 0.0 <= res[f"{guidance}_eps_max"] < 1.0
        assert res[f"{guidance}_guide_power_W"] > 0.0
    # the cage starts centred on the origin, the inner ring lowered by its load: eps(0) = drop / c
    assert res["inner_eps_max"] >= 27e-6 / 0.25e-3 * 0.95


def test_step6_power_and_audit(out_dir: Path) -> None:
    res = _run("step6_power_loss", out_dir)
    assert res["ring_speed_sensor_rad_s"] == pytest.approx(W_24000, rel=1e-12)
    assert res["sensor_vs_record_max_J"] < 1e-9
    assert abs(res["energy_residual"]) < 1e-4
    assert res["eq18_total_W"] == pytest.approx(res["eq18_sum_of_components_W"], rel=1e-12)
    # drive power: exact (accumulator) against the mean of the sampled torque x speed
    assert res["drive_power_W"] == pytest.approx(res["drive_power_sampled_W"], rel=0.02)
    # churning: the restored eq. (16) on the samples and the accumulated dissipation are one law
    assert res["eq_churning_W"] == pytest.approx(res["dissipated_churning_W"], rel=5e-3)
