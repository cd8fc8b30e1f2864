"""Bench section of the app (:mod:`bvi_lib.app.bench`): the served dashboard's first render, cold and
after one warm-up, through ``tools/loadtest.py`` (and headless Chromium when it is installed)."""
from __future__ import annotations

import sys

from .bench_timing import header, machine


def load_tool():
    """``tools/loadtest.py`` of this checkout as a module (None when the file is absent, as in a wheel)."""
    import importlib.util
    from pathlib import Path

    tool = Path(__file__).resolve().parents[2] / "tools" / "loadtest.py"
    if not tool.is_file():
        return None
    spec = importlib.util.spec_from_file_location("bvi_loadtest", tool)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module                # its dataclasses look their module up there
    spec.loader.exec_module(module)
    return module

def dashboard_section(browser: bool | None = None) -> None:
    """First render of the served dashboard, cold and after one warm-up (module docstring).

    Parameters
    ----------
    browser : bool, optional
        Also open the page in headless Chromium after the warm-up (default: when ``/usr/bin/chromium`` exists).
    """
    from pathlib import Path

    header("Dashboard first render (python3 -m bvi_lib serve: Voila, pool of 2 preheated kernels; request to "
            "every panel image received)")
    loadtest = load_tool()
    if loadtest is None:
        print("  skipped: tools/loadtest.py not found (a checkout of the repository has it)")
        return
    if browser is None:
        browser = Path(loadtest.browser_panels.CHROMIUM).exists()
    res = loadtest.run(students=0, duration=1.0, pool=2, browser=browser, recipe="voila.json")   # refills behind
    print(f"  {'fresh server, first visit (cold)':<48} {res.cold_first_render_s:8.2f} s")
    print(f"  {'second visit, after that warm-up (goal <= 3 s)':<48} {res.warm_first_render_s:8.2f} s")
    if browser:
        redraw = ", ".join(f"{t:.2f}" for t in res.browser_redraw_s) or "none"
        print(f"  {'headless Chromium, then: three panels shown':<48} {res.browser_first_render_s:8.2f} s"
              f"   (a move redrew in {redraw} s)")
    rss = [m[1] for m in res.memory]
    print(f"  {'server memory (Voila + kernels), start / peak':<48} {rss[0] if rss else float('nan'):8.0f} / "
          f"{max(rss, default=float('nan')):.0f} MB")
    print(f"  errors: {'; '.join(res.errors[:3]) if res.errors else 'none'}; server stopped: {res.server_gone}")
    print(f"  load before / after: {res.load_before} / {res.load_after}")
    print("  the class load test (20 students, 2 min): python3 tools/loadtest.py --students 20 --duration 120")
    print(f"  [{machine()}]")
