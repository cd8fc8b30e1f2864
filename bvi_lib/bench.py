"""``python3 -m bvi_lib bench``: timing figures (printed, never asserted).

The vehicle-bridge table is the thesis's Chapter 3 case (Section 3.4.3.1,
Fig. 3.10): 18 + 18 m, EI = 3.245e9 N m^2, m = 2052 kg/m, half-car at
30 m/s, 10 Ritz modes, left-support settlement 0.072 m, both schemes, at the
three time steps the thesis timed (0.5 h, 3 h, 22 h in Matlab).

The sweep section times a 400-crossing roughness Monte Carlo of the
chapter-4 quarter car (Table 4.2 case 1, 10 m/s, class A, 60 m bridge at
full prestress, dt = 1e-4) through :func:`bvi_lib.sweep`: serially, on a
2-worker local Dask cluster, the per-task overhead of the cluster, and the
time to resume after an interruption at 50 %.
"""
from __future__ import annotations

import time
import warnings

import numpy as np

from . import cluster
from .bridge import Bridge, Prestress
from .road import RoadProfile
from .sweep import sweep
from .modal import modal_analysis
from .precompute import Precomputation
from .simulate import simulate
from .statics import initial_deflection, static_deflection
from .thesis.params import RITZ_FUNCTIONS, THESIS_HOURS, chapter3_bridge, chapter4_bridge, half_car, table_4_2_quarter_car


def _best(fn, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _bridge_rows():
    bridge = Bridge(spans=[18.0, 18.0], EI=3.2448e9, m=2052.0, zeta=0.02,
                    prestress=Prestress(P=3.113e6, Mo=1.058e6), settlement={1: 0.072}, gravity=True)
    x = np.linspace(0.0, bridge.length, 1001)
    rows = []
    for method in ("ritz", "fe"):
        modes = modal_analysis(bridge, 10, method)
        rows.append((f"modal_analysis 2 x 18 m, 10 modes, {method}", _best(lambda: modal_analysis(bridge, 10, method), 5)))
        rows.append((f"mode shapes at 1001 points ({method})", _best(lambda: modes.shapes(x), 5)))
        rows.append((f"initial deflection, modal ({method})", _best(lambda: initial_deflection(bridge, x, modes), 5)))
    rows.append(("initial deflection, exact, 1001 points", _best(lambda: initial_deflection(bridge, x), 5)))
    rows.append(("static deflection under 2 wheel loads, exact",
                 _best(lambda: static_deflection(bridge, x, [10.0, 14.0], [-3e4, -6e4]), 5)))
    return rows


def _noop(x):
    return x


def _monte_carlo_crossing():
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


def sweep_section(n: int = 400, workers: int = 2) -> None:
    """Print the sweep figures (module docstring)."""
    import tempfile
    crossing, interrupt = _monte_carlo_crossing()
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
    print(f"  {'cluster start (once per process)':<44} {t_start:8.2f} s")
    print(f"  {'per-task overhead (1-point tasks, no work)':<44} {1e3 * per_task:8.2f} ms")
    print(f"  {'resume after an interruption at 50 %':<44} {t_resume:8.2f} s  "
          f"({len(resumed)} results; the first half read from the store)")


def identify_section() -> None:
    """Print the time of a drive-by posterior from 10 passes: cold (likelihood table simulated),
    warm from the disk cache (a new session) and warm in memory (a second call)."""
    import tempfile

    from . import identify
    from .drive_by import base_model, bridge_map, road_map

    model = base_model("effective")
    passes = [model.record(model.tables(70.0), s) for s in np.random.SeedSequence(1).spawn(10)]
    levels = np.arange(0.0, 141.0, 1.0)

    def post(cache):
        return identify.prestress_posterior(passes, model.vehicle, model.speed, model.dt, bridge_map("effective"),
                                            road_map("A"), levels, cache_dir=cache, progress=False)
    print("\nDrive-by posterior from 10 passes (chapter-4 bridge, 1000 kg car at 10 m/s, class A; "
          "table: 15 levels x 100 passes)")
    with tempfile.TemporaryDirectory() as cache:
        identify.clear_memory()
        t0 = time.perf_counter()
        post(cache)
        cold = time.perf_counter() - t0
        identify.clear_memory()
        t0 = time.perf_counter()
        post(cache)
        disk = time.perf_counter() - t0
        t0 = time.perf_counter()
        p = post(cache)
        memory = time.perf_counter() - t0
    print(f"  {'cold (1500 passes simulated)':<44} {cold:8.2f} s")
    print(f"  {'warm, table from the disk cache':<44} {disk:8.3f} s")
    print(f"  {'warm, table in memory':<44} {memory:8.3f} s   (95 % interval {p.interval(0.95)[0]:.0f}-"
          f"{p.interval(0.95)[1]:.0f} %, truth 70 %)")


def profile_section() -> None:
    """Print the time of a profile posterior (notebook 05) from 10 passes of an unknown car: cold (the
    tables of the 40-node VehiclePrior simulated), warm from the disk cache, warm in memory."""
    import tempfile

    from .drive_by import posterior, profile_studies as ps, tables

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


def main() -> int:
    print("bvi_lib benchmark (best of several runs, this machine; numba loop is single-threaded)\n")
    rows = _bridge_rows()
    width = max(len(r[0]) for r in rows)
    for name, t in rows:
        print(f"  {name:<{width}}  {1e3 * t:9.3f} ms")

    bridge = chapter3_bridge(settlement={0: 0.072})
    car = half_car()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)     # dt = 1e-3 is coarse for mode 10, as in the thesis
        simulate(bridge, car, 30.0, dt=1e-3)             # JIT warm-up (compiled code is cached on disk)
        simulate(bridge, car, 30.0, dt=1e-3, scheme="iterative")
        print("\nChapter 3 case: 18 + 18 m, half-car at 30 m/s, 10 Ritz modes, left support settled 0.072 m")
        print("  cold = new bridge (modal analysis + interpolation tables + run); warm = modes reused (sweeps)")
        print(f"  {'scheme':<10} {'dt [s]':>8} {'steps':>7} {'cold [ms]':>10} {'warm [ms]':>10} "
              f"{'steps/s':>10} {'thesis':>7} {'speed-up':>10}")
        for scheme in ("coupled", "iterative"):
            for dt in (1e-3, 1e-4, 1e-5):
                rep = 3 if dt < 1e-4 else 7
                cold = _best(lambda: simulate(chapter3_bridge(settlement={0: 0.072}), car, 30.0, dt=dt,
                                              scheme=scheme), rep)
                modes = Precomputation(modal_analysis(bridge, 10))   # tables reused, as in sweeps
                simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes)
                warm = _best(lambda: simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes), rep)
                n = simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes).n_steps
                hours = THESIS_HOURS[dt]
                print(f"  {scheme:<10} {dt:8.0e} {n:7d} {1e3 * cold:10.1f} {1e3 * warm:10.1f} "
                      f"{n / warm:10.3g} {hours:5.1f} h {hours * 3600 / cold:10.3g}x")
    sweep_section()
    identify_section()
    profile_section()
    return 0
