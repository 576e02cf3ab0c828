"""docs/model.md §10.4's cost table is the rendering of the committed benchmark files, and the
benchmark's full-study estimate adds up per-case costs as documented."""

import json
from pathlib import Path

import pytest
from vpocket_crb.benchmarks import cost_doc, suite

ROOT = Path(__file__).resolve().parents[1]


def test_cost_table_in_the_docs_matches_the_benchmark_files():
    before = json.loads((ROOT / "docs" / "data" / "benchmark_before.json").read_text())
    after = json.loads((ROOT / "docs" / "data" / "benchmark.json").read_text())
    parts = json.loads((ROOT / "docs" / "data" / "kernel_parts.json").read_text())
    doc = (ROOT / "docs" / "model.md").read_text()
    block = doc.split("<!-- cost-table begin -->\n", 1)[1].split("<!-- cost-table end -->", 1)[0]
    assert block == cost_doc.cost_table(before, after)
    block = doc.split("<!-- kernel-parts begin -->\n", 1)[1].split("<!-- kernel-parts end -->", 1)[0]
    assert block == cost_doc.parts_table(parts) + "\n"
    assert doc == cost_doc.render_cost_doc(doc, before, after, parts)  # the quoted figures too (scripts/cost_doc.py)
    readme = (ROOT / "README.md").read_text()
    assert "<!-- bench:default_window_ms -->" in readme  # the default case's own times: docs/data/first_run.json
    assert readme == cost_doc.render_bench_values(readme, after)
    for key in ("bodies_only_ms_per_step", "empty_callback_ms_per_step", "ratio_model_to_empty_callback",
                "ratio_ode_to_builtin", "default_case_wall_s", "crossing_ms_per_step", "full_study_wall_s"):
        assert key in after
    assert after["full_study"]["returncode"] == 0 and after["full_study"]["engine"] == "ode"


def test_cost_values_by_hand():
    """The quoted figures from a made-up benchmark file: the window at the model's and at the crossing's
    cost per step, the shares of the study's case time."""
    after = {"step_s": 2e-6, "default_case": {"simulated_s": 0.105}, "crossing_ms_per_step": 0.04,
             "ratio_crossing_to_empty_callback": 1.5,
             "cpu_ms_per_step": {"model": 0.06, "ode": 0.013, "ode_arc": 0.052},
             "full_study": {"per_case": {"start_v_s": 100.0, "start_arc_s": 30.0, "window_v_s": 50.0,
                                         "window_arc_s": 20.0}}}
    v = cost_doc.cost_values(after)
    assert v["window_s"] == f"{52500 * 0.06e-3:.1f}" and v["window_floor_s"] == f"{52500 * 0.04e-3:.1f}"
    assert v["study_start_share"] == "65 %" and v["study_arc_share"] == "25 %"  # 130/200, 50/200
    assert v["arc_over_v"] == "4.0" and v["crossing_ratio"] == "1.50"
    assert v["default_window_ms"] == "105" and v["default_case_s"] == "—" and v["default_floor_s"] == "—"
    after["default_case"].update(balanced_start_wall_s=1.5, rest_wall_s=2.0)
    assert cost_doc.cost_values(after)["default_floor_s"] == f"{52500 * 0.04e-3 + 1.5 + 2.0:.1f}"


def test_study_estimate_by_hand(tmp_path, monkeypatch):
    """Two V cases and one arc case: start at the ODE's cost, window at the model's, per shape."""
    data = tmp_path / "docs" / "data"
    data.mkdir(parents=True)
    (data / "speed.csv").write_text("case_id,pocket,simulated_s\na,v,0.05\nb,arc,0.1\n")
    (data / "load.csv").write_text("case_id,pocket,simulated_s\na,v,0.05\nc,v,0.2\n")  # a again: counted once
    monkeypatch.setattr(suite, "ROOT", tmp_path)
    cpu = {"ode": 0.02, "ode_arc": 0.08, "model": 0.07, "model_arc": 0.13}
    est = suite.study_estimate(cpu, 2e-6, 0.4, workers=2)
    start_steps = 0.4 / 4e-6  # 1e5 steps of the ODE at the start's step
    by_hand = (2 * start_steps * 0.02e-3 + start_steps * 0.08e-3  # starts: V, V, arc
               + (0.05 + 0.2) / 2e-6 * 0.07e-3 + 0.1 / 2e-6 * 0.13e-3)  # windows
    assert est["cases"] == 3
    assert est["cpu_s_all_cases"] == pytest.approx(by_hand, rel=1e-12)
    # a row run on the ODE twin has its window at the ODE's cost
    (data / "speed.csv").write_text("case_id,pocket,simulated_s,engine\na,v,0.05,ode\nb,arc,0.1,ode\n")
    est = suite.study_estimate(cpu, 2e-6, 0.4, workers=2)
    by_hand = (2 * start_steps * 0.02e-3 + start_steps * 0.08e-3
               + 0.05 / 2e-6 * 0.02e-3 + 0.2 / 2e-6 * 0.07e-3 + 0.1 / 2e-6 * 0.08e-3)
    assert est["cpu_s_all_cases"] == pytest.approx(by_hand, rel=1e-12)
    assert est["estimated_wall_s"] == pytest.approx(by_hand / 2, rel=1e-12)


def test_floors_run_the_model_loop():
    """The floor variants build and run with ExudynBearing's chunked loop; the empty callback is
    called four times per RK4 step (RK44), the bodies-only system has no generic object."""
    from vpocket_crb.benchmarks.callback_overhead import make_floor
    from vpocket_crb.models.params.parameters import BearingParams

    p = BearingParams().replace(geometry__n_rollers=8)
    calls = []
    m = make_floor("empty_callback", 2e-6, params=p)
    inner = m._force_callback
    m.mbs.SetObjectParameter(m.mbs.systemData.NumberOfObjects() - 1, "forceUserFunction",
                             lambda *a: (calls.append(1), inner(*a))[1])
    m.run(100 * 2e-6, stop=lambda _m: False)
    assert m.steps_done == 100 and len(calls) == 400
    b = make_floor("bodies_only", 2e-6, params=p)
    b.run(50 * 2e-6, stop=lambda _m: False)
    assert b.steps_done == 50 and b.mbs.systemData.NumberOfObjects() == p.geometry.n_rollers + 2


def test_study_split_adds_the_case_files_by_part_and_shape(tmp_path):
    """full_study.per_case: the starts' and the stable-stage runs' wall times of the case files, V and arc
    apart, by hand from three made-up cases."""
    cases = tmp_path / "cases"
    cases.mkdir()
    bursts = {"a": [0.015, 0.015, 0.04, 0.06], "b": [0.015, 0.04, 0.04, 0.06, 0.06], "c": [0.015]}
    simulated = {"a": 0.23, "b": 0.315, "c": 0.115}  # the bursts plus one or two 0.1 s settling runs
    for name, pocket, start, window in (("a", "v", 1.5, 0.75), ("b", "v", 2.0, 1.0), ("c", "arc", 4.0, 8.5)):
        its = [{"burst_s": b} for b in bursts[name]]
        (cases / f"{name}.json").write_text(json.dumps({"row": {"pocket": pocket, "wall_s": window},
                                                        "summary": {"start": {"wall_s": start, "iterations": its,
                                                                              "simulated_s": simulated[name]}}}))
    split = suite._study_split(tmp_path)
    phases = split.pop("start_simulated_s")
    assert split == {"start_v_s": 3.5, "start_arc_s": 4.0, "window_v_s": 1.75, "window_arc_s": 8.5,
                     "cases_v": 2, "cases_arc": 1}
    assert phases == pytest.approx({"bracket": 4 * 0.015, "refine": 3 * 0.04, "accept": 3 * 0.06, "settle": 0.3},
                                   abs=1e-12)
    # a warm start would skip the search (bracket and refinement): the study less that share of its starts
    after = {"full_study_wall_s": 100.0, "full_study": {"per_case": {**split, "start_simulated_s": phases}}}
    search = (0.06 + 0.12) / 0.66
    start_share = 7.5 / 17.75
    assert cost_doc.cost_values(after)["study_perfect_hint_s"] == f"{100.0 * (1 - search * start_share):.0f}"
    assert cost_doc.cost_values(after)["start_settle_share"] == f"{100 * 0.3 / 0.66:.0f} %"


def test_the_kernel_parts_add_up_to_an_evaluation():
    """docs/data/kernel_parts.json: the parts of an evaluation, each timed in a loop of its own, add up to about
    the whole evaluation timed in the same run: not below 0.9 of it (the rest, the zeroing, the external loads
    and the powers' store, is small), and not above 1.4 (timed apart a part loses the overlap with its
    neighbours that the processor finds in a whole evaluation; measured 1.2-1.25 for the V pocket in repeated
    runs); the sub-parts of loop A lie within it; the arc pocket runs no loop B (it has no flat wall); and at the
    default case every roller presses on the outer raceway (its centrifugal force) and few on the inner (the
    load zone of 100 N)."""
    from vpocket_crb.benchmarks.kernel_parts import TOP_PARTS

    result = json.loads((ROOT / "docs" / "data" / "kernel_parts.json").read_text())
    for pocket, r in result["pockets"].items():
        us = r["us_per_evaluation"]
        assert 0.9 < sum(us[k] for k in TOP_PARTS if k in us) / us["evaluation"] < 1.4, pocket
        assert us["raceways_states"] + us["raceways_laws_library"] < us["raceways"]
        assert r["share"]["raceways"] == pytest.approx(us["raceways"] / us["evaluation"], rel=1e-12)
        assert r["loaded_contacts"]["outer"] == r["rollers"] == 26
        assert 0 < r["loaded_contacts"]["inner"] < 13
    assert "flat_walls_open" in result["pockets"]["v"]["us_per_evaluation"]
    assert "flat_walls_open" not in result["pockets"]["arc"]["us_per_evaluation"]


def test_kernel_parts_runs_on_a_short_round():
    """The measurement itself, on a few evaluations: every part of the V pocket timed, positive."""
    from vpocket_crb.benchmarks.kernel_parts import PARTS, kernel_parts

    r = kernel_parts("v", evaluations=20, rounds=1)
    us = r["us_per_evaluation"]
    assert set(us) == set(PARTS) | {"evaluation"}
    assert all(v > 0.0 for v in us.values())
    assert all(r["share"][k] == us[k] / us["evaluation"] for k in PARTS)


def test_the_best_round_is_kept():
    """``_best_us`` keeps the cheapest round: a loop that burns 6, 2 and 4 ms of CPU time in its three rounds
    (after the compile call) gives 2 ms per call, within the clock's granularity."""
    import time

    from vpocket_crb.benchmarks.kernel_parts import _best_us

    costs = iter([0.0, 6e-3, 2e-3, 4e-3])

    def burn(n):
        c0, dt = time.process_time(), next(costs)
        while time.process_time() - c0 < dt:
            pass
    assert _best_us(burn, (), evaluations=1, rounds=3) == pytest.approx(2e3, rel=0.25)
