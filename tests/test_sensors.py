"""Exudyn's sensors of contact forces and speeds (models/engines/sensors.py) against the model's recording,
the laws written out by hand, the energy accumulators, and Exudyn's own file reader."""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from vpocket_crb.contact_callbacks import bearing_forces as bf  # noqa: E402
from vpocket_crb.models.analysis.results import COMPONENTS, window_power_means  # noqa: E402
from vpocket_crb.models.engines.exudyn_model import ExudynBearing  # noqa: E402
from vpocket_crb.models.engines.sensors import (  # noqa: E402
    SENSORS,
    add_bearing_sensors,
    power_loss_from_sensors,
    read_sensor_files,
    sensor_columns,
)
from vpocket_crb.models.params.parameters import BearingParams  # noqa: E402

W_24000 = 24000.0 * 2.0 * math.pi / 60.0  # rad/s
STEP = 2.0e-6
PERIOD = 1.0e-4  # the default record / sensor period


@pytest.fixture(scope="module")
def chunked_run(tmp_path_factory: pytest.TempPathFactory):
    """Default bearing, 3 ms in three 1 ms chunks, sensors stored and written to files."""
    folder = tmp_path_factory.mktemp("sensors") / "files"
    m = ExudynBearing(BearingParams(), step=STEP, record_period=PERIOD)
    sensors = add_bearing_sensors(m, directory=folder)
    m.run(3.0e-3, check_every=1.0e-3)
    return m, sensors


def _rows_at(data: np.ndarray, t: np.ndarray) -> np.ndarray:
    i = np.searchsorted(data[:, 0], t - 1e-12)
    assert np.allclose(data[i, 0], t, rtol=0, atol=1e-12)  # the same steps (times summed in other orders)
    return data[i, 1:]


def test_written_every_period_over_all_chunks(chunked_run):
    m, sensors = chunked_run
    data = sensors.data()
    cols = sensor_columns(m.z)
    assert set(data) == set(SENSORS) == set(cols)
    expected_t = PERIOD * np.arange(31)  # 0 .. 3 ms, the chunk starts not repeated
    for name, rows in data.items():
        assert rows.shape == (31, 1 + len(cols[name])), name
        assert np.allclose(rows[:, 0], expected_t, rtol=0, atol=1e-12), name
    # the same times as the recording, which reads the accepted state of a step's first RK stage
    assert np.allclose(data["body_speeds"][:, 0], np.asarray(m.recording.t), rtol=0, atol=1e-12)


def test_sensors_and_recording_agree_exactly(chunked_run):
    """Same state, same kernel: the sensors' values are the recorded ones to the last bit
    (the recording keeps the per-roller values in float32, the speeds in float64)."""
    m, sensors = chunked_run
    arr = m.recording.arrays()
    t = arr["t"]
    z = m.z
    rec = arr["rec"]
    d = sensors.data()

    def f32(name: str) -> np.ndarray:
        return _rows_at(d[name], t).astype(np.float32)

    fin, fout = f32("inner_raceway"), f32("outer_raceway")
    assert np.array_equal(fin[:, :z], rec[:, :, bf.R_FN_IN]) and np.array_equal(fin[:, z:], rec[:, :, bf.R_FT_IN])
    assert np.array_equal(fout[:, :z], rec[:, :, bf.R_FN_OUT]) and np.array_equal(fout[:, z:], rec[:, :, bf.R_FT_OUT])
    for k in range(4):
        walls = slice(k * z, (k + 1) * z)
        assert np.array_equal(f32("pocket_normal")[:, walls], rec[:, :, bf.R_FN_WALL + k])
        assert np.array_equal(f32("pocket_tangential")[:, walls], rec[:, :, bf.R_FT_WALL + k])
        assert np.array_equal(f32("sliding_speed")[:, (2 + k) * z:(3 + k) * z], rec[:, :, bf.R_U_WALL + k])
    u = f32("sliding_speed")
    assert np.array_equal(u[:, :z], rec[:, :, bf.R_U_IN]) and np.array_equal(u[:, z:2 * z], rec[:, :, bf.R_U_OUT])
    assert np.array_equal(_rows_at(d["sliding_speed"], t)[:, -1], arr["grec"][:, bf.G_GUIDE_U])
    assert np.array_equal(f32("churning_drag"), rec[:, :, bf.R_F_DRAG])
    guide = _rows_at(d["cage_guide"], t)
    for k, g in enumerate((bf.G_GUIDE_FR, bf.G_GUIDE_FT, bf.G_GUIDE_FC, bf.G_GUIDE_FRICTION, bf.G_GUIDE_TORQUE)):
        assert np.array_equal(guide[:, k], arr["grec"][:, g])
    assert np.array_equal(_rows_at(d["body_speeds"], t), arr["qd"])


def test_sensor_columns_obey_the_laws(chunked_run):
    """The columns are the physical quantities: the set speed; the traction law (eq. 7)
    Ft = mu(u) Fn at both raceways; the land friction of eqs. (9), (17) mu (|F_film| + F_c) sgn(u)."""
    m, sensors = chunked_run
    p = m.params
    d = sensors.data()
    z = m.z
    speeds = d["body_speeds"]
    omega = {b: speeds[:, 1 + sensor_columns(z)["body_speeds"].index(f"omega_{b}")] for b in ("inner_ring", "cage")}
    assert np.allclose(omega["inner_ring"], W_24000, rtol=1e-12, atol=0)
    # Exudyn's own SensorNode items of the model (AngularVelocity, z component) on the same nodes
    for b in ("inner_ring", "cage"):
        assert np.array_equal(omega[b], m.sensor_data(f"{b}_angular_velocity")[:, -1]), b
    a, b, c, dd = -0.03, 0.16, 2.0, 0.03  # Table-3 traction constants (docs/parameters.md)
    v_reg = 0.01

    def mu(u):
        return ((a + b * np.abs(u)) * np.exp(-c * np.abs(u)) + dd) * u / np.sqrt(u * u + v_reg * v_reg)

    u = d["sliding_speed"][:, 1:]
    for name, us in (("inner_raceway", u[:, :z]), ("outer_raceway", u[:, z:2 * z])):
        f = d[name][:, 1:]
        assert np.max(f[:, :z]) > 100.0  # loaded contacts present
        assert np.allclose(f[:, z:], mu(us) * f[:, :z], rtol=1e-12, atol=1e-12), name
    g = d["cage_guide"][:, 1:]
    ug = u[:, -1]
    mu_g = p.guide.friction
    assert np.allclose(g[:, 3], mu_g * (np.hypot(g[:, 0], g[:, 1]) + g[:, 2]) * ug / np.sqrt(ug**2 + v_reg**2),
                       rtol=1e-12, atol=1e-15)


def test_files_are_exudyns_format_and_plot_sensor_reads_them(chunked_run, tmp_path):
    import exudyn.plot

    m, sensors = chunked_run
    files = sensors.files()
    assert all(f.is_file() for f in files.values())
    text = files["inner_raceway"].read_text().splitlines()
    assert text[0].startswith("#Exudyn") and sum("sensor output file" in line for line in text) == 1  # one header
    read = read_sensor_files(sensors.directory)
    for name, rows in sensors.data().items():
        assert read[name].shape == rows.shape
        assert np.allclose(read[name], rows, rtol=1e-9, atol=1e-12), name  # 10 significant digits
    png = tmp_path / "fn.png"
    _plt, fig, ax, _line = exudyn.plot.PlotSensor(m.mbs, str(files["inner_raceway"]), components=[0, m.z],
                                                  fileName=str(png))
    y = ax.get_lines()[1].get_ydata()  # roller 1, Ft at the inner raceway; the file repeats each chunk start
    raw = np.loadtxt(files["inner_raceway"], comments="#", delimiter=",")
    assert len(raw) == 31 + 2 and np.allclose(y, raw[:, 1 + m.z], rtol=1e-12)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    _plt.close(fig)


def test_period_of_one_step_reproduces_the_accumulators():
    """Shrinking the period to the step: the trapezoidal mean of the sampled eqs. 14-18 tends to
    the accumulated integral (RK4 quadrature of the same formulas) as O(h^4). Measured at 2, 1,
    0.5 us for the inner raceway (intermittent light-load contacts, the largest): -7.3e-3,
    -4.6e-4, -2.8e-5; the other components are below 3e-5 at 1 us."""
    h = 1.0e-6
    p = BearingParams()
    m = ExudynBearing(p, step=h, record_period=h, sensors=False)
    sensors = add_bearing_sensors(m)
    m.run(4.0e-3)
    arr = m.recording.arrays()
    t = arr["t"]
    i0, i1 = int(round(2.0e-3 / h)), len(t) - 1
    _, accumulated = window_power_means(t, arr["acc"], i0, i1)
    from_sensors = power_loss_from_sensors(sensors.data(), p, (t[i0], t[i1]))
    tol = {"pocket": 1e-6, "raceway_inner": 1e-3, "raceway_outer": 1e-4, "churning": 1e-6, "cage_guide": 1e-6,
           "total": 1e-6}
    for k, v in accumulated.items():
        assert from_sensors[k] == pytest.approx(v, rel=tol[k]), k


def test_summary_power_from_sensor_files_within_sampling_error(tmp_path):
    """`vpocket-crb case --sensor-files`: summary.json's power_loss_from_sensors_W against the
    accumulated power_loss_W within 3 sampling standard errors (estimated from successive
    differences of the samples, models/engines/sensors.sampling_standard_error), and the files reproduce it."""
    from vpocket_crb.commands.case import main

    out = tmp_path / "case"
    assert main(["--t-end", "0.012", "--start", "epicyclic", "--sensor-files", "--no-plots", "--quiet",
                 "--out", str(out)]) == 3  # 12 ms at a fixed --t-end: written, not converged
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case"]  # the temporary sensor folder moved in
    s = json.loads((out / "summary.json").read_text())
    acc, sens, se = s["power_loss_W"], s["power_loss_from_sensors_W"], s["power_loss_from_sensors_sampling_se_W"]
    assert set(sens) == set(acc) == set(COMPONENTS) | {"total"}
    for k in acc:
        assert 0.0 < se[k] < 0.1 * acc[k], k
        assert abs(sens[k] - acc[k]) <= 3.0 * se[k], (k, sens[k], acc[k], se[k])
    files = power_loss_from_sensors(read_sensor_files(out / "sensors"), BearingParams(), tuple(s["stable_window_s"]))
    for k in acc:
        assert files[k] == pytest.approx(sens[k], rel=1e-8), k


def test_sensor_files_need_the_exudyn_engine(tmp_path, capsys):
    from vpocket_crb.commands.case import main

    assert main(["--engine", "ode", "--sensor-files", "--out", str(tmp_path / "x")]) == 2
    assert "--sensor-files" in capsys.readouterr().err
    assert list(Path(tmp_path).iterdir()) == []


def test_sensors_added_once_and_before_the_run():
    m = ExudynBearing(BearingParams().replace(geometry__n_rollers=8), step=STEP, sensors=False)
    add_bearing_sensors(m)
    with pytest.raises(ValueError, match="already has sensors"):
        add_bearing_sensors(m)
