"""The documentation site (mkdocs.yml: MkDocs, Material theme, mkdocstrings, mkdocs-jupyter) builds in
strict mode, so a broken link, a missing figure or an unresolvable API reference fails this test.  It works
offline (no script, style sheet or font from another host: the maths renderer is bundled), its notebook
pages show the notebooks as run, and its API reference covers the entry points a user scripts against."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_site_builds_strict(tmp_path: Path) -> None:
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
                          cwd=ROOT, capture_output=True, text=True, timeout=600, env=env)
    assert proc.returncode == 0, proc.stderr[-4000:]
    # every page of docs/ is on the site, with the search index
    for page in sorted((ROOT / "docs").glob("*.md")):
        name = "" if page.stem == "index" else page.stem
        assert (site / name / "index.html").exists(), page.name
    index = json.loads((site / "search" / "search_index.json").read_text())
    assert any("Lee" in doc["text"] and "Wang" in doc["text"] for doc in index["docs"])
    # the notebooks, as run: every step's page shows its figure (an image output) and printed numbers
    scripts = sorted((ROOT / "scripts" / "tutorial").glob("step*.py"))
    for script in scripts:
        html = (site / "notebooks" / script.stem / "index.html").read_text()
        assert "Exercises" in html
        assert re.search(r'<img[^>]+src="data:image/png;base64,', html), script.stem
        assert "jp-OutputArea-output" in html, script.stem
        # its $...$ stay in the markdown cells, which the bundled MathJax typesets (javascripts/mathjax.js)
        assert 'src="../../javascripts/vendor/mathjax/tex-svg-full.js"' in html and "jp-RenderedMarkdown" in html
    # offline: every page loads its scripts, style sheets and fonts from the site itself
    pages = sorted(site.rglob("*.html"))
    assert len(pages) > 15
    for page in pages:
        html = page.read_text(encoding="utf-8")
        remote = re.findall(r'<(?:script|link|img)\b[^>]*\b(?:src|href)="((?:https?:)?//[^"]+)"', html)
        assert not remote, (page.relative_to(site), remote)
        assert "fonts.googleapis" not in html and "fonts.gstatic" not in html
    mathjax = site / "javascripts" / "vendor" / "mathjax" / "tex-svg-full.js"
    assert mathjax.stat().st_size > 1_000_000 and (mathjax.parent / "LICENSE").is_file()
    model = (site / "model" / "index.html").read_text(encoding="utf-8")
    assert 'src="../javascripts/vendor/mathjax/tex-svg-full.js"' in model and 'class="arithmatex"' in model
    config = (site / "javascripts" / "mathjax.js").read_text(encoding="utf-8")
    assert 'processHtmlClass: "arithmatex"' in config and 'processHtmlClass: "jp-RenderedMarkdown"' in config
    # the API reference, from the docstrings: the models, and the entry points a script calls
    api = (site / "api" / "index.html").read_text()
    assert "Build and run the Exudyn model of one bearing at one operating point." in api
    for name in ("add_bearing_graphics", "run_case", "write_outputs", "case_folder", "with_status", "run_study",
                 "speed_sweep", "orthogonal", "run_thermal_case", "steady_state", "bearing_network",
                 "load_spec", "case_spec", "OdeBearing", "balanced_start", "detect_stable_window"):
        assert re.search(rf'id="vpocket_crb\.models\.(?:\w+\.)+{name}"', api), name
