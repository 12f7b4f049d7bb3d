"""A minimal, dependency-free HTML report builder. The page stands alone: its figures, written
as PNG files next to it, are embedded in it as data URIs, so the one file can be mailed or
opened anywhere without a network or its folder."""

from __future__ import annotations

import base64
import html
import pathlib
import re

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1000px; margin: 2em auto; color: #222;
       line-height: 1.45; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; font-size: 0.85em; margin: 1em 0; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: right; }
td { white-space: nowrap; }  /* a value ("+44.8 %") never breaks over two lines */
th { background: #f3f3f3; } td:first-child, th:first-child { text-align: left; }
td.good { background: #e3f4e3; } td.bad { background: #f8e1e1; }
figure { margin: 1.2em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #555; }
.verdict { padding: 0.8em 1em; border-left: 5px solid #c33; background: #fbf1f1; }
.verdict.holds { border-color: #393; background: #eef8ee; }
code { background: #f4f4f4; padding: 0 3px; }
pre { background: #f6f6f6; padding: 0.6em 1em; overflow-x: auto; font-size: 0.85em; }
.wide { overflow-x: auto; }
"""


def escape(text) -> str:
    return html.escape(str(text))


def paragraph(text: str) -> str:
    return f"<p>{escape(text)}</p>"


def verdict(text: str, holds: bool) -> str:
    return f'<p class="verdict{" holds" if holds else ""}">{escape(text)}</p>'


def figure(path: str, caption: str) -> str:
    return (f'<figure><img src="{escape(path)}" alt="{escape(caption)}">'
            f"<figcaption>{escape(caption)}</figcaption></figure>")


def table(header: list[str], rows: list[list], classes: list[list[str]] | None = None) -> str:
    """HTML table; ``classes`` optionally gives a CSS class per cell (e.g. "good", "bad")."""
    head = "".join(f"<th>{escape(h)}</th>" for h in header)
    body = []
    for i, row in enumerate(rows):
        cells = []
        for j, cell in enumerate(row):
            css = classes[i][j] if classes else ""
            cells.append(f'<td class="{css}">{escape(cell)}</td>' if css
                         else f"<td>{escape(cell)}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<div class='wide'><table><tr>{head}</tr>{''.join(body)}</table></div>"


_FIGURE_SOURCE = re.compile(r'<img src="([^":/]+\.png)"')


def page(title: str, parts: list[str], folder) -> str:
    """The whole page of ``parts``, each figure (``figure(name, ...)``, a PNG file in
    ``folder``) embedded as a data URI.

    title : str - page title and heading [-]
    parts : list of str - HTML parts from the builders of this module [-]
    folder : str or Path - the folder holding the figures' files [-]
    """
    folder = pathlib.Path(folder)

    def embedded(match):
        data = base64.b64encode((folder / html.unescape(match[1])).read_bytes()).decode()
        return f'<img src="data:image/png;base64,{data}"'

    body = _FIGURE_SOURCE.sub(embedded, "".join(parts))
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>{escape(title)}</title><style>{STYLE}</style></head><body>"
            f"<h1>{escape(title)}</h1>{body}</body></html>")


def preformatted(text: str) -> str:
    """``text`` as it is written (a file quoted in the report)."""
    return f"<pre>{escape(text)}</pre>"


def numbered_list(items: list[str]) -> str:
    return "<ol>" + "".join(f"<li>{escape(item)}</li>" for item in items) + "</ol>"


def section(title: str) -> str:
    return f"<h2>{escape(title)}</h2>"
