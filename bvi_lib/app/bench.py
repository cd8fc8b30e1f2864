"""``python3 -m bvi_lib bench``: timing figures (printed, never asserted).

Every section starts with the machine (CPU model, cores) and the load
average at that moment: a figure means nothing without them, and figures
compare only within one run.

The cold-start section runs a first crossing in a new process on a copy of
the package without caches (no numba cache, no bytecode: a fresh clone),
then again with the caches that run left (as after ``python3 -m bvi_lib warm``).  The
reuse section compares a run given a :class:`~bvi_lib.Precomputation`, a
plain :class:`~bvi_lib.ModalBasis` and ``n_modes`` only against the time of
the compiled kernel inside it, and the kernel against a naive loop that
assembles and solves the dense coupled system at every step (the
yardstick, :func:`naive_coupled`).  The convoy section gives the cost per
step for 1 to 20 axles.

The vehicle-bridge table is the thesis's Chapter 3 case (Section 3.4.3.1,
Fig. 3.10): 18 + 18 m, EI = 3.245e9 N m^2, m = 2052 kg/m, half-car at
30 m/s, 10 Ritz modes, left-support settlement 0.072 m, both schemes, at the
three time steps the thesis timed (0.5 h, 3 h, 22 h in Matlab).

The sweep section times a 400-crossing roughness Monte Carlo of the
chapter-4 quarter car (Table 4.2 case 1, 10 m/s, class A, 60 m bridge at
full prestress, dt = 1e-4) through :func:`bvi_lib.sweep`: serially, on a
2-worker local Dask cluster, the same crossings shared by two plain
processes running at once (the yardstick: what two processes get from this
machine at all, :func:`~bvi_lib.app.bench_studies.two_processes`), the
per-task overhead of the cluster, and the time to resume after an
interruption at 50 %.

The dashboard section serves ``notebooks/dashboard.ipynb`` as ``python3 -m
bvi_lib serve`` does (Voila, preheated kernels) and times the first render of
the page -- request to every panel image received over the kernel's
websocket -- on the fresh server (cold: it waits for the first preheated
kernel) and on a second visit after the pool refilled (``tools/loadtest.py``
with no students; the class load test is that tool with students), then opens
the page in headless Chromium (when ``/usr/bin/chromium`` exists): the first
panels and one redraw as a real page shows them.  Alone::

    python3 -c "from bvi_lib.app.bench import dashboard_section; dashboard_section()"
"""
from __future__ import annotations

from ..infra import cluster
from .bench_app import dashboard_section, load_tool
from .bench_solver import (bridge_rows, building_blocks_section, chapter3_section, cold_start_section,
                           convoy_section, kernel_inputs, naive_compiled, naive_coupled, reuse_section)
from .bench_studies import identify_section, profile_section, sweep_section
from .bench_timing import best, header, kernel_timer, machine

__all__ = ["best", "bridge_rows", "building_blocks_section", "chapter3_section", "cold_start_section",
           "convoy_section", "dashboard_section", "header", "identify_section", "kernel_inputs", "kernel_timer",
           "load_tool", "machine", "main", "naive_compiled", "naive_coupled", "profile_section", "reuse_section",
           "sweep_section"]


def main() -> int:
    """Every section, in order, each headed by the machine and its load."""
    print("bvi_lib benchmark (best of several runs, this machine; numba loop is single-threaded)")
    print(f"  [{machine()}]\n")
    cold_start_section()
    print()
    building_blocks_section()
    chapter3_section()
    reuse_section()
    convoy_section()
    for section in (sweep_section, identify_section, profile_section):
        print(f"\n  [{machine()}]", end="")
        section()
    cluster.shutdown()           # the sweeps' local cluster, closed while its event loop runs (at exit
    dashboard_section()          # it printed a CommClosedError traceback after the dashboard section)
    return 0
