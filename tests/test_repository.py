"""The repository speaks of the project alone and ships its licence, citation and changelog."""

from __future__ import annotations

import re
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# phrases about how the project was made, or paths of one machine (built so that this file does not match)
FORBIDDEN = [re.compile(p, re.IGNORECASE) for p in (
    r"\bissue " + r"\d", r"\bsession\b", r"\bthe " + "brief", "user's " + "card", r"\bcollea" + "gue",
    "/" + "work/", r"\.\./" + "shared", "exudyn" + "-facts",
)]
TEXT_SUFFIXES = {".py", ".md", ".toml", ".cff", ".txt", ".cfg", ".yml", ".yaml", ""}


def _tracked_text_files() -> list[Path]:
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("needs a git checkout")
    files = [ROOT / f for f in out.splitlines()]
    return [f for f in files if f.is_file() and f.suffix in TEXT_SUFFIXES and f.name != Path(__file__).name
            and f.parts[-2:-1] != ("data",)]


def test_prose_speaks_of_the_project_alone():
    hits = []
    for f in _tracked_text_files():
        try:
            text = f.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            if any(p.search(line) for p in FORBIDDEN):
                hits.append(f"{f.relative_to(ROOT)}:{n}: {line.strip()[:100]}")
    assert not hits, "\n".join(hits)


def test_licence_citation_changelog():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    licence = (ROOT / "LICENSE").read_text()
    assert meta["license"] == "BSD-3-Clause" and meta["license-files"] == ["LICENSE"]
    assert "BSD 3-Clause License" in licence
    assert "the vpocket-crb authors" in licence
    yaml = pytest.importorskip("yaml")  # the test extra installs it
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software" and cff["version"] == meta["version"]
    titles = " ".join(r["title"] for r in cff["references"])
    assert "V-shaped pocket cylindrical roller bearing" in titles and "Exudyn" in titles
    assert f"## {meta['version']}" in (ROOT / "CHANGELOG.md").read_text()


def test_second_mutation_round_page_matches_its_csv():
    """docs/test_quality.md's second-round table and score are those of docs/data/mutation_units.csv."""
    import csv

    rows = list(csv.DictReader((ROOT / "docs" / "data" / "mutation_units.csv").open(encoding="utf-8")))
    page = (ROOT / "docs" / "test_quality.md").read_text(encoding="utf-8")

    def word(v: str) -> str:
        return "caught" if v == "True" else "**not caught**"

    for r in rows:
        line = (f"| {r['id']} | `{r['module'].split('/')[-1]}` | {r['bug']} | {word(r['caught_before'])} | "
                f"{word(r['caught_after'])} |")
        assert line in page, line
    before = sum(r["caught_before"] == "True" for r in rows)
    after = sum(r["caught_after"] == "True" for r in rows)
    assert f"**before {before}/{len(rows)}, after {after}/{len(rows)}**" in page
