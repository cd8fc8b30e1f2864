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

import hashlib
import itertools
import json
import math
import os
import time
import traceback
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from tqdm.std import tqdm

from . import cluster
from .checks import check_bool, check_entropy, check_int, check_keywords, check_path, check_real, check_text
from .cache import (CacheWarning, clean_stale_temporaries, from_storable, key_string, packed, to_storable,
                    write_atomic)

#: A sweep whose serial run time, estimated from its first point, exceeds
#: this many seconds runs on the local cluster (``"auto"``; starting one
#: costs a few seconds).
PARALLEL_SECONDS = 5.0

#: Chunks per worker aimed at by :func:`chunk_size` (load balance vs overhead).
CHUNKS_PER_WORKER = 8

TIMEOUT_ENV = "BVI_SWEEP_TIMEOUT"


class SweepError(RuntimeError):
    """Some points of a sweep failed twice; ``failures`` lists ``(params, error)``."""

    def __init__(self, message, failures):
        super().__init__(message)
        self.failures = failures


def chunk_size(n_points: int, n_workers: int) -> int:
    """Points per task: ``ceil(n_points / (CHUNKS_PER_WORKER * n_workers))``, at least 1.

    400 crossings on 2 workers give chunks of 25 (about 0.1-0.3 s of work
    each, against a per-task overhead of a few ms) and 16 tasks.
    """
    n_points, n_workers = check_int("n_points", n_points, 0), check_int("n_workers", n_workers, 0)
    return max(1, math.ceil(n_points / (CHUNKS_PER_WORKER * max(1, n_workers))))


def chunk_plan(n_points: int, n_workers: int, size: int | None = None) -> list:
    """Points per task, in submission order, summing to `n_points`.

    A given `size` gives equal chunks of `size`.  Otherwise the chunks are *guided*:
    :func:`chunk_size` points while plenty are left, then ``ceil(left / (2 n_workers))``
    down to a quarter of that size (the remainder joins the last chunk), so that the workers finish together: with equal
    chunks the last chunk alone (1/16 of a 400-crossing sweep on 2 workers) could leave
    one worker idle for a sixteenth of the run, which bounded the speed-up at about
    1.8x.  The smallest chunks, a quarter of the first, keep the per-task overhead small
    against their work (``python3 -m bvi_lib bench`` prints both).  Results never depend
    on the chunking (module docstring).
    """
    if size is not None:
        return [min(size, n_points - s) for s in range(0, n_points, size)]
    base = chunk_size(n_points, n_workers)
    tail = max(1, math.ceil(base / 4))
    plan, left = [], n_points
    while left > 0:
        s = min(base, max(tail, math.ceil(left / (2 * max(1, n_workers)))), left)
        if left - s < tail:
            s = left                          # no remainder smaller than the smallest chunk
        plan.append(s)
        left -= s
    return plan


def point_seed(root: np.random.SeedSequence, i: int) -> np.random.SeedSequence:
    """The ``i``-th child of `root`, as ``root.spawn`` would make it, without spawning the others
    (and without changing `root`)."""
    return np.random.SeedSequence(root.entropy, spawn_key=tuple(root.spawn_key) + (i,),
                                  pool_size=root.pool_size)


def fresh_seed(ss: np.random.SeedSequence) -> np.random.SeedSequence:
    """A copy of `ss` that has spawned no children: ``spawn`` changes the object it is called on,
    so every attempt at a point (and the row returned) gets its own copy."""
    return np.random.SeedSequence(ss.entropy, spawn_key=tuple(ss.spawn_key), pool_size=ss.pool_size)


def _code_hash(code, h) -> None:
    h.update(code.co_code)
    h.update(repr(code.co_names).encode())
    for c in code.co_consts:
        if hasattr(c, "co_code"):
            _code_hash(c, h)
        else:
            h.update(repr(c).encode())


def function_fingerprint(func) -> str:
    """SHA-256 of a callable's qualified name, byte code (not its file name or line numbers, so a
    notebook cell keeps its fingerprint across kernels), default arguments and, for a
    ``functools.partial``, its bound arguments (all as exact JSON: :func:`bvi_lib.infra.cache.key_string`
    raises TypeError otherwise).  Values a closure captures are not included: pass them in the
    sweep's ``key``."""
    h = hashlib.sha256()
    bound = []
    target = func
    while hasattr(target, "func") and hasattr(target, "keywords"):          # functools.partial, nested
        bound.append({"args": list(target.args), "keywords": dict(target.keywords)})
        target = target.func
    h.update(f"{getattr(target, '__module__', '')}.{getattr(target, '__qualname__', type(target).__qualname__)}".encode())
    code = getattr(target, "__code__", None) or getattr(getattr(target, "__call__", None), "__code__", None)
    if code is not None:
        _code_hash(code, h)
    defaults = {"defaults": list(getattr(target, "__defaults__", None) or ()),
                "kwdefaults": dict(getattr(target, "__kwdefaults__", None) or {}), "bound": bound}
    try:
        h.update(key_string(defaults).encode())
    except TypeError as exc:
        raise TypeError(f"sweep(store=...): the function's default or bound arguments have no exact "
                        f"JSON form ({exc}); bind them in a closure and describe them in key=") from None
    return h.hexdigest()


def run_points(func, params: list, indices: list, seeds: list | None, retries: int = 1) -> tuple:
    """Evaluate `func` at some grid points (one task); never raises for a point.

    Returns
    -------
    results : dict {index: result}
    failures : dict {index: str}
        The exception (with its traceback) of points that failed ``1 + retries`` times.
    """
    results, failures = {}, {}
    for j, i in enumerate(indices):
        kwargs = dict(params[j])
        for attempt in range(1 + retries):
            if seeds is not None:
                kwargs["seed_sequence"] = fresh_seed(seeds[j])          # the same draws on every attempt
            try:
                results[i] = func(**kwargs)
                failures.pop(i, None)
                break
            except Exception as exc:                     # noqa: BLE001 - reported with the parameters
                failures[i] = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=-3)}"
    return results, failures


class ChunkStore:
    """Finished chunks of one sweep in ``folder/<fingerprint>/``: one ``chunk-<lo>-<hi>.npz`` each.

    A chunk file holds its results as JSON plus arrays (:func:`bvi_lib.infra.cache.to_storable`) and
    is read with ``numpy.load(allow_pickle=False)``: loading a store never runs code, whoever
    wrote into it (module docstring, "Trust model").  A file that is not a readable chunk of this
    sweep (truncated, foreign, a planted pickle) is never executed and never deleted: it is moved
    to ``quarantine/`` with a :class:`~bvi_lib.infra.cache.CacheWarning` naming both paths.  Results
    that have no such form (an object of another package) are not stored: one warning, and the
    sweep goes on (not resumable); so is a failed write (a full disk), the warning naming the path.
    """

    FORMAT = 1

    def __init__(self, folder, fingerprint: str):
        self.dir = Path(folder) / fingerprint[:24]
        self.fingerprint = fingerprint
        self.stored = 0                   # points stored or found
        self.off = None                   # why this store stopped storing (warned once)

    def quarantine(self, f: Path, why: str) -> None:
        """Move `f` to ``quarantine/`` (never read again, kept for inspection) and warn."""
        dest = self.dir / "quarantine" / f.name
        try:
            dest.parent.mkdir(exist_ok=True)
            k = 1
            while dest.exists():
                dest, k = dest.with_name(f"{f.name}.{k}"), k + 1
            os.replace(f, dest)
            where = f"moved to {dest}"
        except OSError as exc:
            where = f"left in place (could not move it: {exc.strerror or exc})"
        warnings.warn(f"sweep store: {f} is not a readable chunk of this sweep ({why}); nothing in it was "
                      f"executed (the store reads no pickle); {where}; its points are recomputed -- inspect "
                      f"it, then delete it", CacheWarning, stacklevel=4)

    def read(self, f: Path) -> dict:
        """{index: result} of one chunk file (ValueError/OSError/... if it is not one of this sweep)."""
        with np.load(f, allow_pickle=False) as z:
            meta = json.loads(str(z["__meta__"][()]))
            if meta.get("format") != self.FORMAT or meta.get("fingerprint") != self.fingerprint:
                raise ValueError("written for another sweep or by another version")
            indices, trees = meta["indices"], meta["results"]
            if len(indices) != len(trees) or not all(isinstance(i, int) for i in indices):
                raise ValueError("inconsistent index list")
            arrays = {k: z[k] for k in z.files if k != "__meta__"}     # each group read once
        return {i: from_storable(t, arrays) for i, t in zip(indices, trees)}

    def load(self) -> dict:
        """{index: result} of every readable chunk file; anything else is quarantined (class docstring)."""
        done = {}
        if not self.dir.is_dir():
            return done
        clean_stale_temporaries(self.dir)
        for f in sorted(self.dir.iterdir()):
            if f.name == "quarantine" or (f.name.startswith(".") and f.name.endswith(".tmp")):
                continue
            if not (f.is_file() and f.name.startswith("chunk-") and f.suffix == ".npz"):
                self.quarantine(f, "not a chunk-*.npz file")
                continue
            try:
                done.update(self.read(f))
            except Exception as exc:                     # noqa: BLE001 - truncated, foreign, planted, ...
                self.quarantine(f, f"{type(exc).__name__}: {exc}")
        self.stored = len(done)
        return done

    def stop(self, why: str) -> None:
        if self.off is None:
            self.off = why
            warnings.warn(f"sweep store: {why}; {self.stored} points are stored in {self.dir}; the sweep goes on "
                          "without storing (a rerun recomputes the others)", CacheWarning, stacklevel=4)

    def save(self, results: dict) -> None:
        """Store one chunk's results atomically (temporary file, fsync, ``os.replace``)."""
        if not results or self.off is not None:
            return
        order = sorted(results)
        arrays = {}
        try:
            trees = [to_storable(results[i], arrays) for i in order]
        except TypeError as exc:
            self.stop(f"results not stored ({exc})")
            return
        meta = json.dumps({"format": self.FORMAT, "fingerprint": self.fingerprint, "indices": order,
                           "results": trees})
        try:
            write_atomic(self.dir / f"chunk-{order[0]:07d}-{order[-1]:07d}.npz",
                         lambda fh: np.savez(fh, __meta__=np.array(meta), **packed(arrays)),
                         kept="no partial chunk is left")
        except OSError as exc:
            self.stop(str(exc))
            return
        self.stored += len(order)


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
    if timeout is None:
        raw = os.environ.get(TIMEOUT_ENV, "1800")
        try:
            timeout = float(raw)
        except ValueError:
            raise ValueError(f"{TIMEOUT_ENV} must be a number of seconds > 0, got {raw!r}") from None
        if not 0 < timeout < math.inf:
            raise ValueError(f"{TIMEOUT_ENV} must be a number of seconds > 0, got {raw!r}")
    return check_real("timeout [s]", timeout, 0.0, lo_open=True)


def _fingerprint(func, names, combos, seed, key) -> str:
    text = key_string({"function": function_fingerprint(func), "names": list(names),
                       "grid": [list(c) for c in combos], "seed": seed, "key": key})
    return hashlib.sha256(text.encode()).hexdigest()


def sweep(func, grid: dict, progress: bool | None = None, desc: str = "", *, seed=None, store=None,
          key=None, client="auto", serial: bool = False, chunk_size: int | None = None, retries: int = 1,
          timeout: float | None = None) -> "SweepResult":
    """Evaluate ``func(**params)`` for every combination of `grid`.

    Parameters
    ----------
    func : callable
        Called with one keyword per grid entry (plus ``seed_sequence`` when
        `seed` is given); returns anything picklable (with `store`, what
        :func:`bvi_lib.infra.cache.to_storable` stores, or it is not stored).  Must be
        deterministic given its arguments.
    grid : dict {name: sequence}
        Values of each parameter; the product is taken in insertion order.
    progress : bool, optional
        Show a progress bar (default: unless ``BVI_QUIET`` is 1).
    desc : str
        Label of the progress bar.
    seed : int or numpy.random.SeedSequence, optional
        Root of the per-point seeds (module docstring); recorded in every
        row as ``row["seed_sequence"]``.
    store : path-like, optional
        Folder for the resumable per-chunk storage.
    key : dict, optional
        What `func` depends on besides its arguments and the package code
        (values it closes over), exact JSON as in :func:`bvi_lib.infra.cache.cached`.
    client : "auto", None or distributed.Client
        Where to run (:func:`bvi_lib.infra.cluster.client_for`); ``None`` = serially here.
    serial : bool
        Same as ``client=None`` (debugging: tracebacks and breakpoints in this process).
    chunk_size : int, optional
        Points per task (default :func:`chunk_size` of the worker count).
    retries : int
        Extra attempts for a point that raises (default 1).
    timeout : float, optional
        Seconds to wait for the next chunk before giving up (default
        ``BVI_SWEEP_TIMEOUT`` or 1800).

    Returns
    -------
    SweepResult
        A list of dicts, one per combination in grid order (the parameters
        plus ``"result"``, and ``"seed_sequence"`` with `seed`), with lookup
        by parameters and a table view.

    Raises
    ------
    SweepError
        If some points failed twice (after the others were computed and stored).
    TimeoutError
        If no chunk finished within `timeout`.
    """
    timeout = _check(func, grid, progress, retries, chunk_size, timeout)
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
                          stacklevel=2)
    names = list(grid)
    combos = list(itertools.product(*(list(grid[n]) for n in names)))
    params = [dict(zip(names, c)) for c in combos]
    try:
        root = None if seed is None else (fresh_seed(seed) if isinstance(seed, np.random.SeedSequence)
                                          else np.random.SeedSequence(seed))
    except (TypeError, ValueError) as exc:
        raise TypeError(f"seed must be an int >= 0, a sequence of them or a numpy SeedSequence, got {seed!r:.60} "
                        f"({exc})") from None
    seeds = None if root is None else [point_seed(root, i) for i in range(len(params))]
    seed_key = None if root is None else {"entropy": str(root.entropy), "spawn_key": list(root.spawn_key)}
    chunks = ChunkStore(store, _fingerprint(func, names, combos, seed_key, key)) if store is not None else None
    done = chunks.load() if chunks is not None else {}
    todo = [i for i in range(len(params)) if i not in done]
    show = (not cluster.quiet()) if progress is None else progress
    bar = tqdm(total=len(params), initial=len(done), desc=desc or "sweep", leave=False, file=cluster.notice_stream(),
               disable=not show)
    failures = {}
    try:
        _execute(func, params, seeds, todo, done, failures, chunks, bar, client=None if serial else client,
                 chunk=chunk_size, retries=retries, timeout=timeout, desc=desc)
    finally:
        bar.close()
    if failures:
        listed = [(params[i], failures[i]) for i in sorted(failures)]
        lines = "\n".join(f"  {p}: {err.splitlines()[0]}" for p, err in listed[:10])
        more = f"\n  ... and {len(listed) - 10} more" if len(listed) > 10 else ""
        raise SweepError(f"{len(listed)} of {len(params)} sweep points failed (after {retries} "
                         f"retr{'y' if retries == 1 else 'ies'}); the other {len(done)} are "
                         f"{'stored' if chunks else 'computed'}:\n{lines}{more}", listed)
    out = SweepResult(names)
    for i, p in enumerate(params):
        row = dict(p, result=done[i])
        if seeds is not None:
            row["seed_sequence"] = fresh_seed(seeds[i])
        out.append(row)
    return out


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

    _execute_dask(dask, func, pick, todo, finish, chunk, retries, timeout, desc, kept)


def _execute_dask(dask, func, pick, todo, finish, chunk, retries, timeout, desc, kept):
    """Submit the chunks of `todo` and collect them as they finish.

    A worker that dies can take with it results not yet fetched and its copy of the
    scattered function; Dask then cancels the futures that needed them.  Those chunks are
    submitted once more (the function scattered again); a chunk cancelled twice, or one
    whose task raised, is reported through `finish` as failed, with its points.  Losing the
    scheduler (killed, unreachable) raises ``ConnectionError`` saying what `kept` reports (the points
    done and where they are), and which settings bound the waits.
    """
    from concurrent.futures import CancelledError

    from distributed import wait
    n_workers = max(1, len(dask.scheduler_info(n_workers=-1).get("workers", {})))
    plan = chunk_plan(len(todo), n_workers, chunk)
    shared = [None]

    def submit(idx):
        if shared[0] is None or shared[0].status != "finished":
            [shared[0]] = dask.scatter([func], broadcast=True, hash=False)
        return dask.submit(run_points, shared[0], *pick(idx), retries, pure=False, retries=1)

    futures, resubmitted = {}, set()
    s = 0
    for size in plan:
        idx = todo[s:s + size]
        s += size
        futures[submit(idx)] = idx
    pending = set(futures)
    try:
        while pending:
            try:
                finished, pending = wait(pending, timeout=timeout, return_when="FIRST_COMPLETED")
            except CancelledError:
                if dask.status != "running":
                    raise
                finished = {f for f in pending if f.status != "pending"}
                pending = pending - finished
            for fut in finished:
                idx = futures.pop(fut)
                if fut.cancelled() and tuple(idx) not in resubmitted:
                    resubmitted.add(tuple(idx))
                    again = submit(idx)
                    futures[again] = idx
                    pending.add(again)
                    continue
                try:
                    outcome = fut.result()
                except Exception as exc:               # noqa: BLE001 - KilledWorker, cancelled twice, unpicklable...
                    if dask.status != "running":
                        raise                          # the scheduler is gone, not this chunk's fault
                    outcome = ({}, {i: f"{type(exc).__name__}: {exc} (the task of this chunk failed)" for i in idx})
                finish(*outcome)                       # a store error here is raised, not mislabelled
    except Exception as exc:                           # noqa: BLE001 - sorted out below
        lost = dask.status != "running" or (isinstance(exc, OSError) and not isinstance(exc, TimeoutError))
        if lost:
            address = dask.scheduler.address if dask.scheduler else ""
            first = (str(exc).strip().splitlines() or [""])[0][:120]
            cluster.forget(dask)
            raise ConnectionError(
                f"sweep {desc or ''}: lost the Dask scheduler {address} "
                f"({type(exc).__name__}: {first}); {kept()}; rerun to compute the others (with store= only those) "
                f"once the cluster is back, or set {cluster.SCHEDULER_ENV}=serial.  Waits: "
                f"{cluster.TIMEOUT_ENV}={cluster.connect_timeout():g} s to reconnect, "
                f"{TIMEOUT_ENV}={timeout:g} s for the next chunk") from None
        if isinstance(exc, TimeoutError):
            left = sum(len(futures[f]) for f in pending)
            raise TimeoutError(f"sweep {desc or ''}: no chunk finished within {timeout:g} s "
                               f"({left} points left; {kept()}); raise timeout= or "
                               f"{TIMEOUT_ENV}, or check the workers (dashboard {dask.dashboard_link})") from None
        raise
    finally:
        for fut in pending:
            fut.cancel()


class SweepResult(list):
    """The rows of a :func:`sweep`: a list of ``{**params, "result": ...}``.

    Besides list access it finds a result by its parameters and turns the
    rows into a table, so that a notebook does not rebuild a dict keyed by
    parameter tuples for every study.

    Parameters
    ----------
    names : sequence of str
        The grid's parameter names, in order.
    """

    def __init__(self, names, rows=()):
        super().__init__(rows)
        self.names = tuple(names)

    def result(self, **params):
        """The result of the combination given by every parameter (by keyword).

        Raises
        ------
        KeyError
            If no row has these parameter values (the grid's values are listed).
        """
        if set(params) != set(self.names):
            raise TypeError(f"give every parameter of the sweep, {list(self.names)}; got {sorted(params)}")
        for row in self:
            if all(row[k] == v for k, v in params.items()):
                return row["result"]
        raise KeyError(f"no sweep row with {params}; values: "
                       + ", ".join(f"{n} in {self.values(n)}" for n in self.names))

    def values(self, name: str) -> list:
        """The distinct values of parameter `name`, in grid order."""
        if name not in self.names:
            raise KeyError(f"{name!r} is not a parameter of the sweep {list(self.names)}")
        return list(dict.fromkeys(row[name] for row in self))

    def frame(self, **fields):
        """The rows as a ``pandas.DataFrame``: one column per parameter and per field.

        Parameters
        ----------
        **fields : str or callable
            Column name -> attribute or key of each result (a ``str``), or a
            function of the result.

        Returns
        -------
        pandas.DataFrame
            ``len(self)`` rows; parameter columns first, in grid order.
        """
        def get(result, how):
            if callable(how):
                return how(result)
            return result[how] if isinstance(result, dict) else getattr(result, how)

        return pd.DataFrame([{**{n: row[n] for n in self.names},
                              **{col: get(row["result"], how) for col, how in fields.items()}} for row in self])
