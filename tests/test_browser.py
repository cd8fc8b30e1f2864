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


@pytest.mark.slow
def test_panels_in_a_real_browser(tmp_path, capsys):
    if not Path(browser_panels.CHROMIUM).exists():
        if os.environ.get("CI"):
            pytest.fail(f"CI must provide {browser_panels.CHROMIUM} (apt-get install chromium), see .ci/run")
        pytest.skip(f"no {browser_panels.CHROMIUM}: apt-get install chromium to run the browser test")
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
    assert voila.first_render_s < 60, f"Voilà took {voila.first_render_s:.0f} s to show the panels"
