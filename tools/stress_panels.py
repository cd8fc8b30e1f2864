"""Stress test of notebook execution under load (opt-in; not part of ``pytest``).

Runs notebooks under papermill ``--runs`` times in a row while ``--load``
busy-loop processes keep the cores occupied, with a per-cell timeout, and
counts every run as ``ok``, ``stall`` (a cell waited the whole timeout: the
upstream nbclient/widget deadlock shows up this way, either as a
CellTimeoutError or as a run released only by the timeout) or ``fail``::

    python3 tools/stress_panels.py --runs 20 --load 2 notebooks/01-*.ipynb ...
    python3 tools/stress_panels.py --runs 40 --legacy-minimal      # the old `interactive` pattern
    python3 tools/stress_panels.py --runs 40 --panel-minimal       # a bvi_lib.infra.panels.Panel

``--panels live|static`` sets ``BVI_PANELS`` for the kernels: ``live``
builds the ipywidgets panels inside the nbclient run (what Voilà does),
``static`` is what ``python3 -m bvi_lib reproduce`` does.  Extra papermill
parameters: ``-p name value`` (value parsed as a Python literal).
"""
from __future__ import annotations

import argparse
import ast
import multiprocessing as mp
import os
import sys
import tempfile
import time
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent

LEGACY = """import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np

def draw(a=1.0, b=2):
    fig, ax = plt.subplots(figsize=(5, 3))
    x = np.linspace(0, 10, 500)
    ax.plot(x, np.sin(a * x) * b)
    plt.show()
    return fig

widgets.interactive(draw, a=widgets.FloatSlider(value=1.0, min=0.1, max=5.0, continuous_update=False),
                    b=widgets.IntSlider(value=2, min=1, max=5, continuous_update=False))"""

PANEL = """import numpy as np
from bvi_lib.infra.panels import Control, Panel, View

class Sine(View):
    figsize = (5, 3)
    def setup(self, fig):
        self.ax = fig.subplots()
        self.line = self.ax.plot([], [])[0]
        self.ax.set(xlabel="x [m]", ylabel="y [m]", xlim=(0, 10), ylim=(-5.5, 5.5))
    def update(self, data, values, previous):
        self.line.set_data(*data)

def compute(a=1.0, b=2):
    x = np.linspace(0, 10, 500)
    return x, np.sin(a * x) * b

panel = Panel(compute, Sine(), [Control.slider("a", "a", 1.0, 0.1, 5.0, 0.1), Control.slider("b", "b", 2, 1, 5, 1)])
panel.show()"""


def _burn(stop):
    x = 0
    while not stop.is_set():
        for _ in range(100000):
            x += 1


def _minimal(source: str, folder: Path) -> Path:
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("x = 1"), nbformat.v4.new_code_cell(source),
                nbformat.v4.new_code_cell("print('done', x)")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = folder / "minimal.ipynb"
    nbformat.write(nb, str(path))
    return path


def run_once(nb: Path, out: Path, timeout: float, parameters: dict) -> tuple:
    import papermill as pm
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    t0 = time.perf_counter()
    try:
        pm.execute_notebook(str(nb), str(out), kernel_name="python3", cwd=str(nb.parent),
                            parameters=parameters, progress_bar=False, log_output=False,
                            execution_timeout=timeout)
    except CellTimeoutError:
        return "stall", time.perf_counter() - t0
    except DeadKernelError:
        return "dead kernel", time.perf_counter() - t0
    except Exception as exc:                         # noqa: BLE001 - counted and printed
        print(f"    {type(exc).__name__}: {str(exc)[:300]}", flush=True)
        return "fail", time.perf_counter() - t0
    elapsed = time.perf_counter() - t0
    # nbclient's missed wake-up (see bvi_lib.infra.panels) is released by the timeout: the reply was
    # there all along, so the run "succeeds" after waiting one full timeout -- still a stall.
    return ("stall" if elapsed >= timeout else "ok"), elapsed


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("notebooks", nargs="*", type=Path)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--load", type=int, default=2, help="busy-loop processes (default 2)")
    ap.add_argument("--timeout", type=float, default=300.0, help="per-cell timeout in s (a stall)")
    ap.add_argument("--panels", choices=["live", "static"], default="live")
    ap.add_argument("--legacy-minimal", action="store_true", help="add the old ipywidgets.interactive notebook")
    ap.add_argument("--panel-minimal", action="store_true", help="add a minimal bvi_lib.infra.panels notebook")
    ap.add_argument("-p", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    args = ap.parse_args(argv)
    params = {k: ast.literal_eval(v) for k, v in args.p}
    os.environ["BVI_PANELS"] = args.panels
    os.environ.setdefault("BVI_QUIET", "1")
    tmp = Path(tempfile.mkdtemp(prefix="bvi-stress-"))
    nbs = [p.resolve() for p in args.notebooks]
    if args.legacy_minimal:
        (tmp / "legacy").mkdir()
        nbs.append(_minimal(LEGACY, tmp / "legacy"))
    if args.panel_minimal:
        (tmp / "panel").mkdir()
        nbs.append(_minimal(PANEL, tmp / "panel"))
    if not nbs:
        ap.error("no notebooks given")
    stop = mp.Event()
    burners = [mp.Process(target=_burn, args=(stop,), daemon=True) for _ in range(args.load)]
    for b in burners:
        b.start()
    counts = {}
    try:
        for nb in nbs:
            tally, times = {}, []
            for i in range(args.runs):
                kind, dt = run_once(nb, tmp / f"out-{i}.ipynb", args.timeout,
                                    params if nb.parent.parent == ROOT else {})
                tally[kind] = tally.get(kind, 0) + 1
                times.append(dt)
                print(f"{nb.name} run {i + 1}/{args.runs}: {kind} ({dt:.1f} s)", flush=True)
            counts[nb.name] = tally
            times.sort()
            print(f"== {nb.name}: {tally}; wall per run min {times[0]:.1f} s, median "
                  f"{times[len(times) // 2]:.1f} s, max {times[-1]:.1f} s "
                  f"(panels={args.panels}, load={args.load}, timeout={args.timeout:g} s)", flush=True)
    finally:
        stop.set()
        for b in burners:
            b.join(timeout=5)
            if b.is_alive():
                b.terminate()
    bad = sum(n for t in counts.values() for k, n in t.items() if k != "ok")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
