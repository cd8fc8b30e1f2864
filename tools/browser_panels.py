"""Drive the live panels in a real browser (headless Chromium via Playwright) and time them.

Used by ``tests/test_browser.py`` (run by ``.ci/run``) and by hand for
before/after figures and screenshots::

    python3 tools/browser_panels.py --out output/browser      # Voilà dashboard + JupyterLab notebook 00

What it does
------------
- copies ``notebooks/`` into a temporary folder and serves that copy, never
  the repository (JupyterLab's autosave once stripped stored outputs that
  nbval compares; the notebooks' ``../output`` then lies in the copy too);
  the servers' kernels import the ``bvi_lib`` of this tree (``PYTHONPATH``);
- starts Voilà on the copy's ``dashboard.ipynb`` and JupyterLab on
  127.0.0.1 (free ports, token-less, no browser), each as its own process
  group, and stops both by their own process ids whatever happens;
- opens the pages in Chromium (``/usr/bin/chromium``: Playwright's own
  browser download is impossible here), waits for every panel image;
- moves controls through their readout boxes (type the value, Enter -- what
  a user does on release) and times, *in the page* with
  ``performance.now()``, the interval from the key press to the panel's
  image changing (a MutationObserver on its ``src``);
- collects page errors, console errors and the texts "model not found" /
  "redraw failed"; takes a PNG screenshot of each panel.

Every wait has a timeout and a message; timings are printed, never asserted
here (the machine is shared and noisy).
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = "/usr/bin/chromium"

#: (panel index on the page, control label, values to set in turn).  The first value of each row is one
#: step from the default (the "default case" latency); the others are the control's extremes.
DASHBOARD_PLAN = [
    (0, "prestress %", [90, 0, 140, 100]),
    (0, "speed m/s", [25.0, 5.0, 40.0, 20.0]),
    (1, "settl. m", [0.066, 0.0, 0.072]),
    (1, "speed m/s", [35.0, 10.0, 40.0, 30.0]),
    (2, "prestress %", [90, 0, 140, 100]),
    (2, "speed m/s", [15.0, 5.0, 40.0, 10.0]),
]

_OBSERVE_JS = """
() => {
  window.__bviChanges = [];
  document.querySelectorAll('img.widget-image, .widget-image img, img[class*="widget-image"]').forEach((img, i) => {
    new MutationObserver(() => window.__bviChanges.push({i: i, t: performance.now()}))
      .observe(img, {attributes: true, attributeFilter: ['src']});
  });
  return document.querySelectorAll('img.widget-image, .widget-image img, img[class*="widget-image"]').length;
}
"""
IMAGES = 'img.widget-image, .widget-image img, img[class*="widget-image"]'


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextmanager
def server(cmd: list, port: int, env: dict, log: Path, timeout: float = 90.0, cwd=ROOT):
    """Run `cmd` in `cwd`, in its own process group, until the port answers; always stopped by its pid."""
    log.parent.mkdir(parents=True, exist_ok=True)
    fh = open(log, "w")
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=fh, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        t0 = time.monotonic()
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"{cmd[2] if len(cmd) > 2 else cmd[0]} exited with {proc.returncode} before listening; "
                                   f"see {log}")
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            if time.monotonic() - t0 > timeout:
                raise TimeoutError(f"server {cmd[:3]} did not listen on port {port} within {timeout:.0f} s; see {log}")
            time.sleep(0.2)
        yield proc
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=15)
        fh.close()


@dataclass
class Measurement:
    page: str
    first_render_s: float = float("nan")
    rows: list = field(default_factory=list)        # (panel, label, value, latency_ms, changed)
    errors: list = field(default_factory=list)
    screenshots: list = field(default_factory=list)
    disabled_checks: list = field(default_factory=list)

    def table(self) -> str:
        out = [f"{self.page}: first render {self.first_render_s:.1f} s",
               f"{'panel':>5} {'control':<14} {'value':>8} {'latency [ms]':>13}"]
        for p, label, v, ms, changed in self.rows:
            out.append(f"{p:>5} {label:<14} {v!s:>8} {ms:13.0f}" + ("" if changed else "   (no redraw)"))
        return "\n".join(out)


def _slider(page, panel: int, label: str):
    """The readout box of the `panel`-th occurrence of a slider labelled `label`."""
    sliders = page.locator(".widget-slider", has=page.locator(".widget-label", has_text=label))
    n = sliders.count()
    hits = [i for i in range(n) if sliders.nth(i).locator(".widget-label").first.inner_text().strip() == label]
    # panels are in page order; the k-th panel holding this label is the k-th hit among panels that have it
    idx = _panel_rank(page, panel, label, hits, sliders)
    return sliders.nth(idx).locator(".widget-readout")


def _panel_rank(page, panel, label, hits, sliders):
    """Which occurrence of `label` belongs to panel `panel` (by the panels' image order)."""
    imgs = page.locator(IMAGES)
    owners = []
    for i in hits:
        y = sliders.nth(i).bounding_box()["y"]
        owner = sum(1 for k in range(imgs.count()) if imgs.nth(k).bounding_box()["y"] < y)
        owners.append(owner)                       # the panel whose image lies above the control (previous panel)
    for i, own in zip(hits, owners):
        if own == panel:
            return i
    raise LookupError(f"no control {label!r} in panel {panel}; found it under panels {owners}")


def set_value(page, panel: int, label: str, value, timeout_ms: float = 30000.0) -> tuple:
    """Type `value` into the readout of a control and time the redraw of that panel's image (ms)."""
    box = _slider(page, panel, label)
    page.evaluate("() => { window.__bviChanges = window.__bviChanges || []; }")
    n_before = page.evaluate("() => window.__bviChanges.length")
    box.click()
    page.keyboard.press("Control+A")
    page.keyboard.type(str(value))
    t0 = page.evaluate("() => performance.now()")
    page.keyboard.press("Enter")
    try:
        page.wait_for_function(f"() => window.__bviChanges.slice({n_before}).some(c => c.i === {panel})",
                               timeout=timeout_ms)
    except Exception:                                  # noqa: BLE001 - reported as "no redraw"
        return float("nan"), False
    t1 = page.evaluate(f"() => window.__bviChanges.slice({n_before}).find(c => c.i === {panel}).t")
    page.wait_for_timeout(150)                         # let a second (faint previous) update settle
    return t1 - t0, True


#: Voilà's lab template links Font Awesome from jsDelivr (icons only; the panels use none).  There is no internet
#: here or in CI, so the harness answers those two stylesheet requests with an empty stylesheet instead of
#: letting them fail; every other request goes to the servers, and any failure is reported.
OFFLINE_STUBS = ("https://cdn.jsdelivr.net/npm/@fortawesome/",)


def _collect_errors(page, sink: list):
    for prefix in OFFLINE_STUBS:
        page.route(prefix + "**", lambda route: route.fulfill(status=200, content_type="text/css", body=""))
    page.on("pageerror", lambda e: sink.append(f"pageerror: {e}"))
    page.on("console", lambda m: sink.append(f"console.{m.type}: {m.text}") if m.type == "error" else None)
    page.on("requestfailed", lambda r: sink.append(f"request failed: {r.url[:120]} ({r.failure})"))
    page.on("response", lambda r: sink.append(f"HTTP {r.status}: {r.url[:120]}") if r.status >= 400 else None)


def _text_errors(page) -> list:
    text = page.inner_text("body")
    return [f"page text: {s!r}" for s in ("model not found", "redraw failed", "Traceback") if s in text]


def measure_voila(browser, port: int, out: Path, plan=DASHBOARD_PLAN, timeout_s: float = 120.0) -> Measurement:
    m = Measurement("voila dashboard")
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    _collect_errors(page, m.errors)
    t0 = time.monotonic()
    page.goto(f"http://127.0.0.1:{port}/", timeout=timeout_s * 1000)
    page.wait_for_function(f"() => document.querySelectorAll('{IMAGES}').length >= 3", timeout=timeout_s * 1000)
    m.first_render_s = time.monotonic() - t0
    page.evaluate(_OBSERVE_JS)
    for panel, label, values in plan:
        for v in values:
            ms, changed = set_value(page, panel, label, v)
            m.rows.append((panel, label, v, ms, changed))
    m.disabled_checks = _disabled_checks(page)
    for k in range(page.locator(IMAGES).count()):
        path = out / f"voila_panel_{k}.png"
        page.locator(IMAGES).nth(k).screenshot(path=str(path))
        m.screenshots.append(path)
    page.screenshot(path=str(out / "voila_dashboard.png"), full_page=True)
    m.screenshots.append(out / "voila_dashboard.png")
    m.errors += _text_errors(page)
    page.close()
    return m


def _disabled_checks(page) -> list:
    """Controls the page shows as disabled (e.g. the seed on a smooth road)."""
    return page.evaluate("""() => Array.from(document.querySelectorAll('.widget-slider, .widget-dropdown'))
        .filter(w => w.querySelector('[disabled], .mod-disabled, [contenteditable=false]') || w.classList.contains('mod-disabled'))
        .map(w => (w.querySelector('.widget-label') || {}).innerText)""")


def measure_lab(browser, port: int, notebook: str, out: Path, plan, timeout_s: float = 180.0) -> Measurement:
    """Open `notebook` in JupyterLab, run all cells, move the panel's controls."""
    m = Measurement(f"jupyterlab {notebook}")
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    _collect_errors(page, m.errors)
    t0 = time.monotonic()
    page.goto(f"http://127.0.0.1:{port}/lab/tree/{notebook}?reset", timeout=timeout_s * 1000)   # no restored tabs
    page.wait_for_selector(".jp-Notebook", timeout=timeout_s * 1000)
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle'], .jp-KernelStatus", timeout=timeout_s * 1000)
    page.wait_for_timeout(1500)
    page.locator(".jp-Notebook").click()
    page.keyboard.press("Escape")
    page.evaluate("() => window.jupyterapp && window.jupyterapp.commands.execute('notebook:run-all-cells')")
    if not page.evaluate("() => !!window.jupyterapp"):
        page.get_by_role("menuitem", name="Run").click()
        page.get_by_text("Run All Cells", exact=True).click()
    try:
        page.wait_for_function(f"() => document.querySelectorAll('{IMAGES}').length >= 1", timeout=timeout_s * 1000)
    except Exception:
        page.screenshot(path=str(out / "lab_no_panel.png"), full_page=True)     # what the page showed instead
        raise
    m.first_render_s = time.monotonic() - t0
    page.evaluate(_OBSERVE_JS)
    page.locator(IMAGES).first.scroll_into_view_if_needed()
    for panel, label, values in plan:
        for v in values:
            ms, changed = set_value(page, panel, label, v)
            m.rows.append((panel, label, v, ms, changed))
    path = out / "lab_panel.png"
    page.locator(IMAGES).first.screenshot(path=str(path))
    m.screenshots.append(path)
    m.errors += _text_errors(page)
    page.close()
    return m


def copy_notebooks(dest: Path) -> Path:
    """Copy the repository's ``notebooks/`` (stored outputs included) to ``dest/notebooks``; returns `dest`."""
    shutil.copytree(ROOT / "notebooks", dest / "notebooks", ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    return dest


def run(out: Path, pythonpath: str | None = None, lab_notebook: str | None = "notebooks/00-getting-started.ipynb",
        lab_plan=((0, "prestress %", [50, 140]), (0, "speed m/s", [30.0, 5.0]))) -> list:
    """Measure the Voilà dashboard and (unless `lab_notebook` is None) a notebook in JupyterLab, both served
    from a temporary copy of ``notebooks/``; screenshots and server logs go to `out`."""
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="bvi-browser-") as work:
        return _run(out, copy_notebooks(Path(work)), pythonpath, lab_notebook, lab_plan)


def kernel_environment(pythonpath=None) -> dict:
    """The servers' environment: live panels, quiet, and the kernels import this tree's bvi_lib (or `pythonpath`)."""
    env = dict(os.environ, BVI_QUIET="1", PYTHONUNBUFFERED="1")
    env.pop("BVI_PANELS", None)                                  # live panels
    # the kernels run in the copy: point them at this tree's bvi_lib (or the one asked for)
    env["PYTHONPATH"] = pythonpath or os.pathsep.join([str(ROOT)] + [p for p in [os.environ.get("PYTHONPATH")] if p])
    return env


def lab_command(port: int, work: Path) -> list:
    """JupyterLab on 127.0.0.1:`port` serving `work`, without token, news or update checks."""
    return [sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={port}", "--ip=127.0.0.1",
            "--ServerApp.token=", "--ServerApp.password=", "--ServerApp.disable_check_xsrf=True",
            f"--ServerApp.root_dir={work}", "--allow-root", "--LabApp.news_url=",
            "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]


def lab_environment(env: dict, out: Path) -> dict:
    """`env` with a JupyterLab workspace and config folder of its own under `out` (no user settings or news)."""
    return dict(env, JUPYTERLAB_WORKSPACES_DIR=str(out / "lab-workspaces"), JUPYTER_CONFIG_DIR=str(out / "jupyter-config"))


#: The exercise a student answers wrongly, then rightly (issue 22): Exercise 3.2 of notebook 02.
EXERCISE_CELLS = ('from bvi_lib.present import exercises\nexercises.check_3_2("smaller")',
                  'exercises.check_3_2("Larger ")')


def exercise_in_lab(out: Path, timeout_s: float = 240.0) -> list:
    """Run a wrong, then a right answer to an exercise in JupyterLab (headless Chromium); returns the two
    verdicts as shown: ``[(text, colour), ...]``, and writes ``out/lab_exercise.png``."""
    import nbformat
    from playwright.sync_api import sync_playwright

    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="bvi-exercise-") as work:
        work = Path(work)
        nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in EXERCISE_CELLS])
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        nbformat.write(nb, str(work / "exercise.ipynb"))
        port = free_port()
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--disable-dev-shm-usage"])
            try:
                with server(lab_command(port, work), port, lab_environment(kernel_environment(), out),
                            out / "lab_exercise.log", cwd=work):
                    page = browser.new_page(viewport={"width": 1200, "height": 800})
                    page.goto(f"http://127.0.0.1:{port}/lab/tree/exercise.ipynb?reset", timeout=timeout_s * 1000)
                    page.wait_for_selector(".jp-Notebook", timeout=timeout_s * 1000)
                    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle'], .jp-KernelStatus",
                                           timeout=timeout_s * 1000)
                    page.wait_for_timeout(1500)
                    page.locator(".jp-Notebook").click()
                    page.keyboard.press("Escape")
                    page.get_by_role("menuitem", name="Run").click()             # as a student does
                    page.get_by_text("Run All Cells", exact=True).click()
                    try:
                        page.wait_for_function("() => document.querySelectorAll('.jp-OutputArea-output b').length >= 2",
                                               timeout=timeout_s * 1000)
                    except Exception:
                        page.screenshot(path=str(out / "lab_exercise_failed.png"))    # what the page showed instead
                        raise
                    shown = page.evaluate("() => [...document.querySelectorAll('.jp-OutputArea-output')].map(o => "
                                          "{const b = o.querySelector('b'); return [o.innerText, b ? "
                                          "getComputedStyle(b).color : '']})")
                    page.screenshot(path=str(out / "lab_exercise.png"))
            finally:
                browser.close()
    return [tuple(x) for x in shown]


def _run(out: Path, work: Path, pythonpath, lab_notebook, lab_plan) -> list:
    from playwright.sync_api import sync_playwright

    env = kernel_environment(pythonpath)
    results = []
    vport, lport = free_port(), free_port()
    voila = [sys.executable, "-m", "voila", "notebooks/dashboard.ipynb", "--no-browser", f"--port={vport}",
             "--Voila.ip=127.0.0.1", "--show_tracebacks=True"]
    lab, lab_env = lab_command(lport, work), lab_environment(env, out)
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--disable-dev-shm-usage"])
        try:
            with server(voila, vport, env, out / "voila.log", cwd=work):
                results.append(measure_voila(browser, vport, out))
            if lab_notebook:
                with server(lab, lport, lab_env, out / "lab.log", cwd=work):
                    results.append(measure_lab(browser, lport, lab_notebook, out, lab_plan))
        finally:
            browser.close()
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="output/browser", help="screenshots, logs and latencies.json")
    ap.add_argument("--pythonpath", default=None, help="PYTHONPATH for the servers (e.g. an older checkout)")
    ap.add_argument("--no-lab", action="store_true", help="Voilà only")
    args = ap.parse_args(argv)
    out = Path(args.out)
    results = run(out, args.pythonpath, None if args.no_lab else "notebooks/00-getting-started.ipynb")
    for m in results:
        print(m.table())
        print("errors:", m.errors or "none")
        print("disabled controls:", m.disabled_checks)
    (out / "latencies.json").write_text(json.dumps([{"page": m.page, "first_render_s": m.first_render_s, "rows": m.rows,
                                                      "errors": m.errors} for m in results], indent=1, default=str))
    return 1 if any(m.errors or not all(r[4] for r in m.rows) for m in results) else 0


if __name__ == "__main__":
    sys.exit(main())
