"""One HTML index per benchmark run: the run's summary and links to every file it wrote.

:func:`write_index` writes ``index.html`` in a benchmark's output folder: the
summary the run returned, its figures (PNG shown inline, HTML reports linked),
its reports (markdown) and its tables (CSV), each linked by a path relative to
the folder so that the folder can be moved or archived as it is.  The page is
plain HTML with no script and nothing fetched from elsewhere.
"""

from __future__ import annotations

import html
from pathlib import Path
from urllib.parse import quote

from truckdrone.instances.atomic import write_text_atomic

INDEX = "index.html"
KINDS = (("figures", (".png", ".svg", ".html")), ("reports", (".md", ".txt")), ("tables", (".csv", ".json")))
"""Sections of the index and the file suffixes each lists."""

_STYLE = ("body{font-family:Helvetica,Arial,sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;color:#222}"
          "table{border-collapse:collapse}td{border-bottom:1px solid #ddd;padding:2px 10px;vertical-align:top}"
          "figure{display:inline-block;margin:0 1em 1em 0}img{max-width:520px;border:1px solid #ddd}")


def _files(out: Path) -> list[Path]:
    return sorted(p for p in out.rglob("*") if p.is_file() and p.name != INDEX)


def _value(v) -> str:
    if isinstance(v, (list, tuple)):
        return ", ".join(map(str, v))
    return str(v)


def write_index(out_dir, summary: dict, title: str) -> Path | None:
    """Write ``index.html`` in ``out_dir`` for one run; None (nothing written) when the folder does not exist.

    Parameters
    ----------
    out_dir : str or Path
        The run's output folder.
    summary : dict
        What the benchmark's ``run`` returned (shown as a table).
    title : str
        The benchmark's one-line description.

    Returns
    -------
    Path or None
    """
    out = Path(out_dir)
    if not out.is_dir():
        return None
    files = _files(out)
    rows = "".join(f"<tr><td>{html.escape(str(k))}</td><td>{html.escape(_value(v))}</td></tr>"
                   for k, v in summary.items())
    parts = [f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
             f"<style>{_STYLE}</style></head><body><h1>{html.escape(title)}</h1>",
             f"<h2>summary</h2><table>{rows}</table>"]
    for section, suffixes in KINDS:
        chosen = [p for p in files if p.suffix.lower() in suffixes]
        if not chosen:
            continue
        parts.append(f"<h2>{section}</h2>")
        for p in chosen:
            rel = p.relative_to(out).as_posix()
            link = html.escape(quote(rel), quote=True)
            if p.suffix.lower() in (".png", ".svg"):
                parts.append(f'<figure><a href="{link}"><img src="{link}" alt="{link}"></a>'
                             f"<figcaption>{html.escape(rel)}</figcaption></figure>")
            else:
                parts.append(f'<p><a href="{link}">{html.escape(rel)}</a> ({p.stat().st_size / 1024:.0f} kB)</p>')
    parts.append("</body></html>\n")
    path = out / INDEX
    write_text_atomic(path, "\n".join(parts))
    return path
