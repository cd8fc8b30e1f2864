"""Running one notebook for :mod:`bvi_lib.app.reproduce`: papermill with bounded waits (per-cell and
kernel-start timeouts), a failure message naming the cell, the saved copy stripped of widget state,
and several notebooks at once in spawned processes.  (The module docstring of
:mod:`bvi_lib.app.reproduce` explains why nothing here can hang.)
"""
from __future__ import annotations

import multiprocessing
import os
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from contextlib import contextmanager
from pathlib import Path

import nbformat
import papermill as pm
from nbclient.exceptions import CellTimeoutError, DeadKernelError

from ..infra.cache import write_atomic

#: Default per-cell execution timeout (s).
CELL_TIMEOUT = 900.0
TIMEOUT_ENV = "BVI_CELL_TIMEOUT"
START_TIMEOUT_ENV = "BVI_KERNEL_START_TIMEOUT"

_WIDGET_MIME = ("application/vnd.jupyter.widget-view+json", "application/vnd.jupyter.widget-state+json")


def strip_widgets(nb):
    """Remove widget state and widget-view outputs from a notebook (in place; returned).

    A stored notebook with widget views shows "Error displaying widget:
    model not found" when reopened; the text/plain (or image) fallback of
    each such output is kept.
    """
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        if cell.get("cell_type") != "code":
            continue
        kept = []
        for out in cell.get("outputs", []):
            data = out.get("data")
            if data is not None:
                for mime in _WIDGET_MIME:
                    data.pop(mime, None)
                if not data:
                    continue
            kept.append(out)
        cell["outputs"] = kept
    return nb


def parse_seconds(what: str, value) -> float:
    """`value` as a finite number of seconds >= 0; ValueError naming `what` otherwise."""
    try:
        t = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a number of seconds >= 0, got {value!r}") from None
    if not (t >= 0) or t == float("inf"):
        raise ValueError(f"{what} must be a finite number of seconds >= 0, got {value!r}")
    return t


def cell_timeout(value=None) -> float | None:
    """The per-cell timeout in s (None: no timeout) from `value`, the environment or the default."""
    if value is None:
        value = os.environ.get(TIMEOUT_ENV, CELL_TIMEOUT)
    return parse_seconds(f"cell timeout ({TIMEOUT_ENV} or --cell-timeout; 0: none)", value) or None


def start_timeout() -> float:
    """Seconds to wait for a kernel to start (``BVI_KERNEL_START_TIMEOUT``, default 120, > 0)."""
    t = parse_seconds(START_TIMEOUT_ENV, os.environ.get(START_TIMEOUT_ENV, 120))
    if t == 0:
        raise ValueError(f"{START_TIMEOUT_ENV} must be > 0 s, got 0")
    return t


def _running_cell(out_nb: Path) -> str:
    """'cell [i]: first line' of the cell papermill was executing (from its saved copy)."""

    try:
        nb = nbformat.read(str(out_nb), as_version=4)
    except Exception:                                  # noqa: BLE001 - best effort for the message
        return "an unknown cell"
    last = None
    for i, cell in enumerate(nb.cells):
        pm_meta = cell.get("metadata", {}).get("papermill", {})
        if cell.get("cell_type") == "code" and pm_meta.get("start_time"):
            last = (i, cell)
    if last is None:
        return "the first cell"
    i, cell = last
    first = next((ln for ln in cell.source.splitlines() if ln.strip()), "")
    return f"cell {i + 1} ({first.strip()[:60]!r})"


def _describe_failure(exc, out_nb: Path, timeout) -> str:
    if isinstance(exc, CellTimeoutError):
        return f"{_running_cell(out_nb)} exceeded the per-cell timeout of {timeout:g} s " \
               f"(raise it with --cell-timeout or {TIMEOUT_ENV})"
    if isinstance(exc, DeadKernelError):
        return f"the kernel died while executing {_running_cell(out_nb)} (out of memory or a crash)"
    if isinstance(exc, RuntimeError) and "Kernel didn't respond" in str(exc):
        return f"the kernel did not start: {exc}"
    cell = getattr(exc, "exec_count", None)
    ename = getattr(exc, "ename", type(exc).__name__)
    evalue = getattr(exc, "evalue", str(exc))
    where = f"cell [{cell}]" if cell is not None else _running_cell(out_nb)
    return f"{where}: {ename}: {evalue}"


@contextmanager
def environment(**values):
    """Set environment variables (``str(value)``) inside the block; restore (or remove) them after."""
    old = {k: os.environ.get(k) for k in values}
    os.environ.update({k: str(v) for k, v in values.items()})
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def output_parameters(nb: Path, out: Path) -> dict:
    """``figure_dir``/``cache_dir`` inside `out` for the notebook parameters that exist."""

    declared = pm.inspect_notebook(str(nb))
    wanted = {"figure_dir": out / "figures", "cache_dir": out / "cache"}
    return {k: str(v) for k, v in wanted.items() if k in declared}


def run_notebook(nb: Path, out_nb: Path, parameters: dict, timeout) -> str | None:
    """Execute one notebook; None if it ran, else the failure message."""

    start = start_timeout()
    out_nb.unlink(missing_ok=True)                # never describe a previous run's copy
    try:
        pm.execute_notebook(str(nb), str(out_nb), kernel_name="python3", cwd=str(nb.parent),
                            parameters=parameters, progress_bar=False, log_output=False,
                            execution_timeout=timeout, start_timeout=start)
    except Exception as exc:  # PapermillExecutionError, CellTimeoutError, DeadKernelError, ...
        return _describe_failure(exc, out_nb, timeout)
    finally:
        _strip_saved(out_nb)
    return None


def _strip_saved(out_nb: Path) -> None:
    """Strip widget state from papermill's saved copy; a copy that cannot be read is reported, not raised
    (the run's own failure message must not be replaced)."""

    if not out_nb.exists():
        return
    try:
        text = nbformat.writes(strip_widgets(nbformat.read(str(out_nb), as_version=4)))
        text += "" if text.endswith("\n") else "\n"                   # as nbformat.write
        write_atomic(out_nb, lambda fh: fh.write(text.encode("utf-8")), mode=out_nb.stat().st_mode & 0o777)
    except Exception as exc:                           # noqa: BLE001 - a partial copy of a failed run
        print(f"    note: could not clean {out_nb.name} ({type(exc).__name__}: {exc})", file=sys.stderr)


def run_job(nb: Path, out_nb: Path, parameters: dict, timeout, env: dict) -> tuple:
    """:func:`run_notebook` with `env` set around it; ``(failure message or None, seconds)``.
    Top-level so that a process pool can run it."""
    t0 = time.perf_counter()
    with environment(**env):
        msg = run_notebook(nb, out_nb, parameters, timeout)
    return msg, time.perf_counter() - t0


def run_concurrently(jobs, n_jobs, timeout, done):
    """Run `jobs` in up to `n_jobs` spawned processes, reporting each as it finishes.  Every
    notebook is bounded by its cell timeouts; a worker process that dies is reported as a failure."""
    with ProcessPoolExecutor(max_workers=n_jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        pending = {}
        for i, (nb, out_nb, params, env) in enumerate(jobs, 1):
            print(f"[{i}/{len(jobs)}] {nb.name}: running", flush=True)
            pending[pool.submit(run_job, nb, out_nb, params, timeout, env)] = (i, nb, out_nb, time.perf_counter())
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in finished:
                i, nb, out_nb, t0 = pending.pop(fut)
                try:
                    msg, seconds = fut.result()
                except Exception as exc:                    # noqa: BLE001 - BrokenProcessPool, ...
                    msg, seconds = f"the runner process failed: {type(exc).__name__}: {exc}", time.perf_counter() - t0
                done(i, nb, out_nb, msg, seconds)
