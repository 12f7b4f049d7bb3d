"""Every Python snippet of the documentation (README.md and docs/*.md) runs as written, in a
fresh folder, with the installed package: a snippet that drifts from the code fails here."""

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
    assert {"README.md", "engine.md", "control_timing.md"} <= pages


@pytest.mark.parametrize("page, index, code", snippets(),
                         ids=[f"{name}-{i}" for name, i, _ in snippets()])
def test_snippet_runs(tmp_path, page, index, code):
    completed = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                               text=True)
    assert completed.returncode == 0, f"{page} snippet {index}:\n{completed.stderr[-3000:]}"
