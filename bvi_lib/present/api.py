"""The API reference: every public module of ``bvi_lib`` as a web page, ``output/html/api/``.

``python3 -m bvi_lib api`` builds it alone; ``python3 -m bvi_lib reproduce``
builds it before the notebooks' web pages (:mod:`bvi_lib.present.webpages`), whose
index links it.  The notebooks link a symbol as
``../output/html/api/bvi_lib/<module>.html#<name>`` (right from ``notebooks/``
in JupyterLab; their web pages rewrite it to ``api/...``), e.g.
``../output/html/api/bvi_lib/solve/simulate.html#simulate`` or
``../output/html/api/bvi_lib/studies/thesis/params.html#THESIS_S1``: :func:`page_of`.

The generator is pdoc (pinned in environment.txt): it reads numpydoc
sections (``docformat="numpy"``) without a Sphinx project, writes one static
page per module with a local search index, and its anchors are the plain
qualified names (``#Bridge.modal``).  Its math mode would load MathJax 3 from
a CDN; the template ``api_templates/math.html.jinja2`` loads the site's own
MathJax 2 copy instead (:func:`bvi_lib.present.webpages.copy_assets`), so the pages
read offline.

Every public module is listed explicitly (:func:`public_modules`): pdoc
follows ``__all__`` for submodules, and the package's ``__all__`` names only
a few.  The lazy names of the package (``bvi_lib.__getattr__``) resolve when
pdoc reads them.  Pages are written atomically with mode 0644
(:func:`bvi_lib.present.webpages.write_page`); pages of modules that no longer exist
are removed.  A build is skipped when the sources, templates and versions
are those of the existing pages (the stamp ``api/.source``, a
:func:`bvi_lib.infra.cache.tree_fingerprint`).
"""
from __future__ import annotations

import html
import importlib
import importlib.metadata
import pkgutil
from pathlib import Path

from ..infra.cache import tree_fingerprint
from .webpages import MATHJAX_DIST, MATHJAX_HEAD, copy_assets, public_dir, write_page

PACKAGE = "bvi_lib"
_PACKAGE_DIR = Path(__file__).resolve().parents[1]
#: pdoc templates that replace pdoc's own (math.html.jinja2: the local MathJax).
TEMPLATES = _PACKAGE_DIR / "api_templates"


def public_modules() -> list[str]:
    """``bvi_lib`` and every submodule whose dotted name has no part starting with ``_``, sorted."""
    names = [PACKAGE] + [m.name for m in pkgutil.walk_packages([str(_PACKAGE_DIR)], prefix=f"{PACKAGE}.")]
    return sorted(n for n in names if not any(part.startswith("_") for part in n.split(".")))


def page_of(module: str) -> str:
    """The page of dotted `module` relative to ``api/``: ``bvi_lib.studies.thesis.params`` -> ``bvi_lib/studies/thesis/params.html``."""
    return module.replace(".", "/") + ".html"


def resolve_lazy_names(name: str):
    """Import module `name` and fetch every name of its ``__all__``, so that the names a module
    ``__getattr__`` imports on first use (``bvi_lib``, ``bvi_lib.studies.thesis``) are in its namespace when
    pdoc reads it (pdoc looks a name of ``__all__`` up there, or else imports it as a submodule).
    Returns the module."""
    module = importlib.import_module(name)
    for attr in getattr(module, "__all__", ()):
        getattr(module, attr)
    return module


def fingerprint() -> str:
    """SHA-256 of the package's sources, the templates and the versions of pdoc and MathJax's package."""
    versions = " ".join(f"{d}=={importlib.metadata.version(d)}" for d in ("pdoc", MATHJAX_DIST))
    return tree_fingerprint(_PACKAGE_DIR, TEMPLATES, versions)


def index_page(docstrings: dict) -> str:
    """The reference's ``index.html``: every module (dotted name -> its docstring) with the first paragraph
    of its docstring, indented by depth.  (pdoc's own index only redirects to ``bvi_lib.html``, whose list
    of submodules follows the package's ``__all__`` and so shows five of them.)"""
    rows = []
    for name in sorted(docstrings):
        summary = " ".join(docstrings[name].strip().split("\n\n")[0].split()).replace("``", "")
        depth = name.count(".")
        rows.append(f"<li style='margin-left: {2 * depth}em'><a href=\"{page_of(name)}\"><code>{html.escape(name)}</code></a>"
                    f" &mdash; {html.escape(summary)}</li>")
    items = "\n".join(rows)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>bvi_lib API reference</title>
<style>body {{font-family: sans-serif; max-width: 60em; margin: 2em auto; line-height: 1.5}}
ul {{list-style: none; padding-left: 0}}</style></head>
<body><p><a href="../index.html">&larr; the notebooks</a></p>
<h1><code>bvi_lib</code> API reference</h1>
<p>Every public module, generated from the docstrings (numpydoc) by pdoc. Units SI, vertical displacement
upward positive (see <a href="{page_of(PACKAGE)}"><code>bvi_lib</code></a>).</p>
<ul>
{items}
</ul></body></html>
"""


def write_api(out_dir, force: bool = False) -> Path:
    """Write the API reference to ``<out_dir>/html/api/``; return its ``index.html``.

    Parameters
    ----------
    out_dir : path-like
        The output folder (``output/``); MathJax is copied to ``<out_dir>/html/mathjax``.
    force : bool
        Rebuild even when the stamp says the pages are up to date.
    """
    import pdoc.doc
    import pdoc.render

    site = public_dir(Path(out_dir) / "html")
    api = public_dir(site / "api")
    copy_assets(site)
    stamp, key = api / ".source", fingerprint()
    index = api / "index.html"
    if not force and index.is_file() and stamp.is_file() and stamp.read_text(encoding="utf-8") == key:
        return index
    pdoc.render.configure(docformat="numpy", math=True, search=True, show_source=True,
                          template_directory=TEMPLATES, footer_text="bvi-lab API reference")
    pdoc.render.env.globals["bvi_mathjax_head"] = MATHJAX_HEAD      # used by api_templates/math.html.jinja2
    modules = {name: pdoc.doc.Module(resolve_lazy_names(name)) for name in public_modules()}
    written = set()
    for name, module in modules.items():
        written.add(write_page(api / page_of(name), pdoc.render.html_module(module, modules)))
    written.add(write_page(index, index_page({name: m.docstring for name, m in modules.items()})))
    written.add(write_page(api / "search.js", pdoc.render.search_index(modules)))
    for old in api.rglob("*.html"):
        if old not in written:
            old.unlink()
    write_page(stamp, key)
    return index
