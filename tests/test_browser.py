"""The live panels in a real browser: Voilà serves the dashboard, JupyterLab runs notebook 00;
headless Chromium moves the prestress and speed controls of every panel (tools/browser_panels.py).
Both serve a temporary copy of notebooks/ and the screenshots go to tmp_path: the test never writes
the repository (JupyterLab's autosave once stripped notebook 00's stored outputs, issue 21.3).

Checked: every move redraws its panel's image, no page error, console error, failed request
or "model not found"/"redraw failed" text, the seed control is disabled on the smooth road,
screenshots are written.  Latencies and Voilà's time to first render are printed (timings
are noisy on a shared machine: printed, not asserted).  Needs Debian's chromium
(``apt-get install chromium``; ``.ci/run`` installs it): skipped without it, except under CI
where its absence is a failure.
"""
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import browser_panels  # noqa: E402


def _notebook_bytes():
    return {p.name: p.read_bytes() for p in sorted((ROOT / "notebooks").glob("*.ipynb"))}


def _need_chromium():
    if not Path(browser_panels.CHROMIUM).exists():
        if os.environ.get("CI"):
            pytest.fail(f"CI must provide {browser_panels.CHROMIUM} (apt-get install chromium), see .ci/run")
        pytest.skip(f"no {browser_panels.CHROMIUM}: apt-get install chromium to run the browser test")


@pytest.mark.slow
def test_panels_in_a_real_browser(tmp_path, capsys):
    _need_chromium()
    out = tmp_path / "browser"
    before = _notebook_bytes()
    results = browser_panels.run(out)
    assert _notebook_bytes() == before, "the browser test changed notebooks/"
    with capsys.disabled():
        print()
        for m in results:
            print(m.table())
    voila, lab = results
    for m in results:
        assert not m.errors, f"{m.page}: {m.errors}"
        missing = [(p, label, v) for p, label, v, ms, changed in m.rows if not changed]
        assert not missing, f"{m.page}: no redraw after {missing}"
        assert m.screenshots and all(p.stat().st_size > 5000 for p in m.screenshots)
    assert len(voila.rows) == sum(len(v) for _, _, v in browser_panels.DASHBOARD_PLAN)
    assert "seed" in voila.disabled_checks, "the seed control should be disabled on the smooth road"
    # no timing is asserted: measure_voila waits at most 120 s for the panels and fails with its own message


@pytest.mark.slow
def test_web_pages_typeset_offline(tmp_path, capsys):
    """The web pages (output/html) read offline (issue 22): a site built in tmp_path from the stored notebooks
    is served on 127.0.0.1 and every other request is aborted (tools/browser_pages.py).  Each chapter page
    typesets every formula MathJax finds (none left as raw $$ or \\command, no MathJax error), loads nothing
    else, has no failed request or page error, and is titled with its first heading; the API pages load
    the same local MathJax.  A control page exported with nbconvert's defaults (MathJax and require.js from
    a CDN) shows that the gate and the raw-TeX count do catch a page that needs the network."""
    _need_chromium()
    import nbformat
    from nbconvert import HTMLExporter

    import browser_pages
    from bvi_lib.present.webpages import chapter_title

    before = _notebook_bytes()
    site = browser_pages.build_site(tmp_path / "site")
    chapter = nbformat.read(str(ROOT / "notebooks" / "01-prestressed-bridge.ipynb"), as_version=4)
    (site / "control-cdn.html").write_text(HTMLExporter(template_name="lab").from_notebook_node(chapter)[0])
    results = {c.page: c for c in browser_pages.run(tmp_path / "shots", site)}
    assert _notebook_bytes() == before, "the browser test changed notebooks/"
    with capsys.disabled():
        print()
        for c in results.values():
            print(c.line())
    control = results.pop("control-cdn.html")
    assert control.blocked and all("127.0.0.1" not in u for u in control.blocked)
    assert control.typeset == 0 and len(control.raw_tex) >= 10, "offline, the CDN page should show raw TeX"
    for stem in [p.stem for p in sorted((ROOT / "notebooks").glob("*.ipynb"))]:
        c = results[f"{stem}.html"]
        nb = nbformat.read(str(ROOT / "notebooks" / f"{stem}.ipynb"), as_version=4)
        assert c.title == chapter_title(nb) and c.title != "Notebook", (c.page, c.title)
        assert c.mathjax == "done", (c.page, c.mathjax)
        assert c.typeset == c.sources and not c.math_errors and not c.raw_tex, (c.page, c.typeset, c.sources,
                                                                               c.math_errors, c.raw_tex[:3])
        if stem[:2] in ("01", "02", "03"):
            assert c.sources >= 20, f"{c.page}: only {c.sources} formulas found"
    for c in results.values():
        assert not c.blocked and not c.failed and not c.errors, (c.page, c.blocked, c.failed, c.errors)
        assert c.screenshot.stat().st_size > 5000
    for page in browser_pages.API_PAGES[1:]:
        assert results[page].mathjax == "done", (page, results[page].mathjax)
    assert results["index.html"].title == "bvi-lab: the notebooks"


@pytest.mark.slow
def test_an_exercise_goes_wrong_then_right_in_jupyterlab(tmp_path):
    """Issue 22: in JupyterLab (headless Chromium), a wrong answer to Exercise 3.2 shows "not yet" in
    orange with the first hint only, and a right one (untrimmed, capitalised: normalised) "right" in green.
    The expected words come from the exercise's own statement (a settled deck's dip raises the force)."""
    _need_chromium()
    before = _notebook_bytes()
    shown = browser_panels.exercise_in_lab(tmp_path / "browser")
    assert _notebook_bytes() == before
    assert len(shown) == 2, shown
    (wrong, wrong_colour), (right, right_colour) = shown
    assert "not yet" in wrong and "Hint 1 of" in wrong and "Hint 2 of" not in wrong, wrong
    assert wrong_colour == "rgb(179, 89, 0)", wrong_colour        # #b35900
    assert "right" in right and "not yet" not in right, right
    assert right_colour == "rgb(26, 127, 55)", right_colour       # #1a7f37
    assert (tmp_path / "browser" / "lab_exercise.png").stat().st_size > 5000
