"""Where sweeps run: a Dask ``distributed`` client, chosen once per process.

:func:`bvi_lib.sweep` asks :func:`client_for` for a client.  The choice,
in order:

1. an explicit ``client=`` (a ``distributed.Client``; ``None`` = serial);
2. the environment variable ``BVI_DASK_SCHEDULER``:

   - ``tcp://host:8786`` (any scheduler address): connect to that cluster,
     so a notebook scales out with no code change;
   - ``serial``: never start or use a cluster (debugging, the test session);
   - ``local``: the local cluster below, even for small sweeps;

3. otherwise (``"auto"``) a local cluster with one single-threaded worker
   *process* per core (the numba loop holds the GIL and is single-threaded,
   so processes, not threads, give the speed-up), started on demand the
   first time a sweep is big enough to pay for it and reused by every later
   sweep of the process.

The local cluster needs no ``if __name__ == "__main__":`` guard.  Its
scheduler runs in this process (as in :class:`distributed.LocalCluster`),
but each worker is a separate program, ``python -m dask spec <scheduler>``
(:class:`distributed.deploy.subprocess.SubprocessWorker`, a Dask nanny
inside), started with ``subprocess`` rather than ``multiprocessing``: it
never re-imports the caller's ``__main__``, so a plain script that sweeps
at its top level works and runs on every core.  (``LocalCluster``'s
nannies start their workers with multiprocessing's *spawn*, which re-runs
an unguarded script's top level in every worker and fails.)  Functions
defined in the script reach the workers by value (cloudpickle); the
workers get this process's ``sys.path`` (``PYTHONPATH``) so that modules
next to the script import there too.  Each worker watches this process
and exits when it is gone, so a killed run leaves no workers behind.
On Windows, where ``SubprocessWorker`` does not run, the
``LocalCluster`` is used (and scripts need the guard).  ``SubprocessWorker``
is marked experimental in distributed 2026.11.0 (pinned in
``environment.txt``); ``tests/test_sweep_dask.py`` runs unguarded scripts
against it, so an upgrade that breaks it fails there.

Every wait is bounded: connecting or starting a cluster fails after
``BVI_DASK_TIMEOUT`` s (default 60) with a message naming the address.
Workers load the compiled kernels from numba's on-disk cache
(``cache=True``) and are warmed once when the cluster starts, so no task
pays the JIT.  The dashboard link is printed (stdout in a Jupyter kernel, else stderr:
:func:`notice_stream`) when a cluster is
started or connected, unless ``BVI_QUIET`` is set.
"""
from __future__ import annotations

import atexit
import os
import re
import sys
import threading

# the local workers' programs and environment; their public names stay importable from here
from .checks import env_seconds
from .local_workers import (WATCH_PARENT, WORKER_ENVIRON, local_cluster, subprocess_workers,  # noqa: F401
                            worker_environment)

SCHEDULER_ENV = "BVI_DASK_SCHEDULER"
TIMEOUT_ENV = "BVI_DASK_TIMEOUT"
QUIET_ENV = "BVI_QUIET"

_lock = threading.Lock()
_clients: dict = {}          # address or "local" -> Client (one per process)


def scheduler_setting() -> str:
    """``BVI_DASK_SCHEDULER``: an address, ``"serial"``, ``"local"`` or ``"auto"`` (unset/empty).

    Raises
    ------
    ValueError
        If the value is none of these (an address is ``scheme://host:port`` or ``host:port``).
    """
    value = os.environ.get(SCHEDULER_ENV, "").strip()
    if value in ("", "auto"):
        return "auto"
    if value in ("serial", "local") or re.fullmatch(r"([a-z]+://)?[^\s/:]+:\d+/?", value) \
            or re.fullmatch(r"[a-z]+://\[[0-9a-fA-F:]+\]:\d+/?", value):
        return value
    raise ValueError(f"{SCHEDULER_ENV} must be empty or 'auto', 'serial', 'local' or a Dask scheduler address "
                     f"such as tcp://127.0.0.1:8786, got {value!r}")


def quiet() -> bool:
    """``BVI_QUIET``: whether progress bars and cluster notes are suppressed.

    Unset, empty, ``0``, ``false``, ``no`` or ``off`` mean not quiet; ``1``, ``true``,
    ``yes`` or ``on`` (any case) mean quiet.

    Raises
    ------
    ValueError
        For any other value (naming the variable).
    """
    value = os.environ.get(QUIET_ENV, "").strip().lower()
    if value in ("", "0", "false", "no", "off"):
        return False
    if value in ("1", "true", "yes", "on"):
        return True
    raise ValueError(f"{QUIET_ENV} must be 1/true/yes/on (quiet) or 0/false/no/off/empty (not quiet), "
                     f"got {os.environ.get(QUIET_ENV)!r}")


def connect_timeout() -> float:
    """Seconds allowed for connecting to or starting a cluster (``BVI_DASK_TIMEOUT``, default 60)."""
    return env_seconds(TIMEOUT_ENV, 60)


def n_cores() -> int:
    """Cores this process may use (the affinity mask where the OS has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:                        # macOS, Windows
        return os.cpu_count() or 1


def on_worker() -> bool:
    """True inside a Dask worker task (a sweep there runs serially, never nests clusters)."""
    try:
        from distributed import get_worker
        get_worker()
        return True
    except (ImportError, ValueError):
        return False


def notice_stream():
    """Where progress bars and cluster notes go: stdout inside a Jupyter kernel (its stderr shows as a
    pink box, which reads as an error to a student), stderr elsewhere (a terminal, a log)."""
    return sys.stdout if "ipykernel" in sys.modules else sys.stderr


def _say(msg: str) -> None:
    if not quiet():
        print(msg, file=notice_stream(), flush=True)


#: The warm-up hooks (functions of no argument) every worker runs once when a cluster starts
#: (:func:`warm_worker`).  This module knows no physics: the layer that needs warm workers registers
#: its hook with :func:`add_warm_up` when it is imported (:mod:`bvi_lib` registers
#: :func:`bvi_lib.solve.warm.warm_worker`, one tiny crossing per scheme, which loads the compiled kernels).
#: A worker runs the hooks registered in its own process, i.e. by the modules it imported.
WARM_UP_HOOKS: list = []


def add_warm_up(hook) -> None:
    """Register `hook` (a function of no argument, defined in an importable module) to run once
    on every worker when a cluster starts or is connected (:func:`warm_all`); registering it
    again does nothing."""
    if not callable(hook):
        raise TypeError(f"hook must be a function of no argument, got {type(hook).__name__}")
    if hook not in WARM_UP_HOOKS:
        WARM_UP_HOOKS.append(hook)


def warm_worker() -> bool:
    """Run every hook of :data:`WARM_UP_HOOKS` (on a worker: those its imports registered)."""
    for hook in list(WARM_UP_HOOKS):
        hook()
    return True


def warm_all(client) -> None:
    """Run :func:`warm_worker` (the registered warm-up hooks) once on every worker, waiting at most
    :func:`connect_timeout`.

    Raises
    ------
    TimeoutError
        Naming how many workers did not finish, the time allowed and ``BVI_DASK_TIMEOUT``.
    """
    from distributed import wait
    t = connect_timeout()
    workers = list(client.scheduler_info(n_workers=-1).get("workers", {}))
    futs = [client.submit(warm_worker, workers=[w], pure=False, allow_other_workers=False) for w in workers]
    try:
        wait(futs, timeout=t)                    # raises TimeoutError (it does not return the unfinished)
    except TimeoutError:
        pending = [f for f in futs if f.status == "pending"]
        for f in futs:
            f.cancel()
        raise TimeoutError(f"{len(pending)} of {len(futs)} Dask workers did not load bvi_lib within {t:g} s "
                           f"({TIMEOUT_ENV}); on a loaded machine or with a cold numba cache raise "
                           f"{TIMEOUT_ENV}, or set {SCHEDULER_ENV}=serial to run sweeps in this process") from None
    for f in futs:
        f.result()


def connect(address: str):
    """A client of the scheduler at `address` (reused per process)."""
    from distributed import Client
    with _lock:
        client = _clients.pop(address, None)
        if client is not None and client.status == "running":
            _clients[address] = client
            return client
        if client is not None:
            _close(client)
        try:
            client = Client(address, timeout=connect_timeout())
        except (OSError, TimeoutError) as exc:
            raise RuntimeError(f"could not connect to the Dask scheduler {address!r} (from {SCHEDULER_ENV}) "
                               f"within {connect_timeout():g} s: {exc}; start one with "
                               f"'dask scheduler' and 'dask worker {address}', or unset {SCHEDULER_ENV}") from exc
        try:
            warm_all(client)
        except BaseException:
            _close(client)
            raise
        _clients[address] = client
    _say(f"bvi_lib: sweeps run on the Dask cluster at {address} (dashboard: {client.dashboard_link})")
    return client


def start_local_cluster(n: int):
    """A cluster of `n` single-threaded local workers and its client, every worker warmed.

    On POSIX the scheduler runs in this process and each worker is a program of its own
    (module docstring); elsewhere a :class:`distributed.LocalCluster`.  Bounded by
    :func:`connect_timeout`.
    """
    from distributed import Client
    t = connect_timeout()
    cluster = local_cluster(n, t)
    client = None
    try:
        client = Client(cluster, timeout=t)
        client.wait_for_workers(n, timeout=t)
        warm_all(client)
    except BaseException:
        _close(client, cluster)
        raise
    return client


def local_client(n_workers: int | None = None):
    """The process's local cluster client (module docstring), started on first use.

    Parameters
    ----------
    n_workers : int, optional
        Worker processes (default: one per core), each single-threaded.
    """
    with _lock:
        client = _clients.pop("local", None)
        if client is not None and client.status == "running":
            _clients["local"] = client
            return client
        if client is not None:
            _close(client)
        n = n_workers or n_cores()
        try:
            client = start_local_cluster(n)
        except (OSError, TimeoutError, RuntimeError) as exc:
            hint = ("" if subprocess_workers() else "; in a script, sweep under 'if __name__ == \"__main__\":' "
                    "(the workers are spawned)")
            raise RuntimeError(f"could not start a local Dask cluster of {n} workers within "
                               f"{connect_timeout():g} s ({TIMEOUT_ENV}): {type(exc).__name__}: {exc}{hint}; "
                               f"raise {TIMEOUT_ENV}, or set {SCHEDULER_ENV}=serial to run sweeps in this "
                               f"process") from exc
        _clients["local"] = client
    _say(f"bvi_lib: started a local Dask cluster, {n} single-threaded worker processes "
         f"(dashboard: {client.dashboard_link})")
    return client


def client_for(client="auto", wanted: bool = True):
    """The client a sweep uses, or None to run it serially in this process.

    Parameters
    ----------
    client : "auto", None or distributed.Client
        Explicit choice; ``"auto"`` follows ``BVI_DASK_SCHEDULER`` (module docstring).
    wanted : bool
        For ``"auto"`` without a configured address: whether this sweep is
        worth a local cluster (the caller's estimate of its run time).
    """
    if client is None:
        return None
    if client != "auto":
        from distributed import Client
        if not isinstance(client, Client):
            raise TypeError(f"client must be 'auto', None or a distributed.Client, got {type(client).__name__}")
        return client
    if on_worker():
        return None
    setting = scheduler_setting()
    if setting == "serial":
        return None
    if setting == "local":
        return local_client()
    if setting != "auto":
        return connect(setting)
    if wanted and n_cores() > 1:
        return local_client()
    return None


def _close(client, cluster=None) -> None:
    """Close a client and its (or the given) cluster, each on its own, ignoring errors of closing."""
    cluster = cluster if cluster is not None else getattr(client, "cluster", None)
    for thing in (client, cluster):
        if thing is None:
            continue
        try:
            thing.close(timeout=10)
        except Exception:                         # noqa: BLE001 - closing, nothing left to report to
            pass


def forget(client) -> None:
    """Close `client` (and its local cluster) and drop it from this process's clients, so that the
    next sweep connects or starts afresh (after its scheduler was lost)."""
    with _lock:
        for name, c in list(_clients.items()):
            if c is client:
                del _clients[name]
    _close(client)


def shutdown() -> None:
    """Close every client (and the local cluster) this process started."""
    with _lock:
        for client in list(_clients.values()):
            _close(client)
        _clients.clear()


atexit.register(shutdown)
