"""``python3 -m bvi_lib warm``: compile the time-stepping kernels once, into numba's disk cache.

The kernels of :mod:`bvi_lib.solve.newmark` are compiled with ``cache=True``: the
machine code is written next to the source (``bvi_lib/solve/__pycache__``, or
numba's user cache directory where that is not writable) and every later
process loads it instead of compiling.  numba 0.68 keys that cache on a hash
of the source file, so it stays valid across processes, clones of the same
commit and checkouts that leave :mod:`bvi_lib.solve.newmark` unchanged.

Compiling takes about 8 s of CPU per kernel, so a fresh clone's first crossing
would take that long.  :func:`warm` pays it once, ahead of time: the README's
set-up command runs it, ``python3 -m bvi_lib reproduce`` runs it before the
first notebook (so that parallel notebooks and Dask workers load one cache
instead of each compiling), and CI runs it after the install.  A second call
loads the cache and takes well under a second.

The argument types of a kernel are part of the cache key: warming runs
:func:`bvi_lib.simulate` itself (one short crossing per scheme), so exactly the
types a crossing passes are compiled.
"""
from __future__ import annotations

import time
import warnings

from . import newmark
from ..model.bridge import Bridge
from .hermite import hermite_fill
from .simulate import simulate
from ..model.vehicles import QuarterCar

#: The compiled functions a crossing calls: the time-stepping kernel of each scheme and the axle tables.
KERNELS = {"coupled": newmark.run_convoy, "iterative": newmark.run_iterative, "axle tables": hermite_fill}


def warm(verbose: bool = True) -> dict:
    """Compile (or load from the disk cache) the functions of :data:`KERNELS` for the types
    :func:`bvi_lib.simulate` passes: one short crossing per scheme.

    Parameters
    ----------
    verbose : bool
        Print one line per function (compiled or loaded, and the cache directory) and the time.

    Returns
    -------
    dict
        Per entry of :data:`KERNELS`: ``{"compiled": bool, "cache": str}`` (``compiled`` is
        False when it came from the cache or was loaded in this process already), and
        ``"seconds"``: the time of the whole warm-up.
    """
    bridge = Bridge(spans=[10.0], EI=1e9, m=1000.0)
    car = QuarterCar(mv=1000.0, kv=4e5)
    before = {name: sum(k.stats.cache_misses.values()) for name, k in KERNELS.items()}
    t0 = time.perf_counter()
    for scheme in ("coupled", "iterative"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)          # dt coarse for the vehicle: irrelevant here
            simulate(bridge, car, speed=50.0, dt=1e-2, n_modes=1, initial="none", scheme=scheme)
    report = {"seconds": time.perf_counter() - t0}
    for name, kernel in KERNELS.items():
        compiled = sum(kernel.stats.cache_misses.values()) > before[name]
        report[name] = {"compiled": compiled, "cache": str(kernel.stats.cache_path)}
        if verbose:
            print(f"{kernel.__name__:<14} {'compiled and cached' if compiled else 'loaded from the cache'}  "
                  f"({kernel.stats.cache_path})", flush=True)
    if verbose:
        print(f"warm-up: {report['seconds']:.2f} s", flush=True)
    return report


def warm_worker() -> None:
    """The warm-up hook of a Dask worker (registered with :func:`bvi_lib.infra.cluster.add_warm_up` by
    :mod:`bvi_lib`): one tiny crossing per scheme, which loads the compiled kernels from numba's
    disk cache, so that no task pays the JIT."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        simulate(Bridge(spans=[10.0], EI=1e9, m=1000.0), QuarterCar(mv=1000.0, kv=1e5, cv=1e3), 20.0,
                 dt=1e-3, n_modes=2)
        simulate(Bridge(spans=[10.0], EI=1e9, m=1000.0), QuarterCar(mv=1000.0, kv=1e5, cv=1e3), 20.0,
                 dt=1e-3, n_modes=2, scheme="iterative")
