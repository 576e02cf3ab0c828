"""The tutorial as Jupyter notebooks: generated from the step scripts (jupytext, one source) and
executed with nbclient in --short mode, exercises included; every step shows its figure, and
the notebook's markdown starts with the prerequisites and a notation table and ends with exercises."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
TUTORIAL = ROOT / "scripts" / "tutorial"


def _make_notebooks(out: Path) -> list[Path]:
    spec = importlib.util.spec_from_file_location("make_notebooks", TUTORIAL / "make_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.make_notebooks(out)


@pytest.fixture(scope="module")
def notebooks(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    return _make_notebooks(tmp_path_factory.mktemp("notebooks"))


def test_one_notebook_per_step_from_its_script(notebooks: list[Path]) -> None:
    import jupytext

    scripts = sorted(TUTORIAL.glob("step*.py"))
    assert [p.stem for p in notebooks] == [p.stem for p in scripts]
    for script, path in zip(scripts, notebooks, strict=True):
        nb = nbformat.read(path, as_version=4)
        # the notebook's cells are the script's cells, and converting back gives the same cells again
        cells = [(c.cell_type, c.source) for c in jupytext.read(script, fmt="py:percent").cells]
        assert [(c.cell_type, c.source) for c in nb.cells] == cells
        back = jupytext.reads(jupytext.writes(nb, fmt="py:percent"), fmt="py:percent")
        assert [(c.cell_type, c.source) for c in back.cells] == cells
        md = [c.source for c in nb.cells if c.cell_type == "markdown"]
        assert "**Prerequisites.**" in md[0] and "| symbol | meaning | unit |" in md[0]
        assert md[-1].startswith("## Exercises") and "*Solution" in md[-1]


@pytest.mark.parametrize("index", range(7))
def test_notebook_runs_short(notebooks: list[Path], index: int, tmp_path: Path,
                             monkeypatch: pytest.MonkeyPatch) -> None:
    path = notebooks[index]
    nb = nbformat.read(path, as_version=4)
    monkeypatch.setenv("VPOCKET_TUTORIAL_ARGS", f"--short --out {tmp_path}")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    # the kernel runs in scripts/tutorial, where the steps import their shared helpers
    # (the kernel inherits this process's environment, with the variables set above)
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(TUTORIAL)}}).execute()
    assert (tmp_path / f"{path.stem}.png").stat().st_size > 10_000
    assert (tmp_path / f"{path.stem}.json").exists()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert any("image/png" in o.get("data", {}) for o in outputs)  # the figure is shown
    assert not any(o.get("output_type") == "error" for o in outputs)
    # the last cell, the exercises' check, ran and printed its numbers
    last = [c for c in nb.cells if c.cell_type == "code"][-1]
    assert any(o.get("output_type") == "stream" and o.get("text", "").strip() for o in last.outputs)


def test_committed_notebooks_are_the_scripts_as_run() -> None:
    """docs/notebooks/ holds each step's notebook as run (the site shows it): its cells are the step
    script's cells, every code cell ran once in order, without an error, the figure is shown, and no
    output names a folder of the machine that ran it.  After a change to a step script, rerun
    ``python scripts/tutorial/make_notebooks.py --execute --out docs/notebooks``."""
    import jupytext

    scripts = sorted(TUTORIAL.glob("step*.py"))
    committed = sorted((ROOT / "docs" / "notebooks").glob("step*.ipynb"))
    assert [p.stem for p in committed] == [p.stem for p in scripts]
    for script, path in zip(scripts, committed, strict=True):
        nb = nbformat.read(path, as_version=4)
        cells = [(c.cell_type, c.source) for c in jupytext.read(script, fmt="py:percent").cells]
        assert [(c.cell_type, c.source) for c in nb.cells] == cells, f"{path.name} is stale: rerun make_notebooks"
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert [c.execution_count for c in code] == list(range(1, len(code) + 1)), path.name
        outputs = [o for c in code for o in c.outputs]
        assert not any(o.output_type == "error" for o in outputs), path.name
        assert any("image/png" in o.get("data", {}) for o in outputs), path.name
        text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
        assert text.strip(), path.name
        for folder in ("/" + name + "/" for name in ("tmp", "work", "root", "home")):  # built: this file is scanned
            assert folder not in text, (path.name, folder)
