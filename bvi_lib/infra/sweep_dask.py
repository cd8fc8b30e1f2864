"""Running the chunks of a sweep on a Dask cluster: submit them, collect them as they finish,
resubmit the chunks a dying worker took with it, and turn a lost scheduler or a long silence into
an error that says what was kept.  Knows no physics; used by :func:`bvi_lib.infra.sweep.sweep`.
"""
from __future__ import annotations

from . import cluster
from .chunking import chunk_plan, run_points

TIMEOUT_ENV = "BVI_SWEEP_TIMEOUT"


def run_on_cluster(dask, func, pick, todo, finish, chunk, retries, timeout, desc, kept) -> None:
    """Submit the chunks of `todo` to the client `dask` and collect them as they finish.

    A worker that dies can take with it results not yet fetched and its copy of the
    scattered function; Dask then cancels the futures that needed them.  Those chunks are
    submitted once more (the function scattered again); a chunk cancelled twice, or one
    whose task raised, is reported through `finish` as failed, with its points.  Losing the
    scheduler (killed, unreachable) raises ``ConnectionError`` saying what `kept` reports (the points
    done and where they are), and which settings bound the waits.

    Parameters
    ----------
    pick : callable
        Indices of a chunk -> the positional arguments of :func:`~bvi_lib.infra.chunking.run_points`
        after the function (params, indices, seeds).
    finish : callable
        Called with ``(results, errors)`` of every chunk that is done.
    kept : callable
        () -> the sentence that says how many points are done and where they are kept.
    """
    n_workers = max(1, len(dask.scheduler_info(n_workers=-1).get("workers", {})))
    submit = _submitter(dask, func, pick, retries)
    futures, s = {}, 0
    for size in chunk_plan(len(todo), n_workers, chunk):
        idx = todo[s:s + size]
        s += size
        futures[submit(idx)] = idx
    pending = set(futures)
    try:
        _collect(dask, submit, futures, pending, finish, timeout)
    except Exception as exc:                           # noqa: BLE001 - sorted out by _explained
        err = _explained(exc, dask, futures, pending, timeout, desc, kept)
        if err is exc:
            raise
        raise err from None
    finally:
        for fut in pending:
            fut.cancel()


def _submitter(dask, func, pick, retries):
    """A function: chunk indices -> the future of its task (`func` scattered to every worker once,
    and again after the worker that held it died)."""
    shared = [None]

    def submit(idx):
        if shared[0] is None or shared[0].status != "finished":
            [shared[0]] = dask.scatter([func], broadcast=True, hash=False)
        return dask.submit(run_points, shared[0], *pick(idx), retries, pure=False, retries=1)

    return submit


def _collect(dask, submit, futures, pending, finish, timeout) -> None:
    """Wait for the `pending` futures (a set, emptied in place) and `finish` each chunk; a cancelled
    chunk is submitted once more."""
    from concurrent.futures import CancelledError

    from distributed import wait
    resubmitted = set()
    while pending:
        try:
            finished, still = wait(pending, timeout=timeout, return_when="FIRST_COMPLETED")
        except CancelledError:
            if dask.status != "running":
                raise
            finished = {f for f in pending if f.status != "pending"}
            still = pending - finished
        pending.intersection_update(still)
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


def _explained(exc, dask, futures, pending, timeout, desc, kept) -> BaseException:
    """The error to raise for `exc` from :func:`_collect`: ConnectionError for a lost scheduler,
    TimeoutError naming the points left, else `exc` itself."""
    lost = dask.status != "running" or (isinstance(exc, OSError) and not isinstance(exc, TimeoutError))
    if lost:
        address = dask.scheduler.address if dask.scheduler else ""
        first = (str(exc).strip().splitlines() or [""])[0][:120]
        cluster.forget(dask)
        return ConnectionError(
            f"sweep {desc or ''}: lost the Dask scheduler {address} "
            f"({type(exc).__name__}: {first}); {kept()}; rerun to compute the others (with store= only those) "
            f"once the cluster is back, or set {cluster.SCHEDULER_ENV}=serial.  Waits: "
            f"{cluster.TIMEOUT_ENV}={cluster.connect_timeout():g} s to reconnect, "
            f"{TIMEOUT_ENV}={timeout:g} s for the next chunk")
    if isinstance(exc, TimeoutError):
        left = sum(len(futures[f]) for f in pending)
        return TimeoutError(f"sweep {desc or ''}: no chunk finished within {timeout:g} s "
                            f"({left} points left; {kept()}); raise timeout= or "
                            f"{TIMEOUT_ENV}, or check the workers (dashboard {dask.dashboard_link})")
    return exc
