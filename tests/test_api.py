"""The API reference (bvi_lib.present.api, pdoc): a page for every public module, an anchor for every name of a
module's ``__all__`` (the lazily imported names of ``bvi_lib`` and ``bvi_lib.studies.thesis`` included), nothing
loaded from the network, 0644 pages, and every link the notebooks' markdown makes into
``../output/html/api/`` resolves to an existing page and anchor.  The reference is built once into a
temporary folder (about 25 s of CPU)."""
import importlib
import re
import types
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote

import nbformat
import pytest

from bvi_lib import api

ROOT = Path(__file__).resolve().parent.parent
API_PREFIX = "../output/html/api/"

pytestmark = pytest.mark.slow


class _Ids(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.external = set(), []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        url = attrs.get("src") if tag in ("script", "img", "iframe") else attrs.get("href") if tag == "link" else None
        if url and re.match(r"(https?:)?//", url):
            self.external.append(url)


def parse(path):
    p = _Ids()
    p.feed(path.read_text(encoding="utf-8"))
    return p


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("api")
    api.write_api(out)
    return out / "html"


def test_a_page_for_every_public_module(site):
    """Public modules found independently of public_modules(): every .py file below bvi_lib/ (a package's
    __init__.py is its package) whose dotted name has no part starting with '_'."""
    pkg = ROOT / "bvi_lib"
    expected = set()
    for f in pkg.rglob("*.py"):
        parts = ["bvi_lib", *f.relative_to(pkg).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        if not any(p.startswith("_") for p in parts):
            expected.add(".".join(parts))
    assert {"bvi_lib", "bvi_lib.solve.simulate", "bvi_lib.studies.thesis", "bvi_lib.studies.thesis.params", "bvi_lib.studies.drive_by"} <= expected
    assert set(api.public_modules()) == expected
    missing = [m for m in sorted(expected) if not (site / "api" / api.page_of(m)).is_file()]
    assert not missing, f"no API page for {missing}"
    index = (site / "api" / "index.html").read_text(encoding="utf-8")
    assert all(f'href="{api.page_of(m)}"' in index for m in expected)


def test_every_exported_name_has_an_anchor(site):
    """Each name of a module's __all__ that is not itself a module has an element with that id on the
    module's page; for bvi_lib and bvi_lib.studies.thesis these include names their __getattr__ imports lazily
    (sweep, comparison_frame...), which pdoc would otherwise miss."""
    missing = {}
    for name in api.public_modules():
        module = importlib.import_module(name)
        names = [n for n in getattr(module, "__all__", ()) if not isinstance(getattr(module, n), types.ModuleType)]
        ids = parse(site / "api" / api.page_of(name)).ids
        if lost := [n for n in names if n not in ids]:
            missing[name] = lost
    assert not missing, f"names of __all__ without an anchor on their page: {missing}"
    assert "sweep" in parse(site / "api" / "bvi_lib.html").ids
    assert "THESIS_S1" in parse(site / "api" / "bvi_lib/studies/thesis/params.html").ids


def test_pages_load_nothing_from_the_network_and_are_public(site):
    """pdoc's math mode loads MathJax 3 from a CDN; our template loads the site's copy, at the right depth."""
    pages = sorted((site / "api").rglob("*.html"))
    assert len(pages) > 40
    for p in pages:
        assert not parse(p).external, f"{p.name}: {parse(p).external}"
        assert oct(p.stat().st_mode & 0o777) == oct(0o644)
    params = (site / "api" / "bvi_lib/studies/thesis/params.html").read_text(encoding="utf-8")
    src = re.search(r'<script src="([^"?]*MathJax\.js)', params).group(1)
    assert src == "../../../../mathjax/MathJax.js" and (site / "api" / "bvi_lib/studies/thesis" / src).resolve().is_file()


def notebook_api_links():
    """(notebook, target) for every link into ../output/html/api/ in the notebooks' markdown cells."""
    links = []
    for nb_path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in nbformat.read(str(nb_path), as_version=4).cells:
            if cell.cell_type == "markdown":
                for m in re.finditer(r'(?:\]\(|href=["\'])(' + re.escape(API_PREFIX) + r'[^)"\'\s]+)', cell.source):
                    links.append((nb_path.name, m.group(1)))
    return links


def test_notebook_links_into_the_api_resolve(site):
    """Every link the notebooks make into the API reference names an existing page and anchor (checks the
    links that exist; the pages' existence is checked above whether or not a notebook links them)."""
    broken = []
    for nb, link in notebook_api_links():
        target, _, anchor = link[len(API_PREFIX):].partition("#")
        page = site / "api" / unquote(target)
        if not page.is_file():
            broken.append((nb, link, "no such page"))
        elif anchor and unquote(anchor) not in parse(page).ids:
            broken.append((nb, link, "no such anchor"))
    assert not broken, f"broken links into the API reference: {broken}"


def test_link_check_finds_a_broken_link(site, tmp_path, monkeypatch):
    """The check above can fail: a notebook with one good and two broken links is caught twice."""
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(f"[ok]({API_PREFIX}bvi_lib/solve/simulate.html#simulate), "
                                              f"[no anchor]({API_PREFIX}bvi_lib/solve/simulate.html#nonesuch), "
                                              f"<a href='{API_PREFIX}bvi_lib/model/vehicles/THESIS_S1.html'>no page</a>")]
    nbformat.write(nb, str(nbs / "x.ipynb"))
    monkeypatch.setitem(globals(), "ROOT", tmp_path)
    assert len(notebook_api_links()) == 3
    with pytest.raises(AssertionError, match=r"nonesuch.*no such anchor.*THESIS_S1\.html.*no such page"):
        test_notebook_links_into_the_api_resolve(site)
