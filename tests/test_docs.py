"""The documentation: the site builds with mkdocs in strict mode (a broken link or reference
fails), its API reference holds the docstrings, and every Python snippet of README.md and
docs/*.md runs as written, in a fresh folder: a snippet that drifts from the code fails here."""

import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def snippets():
    """(page name, index, code) of every ```python block of the pages."""
    return [(page.name, i, code) for page in PAGES
            for i, code in enumerate(re.findall(r"^```python\n(.*?)^```", page.read_text(),
                                                re.S | re.M))]


def test_the_documentation_has_snippets_to_run():
    pages = {name for name, _, _ in snippets()}
    assert {"README.md", "index.md", "engine.md", "control_timing.md"} <= pages


def test_the_site_builds_with_its_api_reference(tmp_path):
    site = tmp_path / "site"
    completed = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict",
                                "--config-file", str(ROOT / "mkdocs.yml"), "--site-dir",
                                str(site)], capture_output=True, text=True)
    assert completed.returncode == 0, completed.stderr[-3000:]
    api = (site / "api" / "index.html").read_text()
    assert "sprung_mass" in api and "piston_diameter" in api and "Karnopp" in api
    assert (site / "index.html").exists() and (site / "glossary" / "index.html").exists()


@pytest.mark.parametrize("page, index, code", snippets(),
                         ids=[f"{name}-{i}" for name, i, _ in snippets()])
def test_snippet_runs(tmp_path, page, index, code):
    completed = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                               text=True)
    assert completed.returncode == 0, f"{page} snippet {index}:\n{completed.stderr[-3000:]}"
