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
2-worker local Dask cluster, the per-task overhead of the cluster, and the
time to resume after an interruption at 50 %.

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

import contextlib
import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np

from ..infra import cluster
from ..solve import newmark
from ..model.bridge import Bridge, Prestress
from ..model.road import RoadProfile
from ..infra.sweep import chunk_plan, sweep
from ..model.modal import clear_memory as clear_modal_memory, modal_analysis
from ..solve.precompute import AXLE_BLOCK_STEPS, KEEP_AXLE_BYTES, Precomputation, clear_shared
from ..solve.simulate import Convoy, initial_state, simulate
from ..model.statics import initial_deflection, static_deflection
from ..studies.thesis.params import RITZ_FUNCTIONS, THESIS_HOURS, chapter3_bridge, chapter4_bridge, half_car, table_4_2_quarter_car
from ..model.vehicles import QuarterCar, as_systems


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


def _header(title: str) -> None:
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
        rows.append((f"modal_analysis 2 x 18 m, 10 modes, {method}",
                     _best(lambda: (clear_modal_memory(), modal_analysis(bridge, 10, method)), 5)))
        rows.append((f"modal_analysis again, an equal bridge ({method}, memo)",
                     _best(lambda: modal_analysis(bridge.with_(), 10, method), 5)))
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


_COLD_SCRIPT = """
import time
t0 = time.perf_counter()
import bvi_lib as bvi
t1 = time.perf_counter()
bvi.simulate(bvi.thesis.chapter3_bridge(settlement={0: 0.072}), bvi.thesis.half_car(), speed=30.0, dt=1e-4)
t2 = time.perf_counter()
from bvi_lib.solve.warm import KERNELS
print(t1 - t0, t2 - t1, sum(sum(k.stats.cache_misses.values()) for k in KERNELS.values()))
"""


def cold_start_section() -> None:
    """Print ``import bvi_lib``, the first crossing (chapter-3 half car, dt = 1e-4) and the whole
    process, in a new process on a copy of the package without any cache (``bvi_lib/`` without its
    ``__pycache__``, and ``data/``: a fresh clone), then again with the caches that run left."""
    import shutil

    import bvi_lib

    root = os.path.dirname(os.path.dirname(os.path.abspath(bvi_lib.__file__)))
    _header("Cold start: a new process imports bvi_lib and runs one chapter-3 crossing (dt = 1e-4)")
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copytree(os.path.join(root, "bvi_lib"), os.path.join(tmp, "bvi_lib"),
                        ignore=shutil.ignore_patterns("__pycache__"))
        shutil.copytree(os.path.join(root, "data"), os.path.join(tmp, "data"))
        env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "PYTHONPYCACHEPREFIX")}
        env["PYTHONPATH"] = tmp
        for label in ("no caches (a fresh clone)", "caches from that run (after warm)"):
            t0 = time.perf_counter()
            done = subprocess.run([sys.executable, "-c", _COLD_SCRIPT], env=env, capture_output=True, text=True,
                                  timeout=900, check=True, cwd=tmp)
            whole = time.perf_counter() - t0
            imp, first, compiled = done.stdout.split()
            print(f"  {label:<34} import {float(imp):6.2f} s  first crossing {float(first):6.2f} s  "
                  f"whole process {whole:6.2f} s  ({int(compiled)} functions compiled)")


def naive_coupled(omega2, cb, Mv, Cv, Kv, A, kc, cc, Ws, phi, dphi, u0, du0, v, kn, X0, Xd0, Xdd0):
    """The yardstick: assemble the dense coupled system and solve it at every step (numpy, no
    elimination, no Woodbury), the Newmark average-acceleration update in total form.

    Unknowns ``X = [q, Z]`` (n_modes + n_dof).  At step n, with ``phi_k, dphi_k`` the mode values
    and slopes under axle k and ``a_k`` its row of A (:mod:`bvi_lib.solve.newmark`)::

        M = diag(I, Mv)
        C = [[diag(cb) + sum cc phi phi^T, -sum cc phi a^T], [-sum cc a phi^T, Cv]]
        K = [[diag(omega2) + sum phi (kc phi + v cc dphi)^T, -sum kc phi a^T],
             [-sum a (kc phi + v cc dphi)^T, Kv]]
        F = [-sum phi (kc u0 + cc du0 + Ws), sum a (kc u0 + cc du0)]

    ``kn`` are the Newmark constants (:func:`bvi_lib.solve.newmark.newmark_constants`).  The same code
    runs as plain numpy and compiled by numba (:func:`naive_compiled`).
    Returns the modal coordinates q, shape (n_steps, n_modes).
    """
    ns, na, nb = phi.shape
    nv = Mv.shape[0]
    n = nb + nv
    a0, a1, a2, a3, a4, a5, g0, g1 = kn[0], kn[1], kn[2], kn[3], kn[4], kn[5], kn[6], kn[7]
    M = np.zeros((n, n))
    M[:nb, :nb] = np.eye(nb)
    M[nb:, nb:] = Mv
    x, xd, xdd = X0.copy(), Xd0.copy(), Xdd0.copy()
    q = np.zeros((ns, nb))
    q[0] = x[:nb]
    for i in range(1, ns):
        C = np.zeros((n, n))
        K = np.zeros((n, n))
        F = np.zeros(n)
        C[:nb, :nb] = np.diag(cb)
        K[:nb, :nb] = np.diag(omega2)
        C[nb:, nb:] = Cv
        K[nb:, nb:] = Kv
        for k in range(na):
            p, dp, a = phi[i, k], dphi[i, k], A[k]
            beta = kc[k] * p + v * cc[k] * dp
            C[:nb, :nb] += cc[k] * np.outer(p, p)
            C[:nb, nb:] -= cc[k] * np.outer(p, a)
            C[nb:, :nb] -= cc[k] * np.outer(a, p)
            K[:nb, :nb] += np.outer(p, beta)
            K[:nb, nb:] -= kc[k] * np.outer(p, a)
            K[nb:, :nb] -= np.outer(a, beta)
            ext = kc[k] * u0[i, k] + cc[k] * du0[i, k]
            F[:nb] -= p * (ext + Ws[k])
            F[nb:] += a * ext
        y1 = a0 * x + a2 * xd + a3 * xdd
        y2 = a1 * x + a4 * xd + a5 * xdd
        x_new = np.linalg.solve(K + a0 * M + a1 * C, F + M @ y1 + C @ y2)
        acc = a0 * (x_new - x) - a2 * xd - a3 * xdd
        xd = xd + g0 * xdd + g1 * acc
        xdd = acc
        x = x_new
        q[i] = x[:nb]
    return q


_NAIVE_COMPILED = []


def naive_compiled():
    """:func:`naive_coupled` compiled by numba (cached on disk like the kernels)."""
    if not _NAIVE_COMPILED:
        from numba import njit

        _NAIVE_COMPILED.append(njit(cache=True)(naive_coupled))
    return _NAIVE_COMPILED[0]


def _kernel_inputs(bridge, car, speed, dt, pre):
    """What the coupled kernel of a crossing receives (the stages of :func:`bvi_lib.simulate`)."""
    from ..solve.simulate import axle_tables, time_grid

    convoy = Convoy.of(as_systems([car]), 10.0)
    t, x, on = time_grid(bridge.length, convoy, speed, dt, 0.0, pre.modes.n_modes)
    phi, dphi, u0, du0 = axle_tables(pre, None, "exact", x, on, speed, dt, convoy.offsets)
    X0, Xd0, Xdd0 = initial_state(convoy, pre.modes.n_modes, phi[0], u0[0], du0[0])
    return convoy, phi, dphi, u0, du0, X0, Xd0, Xdd0


def reuse_section() -> None:
    """Print a crossing given a Precomputation, a plain ModalBasis and n_modes only, against the
    kernel inside it; then the kernel against :func:`naive_coupled` at dt = 1e-5."""
    bridge = chapter3_bridge(settlement={0: 0.072})
    car = half_car()
    _header("Reuse: chapter-3 half car at 30 m/s, coupled scheme; a run (best of 5) against the kernel inside it")
    print(f"  {'modes':<18} {'dt [s]':>7} {'Precomputation':>15} {'ModalBasis':>11} {'n_modes only':>13} "
          f"{'kernel':>9} {'ModalBasis / kernel':>20} {'n_modes only / kernel':>22}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        for n_modes, method, dt in ((10, "ritz", 1e-4), (10, "ritz", 1e-5), (40, "fe", 1e-5)):
            clear_shared()
            basis = modal_analysis(bridge, n_modes, method)
            pre = Precomputation(basis)
            figures = []
            with kernel_timer() as kt:
                for kw in (dict(modes=pre), dict(modes=basis), dict(n_modes=n_modes, method=method)):
                    simulate(bridge, car, 30.0, dt=dt, **kw)
                    figures.append(_best(lambda: simulate(bridge, car, 30.0, dt=dt, **kw), 5))
                kernel = min(kt)                         # the best kernel time among those runs
            print(f"  {f'{n_modes} {method}':<18} {dt:7.0e} {1e3 * figures[0]:12.1f} ms {1e3 * figures[1]:8.1f} ms "
                  f"{1e3 * figures[2]:10.1f} ms {1e3 * kernel:6.1f} ms {figures[1] / kernel:19.2f}x "
                  f"{figures[2] / kernel:21.2f}x")
        print(f"  (goal: a run without a Precomputation within 1.5x of its kernel; tables beyond "
              f"{KEEP_AXLE_BYTES / 2**20:.0f} MiB are evaluated in blocks of {AXLE_BLOCK_STEPS} steps)\n"
              f"  [{machine()}]")
        clear_shared()
        dt, n_naive = 1e-5, 20000
        pre = Precomputation(modal_analysis(bridge, 10))
        convoy, phi, dphi, u0, du0, X0, Xd0, Xdd0 = _kernel_inputs(bridge, car, 30.0, dt, pre)
        omega2, cb = pre.modes.omega ** 2, 2 * bridge.zeta * pre.modes.omega
        head = [np.ascontiguousarray(a[:n_naive]) for a in (phi, dphi, u0, du0)]
        args = (omega2, cb, convoy.M, convoy.C, convoy.K, convoy.A, convoy.kc, convoy.cc, convoy.Ws, *head, 30.0,
                newmark.newmark_constants(dt), X0, Xd0, Xdd0)
        t0 = time.perf_counter()
        q_numpy = naive_coupled(*args)
        t_numpy = (time.perf_counter() - t0) / n_naive
        compiled = naive_compiled()
        compiled(*args)                                    # compiled (or loaded from the cache) here
        t_compiled = _best(lambda: compiled(*args), 3) / n_naive
        q_compiled = compiled(*args)
        with kernel_timer() as kt:
            res = simulate(bridge, car, 30.0, dt=dt, modes=pre)
            for _ in range(2):
                simulate(bridge, car, 30.0, dt=dt, modes=pre)
        t_kernel = min(kt) / res.n_steps
        scale = np.abs(res.q[:n_naive]).max()
        diff = max(np.abs(q_numpy - res.q[:n_naive]).max(), np.abs(q_compiled - res.q[:n_naive]).max()) / scale
    n = phi.shape[2] + convoy.n_dof
    print(f"\n  the kernel against a naive loop that assembles and solves the dense {n} x {n} system at every step "
          f"(bench.naive_coupled; dt = 1e-5, first {n_naive} of {res.n_steps} steps; the same q within {diff:.1e}):")
    print(f"  {'naive loop, numpy':<30} {1e6 * t_numpy:9.2f} us/step")
    print(f"  {'naive loop, compiled (numba)':<30} {1e6 * t_compiled:9.2f} us/step")
    print(f"  {'coupled kernel (whole run)':<30} {1e6 * t_kernel:9.3f} us/step   {t_numpy / t_kernel:6.0f}x the numpy "
          f"loop, {t_compiled / t_kernel:5.1f}x the compiled one (goal >= 6x)")


def convoy_section() -> None:
    """Print the cost per step of convoys of 1 to 20 quarter cars (one axle each) on the chapter-3 bridge."""
    bridge = chapter3_bridge(settlement={0: 0.072})
    pre = Precomputation(modal_analysis(bridge, 10))
    _header("Convoys: 1-20 quarter cars (1000 kg, 4e5 N/m, 10 m apart) at 20 m/s, dt = 1e-4, 10 Ritz modes, "
            "coupled; best of 3")
    print(f"  {'axles':>5} {'steps':>7} {'run [ms]':>9} {'kernel [ms]':>12} {'kernel per step [us]':>21}")
    per_step = {}
    for n in (1, 2, 5, 10, 20):
        cars = [QuarterCar(1000.0, 4e5)] * n
        with kernel_timer() as kt:
            res = simulate(bridge, cars, 20.0, dt=1e-4, modes=pre)
            run = _best(lambda: simulate(bridge, cars, 20.0, dt=1e-4, modes=pre), 3)
        kernel = min(kt)
        per_step[n] = kernel / res.n_steps
        print(f"  {n:5d} {res.n_steps:7d} {1e3 * run:9.1f} {1e3 * kernel:12.1f} {1e6 * per_step[n]:21.3f}")
    print(f"  growth of the kernel's cost per step from 10 to 20 axles: n^{np.log2(per_step[20] / per_step[10]):.2f}, "
          f"from 5 to 20: n^{np.log(per_step[20] / per_step[5]) / np.log(4):.2f} (1 = linear)")


def main() -> int:
    print("bvi_lib benchmark (best of several runs, this machine; numba loop is single-threaded)")
    print(f"  [{machine()}]\n")
    cold_start_section()
    print()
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
        _header("Chapter 3 case: 18 + 18 m, half-car at 30 m/s, 10 Ritz modes, left support settled 0.072 m")
        print("  cold = new bridge (modal analysis + interpolation tables + run); warm = modes reused (sweeps)")
        print(f"  {'scheme':<10} {'dt [s]':>8} {'steps':>7} {'cold [ms]':>10} {'warm [ms]':>10} "
              f"{'steps/s':>10} {'thesis':>7} {'speed-up':>10}")
        for scheme in ("coupled", "iterative"):
            for dt in (1e-3, 1e-4, 1e-5):
                rep = 3 if dt < 1e-4 else 7
                cold = _best(lambda: (clear_shared(), clear_modal_memory(),
                                      simulate(chapter3_bridge(settlement={0: 0.072}), car, 30.0, dt=dt,
                                               scheme=scheme)), rep)
                modes = Precomputation(modal_analysis(bridge, 10))   # tables reused, as in sweeps
                simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes)
                warm = _best(lambda: simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes), rep)
                n = simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes).n_steps
                hours = THESIS_HOURS[dt]
                print(f"  {scheme:<10} {dt:8.0e} {n:7d} {1e3 * cold:10.1f} {1e3 * warm:10.1f} "
                      f"{n / warm:10.3g} {hours:5.1f} h {hours * 3600 / cold:10.3g}x")
    reuse_section()
    convoy_section()
    print(f"\n  [{machine()}]", end="")
    sweep_section()
    print(f"\n  [{machine()}]", end="")
    identify_section()
    print(f"\n  [{machine()}]", end="")
    profile_section()
    dashboard_section()
    return 0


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

    _header("Dashboard first render (python3 -m bvi_lib serve: Voila, pool of 2 preheated kernels; request to "
            "every panel image received)")
    loadtest = load_tool()
    if loadtest is None:
        print("  skipped: tools/loadtest.py not found (a checkout of the repository has it)")
        return
    if browser is None:
        browser = Path(loadtest.browser_panels.CHROMIUM).exists()
    res = loadtest.run(students=0, duration=1.0, pool=2, browser=browser)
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
