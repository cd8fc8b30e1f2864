"""Web pages (bvi_lib.present.webpages) and the command line's errors (bvi_lib.__main__): offline pages (local
MathJax), chapter titles, 0644 modes, link rewriting; a failed write names its path in one line, stale
temporaries of a killed run are removed, a read-only output folder ends `reproduce` with an argparse-like
line and no traceback."""
import errno
import os
import re
import time

import nbformat
import pytest

from bvi_lib import cache, webpages
from bvi_lib.__main__ import main


def notebook(path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell("# A chapter"), nbformat.v4.new_code_cell("1 + 1")]
    nbformat.write(nb, str(path))
    return path


def test_site_is_written_and_stale_temporaries_removed(tmp_path):
    site = tmp_path / "out" / "html"
    site.mkdir(parents=True)
    stale, young = site / ".00-a.html.x.tmp", site / ".index.html.y.tmp"
    stale.write_text("left by a killed run")
    young.write_text("a writer at work")
    t = time.time() - 2 * cache.STALE_SECONDS
    os.utime(stale, (t, t))
    index = webpages.write_site([notebook(tmp_path / "00-a.ipynb")], tmp_path / "out")
    assert "00-a.html" in index.read_text() and "A chapter" in (site / "00-a.html").read_text()
    assert not stale.exists() and young.exists()
    assert not [p for p in site.iterdir() if p.suffix == ".tmp" and p != young]


def test_full_disk_names_the_page(tmp_path, monkeypatch):
    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OSError, match=r"could not write .*html/00-a\.html: No space left on device; the previous "
                                      r"page, if any, is unchanged") as err:
        webpages.write_site([notebook(tmp_path / "00-a.ipynb")], tmp_path / "out")
    assert err.value.errno == errno.ENOSPC
    assert not [p for p in (tmp_path / "out" / "html").iterdir() if p.suffix == ".tmp"]


def test_unwritable_output_is_one_line_without_traceback(tmp_path, capsys):
    """--output below a regular file cannot be created (as a read-only folder, also for root)."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "--only", "00-getting", "--output", str(blocker / "out")])
    err = capsys.readouterr().err
    assert exit_.value.code == 1
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert err.startswith("python3 -m bvi_lib reproduce: error: cannot write") and str(blocker) in err
    assert "--output" in err


def chapter(path, heading="# 01 · Chapter 2 — Dynamic `responses` of *bridges*"):
    """A notebook with a chapter heading, display and inline math, a link into the API reference as the
    notebooks write it (right from notebooks/) and a link to another notebook."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(heading),
                nbformat.v4.new_markdown_cell("$$ m \\ddot{w} + EI w'''' = f \\tag{2.7} $$ with $v$ the speed; see "
                                              "[`simulate`](../output/html/api/bvi_lib/simulate.html#simulate) and "
                                              "[chapter 3](02-b.ipynb#Exercise-3.1)."),
                nbformat.v4.new_code_cell("1 + 1")]
    nbformat.write(nb, str(path))
    return path


def test_pages_read_offline_with_chapter_titles_and_public_modes(tmp_path):
    """The issue's list: no page loads anything from the network (MathJax and require.js are copies in
    output/html), each page is titled with its first heading, the API and notebook links work from
    output/html/, report.md is also report.html linked from the index, and with a private umask
    (0077) every file is still 0644 and every folder 0755."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.md").write_text("# Reproduction report\n\n| item | within |\n|---|:---:|\n| f1 | **no** |\n")
    old = os.umask(0o077)
    try:
        index = webpages.write_site([chapter(tmp_path / "01-a.ipynb"), notebook(tmp_path / "02-b.ipynb")], out,
                                    listed=["01-a.ipynb", "02-b.ipynb"])
    finally:
        os.umask(old)
    site = out / "html"
    page = (site / "01-a.html").read_text()
    assert "<title>01 · Chapter 2 — Dynamic responses of bridges</title>" in page
    assert "<title>A chapter</title>" in (site / "02-b.html").read_text()
    assert "Notebook</title>" not in page
    for p in site.glob("*.html"):
        external = re.findall(r'<(?:script|link|img|iframe)[^>]*(?:src|href)="(?:https?:)?//[^"]*"', p.read_text())
        assert not external, f"{p.name} loads from the network: {external}"
    assert f'<script src="{webpages.MATHJAX_URL}">' in page and f'<script src="{webpages.REQUIRE_JS}">' in page
    assert (site / "mathjax" / "MathJax.js").stat().st_size > 10000 and (site / "require.min.js").stat().st_size > 10000
    config = webpages.MATHJAX_URL.split("config=")[1].split(",")[0]
    assert (site / "mathjax" / "config" / f"{config}.js").is_file(), "the configuration the pages ask for is copied"
    assert 'href="api/bvi_lib/simulate.html#simulate"' in page and "../output/html/" not in page
    assert 'href="02-b.html#Exercise-3.1"' in page
    report = (site / "report.html").read_text()
    assert "<title>bvi-lab: reproduction report</title>" in report and "<strong>no</strong>" in report
    assert "href='report.html'" in index.read_text()
    modes = {p.relative_to(site): oct(p.stat().st_mode & 0o777) for p in [site, *site.rglob("*")]}
    wrong = {p: m for p, m in modes.items() if m != (oct(0o755) if (site / p).is_dir() else oct(0o644))}
    assert not wrong, f"not 0644/0755: {dict(list(wrong.items())[:5])}"
    assert len(modes) > 100                       # the MathJax tree is there and was checked


def test_mathjax_copied_once_and_replaced_when_its_source_changes(tmp_path):
    """The stamp mathjax/.source names the distribution: an up-to-date copy is kept as it is (a file added
    to it survives the next call), a copy from another version (stamp differs) is replaced whole, with no
    temporary folder left."""
    site = tmp_path / "html"
    mj = webpages.copy_assets(site)
    (mj / "left-over.js").write_text("not from the package")
    webpages.copy_assets(site)
    assert (mj / "left-over.js").exists(), "an up-to-date copy was copied again"
    (mj / ".source").write_text("jupyter-server-mathjax==0.0.1")
    (mj / "MathJax.js").write_text("an old MathJax")
    webpages.copy_assets(site)
    assert (mj / ".source").read_text().startswith(f"{webpages.MATHJAX_DIST}==0.2") and not (mj / "left-over.js").exists()
    assert (mj / "MathJax.js").stat().st_size > 10000
    assert not [p for p in site.iterdir() if p.name.startswith(".")]


def test_chapter_title_and_links():
    """Titles lose markdown markup but keep words with underscores; only links to listed notebooks become
    pages, and only the ../output/html/ prefix is removed."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("# not a heading"), nbformat.v4.new_markdown_cell("## 00 · Getting started "
                                                                                              "with `bvi_lib` _now_")]
    assert webpages.chapter_title(nb) == "00 · Getting started with bvi_lib now"
    assert webpages.chapter_title(nbformat.v4.new_notebook()) == ""
    body = ('<a href="../output/html/api/bvi_lib.html#sweep">x</a> <a href="solutions.ipynb">s</a> '
            '<a href="other.ipynb">o</a> <a href="https://example.org/x.ipynb">e</a> <a href="../output/report.md">r</a>')
    assert webpages.site_links(body, ["solutions.ipynb"]) == (
        '<a href="api/bvi_lib.html#sweep">x</a> <a href="solutions.html">s</a> '
        '<a href="other.ipynb">o</a> <a href="https://example.org/x.ipynb">e</a> <a href="../output/report.md">r</a>')


def test_glossary_page_and_links(tmp_path):
    """The glossary (a Markdown file beside the notebooks) becomes glossary.html, linked from the index, and a
    notebook's link to glossary.md points to it on the notebook's page; the glossary's own links to notebooks
    become their pages."""
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# Ch\n\nSee the [glossary](glossary.md).")])
    path = tmp_path / "01-a.ipynb"
    nbformat.write(nb, str(path))
    gloss = tmp_path / "glossary.md"
    gloss.write_text("# Glossary\n\n**Ritz** method, used in [the tour](01-a.ipynb).\n", encoding="utf-8")
    index = webpages.write_site([path], tmp_path / "out", listed=["01-a.ipynb"], glossary=gloss)
    site = index.parent
    page = (site / "glossary.html").read_text(encoding="utf-8")
    assert "<title>bvi-lab: glossary</title>" in page and "<strong>Ritz</strong>" in page
    assert 'href="01-a.html"' in page
    assert 'href="glossary.html"' in (site / "01-a.html").read_text(encoding="utf-8")
    assert "href='glossary.html'" in index.read_text(encoding="utf-8")
    assert oct((site / "glossary.html").stat().st_mode & 0o777) == oct(0o644)
