"""``python3 -m bvi_lib reproduce``: execute every chapter notebook with
papermill and gather the thesis comparisons into a report.

Each notebook runs with kernel ``python3`` and cwd ``notebooks/``; its
executed copy goes to ``<output>/notebooks/``.  Every :func:`bvi_lib.compare`
call inside a notebook appends to ``<output>/report_items/<notebook>.jsonl``
(through the ``BVI_REPORT_FILE`` environment variable), and the items of
all notebooks are written to ``<output>/report.json`` and ``report.md``; then
the API reference (:mod:`bvi_lib.present.api`, ``<output>/html/api/``) and the web
pages of the notebooks (:mod:`bvi_lib.present.webpages`, ``<output>/html/``).
When ``--output`` is given, the notebooks' ``figure_dir`` and ``cache_dir``
parameters (where a notebook declares them) are pointed inside it too.

Never hangs
-----------
- The kernels run with ``BVI_PANELS=static`` (:mod:`bvi_lib.infra.panels`): the
  live panels show a static figure and create no widget, so the nbclient
  Output-widget stall cannot occur.
- Every cell has an execution timeout (default 15 min; ``--cell-timeout``
  or ``BVI_CELL_TIMEOUT``, seconds; 0 disables).  A cell that exceeds it
  fails the notebook with a message naming the cell; a kernel that dies is
  reported as a dead kernel (with the cell it was executing), a kernel that
  does not start within ``BVI_KERNEL_START_TIMEOUT`` (default 120 s) as such.
- Executed notebooks are stored without widget state (:func:`strip_widgets`).

Before the first notebook the compiled kernels are built into numba's disk
cache (:func:`bvi_lib.solve.warm.warm`; a no-op when the cache is there), so that no
notebook, parallel job or Dask worker compiles them again.

Concurrency
-----------
``-j N`` runs up to N notebooks at once, each in its own process (spawned,
so each has its own environment and working directory: papermill changes
both).  The kernels then run their sweeps serially
(``BVI_DASK_SCHEDULER=serial``) so that N notebooks do not each start a
cluster on the same cores -- unless ``BVI_DASK_SCHEDULER`` already names a
cluster.  With ``-j 1`` (the default) a long sweep inside a notebook uses
every core through :mod:`bvi_lib.infra.cluster`.

One run per output folder
-------------------------
A run holds the lock of its output folder (:func:`bvi_lib.infra.lock.folder_lock`,
the file ``<output>/.lock`` naming its pid, host and start time) from the
moment it clears the report items until the report and web pages are
written.  A second run on the same folder prints who holds it and waits
(``--lock-timeout`` or ``BVI_LOCK_TIMEOUT``, default 3600 s), then runs;
after the timeout it exits with code 3 and names the holder.  A holder
that died (even by SIGKILL) releases the lock with its process; its file
is replaced and reported as stale.  So concurrent runs serialise, and the
report never holds a notebook's items twice.
"""
from __future__ import annotations

import json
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

from ..infra import cluster
from ..infra.cache import write_atomic
from ..present.api import write_api
from ..infra.checks import check_bool, check_int, check_path, check_text
from ..infra.lock import LockTimeout, folder_lock
from ..infra.panels import PANELS_ENV
from .report import REPORT_ENV, write_report
from ..present.webpages import write_site

ROOT = Path(__file__).resolve().parents[2]

#: Default per-cell execution timeout (s).
CELL_TIMEOUT = 900.0
TIMEOUT_ENV = "BVI_CELL_TIMEOUT"
START_TIMEOUT_ENV = "BVI_KERNEL_START_TIMEOUT"
#: Default wait (s) for another run holding the same output folder.
LOCK_TIMEOUT = 3600.0
LOCK_TIMEOUT_ENV = "BVI_LOCK_TIMEOUT"
#: ``BVI_API=0`` skips the API reference step (the test suite sets it: each reproduce test would
#: otherwise build the reference anew, ~25 s of CPU); default 1.
API_ENV = "BVI_API"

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


def _seconds(what: str, value) -> float:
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
    return _seconds(f"cell timeout ({TIMEOUT_ENV} or --cell-timeout; 0: none)", value) or None


def start_timeout() -> float:
    """Seconds to wait for a kernel to start (``BVI_KERNEL_START_TIMEOUT``, default 120, > 0)."""
    t = _seconds(START_TIMEOUT_ENV, os.environ.get(START_TIMEOUT_ENV, 120))
    if t == 0:
        raise ValueError(f"{START_TIMEOUT_ENV} must be > 0 s, got 0")
    return t


def lock_timeout(value=None) -> float:
    """Seconds to wait for another run on the same output folder (`value`, ``BVI_LOCK_TIMEOUT`` or 3600; 0: do not wait)."""
    if value is None:
        value = os.environ.get(LOCK_TIMEOUT_ENV, LOCK_TIMEOUT)
    return _seconds(f"lock timeout ({LOCK_TIMEOUT_ENV} or --lock-timeout; 0: do not wait)", value)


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


def _output_parameters(nb: Path, out: Path) -> dict:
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


def _run_concurrently(jobs, n_jobs, timeout, done):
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


def reproduce(notebook_dir=None, out_dir=None, only=None, parameters=None, timeout=None,
              in_place: bool = False, n_jobs: int = 1, wait_for_lock=None, api: bool | None = None) -> int:
    """Run the notebooks; return the process exit code (0 = all ran).

    Parameters
    ----------
    notebook_dir, out_dir : path-like, optional
        Defaults ``notebooks/`` and ``output/`` of the repository.  An
        explicit `out_dir` also receives the figures and caches.
    only : list of str, optional
        Run only notebooks whose file name contains one of these strings.
    parameters : dict, optional
        Papermill parameters passed to every notebook.
    timeout : float, optional
        Per-cell timeout in s (0: none); default ``BVI_CELL_TIMEOUT`` or 900.
    in_place : bool
        Also copy each executed notebook back over its source (maintainers:
        refresh the stored outputs that nbval compares).
    n_jobs : int
        Notebooks run at once (module docstring, "Concurrency"); default 1.
    wait_for_lock : float, optional
        Seconds to wait while another run holds the output folder (module docstring, "One run per
        output folder"); default ``BVI_LOCK_TIMEOUT`` or 3600, 0: fail at once.  Exit code 3 when
        it is still held then.
    api : bool, optional
        Also write the API reference (:func:`bvi_lib.present.api.write_api`; skipped when the sources did
        not change); default ``BVI_API`` (``0`` or ``1``) or True.
    """
    n_jobs = check_int("n_jobs (-j)", n_jobs, 1)
    in_place = check_bool("in_place", in_place)
    if parameters is not None and not isinstance(parameters, dict):
        raise TypeError(f"parameters must be a dict {{name: value}} of papermill parameters, got "
                        f"{type(parameters).__name__}")
    if notebook_dir is not None:
        notebook_dir = check_path("notebook_dir", notebook_dir, must_exist=True)
    if out_dir is not None:
        out_dir = check_path("out_dir (--output)", out_dir)
    if only is not None:
        only = _check_only(only, Path(notebook_dir or ROOT / "notebooks"))
    for what, value, parse in (("timeout (--cell-timeout)", timeout, cell_timeout),
                               ("wait_for_lock (--lock-timeout)", wait_for_lock, lock_timeout)):
        try:
            parse(value)
        except ValueError as exc:
            raise ValueError(f"{what}: {exc}") from None
    if api is None:
        setting = os.environ.get(API_ENV, "1")
        if setting not in ("0", "1"):
            raise ValueError(f"{API_ENV} must be 0 (no API reference) or 1, got {setting!r}")
        api = setting == "1"

    timeout = cell_timeout(timeout)
    wait = lock_timeout(wait_for_lock)
    nb_dir = Path(notebook_dir or ROOT / "notebooks").resolve()
    out = Path(out_dir or ROOT / "output").resolve()
    try:
        with folder_lock(out, timeout=wait, what="output folder"):
            return _run_locked(nb_dir, out, out_dir, only, parameters, timeout, in_place, n_jobs, api)
    except LockTimeout as exc:
        print(f"reproduce: {exc} (--output DIR), or raise --lock-timeout / {LOCK_TIMEOUT_ENV}.", file=sys.stderr)
        return 3


def _check_only(only, nb_dir: Path) -> list:
    """`only` as a list of non-empty strings, each matching at least one notebook of `nb_dir`."""
    if isinstance(only, (str, bytes)) or not isinstance(only, (list, tuple)):
        raise TypeError(f"only must be a list of notebook name parts, e.g. ['00-getting'], got {type(only).__name__} "
                        f"{only!r:.60}")
    names = sorted(p.name for p in nb_dir.glob("*.ipynb"))
    for i, part in enumerate(only):
        check_text(f"only[{i}]", part)
        if not any(part in n for n in names):
            raise ValueError(f"only[{i}] = {part!r} matches no notebook in {nb_dir}; notebooks: {', '.join(names)}")
    return list(only)


def _run_locked(nb_dir: Path, out: Path, out_dir, only, parameters, timeout, in_place, n_jobs, api) -> int:
    """:func:`reproduce` once it holds the output folder's lock."""
    (out / "notebooks").mkdir(parents=True, exist_ok=True)
    items_dir = out / "report_items"
    items_dir.mkdir(parents=True, exist_ok=True)
    notebooks = sorted(nb_dir.glob("*.ipynb"))
    if only:
        notebooks = [p for p in notebooks if any(s in p.name for s in only)]
    if not notebooks:
        print(f"no notebooks found in {nb_dir}", file=sys.stderr)
        return 2
    from ..solve.warm import warm        # the kernels compiled once, here, not in every notebook (bvi_lib.solve.warm)

    warm()
    failures = []
    jobs = []
    for nb in notebooks:
        items_file = items_dir / f"{nb.stem}.jsonl"
        items_file.unlink(missing_ok=True)
        redirect = out_dir is not None and not in_place      # stored notebooks keep their relative paths
        params = dict(_output_parameters(nb, out) if redirect else {}, **(parameters or {}))
        env = {REPORT_ENV: str(items_file), PANELS_ENV: "static", "BVI_QUIET": os.environ.get("BVI_QUIET", "1")}
        if n_jobs > 1 and cluster.scheduler_setting() in ("auto", "local"):
            env[cluster.SCHEDULER_ENV] = "serial"
        jobs.append((nb, out / "notebooks" / nb.name, params, env))

    def done(i, nb, out_nb, msg, seconds):
        if msg:
            print(f"[{i}/{len(notebooks)}] {nb.name}: FAILED after {seconds:.1f} s", flush=True)
            print(f"    {nb.name}, {msg}", file=sys.stderr)
            failures.append(f"{nb.name}, {msg}")
        else:
            print(f"[{i}/{len(notebooks)}] {nb.name}: ok ({seconds:.1f} s)", flush=True)
            if in_place:
                data = out_nb.read_bytes()          # atomic: a stored notebook is never half-written
                write_atomic(nb, lambda fh: fh.write(data), mode=nb.stat().st_mode & 0o777,
                             kept="the stored notebook is unchanged")

    if n_jobs == 1:
        for i, (nb, out_nb, params, env) in enumerate(jobs, 1):
            print(f"[{i}/{len(notebooks)}] {nb.name}: running", flush=True)
            done(i, nb, out_nb, *run_job(nb, out_nb, params, timeout, env))
    else:
        _run_concurrently(jobs, n_jobs, timeout, done)
    items = []
    for f in sorted(items_dir.glob("*.jsonl")):
        items += [json.loads(line) for line in f.read_text(encoding="utf-8").splitlines() if line]
    jpath, mpath = write_report(items, out)
    n_in = sum(it["within"] for it in items)
    print(f"report: {n_in}/{len(items)} thesis numbers within tolerance -> {jpath}, {mpath}")
    try:                                          # before the index, which links it when it is there
        if api:
            print(f"API reference: {write_api(out)}")
    except Exception as exc:                      # noqa: BLE001 - the notebooks' pages are still written
        print(f"API reference FAILED: {type(exc).__name__}: {exc}", file=sys.stderr)
        failures.append(f"API reference (python3 -m bvi_lib api), {type(exc).__name__}: {exc}")
    index = write_site([out / "notebooks" / nb.name for nb in notebooks], out, items,
                       failed={f.split(",")[0] for f in failures}, listed=[p.name for p in sorted(nb_dir.glob("*.ipynb"))],
                       glossary=nb_dir / "glossary.md")
    print(f"web pages: {index}")
    if failures:
        print("failed notebooks:\n  " + "\n  ".join(failures), file=sys.stderr)
        return 1
    return 0
