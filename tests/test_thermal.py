"""The thermal network (models/thermal/network.py) and its coupling to the dynamics (models/thermal/coupling.py)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams, ParameterError, load_toml
from vpocket_crb.models.thermal.coupling import (
    Coupling,
    apply_supply,
    film_temperature,
    run_thermal_case,
    slowest_time_constant,
    viscosity_law,
    with_film_temperature,
)
from vpocket_crb.models.thermal.network import (
    NODES,
    Edge,
    Network,
    OilSupply,
    OperatingState,
    ThermalParams,
    bearing_network,
    blok_partition,
    cylinder_wall_resistance,
    fin_conductance,
    flat_plate_h,
    hertz_half_width,
    load_thermal_toml,
    moving_band_conductance,
    oil_viscosity_default,
    parker_oil_fraction,
    steady_state,
    warm_up,
)

Z = 8  # few rollers keep the coupled runs short


def _const(g: float):
    return lambda T: g


def _state(scale: float = 1.0, speed: float = 1.0) -> OperatingState:
    """An operating state of the order of the default case (26 rollers, 24000 r/min)."""
    diss = {"pocket": 40.8, "raceway_inner": 390.4, "raceway_outer": 2.6, "churning": 3.0, "cage_guide": 46.1}
    diss = {k: v * scale for k, v in diss.items()}
    diss["total"] = sum(diss.values())
    return OperatingState(diss, 2513.27 * speed, 115.9 * speed, -1294.0 * speed, (4.0,) * 26, (7.5,) * 26)


# -- the generic network against closed forms ---------------------------------------------------
def test_one_node_limit_is_n_over_w():
    N, W, C, T0 = 480.0, 28.7, 900.0, 40.0
    net = Network(("a",), np.array([C]), (Edge("a-b", "a", "oil_inlet", _const(W)),),
                  {"ambient": T0, "oil_inlet": T0}, np.array([N]))
    ss = steady_state(net)
    assert ss.temperatures_C["a"] - T0 == pytest.approx(N / W, rel=1e-13)
    # warm-up: T0 + N/W (1 - exp(-W t / C))
    t, T = warm_up(net, 5 * C / W, T0=[T0])
    assert np.allclose(T[:, 0], T0 + N / W * (1.0 - np.exp(-W * t / C)), atol=1e-5 * N / W)


def test_two_node_network_against_analytic_solution():
    Q1, Q2, G12, G2b, Tb = 300.0, 50.0, 12.0, 40.0, 25.0
    net = Network(("n1", "n2"), np.array([1.0, 1.0]),
                  (Edge("1-2", "n1", "n2", _const(G12)), Edge("2-b", "n2", "ambient", _const(G2b))),
                  {"ambient": Tb, "oil_inlet": Tb}, np.array([Q1, Q2]))
    ss = steady_state(net)
    t2 = Tb + (Q1 + Q2) / G2b
    assert ss.temperatures_C["n2"] == pytest.approx(t2, rel=1e-14)
    assert ss.temperatures_C["n1"] == pytest.approx(t2 + Q1 / G12, rel=1e-14)
    assert ss.heat_flow_W["1-2"] == pytest.approx(Q1, rel=1e-13)
    assert abs(ss.balance_residual) < 1e-14


def test_slowest_time_constant_of_two_nodes_by_hand():
    """Two capacities in a chain to a boundary: the eigenvalues of C^-1 K are (tr -+ sqrt(tr^2 - 4 det)) / 2
    with tr = G12 / C1 + (G12 + G2b) / C2 and det = G12 G2b / (C1 C2); the slowest mode is the smaller."""
    C1, C2, G12, G2b = 900.0, 300.0, 12.0, 40.0
    net = Network(("n1", "n2"), np.array([C1, C2]),
                  (Edge("1-2", "n1", "n2", _const(G12)), Edge("2-b", "n2", "ambient", _const(G2b))),
                  {"ambient": 25.0, "oil_inlet": 25.0}, np.array([100.0, 0.0]))
    tr = G12 / C1 + (G12 + G2b) / C2
    det = G12 * G2b / (C1 * C2)
    assert slowest_time_constant(net) == pytest.approx(2.0 / (tr - math.sqrt(tr * tr - 4.0 * det)), rel=1e-12)


def test_film_temperature_weights_the_films_by_their_powers():
    """The pocket films at the mean of rollers and cage, the guide film at the mean of cage and guiding
    ring, weighted by the pocket and guide powers; the cavity oil when neither dissipates."""
    temps = {"rollers": 70.0, "cage": 60.0, "inner_ring": 80.0, "outer_ring": 50.0, "oil": 45.0}
    p = BearingParams()
    assert p.guide.guidance == "inner"
    assert film_temperature(p, temps, {"pocket": 30.0, "cage_guide": 10.0}) == pytest.approx(
        (30.0 * 65.0 + 10.0 * 70.0) / 40.0, rel=1e-15)
    assert film_temperature(p, temps, {"pocket": 0.0, "cage_guide": 10.0}) == pytest.approx(70.0, rel=1e-15)
    assert film_temperature(p, temps, {"pocket": 0.0, "cage_guide": 0.0}) == 45.0


# -- laws -----------------------------------------------------------------------------------------
def test_flat_plate_is_the_average_of_the_local_laminar_law():
    # mean over x of the local h_x = 0.332 k/x Re_x^1/2 Pr^1/3 is twice the local value at x = L
    u, L, k, nu, pr = 60.0, 0.0145, 0.0966, 3.8e-5, 650.0
    local = quad(lambda x: 0.332 * k / x * math.sqrt(u * x / nu) * pr ** (1 / 3), 0.0, L)[0] / L
    assert flat_plate_h(u, L, k, nu, pr) == pytest.approx(local, rel=1e-9)


def test_cylinder_wall_and_moving_band_by_hand():
    assert cylinder_wall_resistance(0.05, 0.055, 46.6, 0.02) == pytest.approx(
        math.log(1.1) / (2 * math.pi * 46.6 * 0.02), rel=1e-15)
    # moving band: mean over the band of the semi-infinite-solid rise 2 q sqrt(kappa t / pi) / k
    b, l, v, k, kappa, q = 20e-6, 7e-3, 60.0, 46.6, 1.25e-5, 1e8
    tc = 2 * b / v
    mean_rise = quad(lambda t: 2 * q * math.sqrt(kappa * t / math.pi) / k, 0.0, tc, epsabs=0.0, epsrel=1e-12)[0] / tc
    assert moving_band_conductance(b, l, v, k, kappa) == pytest.approx(q * 2 * b * l / mean_rise, rel=1e-9)


def test_fin_conductance_by_hand_and_its_limits():
    """Adiabatic-tip fin (Incropera & DeWitt, Table 3.4 B): h = 50 W/(m^2 K), P = 0.1 m, k = 50 W/(m K),
    A = 1e-4 m^2, L = 0.02 m give m = sqrt(1000)/m, G = sqrt(0.025) tanh(0.02 sqrt(1000)); a short fin
    is its whole surface at the base temperature (h P L), a long one sqrt(h P k A)."""
    assert fin_conductance(50.0, 0.1, 50.0, 1e-4, 0.02) == pytest.approx(
        math.sqrt(0.025) * math.tanh(0.02 * math.sqrt(1000.0)), rel=1e-14)
    assert fin_conductance(50.0, 0.1, 50.0, 1e-4, 1e-5) == pytest.approx(50.0 * 0.1 * 1e-5, rel=1e-6)
    assert fin_conductance(50.0, 0.1, 50.0, 1e-4, 2.0) == pytest.approx(math.sqrt(0.025), rel=1e-12)
    assert fin_conductance(0.0, 0.1, 50.0, 1e-4, 0.02) == 0.0


def test_hertz_half_width_against_the_peak_pressure():
    """Line contact (Johnson, Contact Mechanics, eqs. 4.43 and 4.45): the peak pressure 2 w / (pi b) of
    the half-width must equal sqrt(w E* / (pi R)), w the load per length; no load, no band."""
    load, length, radius, e_star = 900.0, 0.007, 0.0042, 1.137e11
    b = hertz_half_width(load, length, radius, e_star)
    w = load / length
    assert 2.0 * w / (math.pi * b) == pytest.approx(math.sqrt(w * e_star / (math.pi * radius)), rel=1e-14)
    assert hertz_half_width(0.0, length, radius, e_star) == 0.0


def test_blok_partition():
    assert blok_partition(1.0, 30.0, 1.0, 30.0) == 0.5
    assert blok_partition(1.0, 100.0, 1.0, 25.0) == pytest.approx(10.0 / 15.0)
    assert blok_partition(1.0, 0.0, 1.0, 0.0) == 0.5


def test_parker_oil_fraction_by_hand():
    # 200 cm^3/min, 24000 r/min, d_m = 120 mm: 1.2e5 * 200^0.37 / (24000 * 120^1.7) ~ 1.04 %
    x = 1.2e5 * 200.0**0.37 / (24000.0 * 120.0**1.7)
    assert parker_oil_fraction(0.2, 24000.0, 0.12) == pytest.approx(x, rel=1e-12)
    assert x == pytest.approx(0.0104, rel=0.01)


def test_vogel_matches_reynolds_in_value_and_slope_at_the_reference():
    p = BearingParams()
    rey = viscosity_law(p, Coupling(law="reynolds"))
    vog = viscosity_law(p, Coupling(law="vogel"))
    t0, h = p.lubricant.reference_temperature_C, 1e-4
    assert vog(t0) == pytest.approx(p.lubricant.viscosity, rel=1e-12)
    slope = (math.log(vog(t0 + h)) - math.log(vog(t0 - h))) / (2 * h)
    assert slope == pytest.approx(-p.lubricant.temperature_viscosity, rel=1e-6)
    assert rey(100.0) == pytest.approx(0.033 * math.exp(-0.032 * 60.0), rel=1e-12)
    assert vog(100.0) > rey(100.0)  # Vogel flattens above the reference
    b = 0.032 * (40.0 + 95.0) ** 2  # by hand: B = beta (T0 + C)^2
    assert vog(100.0) == pytest.approx(0.033 * math.exp(b / 195.0 - b / 135.0), rel=1e-12)
    assert vog(100.0) == pytest.approx(0.0087, rel=0.01)
    q = with_film_temperature(p, 70.0, rey)
    assert derive(q).viscosity_Pa_s == pytest.approx(rey(70.0), rel=1e-14)


# -- the bearing network --------------------------------------------------------------------------
def _bearing(supply: OilSupply | None = None, st: OperatingState | None = None):
    p = BearingParams()
    return bearing_network(p, derive(p), ThermalParams(), supply or OilSupply(), st or _state())


def _bearing_with(tp: ThermalParams):
    p = BearingParams()
    return bearing_network(p, derive(p), tp, OilSupply(), _state())


def test_bearing_heat_balance_closes_to_round_off():
    net = _bearing()
    ss = steady_state(net)
    assert abs(ss.balance_residual) < 1e-12
    assert sum(ss.sources_W.values()) == pytest.approx(sum(_state().dissipated_power_W[k] for k in
                                                           ("pocket", "raceway_inner", "raceway_outer",
                                                            "churning", "cage_guide")), rel=1e-14)
    T = np.array([ss.temperatures_C[n] for n in NODES])
    assert np.max(np.abs(net.net_inflow(T))) < 1e-9 * sum(ss.sources_W.values())
    # the oil stream carries m_dot c_p (T_oil - T_in)
    m_cp = 1.0e-3 / 60.0 * BearingParams().lubricant.density * ThermalParams().oil_specific_heat
    assert ss.heat_flow_W["oil-oil_stream"] == pytest.approx(m_cp * (ss.temperatures_C["oil"] - 40.0), rel=1e-12)


def test_temperature_errors_are_the_linear_response_to_the_powers_errors():
    """The statistical error of the temperatures: zero for exact powers; else the linearised network's
    response K^-1 dq to the sources the raised powers add (K at the nominal state's conductances, to the
    conductances' own temperature dependence), positive at every node and proportional to the errors."""
    from vpocket_crb.models.thermal.coupling import temperature_errors

    p, tp, supply, st = BearingParams(), ThermalParams(), OilSupply(), _state()
    eta = oil_viscosity_default(p)
    net = bearing_network(p, derive(p), tp, supply, st, viscosity=eta)
    ss = steady_state(net)
    assert temperature_errors(p, tp, supply, st, {}, eta, ss) == dict.fromkeys(NODES, 0.0)
    se = {"pocket": 0.4, "raceway_inner": 1.2, "raceway_outer": 0.05, "churning": 0.02, "cage_guide": 0.3}
    err = temperature_errors(p, tp, supply, st, se, eta, ss)
    raised = dataclasses.replace(st, dissipated_power_W={k: v + se.get(k, 0.0)
                                                         for k, v in st.dissipated_power_W.items()})
    dq = bearing_network(p, derive(p), tp, supply, raised, viscosity=eta).sources - net.sources
    assert dq.sum() == pytest.approx(sum(se.values()), rel=1e-12)  # every watt of error enters a node
    K, _ = net.linear_system(net.conductances(np.array([ss.temperatures_C[n] for n in net.nodes])))
    linear = dict(zip(net.nodes, np.linalg.solve(K, dq), strict=True))
    for n in NODES:
        assert err[n] > 0.0
        # the convection coefficients follow the oil's viscosity, so the conductances move with the
        # temperatures: the fixed-conductance response is within 2 % of the re-solved one
        assert err[n] == pytest.approx(linear[n], rel=0.025), n
    double = temperature_errors(p, tp, supply, st, {k: 2 * v for k, v in se.items()}, eta, ss)
    assert all(double[n] == pytest.approx(2 * err[n], rel=2e-3) for n in NODES)


def test_more_oil_runs_cooler_and_more_heat_runs_hotter():
    base = steady_state(_bearing()).temperatures_C
    more_oil = steady_state(_bearing(OilSupply(flow_l_min=3.0))).temperatures_C
    hotter = steady_state(_bearing(st=_state(scale=2.0, speed=1.25))).temperatures_C
    for n in NODES:
        assert more_oil[n] < base[n]
        assert hotter[n] > base[n]


def test_oil_air_supply_runs_hotter_than_the_jet_and_balances():
    jet = steady_state(_bearing())
    oil_air = steady_state(_bearing(OilSupply(flow_l_min=0.0005, mode="oil-air")))
    assert abs(oil_air.balance_residual) < 1e-12
    for n in NODES:
        assert oil_air.temperatures_C[n] > jet.temperatures_C[n]


@pytest.mark.parametrize("t_in, t_amb", [(40.0, 20.0), (15.0, 30.0)])
def test_every_temperature_above_the_coldest_boundary(t_in, t_amb):
    ss = steady_state(_bearing(OilSupply(inlet_temperature_C=t_in, ambient_temperature_C=t_amb)))
    assert min(ss.temperatures_C.values()) > min(t_in, t_amb)


@pytest.mark.parametrize("scale", [1.0, 8.0])  # x 8: about 3.9 kW, the cavity flow turns turbulent on the way
def test_warm_up_approaches_the_steady_state(scale):
    net = _bearing(st=_state(scale=scale))
    ss = steady_state(net)
    t, T = warm_up(net, 2.0e4)
    assert np.all(np.diff(T[:, NODES.index("housing")]) >= -1e-6)  # monotone to the solver tolerance
    assert np.allclose(T[-1], [ss.temperatures_C[n] for n in NODES], atol=0.05)


def test_supply_mapping():
    p = BearingParams()
    jet = apply_supply(p, OilSupply(flow_l_min=0.2))
    assert jet.lubricant.oil_volume_fraction == pytest.approx(parker_oil_fraction(0.2, 24000.0, 0.12))
    oa = apply_supply(p, OilSupply(flow_l_min=0.001, mode="oil-air", air_flow_nl_min=39.999))
    assert oa.lubricant.oil_volume_fraction == pytest.approx(0.001 / 40.0, rel=1e-12)
    assert oa.pocket.couette_coefficient == pytest.approx(0.5 * math.pi)


def test_thermal_toml_table(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("[operating]\nradial_load = 900.0\n\n[thermal]\nflow_l_min = 2.5\nhousing_convection = 15.0\n")
    assert load_toml(f).operating.radial_load == 900.0
    tp, supply = load_thermal_toml(f)
    assert supply.flow_l_min == 2.5 and tp.housing_convection == 15.0
    f.write_text("[thermal]\nflow_l_min = \"fast\"\n")
    with pytest.raises(ParameterError, match="flow_l_min"):
        load_thermal_toml(f)
    with pytest.raises(ParameterError, match="housing_outside_diameter"):
        _bearing_with(ThermalParams(housing_outside_diameter=0.1))
    f.write_text("[thermal]\nflow = 2.5\n")
    with pytest.raises(ParameterError, match="flow"):
        load_thermal_toml(f)
    for fld in dataclasses.fields(ThermalParams):
        assert fld.metadata["unit"] and fld.metadata["source"]


def test_cli_rejects_thermal_options_without_thermal(tmp_path, capsys):
    from vpocket_crb.commands.case import main

    out = tmp_path / "o"
    assert main(["--oil-flow", "2", "--out", str(out)]) == 2
    assert main(["--thermal", "--ambient-temp", "900", "--out", str(out)]) == 2
    assert not out.exists()
    assert "--thermal" in capsys.readouterr().err


# -- coupling -------------------------------------------------------------------------------------
RUN = {"engine": "ode", "step": 2e-6, "t_max": 0.2}  # each run until its stable stage converged


def test_coupled_iteration_reproduces_the_uncoupled_run_without_temperature_dependence():
    from vpocket_crb.models.run.case import run_case

    p = BearingParams().replace(geometry__n_rollers=Z, lubricant__temperature_viscosity=0.0)
    coupling = Coupling()
    s, _, _, res = run_thermal_case(p, coupling=coupling, warm_up_s=10.0, **RUN)
    ref, _, _ = run_case(apply_supply(p, OilSupply()), **RUN)
    first = res.iterations[0]
    assert first["dissipated_power_W"] == pytest.approx(ref["dissipated_power_W"]["total"], rel=1e-12)
    assert res.converged
    assert all(it["viscosity_Pa_s"] == p.lubricant.viscosity for it in res.iterations)
    assert s["viscosity"]["viscosity_Pa_s"] == p.lubricant.viscosity
    p_ref = apply_supply(p, OilSupply())
    net = bearing_network(p_ref, derive(p_ref), ThermalParams(), OilSupply(), OperatingState.from_summary(ref))
    t_ref = steady_state(net).temperatures_C
    # the restarted runs continue the uncoupled one: their temperatures differ from its own only by
    # the drift of the short runs' mean power, which scales the rise above the inlet
    drift = abs(s["dissipated_power_W"]["total"] / ref["dissipated_power_W"]["total"] - 1.0)
    for n in NODES:
        rise = t_ref[n] - 40.0
        assert abs(s["temperatures_C"][n] - t_ref[n]) <= 1.5 * drift * rise + coupling.temperature_tol_K


def test_coupled_iteration_converges_with_the_papers_law():
    p = BearingParams().replace(geometry__n_rollers=Z)
    coupling = Coupling()
    s, _, _, res = run_thermal_case(p, coupling=coupling, warm_up_s=10.0, **RUN)
    assert res.converged and 2 <= s["thermal_iterations"] <= coupling.max_iterations
    last = res.iterations[-1]
    assert last["max_node_change_K"] < 0.5 and last["power_change"] < 0.01
    assert last["film_temperature_change_K"] < 0.5
    # the oil warmed above the inlet, so the film viscosity fell below the inlet's
    assert s["viscosity"]["film_temperature_C"] > 40.0
    assert s["viscosity"]["viscosity_Pa_s"] < p.lubricant.viscosity
    assert abs(s["thermal_balance_residual"]) < 1e-12
    assert s["start"]["kind"] == "restart"
    assert set(s["temperatures_C"]) == set(NODES)
    # the statistical error of every temperature, from the last run's power errors
    # the statistical error of every temperature, from the last run's power errors: positive, and the oil's
    # at most what the oil stream would need to carry every watt of the errors away (m_dot c_p dT <= sum dQ)
    err, se = s["temperatures_se_K"], s["dissipated_power_W_se"]
    assert set(err) == set(NODES) and all(e > 0.0 for e in err.values())
    m_cp = 1.0e-3 / 60.0 * p.lubricant.density * ThermalParams().oil_specific_heat
    assert err["oil"] <= sum(se[c] for c in ("pocket", "raceway_inner", "raceway_outer", "churning",
                                             "cage_guide")) / m_cp


@pytest.mark.parametrize("re", [1e4, 2e6])  # laminar and mixed branch
def test_convection_constant_scales_the_whole_law(re):
    from vpocket_crb.models.thermal.network import flat_plate_h

    nu, x = 2.3e-5, 0.0145
    u = re * nu / x
    h0 = flat_plate_h(u, x, 0.0966, nu, 476.0)
    for c in (0.332, 0.0332):
        assert flat_plate_h(u, x, 0.0966, nu, 476.0, c) == pytest.approx(c / 0.664 * h0, rel=1e-14)


def test_convection_constant_table_is_the_recorded_case():
    """docs/data/thermal_default_convection_constant.csv re-solves the network at the recorded default case's
    operating state: its row for the default constant is that run's temperatures; a smaller constant heats
    the inner ring and the rollers; docs/thermal.md's table shows the file's values."""
    import csv
    import json
    from pathlib import Path

    from vpocket_crb.models.thermal.network import ThermalParams

    data = Path(__file__).resolve().parents[1] / "docs" / "data"
    rows = list(csv.DictReader((data / "thermal_default_convection_constant.csv").open(encoding="utf-8")))
    case = json.loads((data / "thermal_default.json").read_text(encoding="utf-8"))
    assert [float(r["convection_constant"]) for r in rows] == [0.664, 0.332, 0.0332]
    assert float(rows[0]["convection_constant"]) == ThermalParams().convection_constant
    for node, t in case["temperatures_C"].items():
        assert float(rows[0][f"T_{node}_C"]) == pytest.approx(t, rel=1e-5), node
    for node in ("inner_ring", "rollers", "cage"):
        ts = [float(r[f"T_{node}_C"]) for r in rows]
        assert ts[0] < ts[1] < ts[2], node
    page = (data.parent / "thermal.md").read_text(encoding="utf-8")
    nodes = ["inner_ring", "rollers", "cage", "outer_ring", "oil", "shaft", "housing"]
    for r in rows:
        line = f"| {float(r['convection_constant']):g} | " + " | ".join(
            f"{float(r['T_' + n + '_C']):.1f}" for n in nodes) + " |"
        assert line in page, line


def test_the_thermal_study_table_is_the_csv():
    """docs/thermal.md §7.2 shows docs/data/thermal_study.csv as ``markdown_table`` writes it, with the
    statistical error of each row's temperatures (the largest of the network's responses to the runs' power
    errors, each an upper bound), whose range the page quotes."""
    from pathlib import Path

    from vpocket_crb.models.thermal.study import markdown_table, read_rows

    root = Path(__file__).resolve().parents[1]
    rows = read_rows(root / "docs" / "data" / "thermal_study.csv")
    assert len(rows) == 13 and all(r["converged"] == "True" for r in rows)
    assert markdown_table(rows) in (root / "docs" / "thermal.md").read_text(encoding="utf-8")
    shown = ("inner_ring", "rollers", "cage", "outer_ring", "oil", "housing")
    largest = [max(float(r[f"T_{n}_se_K"]) for n in shown) for r in rows]
    assert min(largest) > 0.0
    page = (root / "docs" / "thermal.md").read_text(encoding="utf-8")
    assert (f"It is {min(largest):.2f}–{max(largest):.2f} K, the largest for the arc\npocket at 24 000 r/min, "
            "100 N") in page
    worst = rows[largest.index(max(largest))]
    assert (worst["pocket"], float(worst["speed_rpm"]), float(worst["load_N"])) == ("arc", 24000.0, 100.0)
    assert int(worst["iterations"]) == max(int(r["iterations"]) for r in rows) == 6  # "took longest to settle"


def test_the_default_case_prose_is_its_record_and_its_band():
    """docs/thermal.md §7.1: the temperatures are those of docs/data/thermal_default.json, their largest
    statistical error is the record's, and the band's quantiles are those of
    docs/data/band_thermal_24000rpm_100N.json, whose nominal case is the recorded default case."""
    import json
    from pathlib import Path

    data = Path(__file__).resolve().parents[1] / "docs" / "data"
    case = json.loads((data / "thermal_default.json").read_text(encoding="utf-8"))
    band = json.loads((data / "band_thermal_24000rpm_100N.json").read_text(encoding="utf-8"))
    page = " ".join((data.parent / "thermal.md").read_text(encoding="utf-8").split())
    t = case["temperatures_C"]
    assert (f"rollers {t['rollers']:.1f} °C, inner ring {t['inner_ring']:.1f}, cage {t['cage']:.1f}, shaft "
            f"{t['shaft']:.1f}, oil {t['oil']:.1f}, outer ring {t['outer_ring']:.1f}, housing {t['housing']:.1f} °C, "
            f"each with a statistical error of at most {max(case['temperatures_se_K'].values()):.2f} K") in page
    out = band["outputs"]
    for node in NODES:  # the band's nominal case is the recorded one
        assert out[f"temperatures_C.{node}"]["nominal"] == pytest.approx(t[node], abs=1e-9), node
        assert out[f"temperatures_C.{node}"]["se"] == pytest.approx(case["temperatures_se_K"][node], abs=1e-9)
    assert band["cases"]["used"] == band["cases"]["samples"] == 16 and band["design"]["seed"] == 1

    def q(key, fmt):
        o = out[key]
        return " – ".join(format(o[k], fmt) for k in ("p05", "p50", "p95"))

    assert (f"inner ring {q('temperatures_C.inner_ring', '.1f')} °C, rollers {q('temperatures_C.rollers', '.1f')} °C, "
            f"cage {q('temperatures_C.cage', '.1f')} °C, oil {q('temperatures_C.oil', '.1f')} °C, and a dissipated "
            f"power of {q('dissipated_power_W.total', '.0f')} W") in page
    assert out["temperatures_C.inner_ring"]["nominal"] < out["temperatures_C.inner_ring"]["p50"]  # "the cool end"
    inner = out["temperatures_C.inner_ring"]  # "more than a hundred times wider" than the statistical error
    assert inner["p95"] - inner["p05"] > 100 * max(case["temperatures_se_K"].values())
    assert out["cage_slip"]["nominal"] > out["cage_slip"]["p50"]  # most plausible bearings skid less
    for part in ("churning", "cage_guide"):  # and churn more
        assert out[f"dissipated_power_W.{part}"]["nominal"] < out[f"dissipated_power_W.{part}"]["p50"]


def test_band_stems_by_hand():
    """The band files of the thermal study's rows are named by pocket, speed, load and a flow other than
    1 L/min; the V pocket's at 1 L/min keep the default case's name."""
    from vpocket_crb.models.thermal.study import band_stem

    row = {"pocket": "v", "speed_rpm": "24000", "load_N": "100", "oil_flow_l_min": "1"}
    assert band_stem(row) == "band_thermal_24000rpm_100N"
    assert band_stem({**row, "pocket": "arc", "speed_rpm": "12000"}) == "band_thermal_arc_12000rpm_100N"
    assert band_stem({**row, "oil_flow_l_min": "0.5"}) == "band_thermal_24000rpm_100N_0.5Lmin"
    assert band_stem({**row, "load_N": "900", "oil_flow_l_min": "4"}) == "band_thermal_24000rpm_900N_4Lmin"


def test_the_thermal_study_bands_belong_to_its_rows_and_are_the_page():
    """docs/thermal.md §7.2's band table is the rendering of the committed bands (``vpocket-crb band --thermal
    --samples 16 --seed 1``), each band's nominal case is its study row run again (the same temperatures and
    power to the CSV's rounding), its percentiles are ordered, and a row without a band says so."""
    from pathlib import Path

    from vpocket_crb.models.thermal.study import BAND_NODES, band_stem, band_table, read_bands, read_rows

    root = Path(__file__).resolve().parents[1]
    data = root / "docs" / "data"
    rows = read_rows(data / "thermal_study.csv")
    bands = read_bands(rows, data)
    assert len(bands) >= 10  # every V row and the arc rows that were run
    page = (root / "docs" / "thermal.md").read_text(encoding="utf-8")
    block = page.split("<!-- table:thermal_study_bands -->\n", 1)[1].split("\n<!-- /table:thermal_study_bands -->")[0]
    assert block == band_table(rows, bands)
    for r in rows:
        b = bands.get(band_stem(r))
        if b is None:
            lead = ["arc" if r["pocket"] == "arc" else "V 40/50", f"{float(r['speed_rpm']):.0f}",
                    f"{float(r['load_N']):.0f}", f"{float(r['oil_flow_l_min']):g}", "not run"]
            assert "| " + " | ".join(lead) in block
            continue
        op = b["operating_point"]
        assert (op["pocket"], op["speed_rpm"], op["load_N"]) == (r["pocket"], float(r["speed_rpm"]), float(r["load_N"]))
        i, w = b["outputs"]["temperatures_C.inner_ring"], b["outputs"]["dissipated_power_W.total"]
        line = next(x for x in block.splitlines() if x.startswith("| " + " | ".join(
            ["arc" if r["pocket"] == "arc" else "V 40/50", f"{float(r['speed_rpm']):.0f}", f"{float(r['load_N']):.0f}",
             f"{float(r['oil_flow_l_min']):g}"]) + " |"))
        assert line.split(" | ")[4] == f"{i['nominal']:.1f} ({i['p05']:.1f} – {i['p50']:.1f} – {i['p95']:.1f})"
        assert line.split(" | ")[8] == f"{w['nominal']:.0f} ({w['p05']:.0f} – {w['p50']:.0f} – {w['p95']:.0f})"
        assert line.endswith(f" | {b['cases']['used']} of 16 |")
        assert b["design"]["seed"] == 1 and b["cases"]["samples"] == 16
        out = b["outputs"]
        for node in BAND_NODES + ("outer_ring", "housing"):
            o = out[f"temperatures_C.{node}"]
            assert o["nominal"] == pytest.approx(float(r[f"T_{node}_C"]), abs=6e-4), (band_stem(r), node)
            assert o["se"] == pytest.approx(float(r[f"T_{node}_se_K"]), abs=6e-5), (band_stem(r), node)
            assert o["p05"] <= o["p50"] <= o["p95"]
        assert out["dissipated_power_W.total"]["nominal"] == pytest.approx(float(r["power_W"]), abs=6e-3)


def test_the_prose_on_the_thermal_study_bands_is_the_bands():
    """docs/thermal.md §7.2's statements on the bands: every nominal inner ring but one below its band's median;
    from 0.5 to 4 L/min the nominal falls further than the median, and ends below the 5 % point; at 900 N with
    1 L/min the inner ring's 5 % point above 120 degC for both pockets."""
    from pathlib import Path

    from vpocket_crb.models.thermal.study import read_bands, read_rows

    data = Path(__file__).resolve().parents[1] / "docs" / "data"
    rows = read_rows(data / "thermal_study.csv")
    bands = read_bands(rows, data)
    page = " ".join((data.parent / "thermal.md").read_text(encoding="utf-8").split())
    assert ("In every row that has a band but one the nominal inner ring lies below the band's median") in page
    inner = {stem: b["outputs"]["temperatures_C.inner_ring"] for stem, b in bands.items()}
    above = [stem for stem, o in inner.items() if o["nominal"] >= o["p50"]]
    assert above == ["band_thermal_arc_24000rpm_900N"]
    assert "The exception is the arc pocket at 900 N, whose nominal power lies above the band's median too" in page
    power = bands["band_thermal_arc_24000rpm_900N"]["outputs"]["dissipated_power_W.total"]
    assert power["nominal"] > power["p50"]
    assert ("At 900 N with 1 L/min even the band's 5 % point of the inner ring lies above 120 °C, for both "
            "pockets") in page
    for stem in ("band_thermal_24000rpm_900N", "band_thermal_arc_24000rpm_900N"):
        assert bands[stem]["outputs"]["temperatures_C.inner_ring"]["p05"] > 120.0
    lo, hi = (bands[f"band_thermal_24000rpm_100N_{q}Lmin"]["outputs"]["temperatures_C.inner_ring"]
              for q in ("0.5", "4"))
    assert (f"the nominal inner ring falls by {lo['nominal'] - hi['nominal']:.1f} K and the band's median by "
            f"{lo['p50'] - hi['p50']:.1f} K") in page
    assert lo["nominal"] - hi["nominal"] > lo["p50"] - hi["p50"] and hi["nominal"] < hi["p05"]
    # "the arc pocket at 24 000 r/min, 100 N is the slowest coupled run of the table", the one left without a band
    slowest = max(rows, key=lambda r: float(r["wall_s"]))
    assert (slowest["pocket"], float(slowest["speed_rpm"]), float(slowest["load_N"])) == ("arc", 24000.0, 100.0)
    assert "the arc pocket at 24 000 r/min, 100 N is the slowest coupled run of the table" in page


def test_the_thermal_study_page_command():
    """``scripts/run_thermal_study.py --page --check`` finds §7.2's two tables current (exit 0); ``--check``
    alone is refused (exit 2) before anything is read or written."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    script = str(root / "scripts" / "run_thermal_study.py")
    r = subprocess.run([sys.executable, script, "--page", "--check"], capture_output=True, text=True, cwd=root)
    assert r.returncode == 0, r.stderr + r.stdout
    r = subprocess.run([sys.executable, script, "--check"], capture_output=True, text=True, cwd=root)
    assert r.returncode == 2 and "--check goes with --page" in r.stderr


def test_band_files_by_hand():
    """The band file stems of both thermal studies and the pages' band cell, written out by hand."""
    from vpocket_crb.models.thermal.band_files import band_cell, band_file_stem

    assert band_file_stem("", 24000.0, 100.0, 1.0) == "band_thermal_24000rpm_100N"
    assert band_file_stem("eyring", 24000.0, 700.0, 0.5) == "band_thermal_eyring_24000rpm_700N_0.5Lmin"
    o = {"nominal": 51.3348, "p05": 52.152, "p50": 59.706, "p95": 70.349}
    assert band_cell(o, ".1f") == "51.3 (52.2 – 59.7 – 70.3)"
    assert band_cell(o, ".1f", 0.0912) == "51.3 ± 0.09 (52.2 – 59.7 – 70.3)"
    assert band_cell(o, ".0f", 9.51, ".0f") == "51 ± 10 (52 – 60 – 70)"
