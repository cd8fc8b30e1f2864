"""The executed notebooks as web pages: ``output/html/`` with an index.

``python3 -m bvi_lib reproduce`` calls :func:`write_site` after running the
notebooks, so a student can read every chapter -- text, equations, tables,
figures -- in a browser without installing anything.  Pages are converted
by nbconvert (JupyterLab's look), written atomically (:func:`bvi_lib.cache.write_atomic`:
a failed write names the page; temporaries of a killed run are removed) and the index links the chapters and the report, with the report's
count of thesis numbers within tolerance per source table.
"""
from __future__ import annotations

import html
from collections import Counter
from pathlib import Path

import nbformat
from nbconvert import HTMLExporter

from .cache import clean_stale_temporaries, write_atomic


def _atomic_write(path: Path, text: str) -> None:
    write_atomic(path, lambda fh: fh.write(text.encode("utf-8")),
                 kept="the previous page, if any, is unchanged; free space or choose another --output")


def _title(nb) -> str:
    for c in nb.cells:
        if c.cell_type == "markdown" and c.source.lstrip().startswith("#"):
            return c.source.lstrip().splitlines()[0].lstrip("#").strip().replace("`", "")
    return ""


def write_site(notebooks, out_dir, items=(), failed=(), listed=()) -> Path:
    """Convert executed notebooks to ``out_dir/html/<stem>.html`` and write the index.

    Parameters
    ----------
    notebooks : sequence of path-like
        The notebooks executed in this run (``output/notebooks/*.ipynb``).
    out_dir : path-like
        ``output/``; the report files are linked from there.
    items : sequence of dict
        Report items (:func:`bvi_lib.report.compare`), summarised per source.
    failed : collection of str
        File names of notebooks whose run failed (marked in the index).
    listed : sequence of str, optional
        Every notebook file name of the project, for the index: one not run
        now is linked only if a page of an earlier run exists, and marked so.

    Returns
    -------
    pathlib.Path
        The index page.
    """
    out = Path(out_dir)
    site = out / "html"
    site.mkdir(parents=True, exist_ok=True)
    clean_stale_temporaries(site)                 # pages of a killed run's writer
    exporter = HTMLExporter(template_name="lab")
    run_now = {}
    for nb_path in map(Path, notebooks):
        if nb_path.exists():
            nb = nbformat.read(str(nb_path), as_version=4)
            body, _ = exporter.from_notebook_node(nb)
            _atomic_write(site / f"{nb_path.stem}.html", body)
            run_now[nb_path.name] = _title(nb) + (" (run FAILED)" if nb_path.name in failed else "")
        else:
            run_now[nb_path.name] = None
    rows = []
    for name in list(run_now) + [n for n in listed if n not in run_now]:
        page = f"{Path(name).stem}.html"
        if run_now.get(name):
            rows.append((name, page, run_now[name]))
        elif name in run_now:
            rows.append((name, None, "not executed (run FAILED before it was written)"))
        elif (site / page).exists():
            rows.append((name, page, "page from an earlier run (not run this time)"))
        else:
            rows.append((name, None, "not run"))
    total, within = Counter(), Counter()
    for it in items:
        total[it["source"]] += 1
        within[it["source"]] += bool(it["within"])
    links = "\n".join(f"<li><a href='{html.escape(href)}'>{html.escape(name)}</a> &mdash; {html.escape(title)}</li>"
                      if href else f"<li>{html.escape(name)} &mdash; {title}</li>" for name, href, title in rows)
    table = "\n".join(f"<tr><td>{html.escape(s)}</td><td>{within[s]}</td><td>{total[s]}</td></tr>" for s in sorted(total))
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>bvi-lab: the notebooks</title>
<style>body {{font-family: sans-serif; max-width: 60em; margin: 2em auto; line-height: 1.4}}
table {{border-collapse: collapse}} td, th {{border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right}}
td:first-child {{text-align: left}}</style></head>
<body><h1>bvi-lab: vehicle&ndash;bridge interaction, prestress loss and settlement</h1>
<p>Executed notebooks reproducing Zhong (2016), <i>Dynamic interaction of vehicle and bridge subjected to
prestress force loss and foundation settlement</i> (NDSU). Read them here; to run and move the panels, install the
project (<code>python3 -m pip install -r environment.txt</code>) and open them in JupyterLab or Voil&agrave;.</p>
<h2>Chapters</h2><ul>
{links}
</ul>
<h2>Report</h2>
<p>Every thesis number against its reproduction: <a href="../report.md">report.md</a>
(machine-readable: <a href="../report.json">report.json</a>).</p>
<table><tr><th>source</th><th>within tolerance</th><th>items</th></tr>
{table}
</table></body></html>
"""
    index = site / "index.html"
    _atomic_write(index, page)
    return index
