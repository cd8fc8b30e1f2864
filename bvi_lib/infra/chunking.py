"""The points of a sweep: how they are chunked into tasks, the seed each one draws from, and the
task that evaluates a chunk (:func:`run_points`, what a Dask worker runs).

Knows no physics; used by :func:`bvi_lib.infra.sweep.sweep` (whose module docstring explains the
determinism and the chunking).
"""
from __future__ import annotations

import math
import traceback

import numpy as np

from .checks import check_int

#: Chunks per worker aimed at by :func:`chunk_size` (load balance vs overhead).
CHUNKS_PER_WORKER = 8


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
