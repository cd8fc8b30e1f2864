"""Web pages (bvi_lib.webpages) and the command line's errors (bvi_lib.__main__): a failed write names
its path in one line, stale temporaries of a killed run are removed, a read-only output folder ends
`reproduce` with an argparse-like line and no traceback."""
import errno
import os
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
