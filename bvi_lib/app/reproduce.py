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
import os
import sys
from pathlib import Path

from ..infra import cluster
from ..infra.cache import write_atomic
from ..infra.checks import check_bool, check_int, check_path, check_text
from ..infra.lock import LockTimeout, folder_lock
from ..infra.panels import PANELS_ENV
from ..present.api import write_api
from ..present.webpages import write_site
# running one notebook; its public names stay importable from here
from .notebook_run import (CELL_TIMEOUT, START_TIMEOUT_ENV, TIMEOUT_ENV, cell_timeout, environment,  # noqa: F401
                           output_parameters, parse_seconds, run_concurrently, run_job, run_notebook, start_timeout,
                           strip_widgets)
from .report import REPORT_ENV, write_report

ROOT = Path(__file__).resolve().parents[2]

#: Default wait (s) for another run holding the same output folder.
LOCK_TIMEOUT = 3600.0
LOCK_TIMEOUT_ENV = "BVI_LOCK_TIMEOUT"
#: ``BVI_API=0`` skips the API reference step (the test suite sets it: each reproduce test would
#: otherwise build the reference anew, ~25 s of CPU); default 1.
API_ENV = "BVI_API"


def lock_timeout(value=None) -> float:
    """Seconds to wait for another run on the same output folder (`value`, ``BVI_LOCK_TIMEOUT`` or 3600; 0: do not wait)."""
    if value is None:
        value = os.environ.get(LOCK_TIMEOUT_ENV, LOCK_TIMEOUT)
    return parse_seconds(f"lock timeout ({LOCK_TIMEOUT_ENV} or --lock-timeout; 0: do not wait)", value)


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
    notebook_dir, out_dir, only = _check_paths(notebook_dir, out_dir, only, parameters)
    for what, value, parse in (("timeout (--cell-timeout)", timeout, cell_timeout),
                               ("wait_for_lock (--lock-timeout)", wait_for_lock, lock_timeout)):
        try:
            parse(value)
        except ValueError as exc:
            raise ValueError(f"{what}: {exc}") from None
    api = _api_setting() if api is None else api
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


def _check_paths(notebook_dir, out_dir, only, parameters) -> tuple:
    """`notebook_dir` (must exist), `out_dir` and `only` of :func:`reproduce` checked; `parameters` a dict or None."""
    if parameters is not None and not isinstance(parameters, dict):
        raise TypeError(f"parameters must be a dict {{name: value}} of papermill parameters, got "
                        f"{type(parameters).__name__}")
    if notebook_dir is not None:
        notebook_dir = check_path("notebook_dir", notebook_dir, must_exist=True)
    if out_dir is not None:
        out_dir = check_path("out_dir (--output)", out_dir)
    if only is not None:
        only = _check_only(only, Path(notebook_dir or ROOT / "notebooks"))
    return notebook_dir, out_dir, only


def _api_setting() -> bool:
    """``BVI_API`` (``0`` or ``1``, default 1): whether to write the API reference."""
    setting = os.environ.get(API_ENV, "1")
    if setting not in ("0", "1"):
        raise ValueError(f"{API_ENV} must be 0 (no API reference) or 1, got {setting!r}")
    return setting == "1"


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
    jobs = _jobs(notebooks, out, out_dir, items_dir, parameters, in_place, n_jobs)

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
        run_concurrently(jobs, n_jobs, timeout, done)
    _write_outputs(nb_dir, out, items_dir, notebooks, failures, api)
    if failures:
        print("failed notebooks:\n  " + "\n  ".join(failures), file=sys.stderr)
        return 1
    return 0


def _jobs(notebooks, out: Path, out_dir, items_dir: Path, parameters, in_place: bool, n_jobs: int) -> list:
    """``(notebook, executed copy, papermill parameters, environment)`` of every notebook; clears
    each notebook's report items."""
    jobs = []
    for nb in notebooks:
        items_file = items_dir / f"{nb.stem}.jsonl"
        items_file.unlink(missing_ok=True)
        redirect = out_dir is not None and not in_place      # stored notebooks keep their relative paths
        params = dict(output_parameters(nb, out) if redirect else {}, **(parameters or {}))
        env = {REPORT_ENV: str(items_file), PANELS_ENV: "static", "BVI_QUIET": os.environ.get("BVI_QUIET", "1")}
        if n_jobs > 1 and cluster.scheduler_setting() in ("auto", "local"):
            env[cluster.SCHEDULER_ENV] = "serial"
        jobs.append((nb, out / "notebooks" / nb.name, params, env))
    return jobs


def _write_outputs(nb_dir: Path, out: Path, items_dir: Path, notebooks, failures: list, api: bool) -> None:
    """The report (from every notebook's items), the API reference (if `api`; a failure is appended
    to `failures`) and the web pages."""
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
