"""docs/thermal.md §7.3 against its committed data: the page's tables are what scripts/thermal_traction_study.py
writes from docs/data/thermal_traction_study.csv and .json, and the JSON's feedback and flows are recomputed
here from the CSV rows (by hand, not by the script's functions); the flows run follow the study's rule."""

from __future__ import annotations

import csv
import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT / "docs" / "data" / "thermal_traction_study.csv"
JSON = ROOT / "docs" / "data" / "thermal_traction_study.json"
LIMIT = 120.0
_SPEC = importlib.util.spec_from_file_location("thermal_traction_study", ROOT / "scripts" / "thermal_traction_study.py")
tts = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(tts)


def rows():
    with CSV.open(newline="") as fh:
        return list(csv.DictReader(fh))


def test_page_is_generated_from_the_data():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "thermal_traction_study.py"), "--page", "--check"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr + r.stdout


def test_feedback_recomputed_from_the_rows():
    s = json.loads(JSON.read_text(encoding="utf-8"))
    assert s["limit_inner_ring_C"] == LIMIT and s["speed_rpm"] == 24000.0
    by = {(float(r["load_N"]), float(r["oil_flow_l_min"])): r for r in rows()}
    assert s["feedback"], "no feedback case"
    for load, e in s["feedback"].items():
        r = by[(float(load), 1.0)]
        p, p0 = float(r["power_W"]), float(r["inlet_power_W"])
        assert e["power_change"] == pytest.approx(p / p0 - 1.0, rel=1e-12)
        race = float(r["power_raceway_inner_W"]) + float(r["power_raceway_outer_W"])
        race0 = float(r["inlet_power_raceway_inner_W"]) + float(r["inlet_power_raceway_outer_W"])
        assert e["raceway_share"] == pytest.approx(race / p, rel=1e-12)
        assert e["inlet_raceway_share"] == pytest.approx(race0 / p0, rel=1e-12)
        assert (e["cage_slip"], e["inlet_cage_slip"]) == (float(r["cage_slip"]), float(r["inlet_cage_slip"]))
        # the parts add up to the totals (both states)
        parts = ("pocket", "raceway_inner", "raceway_outer", "churning", "cage_guide")
        assert sum(float(r[f"power_{c}_W"]) for c in parts) == pytest.approx(p, abs=0.03)
        assert sum(float(r[f"inlet_power_{c}_W"]) for c in parts) == pytest.approx(p0, abs=0.03)


def test_flows_follow_the_rule_and_the_interpolation():
    s = json.loads(JSON.read_text(encoding="utf-8"))
    loads: dict[float, dict[float, float]] = {}
    for r in rows():
        loads.setdefault(float(r["load_N"]), {})[float(r["oil_flow_l_min"])] = float(r["T_inner_ring_C"])
    assert sorted(loads) == [100.0, 300.0, 500.0, 700.0, 900.0]
    for load, pts in loads.items():
        flows = sorted(pts)
        assert 1.0 in flows  # every load starts at 1 L/min
        if pts[1.0] < LIMIT:  # below the limit there: at most 0.5 L/min besides
            assert set(flows) <= {0.5, 1.0}
        else:  # above: raised 1 -> 2 -> 4 while above
            assert flows == [1.0, 2.0, 4.0][:len(flows)]
            assert all(pts[q] >= LIMIT for q in flows[:-1])
        e = s["flow_at_limit"][f"{load:g}"]
        below = [q for q in flows if pts[q] < LIMIT]
        above = [q for q in flows if pts[q] >= LIMIT]
        if not above:
            assert e == {"flow_l_min": None, "bound": "below the limit at every flow run", "at_most_l_min": min(below)}
        elif not below:
            assert e["flow_l_min"] is None and e["at_least_l_min"] == max(above)
        else:
            q1, q2 = max(above), min(below)  # T(q1) >= limit > T(q2), adjacent flows; T linear in 1/q between them
            assert q2 > q1
            t1, t2 = pts[q1], pts[q2]
            x = 1.0 / q2 + (LIMIT - t2) / (t1 - t2) * (1.0 / q1 - 1.0 / q2)
            assert e["flow_l_min"] == pytest.approx(1.0 / x, rel=1e-12)
            assert e["bracket_l_min"] == [q1, q2]
            assert q1 < e["flow_l_min"] <= q2


def test_the_coupled_cases_bands_belong_to_the_study():
    """The bands of the coupled cases (docs/data/band_thermal_eyring_24000rpm_<load>N[_<flow>Lmin].json,
    `vpocket-crb band --thermal` with the rheological law's specification): each nominal case is its study row
    (two separate runs of the same inputs), its percentiles are ordered, and it sampled the law's
    specification; the 1 L/min rows at 100 and 900 N have one."""
    found = 0
    for row in rows():
        path = ROOT / "docs" / "data" / tts.band_name(float(row["load_N"]), float(row["oil_flow_l_min"]))
        if not path.is_file():
            continue
        found += 1
        band = json.loads(path.read_text(encoding="utf-8"))
        assert band["operating_point"]["load_N"] == float(row["load_N"]) and band["design"]["seed"] == 1
        out = band["outputs"]
        for node in ("inner_ring", "rollers", "cage", "outer_ring", "oil", "housing"):
            o = out[f"temperatures_C.{node}"]
            assert o["nominal"] == pytest.approx(float(row[f"T_{node}_C"]), abs=6e-4), (path.name, node)
            assert o["p05"] <= o["p50"] <= o["p95"]
        assert out["dissipated_power_W.total"]["nominal"] == pytest.approx(float(row["power_W"]), abs=6e-3)
        names = {p["name"] for p in band["design"]["parameters"]}
        assert {"eyring_stress", "limiting_shear_temperature_slope", "cavity_convection_constant"} <= names
        assert "traction_scale" not in names
    assert found >= 2 and (ROOT / "docs" / "data" / tts.band_name(900.0, 1.0)).is_file()


def test_band_names_by_hand():
    assert tts.band_name(100.0, 1.0) == "band_thermal_eyring_24000rpm_100N.json"
    assert tts.band_name(700.0, 0.5) == "band_thermal_eyring_24000rpm_700N_0.5Lmin.json"


def test_the_prose_on_the_900N_band_is_the_bands():
    """thermal.md: at 900 N, 1 L/min, the inner ring's 5 % point lies above the 120 degC limit and its median
    above the nominal; four samples left out (the table's last column)."""
    band = json.loads((ROOT / "docs" / "data" / "band_thermal_eyring_24000rpm_900N.json").read_text(encoding="utf-8"))
    inner = band["outputs"]["temperatures_C.inner_ring"]
    assert inner["p05"] > 120.0 and inner["p50"] > inner["nominal"]
    assert band["cases"]["samples"] - band["cases"]["used"] == 4
    page = " ".join((ROOT / "docs" / "thermal.md").read_text(encoding="utf-8").split())
    assert "At 900 N the inner ring's 5 % point lies above the 120 °C limit" in page
    assert "| 900 | 1 | " in page and "| 12 of 16, seed 1 |" in page


def test_the_prose_on_the_1_l_min_bands_is_the_bands():
    """thermal.md §7.3: at 1 L/min the inner ring's 95 % point lies below 120 degC at 300 N and above it from
    500 N; its median below the limit at 500 N and above it at 700 N, where the chosen bearing stays below."""
    def inner(load):
        band = json.loads((ROOT / "docs" / "data" / tts.band_name(load, 1.0)).read_text(encoding="utf-8"))
        return band["outputs"]["temperatures_C.inner_ring"]
    assert inner(300.0)["p95"] < LIMIT < inner(500.0)["p95"] < inner(700.0)["p95"] < inner(900.0)["p95"]
    assert inner(500.0)["p50"] < LIMIT < inner(700.0)["p50"]
    assert inner(700.0)["nominal"] < LIMIT
    page = " ".join((ROOT / "docs" / "thermal.md").read_text(encoding="utf-8").split())
    assert ("the inner ring's 95 % point lies below the limit at 300 N and above it from 500 N, and its median "
            "passes the limit between 500 and 700 N") in page
