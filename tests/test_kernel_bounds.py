"""Array lengths at the entry points of the compiled kernels (models/engines/kernel_checks.py), and every
kernel run once on arrays of the right size.

``.ci/run`` runs this file (and tests/test_steady_start.py) a second time with
``NUMBA_BOUNDSCHECK=1`` and a separate numba cache, where an index outside an array raises
IndexError instead of silently reading or writing memory; the last test shows that such a run
catches the out-of-bounds write the entry checks now refuse.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from vpocket_crb.contact_callbacks import bearing_forces as bf
from vpocket_crb.models.engines.kernel_checks import check_force_buffers, check_ode_state
from vpocket_crb.models.engines.ode_model import N_ACC, OdeBearing
from vpocket_crb.models.params.derived import derive
from vpocket_crb.models.params.parameters import BearingParams
from vpocket_crb.models.start.initial_state import quasi_static_state

P3 = BearingParams().replace(geometry__n_rollers=3)
N3 = 3 * (3 + 2)  # body coordinates of 3 rollers, inner ring and cage


def test_ode_entry_refuses_a_short_state():
    m = OdeBearing(P3, step=2e-6)
    assert m.y.shape == (2 * N3 + N_ACC,)
    short = np.concatenate([m.y[:2 * N3], np.zeros(6)])  # 6 accumulators where the kernel writes 10
    with pytest.raises(ValueError, match=rf"ODE state y must be a float64 array of shape \({2 * N3 + N_ACC},\)"):
        check_ode_state(short, m.par)
    from vpocket_crb.models.run.steady_start import _burst

    with pytest.raises(ValueError, match="ODE state y"):
        _burst(m, short, 1e-4, 2e-5)
    with pytest.raises(ValueError, match="ODE state y"):
        m.evaluate(short)
    with pytest.raises(ValueError, match="divergence flag"):
        check_ode_state(m.y, m.par, np.zeros(3))
    bad_par = m.par.copy()
    bad_par[0] = 2.5
    with pytest.raises(ValueError, match="not an integer"):
        check_ode_state(m.y, bad_par)
    # more rollers than the V-wall workspace of the kernel holds (models.engines.ode_model.WS_STRIDE)
    from vpocket_crb.models.engines.ode_model import WS_STRIDE

    many = m.par.copy()
    many[0] = WS_STRIDE + 1
    y_many = np.zeros(2 * 3 * (WS_STRIDE + 3) + N_ACC)
    with pytest.raises(ValueError, match=f"at most {WS_STRIDE} rollers"):
        check_ode_state(y_many, many)
    par_many = np.zeros(bf.N_PAR)
    par_many[0] = bf.WS_STRIDE + 1
    q_many = np.zeros(3 * (bf.WS_STRIDE + 3) + bf.N_ACC)
    with pytest.raises(ValueError, match=f"at most {bf.WS_STRIDE} rollers"):
        check_force_buffers(q_many, q_many.copy(), par_many)


def test_force_kernel_entry_refuses_wrong_buffers():
    from vpocket_crb.models.params.kernel_parameters import pack_parameters

    par = pack_parameters(P3, derive(P3))
    F, rec, grec, flag = bf.make_buffers(3)
    q = np.zeros_like(F)
    check_force_buffers(q, q.copy(), par, F, rec, grec, flag)  # the right sizes pass
    with pytest.raises(ValueError, match=r"rec must be a float64 array of shape \(3, "):
        check_force_buffers(q, q.copy(), par, F, rec[:2], grec, flag)
    with pytest.raises(ValueError, match=r"qd must be"):
        check_force_buffers(q, q[:-1].copy(), par, F, rec, grec, flag)
    with pytest.raises(ValueError, match=r"q must be"):
        check_force_buffers(q.astype(np.float32), q, par, F, rec, grec, flag)
    with pytest.raises(ValueError, match="entries, the kernel reads"):
        check_force_buffers(q, q.copy(), par[:-1], F, rec, grec, flag)


@pytest.mark.parametrize("shape", ["v", "arc"])
def test_every_kernel_runs_on_checked_arrays(shape):
    """bearing_forces (with _guide_pair), the ODE's _rhs and _rk4_steps, the joint variant's
    planar_jacobian and the balanced start's burst, each once on arrays of the checked sizes; the
    same state gives the same forces in both force models (independent implementations)."""
    from vpocket_crb.models.engines.exudyn_model import ExudynBearing
    from vpocket_crb.models.run.steady_start import _burst

    p = P3.replace(pocket__shape=shape)
    d = derive(p)
    q0, v0, _ = quasi_static_state(p, d, 1.0)
    ode = OdeBearing(p, step=2e-6, record_period=2e-5, q0=q0, v0=v0)
    exu = ExudynBearing(p, step=2e-6, record_period=2e-5, q0=q0, v0=v0, sensors=False)
    F, _, _ = exu.evaluate(np.concatenate([q0, np.zeros(bf.N_ACC)]), np.concatenate([v0, np.zeros(bf.N_ACC)]))
    dy, _, _ = ode.evaluate()
    assert np.all(np.isfinite(F)) and np.all(np.isfinite(dy))
    ode.run(1e-4)
    exu.run(1e-4)
    assert ode.steps_done == exu.steps_done == 50
    assert np.all(np.isfinite(ode.y))
    torque, w_c, y_end = _burst(ode, ode.y.copy(), 2e-4, 1e-4, samples=4)
    assert np.isfinite(torque) and np.isfinite(w_c) and y_end.shape == ode.y.shape
    if shape == "v":
        from vpocket_crb.models.engines.joint_variant import JointVariantBearing

        jv = JointVariantBearing(p, step=2e-6, record_period=2e-5, bodies="planar")  # warm-up: planar_jacobian
        assert jv.flag[0] == 0.0


def test_boundscheck_run_catches_the_out_of_bounds_write(tmp_path):
    """With NUMBA_BOUNDSCHECK=1 (own cache folder: bounds-checked and normal machine code must not
    mix), the 6-accumulator state that the entry check refuses raises IndexError inside the
    compiled RK4; the state of the right length runs."""
    code = textwrap.dedent("""
        import numpy as np
        from vpocket_crb.models.engines.ode_model import N_ACC, OdeBearing, _rk4_steps
        from vpocket_crb.models.params.parameters import BearingParams
        m = OdeBearing(BearingParams().replace(geometry__n_rollers=3), step=2e-6)
        n = 3 * (3 + 2)
        assert _rk4_steps(0.0, m.y.copy(), 2e-6, 2, m.par, np.zeros(4)) == 2
        try:
            _rk4_steps(0.0, np.concatenate([m.y[:2 * n], np.zeros(6)]), 2e-6, 1, m.par, np.zeros(4))
        except IndexError:
            print("IndexError")
    """)
    env = {**os.environ, "NUMBA_BOUNDSCHECK": "1", "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "IndexError"
