"""The documentation: the site builds with mkdocs in strict mode (a broken link or reference
fails), its API reference holds the docstrings, and every Python snippet of README.md and
docs/*.md runs as written, in a fresh folder: a snippet that drifts from the code fails here."""

import json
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


def _table_rows(text: str, columns: int) -> list[list[str]]:
    """The body rows of the Markdown tables of ``text`` with ``columns`` cells."""
    rows = [[cell.strip() for cell in line.strip().strip("|").split("|")]
            for line in text.splitlines() if line.startswith("| ")]
    return [row for row in rows if len(row) == columns and not row[0].startswith("car")
            and not set(row[0]) <= {"-", " "}]


def _shown(values) -> str:
    """A change range as the guide writes it."""
    low, high = min(values), max(values)
    return f"{low:+.1f} %" if f"{low:+.1f}" == f"{high:+.1f}" else f"{low:+.1f} to {high:+.1f} %"


def test_the_control_law_guide_quotes_the_reference_run():
    """Every row of docs/choosing_a_law.md against the compare part of the regression
    reference, and the claims its prose makes about them."""
    compare = json.loads((ROOT / "tests" / "data" / "paper_metrics.json").read_text())["compare"]
    labels = {e["key"]: e["label"] for e in compare["laws"]["goszczak2020"]}
    roads = {"iso": [r["key"] for r in compare["roads"] if r["key"].startswith("iso")],
             "bump": ["bump"]}

    def changes(car, group, law, metric):
        return [row["change"][metric] for row in compare["table"]
                if row["car"] == car and row["law"] == law and row["road"] in roads[group]]

    findings = {(f["car"], f["group"], f["metric"]): f for f in compare["findings"]}
    guide = (ROOT / "docs" / "choosing_a_law.md").read_text()
    rows = _table_rows(guide, 7)
    assert len(rows) == 14
    for car, group, metric, law, change, seed, active in rows:
        finding = findings[(car, group, metric)]
        assert labels[finding["law"]] == law, (car, group, metric)
        assert _shown(finding["change"]) == change, (car, group, metric)
        assert _shown(finding["active_change"]) == active, (car, group, metric)
        assert _shown(changes(car, group, "sign_switching", metric)) == seed
    seed_rows = _table_rows(guide, 4)
    assert len(seed_rows) == 4
    for car, _, metric, change in seed_rows:
        assert _shown(changes(car, "iso", "sign_switching_seed_range", metric)) == change
    # "on the Table 1 car it is the only semi-active law that lowers it at every speed"
    semi_active = set(labels.values()) - {labels["passive"], labels["active_lqr"]}
    worse = set(findings[("goszczak2020", "iso", "tyre_load_ratio")]["worse_than_passive"])
    assert {labels[key] for key in worse} == semi_active - {labels["clipped_lqr"]}
    # "as the other on-off laws do (`ADD` the most)"; "Every semi-active law raises the peak jerk"
    for car in ("goszczak2020", "megane"):
        jerk = {key: max(changes(car, "iso", key, "jerk_peak")) for key in labels
                if key not in ("passive", "active_lqr")}
        assert max(jerk, key=jerk.get) == "add"
        assert not findings[(car, "iso", "jerk_peak")]["beats_passive"]
