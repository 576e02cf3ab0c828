"""A non-editable install into a fresh environment: the package imports under its own name only and stays
out of the way of a user's own ``models`` package.

``pip install --no-deps --no-build-isolation`` of a copy of the sources into a new virtual environment
that sees the running environment's packages through a ``.pth`` file (so that pip, the build backend the
``test`` extra declares -- ``setuptools>=77``, the first to read the SPDX licence expression -- and the
dependencies come from the environment the tests run in, whatever setuptools the base interpreter or a
brand-new ``python -m venv`` ships, and nothing is downloaded), then, from a folder that holds the user's
own ``models/`` package: ``vpocket_crb.models`` is ours, ``import models`` gives the user's, and no
top-level ``models``, ``contact_callbacks`` or ``benchmarks`` is installed. When the build fails, the test
fails with pip's own message.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import textwrap
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ("pyproject.toml", "README.md", "LICENSE", "vpocket_crb", "models", "contact_callbacks", "benchmarks")

PROBE = textwrap.dedent("""
    import importlib.metadata as md, importlib.util, json, sys
    import vpocket_crb.models.params.parameters as ours
    import models
    dist = md.distribution("vpocket-crb")
    out = {
        "ours": ours.__file__,
        "user_models": getattr(models, "WHO", None),
        "default_rollers": ours.BearingParams().geometry.n_rollers,
        "top_level": (dist.read_text("top_level.txt") or "").split(),
        "files": sorted({str(f).split("/")[0] for f in dist.files if not str(f).startswith("..")}),
        "importable": {name: importlib.util.find_spec(name) is not None
                       for name in ("contact_callbacks", "benchmarks", "commands")},
        "editable": dist.read_text("direct_url.json"),
    }
    print(json.dumps(out))
""")


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fresh")
    src = tmp / "src"
    src.mkdir()
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc")
    for name in SOURCES:
        p = ROOT / name
        if p.is_dir():
            shutil.copytree(p, src / name, ignore=ignore)
        else:
            shutil.copy2(p, src / name)
    env_dir = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env_dir)], check=True, timeout=120)
    py = env_dir / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    # the new environment's own site-packages first, then the running environment's (a plain path entry:
    # the running environment's own .pth files, among them an editable install's finder, are not run)
    new_site = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                              check=True, capture_output=True, text=True, timeout=60, env=env).stdout.strip()
    running = dict.fromkeys(sysconfig.get_paths()[key] for key in ("purelib", "platlib"))
    Path(new_site, "running_environment.pth").write_text("".join(f"{p}\n" for p in running))
    r = subprocess.run([str(py), "-m", "pip", "install", "--no-deps", "--no-build-isolation",
                        "--disable-pip-version-check", "--no-input", str(src)], timeout=300, env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0, f"pip install failed:\n{r.stdout}\n{r.stderr}"
    return tmp, py, env


def _probe(py: Path, cwd: Path, env: dict[str, str]) -> dict:
    r = subprocess.run([str(py), "-c", PROBE], cwd=cwd, env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_user_models_package_and_ours_coexist(venv):
    tmp, py, env = venv
    user = tmp / "user_project"
    (user / "models").mkdir(parents=True)
    (user / "models" / "__init__.py").write_text('WHO = "user"\n')
    got = _probe(py, user, env)
    site = Path(got["ours"]).resolve()
    assert (tmp / "venv").resolve() in site.parents, site  # the fresh install, not a checkout
    assert [p.name for p in site.parents][:3] == ["params", "models", "vpocket_crb"]
    assert got["user_models"] == "user"  # `import models` is the user's package
    assert got["default_rollers"] == 26
    assert got["editable"] is None or '"editable": true' not in got["editable"]


def test_nothing_installed_under_a_second_name(venv):
    tmp, py, env = venv
    empty = tmp / "empty"
    empty.mkdir()
    (empty / "models").mkdir()  # the probe imports `models`: give it the user's, nothing else
    (empty / "models" / "__init__.py").write_text("")
    got = _probe(py, empty, env)
    assert got["top_level"] == ["vpocket_crb"]
    # every installed file lies under vpocket_crb/ (or is the distribution's metadata)
    assert [f for f in got["files"] if not f.endswith(".dist-info")] == ["vpocket_crb"]
    assert got["importable"] == {"contact_callbacks": False, "benchmarks": False, "commands": False}


def test_console_script_of_the_install(venv):
    tmp, py, env = venv
    r = subprocess.run([str(py.parent / "vpocket-crb"), "--version"], cwd=tmp, env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
