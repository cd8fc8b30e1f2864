"""Bench sections of the solver (:mod:`bvi_lib.app.bench`): cold start in a fresh process, the
modal and static building blocks, the chapter-3 table against the thesis's Matlab hours, reuse of the
tables, the kernel against a naive dense loop (:func:`naive_coupled`), convoys."""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np

from ..model.bridge import Bridge, Prestress
from ..model.modal import clear_memory as clear_modal_memory, modal_analysis
from ..model.statics import initial_deflection, static_deflection
from ..model.vehicles import QuarterCar, as_systems
from ..solve import newmark
from ..solve.precompute import AXLE_BLOCK_STEPS, KEEP_AXLE_BYTES, Precomputation, clear_shared
from ..solve.simulate import Convoy, initial_state, simulate
from ..studies.thesis.params import THESIS_HOURS, chapter3_bridge, half_car
from .bench_timing import best, header, kernel_timer, machine


def bridge_rows():
    bridge = Bridge(spans=[18.0, 18.0], EI=3.2448e9, m=2052.0, zeta=0.02,
                    prestress=Prestress(P=3.113e6, Mo=1.058e6), settlement={1: 0.072}, gravity=True)
    x = np.linspace(0.0, bridge.length, 1001)
    rows = []
    for method in ("ritz", "fe"):
        modes = modal_analysis(bridge, 10, method)
        rows.append((f"modal_analysis 2 x 18 m, 10 modes, {method}",
                     best(lambda: (clear_modal_memory(), modal_analysis(bridge, 10, method)), 5)))
        rows.append((f"modal_analysis again, an equal bridge ({method}, memo)",
                     best(lambda: modal_analysis(bridge.with_(), 10, method), 5)))
        rows.append((f"mode shapes at 1001 points ({method})", best(lambda: modes.shapes(x), 5)))
        rows.append((f"initial deflection, modal ({method})", best(lambda: initial_deflection(bridge, x, modes), 5)))
    rows.append(("initial deflection, exact, 1001 points", best(lambda: initial_deflection(bridge, x), 5)))
    rows.append(("static deflection under 2 wheel loads, exact",
                 best(lambda: static_deflection(bridge, x, [10.0, 14.0], [-3e4, -6e4]), 5)))
    return rows



def building_blocks_section() -> None:
    """Print the modal analysis, mode shapes, initial and static deflection timings (:func:`bridge_rows`)."""
    rows = bridge_rows()
    width = max(len(r[0]) for r in rows)
    for name, t in rows:
        print(f"  {name:<{width}}  {1e3 * t:9.3f} ms")


def chapter3_section() -> None:
    """Print the chapter-3 case, both schemes at the thesis's three time steps, cold and warm, against
    the hours the thesis's Matlab program took (module docstring of :mod:`bvi_lib.app.bench`)."""
    bridge = chapter3_bridge(settlement={0: 0.072})
    car = half_car()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)     # dt = 1e-3 is coarse for mode 10, as in the thesis
        simulate(bridge, car, 30.0, dt=1e-3)             # JIT warm-up (compiled code is cached on disk)
        simulate(bridge, car, 30.0, dt=1e-3, scheme="iterative")
        header("Chapter 3 case: 18 + 18 m, half-car at 30 m/s, 10 Ritz modes, left support settled 0.072 m")
        print("  cold = new bridge (modal analysis + interpolation tables + run); warm = modes reused (sweeps)")
        print(f"  {'scheme':<10} {'dt [s]':>8} {'steps':>7} {'cold [ms]':>10} {'warm [ms]':>10} "
              f"{'steps/s':>10} {'thesis':>7} {'speed-up':>10}")
        for scheme in ("coupled", "iterative"):
            for dt in (1e-3, 1e-4, 1e-5):
                rep = 3 if dt < 1e-4 else 7
                cold = best(lambda: (clear_shared(), clear_modal_memory(),
                                     simulate(chapter3_bridge(settlement={0: 0.072}), car, 30.0, dt=dt,
                                              scheme=scheme)), rep)
                modes = Precomputation(modal_analysis(bridge, 10))   # tables reused, as in sweeps
                simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes)
                warm = best(lambda: simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes), rep)
                n = simulate(bridge, car, 30.0, dt=dt, scheme=scheme, modes=modes).n_steps
                hours = THESIS_HOURS[dt]
                print(f"  {scheme:<10} {dt:8.0e} {n:7d} {1e3 * cold:10.1f} {1e3 * warm:10.1f} "
                      f"{n / warm:10.3g} {hours:5.1f} h {hours * 3600 / cold:10.3g}x")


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
    header("Cold start: a new process imports bvi_lib and runs one chapter-3 crossing (dt = 1e-4)")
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

def kernel_inputs(bridge, car, speed, dt, pre):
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
    header("Reuse: chapter-3 half car at 30 m/s, coupled scheme; a run (best of 5) against the kernel inside it")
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
                    figures.append(best(lambda: simulate(bridge, car, 30.0, dt=dt, **kw), 5))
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
        convoy, phi, dphi, u0, du0, X0, Xd0, Xdd0 = kernel_inputs(bridge, car, 30.0, dt, pre)
        omega2, cb = pre.modes.omega ** 2, 2 * bridge.zeta * pre.modes.omega
        head = [np.ascontiguousarray(a[:n_naive]) for a in (phi, dphi, u0, du0)]
        args = (omega2, cb, convoy.M, convoy.C, convoy.K, convoy.A, convoy.kc, convoy.cc, convoy.Ws, *head, 30.0,
                newmark.newmark_constants(dt), X0, Xd0, Xdd0)
        t0 = time.perf_counter()
        q_numpy = naive_coupled(*args)
        t_numpy = (time.perf_counter() - t0) / n_naive
        compiled = naive_compiled()
        compiled(*args)                                    # compiled (or loaded from the cache) here
        t_compiled = best(lambda: compiled(*args), 3) / n_naive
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
    header("Convoys: 1-20 quarter cars (1000 kg, 4e5 N/m, 10 m apart) at 20 m/s, dt = 1e-4, 10 Ritz modes, "
            "coupled; best of 3")
    print(f"  {'axles':>5} {'steps':>7} {'run [ms]':>9} {'kernel [ms]':>12} {'kernel per step [us]':>21}")
    per_step = {}
    for n in (1, 2, 5, 10, 20):
        cars = [QuarterCar(1000.0, 4e5)] * n
        with kernel_timer() as kt:
            res = simulate(bridge, cars, 20.0, dt=1e-4, modes=pre)
            run = best(lambda: simulate(bridge, cars, 20.0, dt=1e-4, modes=pre), 3)
        kernel = min(kt)
        per_step[n] = kernel / res.n_steps
        print(f"  {n:5d} {res.n_steps:7d} {1e3 * run:9.1f} {1e3 * kernel:12.1f} {1e6 * per_step[n]:21.3f}")
    print(f"  growth of the kernel's cost per step from 10 to 20 axles: n^{np.log2(per_step[20] / per_step[10]):.2f}, "
          f"from 5 to 20: n^{np.log(per_step[20] / per_step[5]) / np.log(4):.2f} (1 = linear)")
