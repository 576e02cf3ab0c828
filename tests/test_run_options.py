"""Run defaults live once (models/params/defaults.py); a parameter file's [run] table sets run options, the
command line overrides it; the example parameter files shipped under docs/examples/ load."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
from vpocket_crb.models.engines.exudyn_model import ExudynBearing
from vpocket_crb.models.engines.ode_model import OdeBearing, model_parameters
from vpocket_crb.models.params import defaults
from vpocket_crb.models.params.kernel_parameters import pack_parameters
from vpocket_crb.models.params.parameters import BearingParams, ParameterError, load_toml
from vpocket_crb.models.run.case import run_case
from vpocket_crb.models.studies.study import DEFAULT_RUN_OPTIONS

from vpocket_crb.commands import case as case_cmd

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "docs" / "examples").glob("*.toml"))


def _default(fn, name):
    return inspect.signature(fn).parameters[name].default


def test_every_model_and_runner_uses_the_one_step_and_penetration_limit():
    for fn in (ExudynBearing.__init__, OdeBearing.__init__, run_case):
        assert _default(fn, "step") == defaults.STEP
    for fn in (ExudynBearing.__init__, pack_parameters, model_parameters):
        assert _default(fn, "penetration_limit") == defaults.PENETRATION_LIMIT
    assert _default(run_case, "record_period") == defaults.RECORD_PERIOD
    assert {k: DEFAULT_RUN_OPTIONS[k] for k in ("step", "t_max", "tol")} == {
        k: defaults.RUN_DEFAULTS[k] for k in ("step", "t_max", "tol")}
    assert DEFAULT_RUN_OPTIONS["engine"] == defaults.STUDY_ENGINE  # studies on the twin, a single case on Exudyn
    # every run option run_case takes has its default in RUN_DEFAULTS, with the same value
    for k, v in defaults.RUN_DEFAULTS.items():
        assert _default(run_case, k) == v, k


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_files_load(path):
    params = load_toml(path)
    assert isinstance(params, BearingParams)
    run = defaults.load_run_table(path)
    assert run, f"{path.name} shows a [run] table"
    assert set(run) <= set(defaults.RUN_DEFAULTS)


def test_examples_are_shipped():
    assert {p.name for p in EXAMPLES} >= {"quick.toml", "arc_pocket_900N.toml", "v_pocket_warm_oil.toml"}


def test_quick_example_values():
    path = next(p for p in EXAMPLES if p.name == "quick.toml")
    assert load_toml(path) == BearingParams()
    assert defaults.load_run_table(path) == {"engine": "ode", "step": 2e-6, "t_max": 1.0,
                                            "record_period": 1e-4, "start": "balanced"}


def test_run_table_is_checked(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("[run]\nstep = 1e-3\n")
    with pytest.raises(ParameterError, match=r"bad.toml \[run\]: step"):
        defaults.load_run_table(f)
    f.write_text("[run]\nengine = 'abaqus'\n")
    with pytest.raises(ParameterError, match="engine must be one of"):
        defaults.load_run_table(f)
    f.write_text("[run]\nt_ende = 0.1\n")
    with pytest.raises(ParameterError, match="unknown run option 't_ende'"):
        defaults.load_run_table(f)


def _resolved(monkeypatch, argv):
    """The run options the case command hands to run_case for ``argv`` (run_case replaced)."""
    seen = {}

    class Stop(Exception):
        pass

    def fake_run_case(params, **kw):
        seen.update(kw, params=params)
        raise Stop

    monkeypatch.setattr("vpocket_crb.models.run.case.run_case", fake_run_case)
    monkeypatch.setenv("VPOCKET_CRB_TRACEBACK", "1")  # the command turns other exceptions into exit 1
    with pytest.raises(Stop):
        case_cmd.main(argv)
    return seen


def test_case_command_layers_defaults_run_table_and_options(monkeypatch, tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("[operating]\nradial_load = 300.0\n[run]\nengine = 'ode'\nstep = 1e-6\nt_max = 0.2\n")
    got = _resolved(monkeypatch, ["--params", str(f), "--step", "4e-6", "--quiet", "--out", str(tmp_path / "o")])
    assert got["engine"] == "ode"  # from [run]
    assert got["t_max"] == 0.2  # from [run]
    assert got["step"] == 4e-6  # the command line wins
    assert got["record_period"] == defaults.RECORD_PERIOD  # neither: the default
    assert got["params"].operating.radial_load == 300.0
    got = _resolved(monkeypatch, ["--quiet", "--out", str(tmp_path / "o")])
    assert {k: got[k] for k in ("engine", "step", "t_end", "t_max", "start", "tol")} == {
        k: defaults.RUN_DEFAULTS[k] for k in ("engine", "step", "t_end", "t_max", "start", "tol")}


def test_case_command_rejects_a_bad_run_table(tmp_path, capsys):
    f = tmp_path / "p.toml"
    f.write_text("[run]\nstep = -1.0\n")
    assert case_cmd.main(["--params", str(f), "--out", str(tmp_path / "o")]) == 2
    assert "step must be a finite number > 0" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
