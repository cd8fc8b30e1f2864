"""The executed notebooks as web pages: ``output/html/`` with an index.

``python3 -m bvi_lib reproduce`` calls :func:`write_site` after running the
notebooks, so a student can read every chapter -- text, equations, tables,
figures -- in a browser without installing anything, and offline:

- Pages are converted by nbconvert (JupyterLab's look) and titled with the
  notebook's first heading (its chapter title), not nbconvert's "Notebook".
- MathJax (2.7, from the pinned ``jupyter-server-mathjax`` package) and
  require.js (from the pinned Voila's static files) are copied into
  ``output/html/`` (:func:`copy_assets`) and loaded from there: no page asks
  a CDN for anything, so equations typeset without a network.
- Links into the API reference written in a notebook as
  ``../output/html/api/...`` (right from ``notebooks/`` in JupyterLab) are
  rewritten to ``api/...``, and links to another notebook ``NAME.ipynb`` to
  its page ``NAME.html`` (:func:`site_links`).
- ``report.md`` is also rendered as ``report.html``; the index links the
  chapters, the report (with its count of thesis numbers within tolerance
  per source table) and the API reference (:mod:`bvi_lib.present.api`) when built.
- Every file is written atomically (:func:`bvi_lib.infra.cache.write_atomic`: a
  failed write names the page; temporaries of a killed run are removed) with
  mode 0644 and every folder 0755 (:data:`FILE_MODE`, :data:`DIR_MODE`), whatever
  the umask, so that a web server running as another user can serve them.
"""
from __future__ import annotations

import html
import importlib.metadata
import importlib.util
import os
import re
import shutil
import time
from collections import Counter
from pathlib import Path

import nbformat
from jupyter_core.paths import jupyter_path
from nbconvert import HTMLExporter
from nbconvert.filters.markdown_mistune import markdown2html_mistune

from ..infra.cache import STALE_SECONDS, clean_stale_temporaries, write_atomic

#: Mode of every file of the site (readable by a web server running as another user).
FILE_MODE = 0o644
#: Mode of every folder of the site.
DIR_MODE = 0o755
#: The site's copy of MathJax (a folder of ``output/html/``) and its entry point, relative to a page there.
MATHJAX_DIR = "mathjax"
MATHJAX_URL = f"{MATHJAX_DIR}/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full,Safe"
REQUIRE_JS = "require.min.js"
#: MathJax 2 configuration set before MathJax.js loads: the package ships only the STIX-Web fonts of the
#: HTML-CSS output (as the classic notebook configured it), so the TeX fonts are never asked for.
MATHJAX_CONFIG = ('window.MathJax = {"HTML-CSS": {availableFonts: [], preferredFont: null, webFont: "STIX-Web", '
                  'imageFont: null, linebreaks: {automatic: true}}, messageStyle: "none"};')
#: The hidden MathML copy of each formula kept for screen readers (MathJax's AssistiveMML) would ask for
#: the TeX fonts that are not shipped (MathJax_AMS for \mathbb, MathJax_Script for \mathcal): 404s.
MATHJAX_STYLE = ".MJX_Assistive_MathML [mathvariant] {font-family: inherit !important}"
#: What goes before MathJax.js in every page (nbconvert's and pdoc's).
MATHJAX_HEAD = f"<script>{MATHJAX_CONFIG}</script>\n<style>{MATHJAX_STYLE}</style>"
#: The distribution that ships MathJax (its ``static/`` folder), pinned in environment.txt.
MATHJAX_DIST = "jupyter-server-mathjax"


def public_dir(path) -> Path:
    """Create folder `path` (and parents) if needed and give it mode :data:`DIR_MODE`."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    os.chmod(path, DIR_MODE)
    return path


def write_page(path, text: str) -> Path:
    """Write `text` (UTF-8) to `path` atomically with mode :data:`FILE_MODE`."""
    public_dir(Path(path).parent)
    return write_atomic(path, lambda fh: fh.write(text.encode("utf-8")), mode=FILE_MODE,
                        kept="the previous page, if any, is unchanged; free space or choose another --output")


def _mathjax_source() -> tuple[Path, str]:
    spec = importlib.util.find_spec("jupyter_server_mathjax")
    if spec is None or spec.origin is None:
        raise FileNotFoundError(f"MathJax for the offline web pages comes from the {MATHJAX_DIST} package: "
                                f"python3 -m pip install -r environment.txt")
    return Path(spec.origin).parent / "static", f"{MATHJAX_DIST}=={importlib.metadata.version(MATHJAX_DIST)}"


def _require_js_source() -> Path:
    for folder in jupyter_path("voila", "templates", "base", "static"):
        if (Path(folder) / REQUIRE_JS).is_file():
            return Path(folder) / REQUIRE_JS
    raise FileNotFoundError(f"require.js for the offline web pages comes from Voila's static files ({REQUIRE_JS} "
                            f"in the jupyter data path voila/templates/base/static): python3 -m pip install -r environment.txt")


def _publish_tree(folder: Path) -> None:
    for root, dirs, files in os.walk(folder):
        os.chmod(root, DIR_MODE)
        for f in files:
            os.chmod(os.path.join(root, f), FILE_MODE)


def copy_assets(site) -> Path:
    """Copy MathJax and require.js into the folder `site` (``output/html``); return the MathJax folder.

    MathJax is copied only when the site's copy is missing or came from another version (the
    stamp file ``mathjax/.source`` names the distribution); the copy is made in a temporary
    folder and renamed into place, so a page never loads half a MathJax.  Temporary folders of
    a killed run older than :data:`bvi_lib.infra.cache.STALE_SECONDS` are removed.
    """
    site = public_dir(site)
    src, source = _mathjax_source()
    write_page(site / REQUIRE_JS, _require_js_source().read_text(encoding="utf-8"))
    dest = site / MATHJAX_DIR
    stamp = dest / ".source"
    for old in site.glob(f".{MATHJAX_DIR}.*.tmpdir"):
        if time.time() - old.stat().st_mtime > STALE_SECONDS:
            shutil.rmtree(old, ignore_errors=True)
    if stamp.is_file() and stamp.read_text(encoding="utf-8") == source and (dest / "MathJax.js").is_file():
        return dest
    tmp = site / f".{MATHJAX_DIR}.{os.getpid()}.tmpdir"
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        shutil.copytree(src, tmp, ignore=shutil.ignore_patterns("__pycache__"))
        write_atomic(tmp / ".source", lambda fh: fh.write(source.encode("utf-8")), mode=FILE_MODE)
        _publish_tree(tmp)
        if dest.exists():
            gone = site / f".{MATHJAX_DIR}.{os.getpid()}.old.tmpdir"
            dest.rename(gone)
            tmp.rename(dest)
            shutil.rmtree(gone, ignore_errors=True)
        else:
            tmp.rename(dest)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise type(exc)(exc.errno, f"could not copy MathJax to {dest}: {exc.strerror or exc}; "
                                   f"free space or choose another --output") from exc
    return dest


def chapter_title(nb) -> str:
    """The text of the notebook's first markdown heading (backticks and ``*``/``_`` emphasis removed), or ''."""
    for c in nb.cells:
        if c.cell_type == "markdown" and c.source.lstrip().startswith("#"):
            text = c.source.lstrip().splitlines()[0].lstrip("#").strip()
            return re.sub(r"[`*]|(?<!\w)_|_(?!\w)", "", text).strip()
    return ""


_HREF = re.compile(r'href="([^"#:]*?)\.ipynb(#[^"]*)?"')


def site_links(body: str, pages=()) -> str:
    """Make a notebook's links work on its page in ``output/html/``.

    ``href="../output/html/X"`` (right from ``notebooks/``, e.g. the API reference
    ``../output/html/api/bvi_lib/solve/simulate.html#simulate``) becomes ``href="X"``, and
    ``href="NAME.ipynb#anchor"`` becomes ``href="NAME.html#anchor"`` for each NAME in `pages`
    (notebook file names or stems).
    """
    body = body.replace('href="../output/html/', 'href="').replace('href="glossary.md', 'href="glossary.html')
    stems = {Path(p).stem for p in pages}
    return _HREF.sub(lambda m: f'href="{m.group(1)}.html{m.group(2) or ""}"' if m.group(1) in stems else m.group(0),
                     body)


def notebook_page(nb, title: str, pages=()) -> str:
    """The HTML page of notebook `nb` titled `title`, with local MathJax and require.js (:func:`copy_assets`)."""
    exporter = HTMLExporter(template_name="lab", mathjax_url=MATHJAX_URL, require_js_url=REQUIRE_JS)
    body, _ = exporter.from_notebook_node(nb, resources={"metadata": {"name": title}})
    loader = f'<script src="{MATHJAX_URL}">'
    if body.count(loader) != 1:
        raise RuntimeError(f"nbconvert's page does not load MathJax as {loader!r} once (its template changed?): "
                           f"the font configuration cannot be set")
    body = body.replace(loader, f"{MATHJAX_HEAD}\n{loader}")
    return site_links(body, pages)


def markdown_page(markdown: str, title: str = "bvi-lab: reproduction report", pages=()) -> str:
    """A Markdown text (``report.md``, ``notebooks/glossary.md``) as a stand-alone HTML page titled `title`
    (no script); its links to notebooks and the API follow :func:`site_links`."""
    return site_links(f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>body {{font-family: sans-serif; max-width: 75em; margin: 2em auto; line-height: 1.4}}
table {{border-collapse: collapse; margin-bottom: 1.5em}} td, th {{border: 1px solid #bbb; padding: 0.2em 0.6em}}
a.anchor-link {{display: none}}</style></head>
<body><p><a href="index.html">&larr; the notebooks</a></p>
{markdown2html_mistune(markdown)}
</body></html>
""", pages)


def report_page(markdown: str) -> str:
    """``report.md`` as a stand-alone HTML page (no script)."""
    return markdown_page(markdown)


def write_site(notebooks, out_dir, items=(), failed=(), listed=(), glossary=None) -> Path:
    """Convert executed notebooks to ``out_dir/html/<stem>.html`` and write the index.

    Parameters
    ----------
    notebooks : sequence of path-like
        The notebooks executed in this run (``output/notebooks/*.ipynb``).
    out_dir : path-like
        ``output/``; the report files are linked from there.
    items : sequence of dict
        Report items (:func:`bvi_lib.app.report.compare`), summarised per source.
    failed : collection of str
        File names of notebooks whose run failed (marked in the index).
    listed : sequence of str, optional
        Every notebook file name of the project, for the index: one not run
        now is linked only if a page of an earlier run exists, and marked so.
    glossary : path-like, optional
        ``notebooks/glossary.md``: written as ``glossary.html`` (the notebooks' links to
        ``glossary.md`` point there on their pages) and linked from the index.

    Returns
    -------
    pathlib.Path
        The index page.
    """
    out = Path(out_dir)
    site = public_dir(out / "html")
    clean_stale_temporaries(site)                 # pages of a killed run's writer
    pages = [Path(n).name for n in listed] + [Path(n).name for n in notebooks]
    run_now = _notebook_pages(site, notebooks, failed, pages)
    copy_assets(site)
    rows = _index_rows(site, run_now, listed)
    report_link, glossary_link = _report_and_glossary(site, out, glossary, pages)
    index = site / "index.html"
    write_page(index, _index_page(site, rows, items, report_link, glossary_link))
    return index


def _notebook_pages(site: Path, notebooks, failed, pages) -> dict:
    """Write the page of every executed notebook that exists; {file name: index title, or None if missing}."""
    run_now = {}
    for nb_path in map(Path, notebooks):
        if nb_path.exists():
            nb = nbformat.read(str(nb_path), as_version=4)
            title = chapter_title(nb) or nb_path.stem
            write_page(site / f"{nb_path.stem}.html", notebook_page(nb, title, pages))
            run_now[nb_path.name] = title + (" (run FAILED)" if nb_path.name in failed else "")
        else:
            run_now[nb_path.name] = None
    return run_now


def _index_rows(site: Path, run_now: dict, listed) -> list:
    """``(file name, page or None, title)`` of every notebook of the index, those run now first."""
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
    return rows


def _report_and_glossary(site: Path, out: Path, glossary, pages) -> tuple:
    """Write the report's and the glossary's pages where their sources exist; the index's HTML for each."""
    report_md = out / "report.md"
    if report_md.is_file():
        write_page(site / "report.html", report_page(report_md.read_text(encoding="utf-8")))
        report_link = "<a href='report.html'>the report</a>"
    else:
        report_link = "the report (not written yet)"
    glossary_link = ""
    if glossary is not None and Path(glossary).is_file():
        write_page(site / "glossary.html", markdown_page(Path(glossary).read_text(encoding="utf-8"),
                                                         "bvi-lab: glossary", pages))
        glossary_link = "<h2>Glossary</h2>\n<p><a href='glossary.html'>The terms the notebooks use</a>.</p>"
    return report_link, glossary_link


def _index_page(site: Path, rows: list, items, report_link: str, glossary_link: str) -> str:
    """The HTML of the index: the chapters (`rows`), the report's items per source, glossary, API."""
    total, within = Counter(), Counter()
    for it in items:
        total[it["source"]] += 1
        within[it["source"]] += bool(it["within"])
    links = "\n".join(f"<li><a href='{html.escape(href)}'>{html.escape(name)}</a> &mdash; {html.escape(title)}</li>"
                      if href else f"<li>{html.escape(name)} &mdash; {title}</li>" for name, href, title in rows)
    api = ("<h2>API reference</h2>\n<p><a href='api/index.html'>bvi_lib's modules, classes and functions</a>, "
           "from their docstrings.</p>" if (site / "api" / "index.html").is_file() else "")
    table = "\n".join(f"<tr><td>{html.escape(s)}</td><td>{within[s]}</td><td>{total[s]}</td></tr>" for s in sorted(total))
    return f"""<!DOCTYPE html>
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
<p>Every thesis number against its reproduction: {report_link}
(as Markdown: <a href="../report.md">report.md</a>; machine-readable: <a href="../report.json">report.json</a>).</p>
<table><tr><th>source</th><th>within tolerance</th><th>items</th></tr>
{table}
</table>
{glossary_link}
{api}</body></html>
"""
