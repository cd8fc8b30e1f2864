"""Parameter sweeps: call a function over the Cartesian product of a grid,
on every core (Dask), resumably and deterministically.

``sweep(func, grid)`` evaluates ``func(**params)`` for every combination of
`grid` (insertion order, last name fastest) and returns a
:class:`SweepResult`.  Where it runs is chosen by :mod:`bvi_lib.infra.cluster`:
serially in this process, on a local Dask cluster of one worker process
per core (started when a sweep is estimated to take longer than
:data:`PARALLEL_SECONDS` serially), or on the cluster named by
``BVI_DASK_SCHEDULER``.  Results never depend on that choice.

What makes a sweep trustworthy
------------------------------
- **Deterministic.**  With ``seed=`` every grid point ``i`` receives its own
  ``numpy.random.SeedSequence(entropy, spawn_key=(i,))`` (the ``i``-th child
  of the root, ``SeedSequence.spawn``) as the keyword ``seed_sequence``; it is
  recorded in the row.  A point's draws therefore depend only on the root
  and on its place in the grid -- not on the number of workers, the
  chunking or the order in which chunks finish.  Studies whose random input
  is an explicit integer road seed in the grid are deterministic already.
- **Chunked.**  Points are sent in contiguous chunks (default
  :func:`chunk_plan`: about 8 chunks per worker, smaller ones at the end) so that Dask's per-task
  overhead (a few ms, ``python3 -m bvi_lib bench``) stays small against a
  10 ms crossing, while leaving enough chunks to balance the load.  The
  function (with everything it closes over: modal tables, bridges) is sent
  to each worker once (``Client.scatter(..., broadcast=True)``), not per task.
- **Resumable.**  With ``store=`` (a folder) every finished chunk is written
  atomically (temporary file, fsync, ``os.replace``) as one file under a
  key that fingerprints the function (name and byte code), the grid, the
  seed, the caller's ``key`` (what the function closes over) and the
  package's code (:func:`bvi_lib.infra.cache.code_fingerprint`).  A sweep that
  was interrupted (Ctrl-C, a killed worker or process) finds the stored
  points and computes only the others; an unreadable chunk file is
  moved to the store's ``quarantine/`` with a :class:`~bvi_lib.infra.cache.CacheWarning`.
- **A store never executes what it loads.**  Chunks are ``.npz`` files read
  with ``allow_pickle=False``: the results as JSON (numbers exact, in
  hexadecimal) plus numeric/string arrays (:func:`bvi_lib.infra.cache.to_storable`:
  numbers, strings, arrays, tuples, lists, dicts, ``bvi_lib`` dataclasses).
  A result of another kind is not stored (one warning; the sweep still
  returns it, it is only not resumable).

Trust model of a store
----------------------
Anyone who can write into a store folder (a shared cluster cache, an
``output/cache`` handed on) can change the *numbers* a resumed sweep
returns -- the fingerprint in a chunk is a checksum of the inputs, not a
secret -- but cannot make this process run code: nothing is unpickled, and
the only classes looked up are ``bvi_lib``'s own dataclasses, rebuilt field
by field without calling their constructors.  A store is therefore as
trustworthy as the people who can write to it; keep it private (or
recompute: delete the folder) when its numbers matter.  Files that are not
readable chunks of the sweep are moved to ``quarantine/``, never deleted,
so a planted file stays available as evidence.
- **Failures are reported, not lost.**  A point that raises is retried
  once (``retries``), with the same random draws; if it fails again the
  sweep goes on, stores what succeeded, and then raises :class:`SweepError`
  naming the parameters and the exception of every failed point.  A chunk
  whose worker died is rescheduled by Dask (``retries=1`` on the task, and
  the scheduler's ``allowed-failures``).
- **Bounded waits.**  On a cluster, if no chunk finishes within ``timeout``
  s (default ``BVI_SWEEP_TIMEOUT`` or 1800) the sweep stops with a
  ``TimeoutError`` saying how many points are left; finished chunks stay
  stored.  (Serially there is no wait: the points run in this process.)

A text progress bar (tqdm; on stdout in a Jupyter kernel, on stderr elsewhere:
:func:`bvi_lib.infra.cluster.notice_stream`) is shown in interactive use; it is
suppressed when ``BVI_QUIET`` is 1 (:func:`bvi_lib.infra.cluster.quiet`; ``python3 -m bvi_lib reproduce`` and
the test session set it), so papermill and nbval runs stay quiet.  It is
never a widget: a widget progress bar would leave widget views in a saved
notebook ("model not found" when reopened).
"""
from __future__ import annotations

import itertools
import os
import time
import warnings

import numpy as np
from tqdm.std import tqdm

from . import cluster
from .cache import key_string
from .checks import (check_bool, check_entropy, check_int, check_keywords, check_path, check_real, check_text,
                     env_seconds)
# the parts of a sweep, one concept each; their public names stay importable from here
from .chunking import CHUNKS_PER_WORKER, chunk_plan, chunk_size, fresh_seed, point_seed, run_points
from .sweep_dask import TIMEOUT_ENV, run_on_cluster
from .sweep_result import SweepError, SweepResult
from .sweep_store import ChunkStore, function_fingerprint, sweep_fingerprint

__all__ = ["PARALLEL_SECONDS", "CHUNKS_PER_WORKER", "TIMEOUT_ENV", "ChunkStore", "SweepError", "SweepResult",
           "chunk_plan", "chunk_size", "fresh_seed", "function_fingerprint", "point_seed", "run_points", "sweep",
           "sweep_fingerprint"]

#: A sweep whose serial run time, estimated from its first point, exceeds
#: this many seconds runs on the local cluster (``"auto"``; starting one
#: costs a few seconds).
PARALLEL_SECONDS = 5.0


def _check(func, grid, progress, retries, chunk, timeout):
    if not callable(func):
        raise TypeError(f"func must be callable, got {type(func).__name__}")
    if not isinstance(grid, dict):
        raise TypeError(f"grid must be a dict {{name: sequence of values}}, got {type(grid).__name__}")
    for k, v in grid.items():
        if not isinstance(k, str) or not k.isidentifier():
            raise TypeError(f"grid keys must be parameter names of func (identifiers), got {k!r}")
        if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
            raise TypeError(f"grid[{k!r}] must be a sequence of values, got {v!r:.40}")
    if "seed_sequence" in grid:
        raise ValueError("'seed_sequence' is the keyword sweep(seed=...) passes; rename that grid entry")
    if progress is not None and not isinstance(progress, bool):
        raise TypeError(f"progress must be True, False or None, got {progress!r}")
    check_int("retries", retries, 0)
    if chunk is not None:
        check_int("chunk_size", chunk, 1)
    return check_real("timeout [s]", _env_timeout() if timeout is None else timeout, 0.0, lo_open=True)


def _env_timeout() -> float:
    """The chunk timeout of ``BVI_SWEEP_TIMEOUT`` (default 1800 s)."""
    return env_seconds(TIMEOUT_ENV, 1800)


def _check_rest(func, grid, desc, serial, seed, store, key) -> tuple:
    """`desc`, `serial`, `seed`, `store` checked; `key` must be exact JSON and `func` must take the
    grid's names (and ``seed_sequence`` with a seed); an empty grid entry warns."""
    desc = check_text("desc", desc, allow_empty=True)
    serial = check_bool("serial", serial)
    seed = check_entropy("seed", seed)
    if store is not None:
        store = check_path("store", store)
    if key is not None:
        try:
            key_string(key)
        except TypeError as exc:
            raise TypeError(f"key must be a dict of JSON-exact values: {exc}") from None
    check_keywords("func", func, list(grid) + (["seed_sequence"] if seed is not None else []))
    for k, v in grid.items():
        if hasattr(v, "__len__") and len(v) == 0:
            warnings.warn(f"grid[{k!r}] is empty: the sweep has no points and returns no rows", UserWarning,
                          stacklevel=3)
    return desc, serial, seed, store


def _point_seeds(seed, n: int) -> tuple:
    """(the seed of each of `n` points or None, the root's key for the store's fingerprint)."""
    try:
        root = None if seed is None else (fresh_seed(seed) if isinstance(seed, np.random.SeedSequence)
                                          else np.random.SeedSequence(seed))
    except (TypeError, ValueError) as exc:
        raise TypeError(f"seed must be an int >= 0, a sequence of them or a numpy SeedSequence, got {seed!r:.60} "
                        f"({exc})") from None
    if root is None:
        return None, None
    return [point_seed(root, i) for i in range(n)], {"entropy": str(root.entropy), "spawn_key": list(root.spawn_key)}


def _run_with_bar(func, params, seeds, done, chunks, progress, desc, **how) -> dict:
    """Compute the points not in `done` under a progress bar; {index: error} of the failed ones."""
    todo = [i for i in range(len(params)) if i not in done]
    show = (not cluster.quiet()) if progress is None else progress
    bar = tqdm(total=len(params), initial=len(done), desc=desc or "sweep", leave=False, file=cluster.notice_stream(),
               disable=not show)
    failures = {}
    try:
        _execute(func, params, seeds, todo, done, failures, chunks, bar, desc=desc, **how)
    finally:
        bar.close()
    return failures


def _sweep_error(params, failures, retries, n_done, stored) -> SweepError:
    listed = [(params[i], failures[i]) for i in sorted(failures)]
    lines = "\n".join(f"  {p}: {err.splitlines()[0]}" for p, err in listed[:10])
    more = f"\n  ... and {len(listed) - 10} more" if len(listed) > 10 else ""
    return SweepError(f"{len(listed)} of {len(params)} sweep points failed (after {retries} "
                      f"retr{'y' if retries == 1 else 'ies'}); the other {n_done} are "
                      f"{'stored' if stored else 'computed'}:\n{lines}{more}", listed)


def _rows(names, params, done, seeds) -> SweepResult:
    out = SweepResult(names)
    for i, p in enumerate(params):
        row = dict(p, result=done[i])
        if seeds is not None:
            row["seed_sequence"] = fresh_seed(seeds[i])
        out.append(row)
    return out

def sweep(func, grid: dict, progress: bool | None = None, desc: str = "", *, seed=None, store=None,
          key=None, client="auto", serial: bool = False, chunk_size: int | None = None, retries: int = 1,
          timeout: float | None = None) -> "SweepResult":
    """Evaluate ``func(**params)`` for every combination of `grid`.

    Parameters
    ----------
    func : callable
        Called with one keyword per grid entry (plus ``seed_sequence`` when `seed` is given);
        returns anything picklable (with `store`, what :func:`bvi_lib.infra.cache.to_storable`
        stores, or it is not stored).  Must be deterministic given its arguments.
    grid : dict {name: sequence}
        Values of each parameter; the product is taken in insertion order.
    progress : bool, optional
        Show a progress bar (default: unless ``BVI_QUIET`` is 1).
    desc : str
        Label of the progress bar.
    seed : int or numpy.random.SeedSequence, optional
        Root of the per-point seeds (module docstring); recorded in every row as ``row["seed_sequence"]``.
    store : path-like, optional
        Folder for the resumable per-chunk storage.
    key : dict, optional
        What `func` depends on besides its arguments and the package code (values it closes
        over), exact JSON as in :func:`bvi_lib.infra.cache.cached`.
    client : "auto", None or distributed.Client
        Where to run (:func:`bvi_lib.infra.cluster.client_for`); ``None`` = serially here.
    serial : bool
        Same as ``client=None`` (debugging: tracebacks and breakpoints in this process).
    chunk_size : int, optional
        Points per task (default :func:`chunk_size` of the worker count).
    retries : int
        Extra attempts for a point that raises (default 1).
    timeout : float, optional
        Seconds to wait for the next chunk before giving up (default ``BVI_SWEEP_TIMEOUT`` or 1800).

    Returns
    -------
    SweepResult
        A list of dicts, one per combination in grid order (the parameters plus ``"result"``, and
        ``"seed_sequence"`` with `seed`), with lookup by parameters and a table view.

    Raises
    ------
    SweepError
        If some points failed twice (after the others were computed and stored).
    TimeoutError
        If no chunk finished within `timeout`.
    """
    timeout = _check(func, grid, progress, retries, chunk_size, timeout)
    desc, serial, seed, store = _check_rest(func, grid, desc, serial, seed, store, key)
    names, combos = list(grid), list(itertools.product(*(list(v) for v in grid.values())))
    params = [dict(zip(names, c)) for c in combos]
    seeds, seed_key = _point_seeds(seed, len(params))
    chunks = ChunkStore(store, sweep_fingerprint(func, names, combos, seed_key, key)) if store is not None else None
    done = chunks.load() if chunks is not None else {}
    failures = _run_with_bar(func, params, seeds, done, chunks, progress, desc, client=None if serial else client,
                             chunk=chunk_size, retries=retries, timeout=timeout)
    if failures:
        raise _sweep_error(params, failures, retries, len(done), chunks)
    return _rows(names, params, done, seeds)


def _execute(func, params, seeds, todo, done, failures, chunks, bar, client, chunk, retries, timeout, desc):
    """Run the points `todo`, filling `done` and `failures` (and the store) as chunks finish."""
    if not todo:
        return
    pick = lambda idx: ([params[i] for i in idx], idx, None if seeds is None else [seeds[i] for i in idx])  # noqa: E731

    def finish(results, errors):
        done.update(results)
        failures.update(errors)
        if chunks is not None:
            chunks.save(results)
        bar.update(len(results) + len(errors))

    wanted = False
    if client == "auto" and cluster.scheduler_setting() == "auto" and not cluster.on_worker():
        # time the first point here; a long sweep is worth a cluster
        t0 = time.perf_counter()
        finish(*run_points(func, *pick(todo[:1]), retries))
        wanted = (time.perf_counter() - t0) * (len(todo) - 1) > PARALLEL_SECONDS
        todo = todo[1:]
    dask = cluster.client_for(client, wanted=wanted) if todo else None
    if dask is None:
        size = chunk or chunk_size(len(todo), 1)
        for s in range(0, len(todo), size):
            finish(*run_points(func, *pick(todo[s:s + size]), retries))
        return
    total = len(params)

    def kept():
        where = f"stored in {chunks.dir}" if chunks is not None and chunks.off is None else \
            "kept in memory only (lost when this call raises; pass store= to keep them)"
        return f"{len(done)} of {total} points were done, {where}"

    run_on_cluster(dask, func, pick, todo, finish, chunk, retries, timeout, desc, kept)
