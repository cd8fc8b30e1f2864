"""Timing helpers of ``python3 -m bvi_lib bench``: the machine line printed beside every figure,
best-of-N timing, and the kernel's share of a run (:func:`kernel_timer`)."""
from __future__ import annotations

import contextlib
import os
import time

import numpy as np

from ..solve import newmark


def machine() -> str:
    """``CPU model, n cores, load a / b / c`` (1, 5, 15 min) of this machine, now."""
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            model = next((line.split(":", 1)[1].strip() for line in fh if line.startswith("model name")), model)
    except OSError:
        pass
    load = " / ".join(f"{a:.1f}" for a in os.getloadavg()) if hasattr(os, "getloadavg") else "unknown"
    return f"{model}, {os.cpu_count()} cores, load {load}"

def header(title: str) -> None:
    print(f"\n{title}\n  [{machine()}]")

@contextlib.contextmanager
def kernel_timer():
    """Record the wall time of the coupled kernel of every run inside the block (the sum over the
    blocks of steps of a run, :func:`bvi_lib.solve.simulate.run_kernel`): yields the list, one per run."""
    import importlib

    sim = importlib.import_module("bvi_lib.solve.simulate")     # the module (bvi_lib.simulate is the function)

    times, kernel, runner = [], newmark.run_convoy, sim.run_kernel

    def run(*args, **kw):
        times.append(0.0)
        return runner(*args, **kw)

    def timed(*args):
        t0 = time.perf_counter()
        out = kernel(*args)
        if not times:
            times.append(0.0)
        times[-1] += time.perf_counter() - t0
        return out
    newmark.run_convoy, sim.run_kernel = timed, run
    try:
        yield times
    finally:
        newmark.run_convoy, sim.run_kernel = kernel, runner

def best(fn, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best
