"""The figures of a case and of a thermal run read at a glance: every axis labelled, the operating point
in every title, the stable-stage window shaded where it lies (inside the axes), error bars from the
standard errors, legends naming eqs. (14)-(18), cage and roller slip told apart, and in the thermal
network no label crossed by an arrow, every arrow running from its node's box to the other's."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.patches import Rectangle
from matplotlib.path import Path as MplPath
from vpocket_crb.models.analysis.results import paper_power_series
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.plotting import case_plots as plots
from vpocket_crb.models.run.case import run_case

Z = 6
POINT = "24000 r/min, 100 N, V pocket 40/50 deg, 6 rollers, ode"


@pytest.fixture(scope="module")
def small_run():
    """6 rollers for 20 ms from the epicyclic start: the stable stage lies in the later part of the run."""
    params = BearingParams().replace(geometry__n_rollers=Z)
    summary, arr, model = run_case(params, engine="ode", t_end=0.02, start="epicyclic")
    paper = paper_power_series(arr, params, model.derived)
    return summary, arr, params, paper


def _figures(run):
    summary, arr, params, paper = run
    return {"pocket_power": plots.pocket_power_figure(summary, arr, params, paper),
            "speeds": plots.speeds_figure(summary, arr, params),
            "pocket_forces": plots.pocket_forces_figure(summary, arr, params),
            "power_breakdown": plots.power_breakdown_figure(summary, params)}


def test_every_axis_labelled_and_every_title_carries_the_operating_point(small_run):
    for name, fig in _figures(small_run).items():
        axes = fig.get_axes()
        assert POINT in axes[0].get_title(), (name, axes[0].get_title())
        assert all(ax.get_ylabel() for ax in axes), name
        assert axes[-1].get_xlabel() or name == "power_breakdown", name
        plt.close(fig)


def test_the_window_is_shaded_where_it_lies_inside_the_axes(small_run):
    summary = small_run[0]
    t0, t1 = (1e3 * v for v in summary["stable_window_s"])
    t_ms = 1e3 * small_run[1]["t"]
    assert t0 > t_ms[0] + 1.0  # this run's window does not start at the run's start
    for name, fig in _figures(small_run).items():
        if name == "power_breakdown":
            assert f"{t0:.4g}-{t1:.4g} ms" in fig.get_axes()[0].get_title()
            plt.close(fig)
            continue
        for ax in fig.get_axes():
            spans = [p for p in ax.patches if str(p.get_label()).startswith(plots.WINDOW_LABEL)]
            assert len(spans) == 1, name
            (x0, _), (x1, _) = spans[0].get_path().get_extents(spans[0].get_patch_transform()).get_points() \
                if isinstance(spans[0], Rectangle) else spans[0].get_xy()[[0, 2]]
            lo, hi = ax.get_xlim()
            assert x0 == pytest.approx(t0) and x1 == pytest.approx(t1), name
            assert lo < t_ms[0] and hi > t_ms[-1]  # the axis reaches beyond the record: the edges show
            assert lo < x0 < x1 < hi and (x1 - x0) < 0.9 * (hi - lo), name
            assert "NOT converged" in spans[0].get_label()  # 20 ms: not converged, and the legend says so
        plt.close(fig)


def test_power_breakdown_has_the_standard_errors_as_error_bars(small_run):
    summary, _, params, _ = small_run
    fig = plots.power_breakdown_figure(summary, params)
    ax = fig.get_axes()[0]
    comps = list(plots.COMPONENT_EQUATIONS)
    bars = [c for c in ax.containers if hasattr(c, "errorbar")]
    assert len(bars) == 2
    for container, key in zip(bars, ("power_loss_W", "dissipated_power_W"), strict=True):
        segments = container.errorbar.lines[2][0].get_segments()
        assert len(segments) == len(comps)
        for seg, rect, comp in zip(segments, container.patches, comps, strict=True):
            (_, lo), (_, hi) = seg
            assert rect.get_height() == pytest.approx(summary[key][comp])
            assert hi - lo == pytest.approx(2.0 * summary[key + "_se"][comp])  # mean +- one SE
            assert hi - lo > 0.0
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("eqs. (14)-(18)" in t for t in legend)
    ticks = " ".join(t.get_text() for t in ax.get_xticklabels())
    assert all(f"eq. ({n})" in ticks for n in ("14", "15", "16", "17", "18"))
    plt.close(fig)


def test_cage_and_roller_slip_are_told_apart(small_run):
    summary, arr, params, _ = small_run
    fig = plots.speeds_figure(summary, arr, params)
    top = fig.get_axes()[0]
    cage, rollers = top.get_lines()[:2]
    qd = arr["qd"].reshape(len(arr["t"]), Z + 2, 3)
    d = summary["derived"]
    np.testing.assert_allclose(cage.get_ydata(), 100 * (1 - qd[:, -1, 2] / d["epicyclic_cage_speed_rad_s"]))
    np.testing.assert_allclose(rollers.get_ydata(),
                               100 * (1 - qd[:, 1:Z + 1, 2].mean(axis=1) / d["epicyclic_roller_speed_rad_s"]))
    assert (cage.get_color(), cage.get_linestyle()) != (rollers.get_color(), rollers.get_linestyle())
    # the middle panel: their difference, so that two nearly equal slips are still seen apart
    diff = fig.get_axes()[1].get_lines()[0].get_ydata()
    np.testing.assert_allclose(diff, rollers.get_ydata() - cage.get_ydata())
    plt.close(fig)


class _Shape:
    """An arrow as its pieces (shaft, head), the CLOSEPOLY of the head resolved into a closing line."""

    def __init__(self, pieces):
        self.pieces = pieces

    def intersects_bbox(self, bbox, filled=False):
        return any(piece.intersects_bbox(bbox, filled=filled) for piece in self.pieces)


def test_thermal_network_arrows_run_box_to_box_and_cross_no_label(small_run):
    from vpocket_crb.models.params.derived import derive
    from vpocket_crb.models.thermal import plots as tpl
    from vpocket_crb.models.thermal.coupling import Coupling, viscosity_law
    from vpocket_crb.models.thermal.network import (
        OilSupply,
        OperatingState,
        ThermalParams,
        bearing_network,
        steady_state,
    )

    summary, _, params, _ = small_run
    net = bearing_network(params, derive(params), ThermalParams(), OilSupply(), OperatingState.from_summary(summary),
                          viscosity=viscosity_law(params, Coupling()))
    ss = steady_state(net)
    title = tpl.operating_title(params)
    assert title.startswith("24000 r/min, 100 N, V pocket 40/50 deg, 6 rollers")
    fig = tpl.draw_network(net, ss, title)
    fig.canvas.draw()
    ax = fig.get_axes()[0]
    renderer = fig.canvas.get_renderer()
    node_texts = [t for t in ax.texts if t.get_gid() == "node"]  # the ambient appears twice
    labels = [t for t in ax.texts if t.get_gid() == "flow"]
    arrows = [t for t in ax.texts if t.get_gid() in ("flow-arrow", "stream")]
    assert len(arrows) == len(net.edges) == len(labels)

    def box(t):
        return (t.get_bbox_patch() or t).get_window_extent(renderer)

    node_boxes = [box(t) for t in node_texts]
    housing = box(next(t for t in node_texts if t.get_text().startswith("housing")))
    for arrow in arrows:
        path = arrow.arrow_patch.get_transform().transform_path(arrow.arrow_patch.get_path())  # display
        disp = _Shape([MplPath(v) for v in path.to_polygons(closed_only=False)])  # shaft and head
        for label in labels:
            assert not disp.intersects_bbox(box(label), filled=False), (arrow.get_gid(), label.get_text())
        # the unshrunk ends lie inside the boxes of the two nodes (the radiation path reaches the housing)
        ends = [ax.transData.transform(p) for p in (arrow.xyann, arrow.xy)]
        inside = [[i for i, b in enumerate(node_boxes) if b.contains(*e)] for e in ends]
        assert all(len(i) == 1 for i in inside), (arrow.xyann, arrow.xy, inside)
        for i, b in enumerate(node_boxes):  # and it crosses no other node's box on the way
            if i not in inside[0] + inside[1]:
                assert not disp.intersects_bbox(b, filled=False), node_texts[i].get_text()
    stream = next(a for a in arrows if a.get_gid() == "stream")
    assert tuple(stream.xyann) == tpl.LAYOUT["oil_inlet"] and tuple(stream.xy) == tpl.LAYOUT["oil"]
    rad = [a for a in arrows if a.get_gid() == "flow-arrow" and housing.contains(*ax.transData.transform(a.xyann))]
    assert len(rad) >= 2  # convection and radiation both leave the housing's box
    plt.close(fig)
