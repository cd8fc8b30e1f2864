"""Bench sections of the studies (:mod:`bvi_lib.app.bench`): a roughness Monte Carlo sweep serially
and on a local Dask cluster, the spectral drive-by posterior and the profile posterior, cold and warm."""
from __future__ import annotations

import tempfile
import time
import warnings

import numpy as np

from ..infra import cluster
from ..infra.sweep import chunk_plan, sweep
from ..model.modal import modal_analysis
from ..model.road import RoadProfile
from ..solve.precompute import Precomputation
from ..solve.simulate import simulate
from ..studies.thesis.params import RITZ_FUNCTIONS, chapter4_bridge, table_4_2_quarter_car


def _noop(x):
    return x

def monte_carlo_crossing():
    """One crossing of the sweep benchmark as a function of the road seed (peak body acceleration), and
    the dict whose ``"at"`` seed interrupts it (a closure value: the sweep's fingerprint does not see it)."""
    bridge = chapter4_bridge(100.0)
    modes = Precomputation(modal_analysis(bridge, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 4.1"]))
    car = table_4_2_quarter_car(1)
    interrupt = {"at": None}

    def crossing(seed):
        if seed == interrupt["at"]:                  # a Ctrl-C in the middle of the sweep
            raise KeyboardInterrupt
        return float(np.abs(simulate(bridge, car, 10.0, dt=1e-4, modes=modes, road=RoadProfile("A", 60.0, seed=seed),
                                     initial="none", weight=False).vehicle_acceleration).max())
    return crossing, interrupt

#: One process of the two-process yardstick (:func:`two_processes`): warm, then time its share of the seeds.
_SHARE_SCRIPT = """
import sys, time
from bvi_lib.app.bench_studies import monte_carlo_crossing
crossing, _ = monte_carlo_crossing()
lo, hi = int(sys.argv[1]), int(sys.argv[2])
for seed in range(3):
    crossing(seed)
t0 = time.perf_counter()
for seed in range(lo, hi):
    crossing(seed)
print(time.perf_counter() - t0)
"""


def two_processes(n: int, timeout: float = 900.0) -> float:
    """Seconds for `n` crossings shared by two plain processes running at once (no Dask, no store):
    the most any two-process scheme can get from this machine.  Two cores that slow each other (a
    shared physical core, memory bandwidth) show here, not as a cost of the sweep."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = str(Path(__file__).resolve().parents[2])                   # this checkout's bvi_lib first
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([root] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
    halves = ((0, n // 2), (n // 2, n))
    procs = [subprocess.Popen([sys.executable, "-c", _SHARE_SCRIPT, str(lo), str(hi)], stdout=subprocess.PIPE,
                              text=True, env=env) for lo, hi in halves]
    try:
        outs = [p.communicate(timeout=timeout)[0] for p in procs]
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    if any(p.returncode for p in procs):
        raise RuntimeError(f"a process of the two-process yardstick failed (exit codes {[p.returncode for p in procs]})")
    return max(float(o.split()[-1]) for o in outs)


def sweep_section(n: int = 400, workers: int = 2) -> None:
    """Print the sweep figures (module docstring)."""
    crossing, interrupt = monte_carlo_crossing()
    grid = {"seed": range(n)}
    print(f"\nSweep: {n}-crossing roughness Monte Carlo, chapter-4 quarter car (case 1, 10 m/s, class A, "
          f"60 m, dt = 1e-4, as in Section 4.4.4)")
    t0 = time.perf_counter()
    serial = sweep(crossing, grid, serial=True, progress=False)
    t_serial = time.perf_counter() - t0
    t0 = time.perf_counter()
    client = cluster.local_client(workers)
    t_start = time.perf_counter() - t0
    sweep(crossing, {"seed": range(2 * workers)}, client=client, chunk_size=1, progress=False)   # ship the tables
    t0 = time.perf_counter()
    par = sweep(crossing, grid, client=client, progress=False)
    t_par = time.perf_counter() - t0
    same = [r["result"] for r in par] == [r["result"] for r in serial]
    m = 200
    t0 = time.perf_counter()
    sweep(_noop, {"x": range(m)}, client=client, chunk_size=1, progress=False)
    per_task = (time.perf_counter() - t0) / m
    with tempfile.TemporaryDirectory() as store:
        try:
            interrupt["at"] = n // 2
            sweep(crossing, grid, serial=True, store=store, progress=False,
                  key={"bench": n}, chunk_size=10)
        except KeyboardInterrupt:
            pass
        t0 = time.perf_counter()
        interrupt["at"] = None
        resumed = sweep(crossing, grid, client=client, store=store, progress=False,
                        key={"bench": n})
        t_resume = time.perf_counter() - t0
    print(f"  {'serial (this process)':<44} {t_serial:8.2f} s  {n / t_serial:8.1f} crossings/s")
    print(f"  {f'local Dask cluster, {workers} worker processes':<44} {t_par:8.2f} s  {n / t_par:8.1f} crossings/s"
          f"  ({t_serial / t_par:.2f}x; results identical: {same})")
    if workers == 2:
        t_two = two_processes(n)
        print(f"  {'yardstick: 2 plain processes, no Dask':<44} {t_two:8.2f} s  {n / t_two:8.1f} crossings/s"
              f"  ({t_serial / t_two:.2f}x: this machine's ceiling for 2 processes; the cluster gets "
              f"{100 * t_two / t_par:.0f} % of it)")
    print(f"  {'cluster start (once per process)':<44} {t_start:8.2f} s")
    plan = chunk_plan(n, workers)
    work = t_serial / n * min(plan)
    print(f"  {'per-task overhead (1-point tasks, no work)':<44} {1e3 * per_task:8.2f} ms  "
          f"({100 * per_task / work:.1f} % of the smallest task's work: {min(plan)} crossings, "
          f"{1e3 * work:.0f} ms; {100 * per_task * len(plan) / t_serial:.1f} % of the sweep's; "
          f"{len(plan)} tasks of {max(plan)}-{min(plan)} crossings)")
    print(f"  {'resume after an interruption at 50 %':<44} {t_resume:8.2f} s  "
          f"({len(resumed)} results; the first half read from the store)")

def identify_section() -> None:
    """Print the time of a drive-by posterior from 10 passes: cold (likelihood table simulated, in this
    process: :class:`~bvi_lib.analysis.pass_batch.PassBatch`), warm from the disk cache (a new session)
    and warm in memory (a second call); wall time and this process's CPU time (on a loaded machine
    the wall time is mostly waiting for a core)."""
    from ..analysis import identify
    from ..studies.drive_by import base_model, bridge_map, road_map

    model = base_model("effective")
    passes = model.passes(70.0, 10, np.random.SeedSequence(1))
    levels = np.arange(0.0, 141.0, 1.0)

    def post(cache):
        return identify.prestress_posterior(passes, model.vehicle, model.speed, model.dt, bridge_map("effective"),
                                            road_map("A"), levels, cache_dir=cache, progress=False)
    print("\nDrive-by posterior from 10 passes (chapter-4 bridge, 1000 kg car at 10 m/s, class A; "
          "table: 15 levels x 100 passes)")
    times = []
    with tempfile.TemporaryDirectory() as cache:
        for clear in (True, True, False):
            if clear:
                identify.clear_memory()
            t0, c0 = time.perf_counter(), time.process_time()
            p = post(cache)
            times.append((time.perf_counter() - t0, time.process_time() - c0))
    lo, hi = p.interval(0.95)
    for (label, digits), (wall, cpu) in zip((("cold (1500 passes simulated)", 2), ("warm, table from the disk cache", 3),
                                             ("warm, table in memory", 3)), times):
        print(f"  {label:<44} {wall:8.{digits}f} s   (CPU {cpu:.{digits}f} s)")
    print(f"  {'':<44} 95 % interval {lo:.0f}-{hi:.0f} %, truth 70 %")

def profile_section() -> None:
    """Print the time of a profile posterior (notebook 05) from 10 passes of an unknown car: cold (the
    tables of the 40-node VehiclePrior simulated), warm from the disk cache, warm in memory."""
    import tempfile

    from ..studies.drive_by import posterior, profile_studies as ps, tables

    eff = ps.HYPOTHESIS_MAPS["effective"]
    passes = ps.make_passes(eff(70.0), 10, [1, 2])
    print("\nProfile posterior from 10 passes, car unknown (VehiclePrior: 40 nodes x 17 runs), chapter-4 bridge")
    with tempfile.TemporaryDirectory() as cache:
        times = []
        for clear in (True, True, False):
            if clear:
                tables.clear_memory()
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                post = posterior.profile_posterior(passes, tables.VehiclePrior(), ps.base_setup(), eff,
                                                   reference=ps.REFERENCE, cache_dir=cache, progress=False)
            times.append(time.perf_counter() - t0)
    lo, hi = post.camber.interval(0.95)
    print(f"  {'cold (tables simulated)':<44} {times[0]:8.2f} s")
    print(f"  {'warm, tables from the disk cache':<44} {times[1]:8.3f} s")
    print(f"  {'warm, tables in memory':<44} {times[2]:8.3f} s   (camber level 95 % {lo:.1f}-{hi:.1f} %, "
          f"truth {posterior.camber_level(eff(70.0), ps.REFERENCE):.1f} %)")
