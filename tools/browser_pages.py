"""Read the web pages (``output/html/``) in headless Chromium with the network cut off.

Used by ``tests/test_browser.py`` and by hand::

    python3 tools/browser_pages.py --out output/browser-pages            # builds a site from notebooks/ first
    python3 tools/browser_pages.py --site output/html --out /tmp/shots   # an existing site

What it does
------------
- builds a site into a temporary folder from a copy of ``notebooks/`` (their
  stored outputs; nothing is executed) with :func:`bvi_lib.present.api.write_api` and
  :func:`bvi_lib.present.webpages.write_site` -- never into the repository;
- serves it with ``python3 -m http.server`` on 127.0.0.1 (a free port, its own
  process group, stopped by its pid: :func:`browser_panels.server`);
- opens each page in Chromium (``/usr/bin/chromium``) where every request that
  is not to that server, ``file:`` or ``data:`` is aborted and recorded -- so a
  page that still needs a CDN shows raw TeX here;
- waits for MathJax's queue to drain (timeout and message), then counts the
  typeset formulas (``span.MathJax``, ``mjx-container``),
  MathJax's error boxes, and raw TeX left in the visible text of markdown cells
  and docstrings (``$$``, ``$x$``, ``\\command``; code and pre excluded);
- records the page title, failed local requests and page errors, and takes a
  PNG screenshot of the first display equation of each page.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT))
import browser_panels  # noqa: E402

CHROMIUM = browser_panels.CHROMIUM

#: API pages whose docstrings the test reads too (any page typesets nothing if it has no math, so the
#: checks there are: no blocked request, no error, MathJax loaded).
API_PAGES = ["api/index.html", "api/bvi_lib.html", "api/bvi_lib/solve/simulate.html", "api/bvi_lib/studies/thesis/params.html"]

_WAIT_MATHJAX = """
(timeoutMs) => new Promise((resolve) => {
  if (!document.querySelector('script[src*="MathJax.js"]')) { resolve("no MathJax"); return; }
  const t = setTimeout(() => resolve("timeout"), timeoutMs);
  const ready = () => window.MathJax && MathJax.Hub && MathJax.Hub.Queue;
  const start = Date.now();
  (function poll() {
    if (ready()) { MathJax.Hub.Queue(() => { clearTimeout(t); resolve("done"); }); }
    else if (Date.now() - start > timeoutMs) { resolve("no MathJax"); }
    else { setTimeout(poll, 50); }
  })();
})
"""

_INSPECT = r"""
() => {
  const typeset = document.querySelectorAll('span.MathJax, mjx-container').length;
  const sources = document.querySelectorAll('script[type^="math/tex"]').length;
  const errors = document.querySelectorAll('.MathJax .merror, .MathJax_Error').length
                 + (document.body.innerText.includes('Math Processing Error') ? 1 : 0);
  const raw = [];
  document.querySelectorAll('.jp-RenderedMarkdown, .jp-MarkdownOutput, main.pdoc .docstring').forEach((el) => {
    const c = el.cloneNode(true);
    c.querySelectorAll('code, pre, script, .MathJax, .MathJax_Display, .MathJax_Preview, .MJX_Assistive_MathML')
      .forEach((n) => n.remove());
    const text = c.textContent;
    const re = /\$\$|\$[^$\s][^$]{0,80}?\$|\\[A-Za-z]{2,}/g;
    let m;
    while ((m = re.exec(text)) !== null && raw.length < 20) raw.push(text.slice(Math.max(0, m.index - 30), m.index + 40));
  });
  return {typeset, sources, errors, raw};
}
"""


@dataclass
class PageCheck:
    page: str
    title: str = ""
    mathjax: str = ""                 # "done", "timeout" or "no MathJax"
    typeset: int = 0                  # formulas MathJax rendered
    sources: int = 0                  # formulas MathJax found (its math/tex scripts)
    math_errors: int = 0
    raw_tex: list = field(default_factory=list)
    blocked: list = field(default_factory=list)     # requests to anywhere but the local server
    failed: list = field(default_factory=list)      # local requests that failed (404...)
    errors: list = field(default_factory=list)      # page errors
    screenshot: Path | None = None

    def line(self) -> str:
        return (f"{self.page:<42} MathJax {self.mathjax:<10} typeset {self.typeset:>4} of {self.sources:>4}  "
                f"raw {len(self.raw_tex)}  blocked {len(self.blocked)}  failed {len(self.failed)}  {self.title[:50]}")


def build_site(work: Path) -> Path:
    """Copy ``notebooks/`` to `work`, write the API reference and the pages from the stored outputs into
    ``work/output/html``; return that folder."""
    from bvi_lib.present.api import write_api
    from bvi_lib.present.webpages import write_site

    nbs = browser_panels.copy_notebooks(work) / "notebooks"
    out = work / "output"
    write_api(out)
    notebooks = sorted(nbs.glob("*.ipynb"))
    write_site(notebooks, out, listed=[p.name for p in notebooks])
    return out / "html"


def check_page(context, base: str, page: str, out: Path, timeout_s: float = 90.0) -> PageCheck:
    """Open `base` + `page` in a new tab of `context`, wait for MathJax, inspect it, screenshot it."""
    check = PageCheck(page)
    tab = context.new_page()
    tab.on("pageerror", lambda e: check.errors.append(str(e)))
    tab.on("requestfailed", lambda r: check.failed.append(r.url) if r.url.startswith(base) else None)
    tab.on("response", lambda r: check.failed.append(f"{r.status} {r.url}") if r.status >= 400 else None)
    try:
        tab.goto(base + page, wait_until="load", timeout=timeout_s * 1000)
        check.mathjax = tab.evaluate(_WAIT_MATHJAX, timeout_s * 1000)
        found = tab.evaluate(_INSPECT)
        check.typeset, check.sources, check.math_errors, check.raw_tex = (found["typeset"], found["sources"],
                                                                           found["errors"], found["raw"])
        check.title = tab.title()
        shot = out / (re.sub(r"[^\w.-]", "_", page) + ".png")
        first = tab.locator("div.MathJax_Display").first
        if first.count():
            first.scroll_into_view_if_needed(timeout=10000)
            tab.screenshot(path=str(shot))
        else:
            tab.screenshot(path=str(shot))
        check.screenshot = shot
    finally:
        tab.close()
    return check


def run(out: Path, site: Path | None = None, pages=None) -> list:
    """Check `pages` (default: every chapter page, the index, the report if any, :data:`API_PAGES`) of
    `site` (default: a site built by :func:`build_site` in a temporary folder); screenshots to `out`."""
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="bvi-pages-") as work:
        site = Path(site) if site else build_site(Path(work))
        if pages is None:
            pages = sorted(p.name for p in site.glob("*.html")) + [p for p in API_PAGES if (site / p).is_file()]
        return _run(out, site, pages)


def _run(out: Path, site: Path, pages) -> list:
    from playwright.sync_api import sync_playwright

    port = browser_panels.free_port()
    base = f"http://127.0.0.1:{port}/"
    cmd = [sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1", "--directory", str(site)]
    results, blocked = [], []

    def gate(route):
        url = route.request.url
        if url.startswith(base) or url.startswith(("file:", "data:", "blob:")):
            route.continue_()
        else:
            blocked.append(url)
            route.abort()

    with browser_panels.server(cmd, port, dict(os.environ), out / "http.log", cwd=site):
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--disable-dev-shm-usage"])
            try:
                context = browser.new_context(viewport={"width": 1200, "height": 900})
                context.route("**/*", gate)
                for page in pages:
                    n = len(blocked)
                    check = check_page(context, base, page, out)
                    check.blocked = blocked[n:]
                    results.append(check)
            finally:
                browser.close()
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="output/browser-pages", help="screenshots and the server log")
    ap.add_argument("--site", default=None, help="an existing output/html to read (default: build one from notebooks/)")
    args = ap.parse_args(argv)
    results = run(Path(args.out), args.site)
    bad = 0
    for c in results:
        print(c.line())
        for what in ("raw_tex", "blocked", "failed", "errors"):
            if getattr(c, what):
                bad += 1
                print(f"    {what}: {getattr(c, what)[:5]}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
