"""Opt-in mutation testing of the physics core with mutmut (issue 21.6).

Plants small bugs (mutants: ``<`` for ``<=``, ``+`` for ``-``, a changed constant, a dropped
argument, ...) in one module at a time and runs that module's tests against each; a mutant that
no test notices *survives* and points at an untested line (or is equivalent: a change that
cannot alter any result, argued in the closing note of the issue).

    python3 tools/mutate.py bridge road --budget 300          # 5 min of mutants per module
    python3 tools/mutate.py statics --tests tests/test_statics.py tests/test_modal.py
    python3 tools/mutate.py --list                             # the modules and their default tests
    python3 tools/mutate.py modal --budget 1800 --work /tmp/mm # keep the copy; run again to resume
    python3 tools/mutate.py modal bridge --work /tmp/mm --summary   # table rows + survivors, no run

What it does
------------
- copies ``bvi_lib/``, ``tests/``, ``data/``, ``conftest.py`` and ``pyproject.toml`` into a
  temporary folder (never the repository: mutmut writes its ``mutants/`` next to the sources),
  with a ``[tool.mutmut]`` section that mutates only the chosen module and runs only its tests
  (unit tests; nbval is off there);
- runs ``mutmut run`` with one child process (the machine is shared; ``--children 2`` on an idle
  2-core machine) for at most ``--budget``
  seconds per module, then stops it by its own process group and reads ``mutmut results``:
  mutants not run within the budget are reported as such, never as killed;
- prints each survivor with its diff and writes them to ``<out>/<module>.survivors.txt``
  (default ``--out``: a temporary folder, printed); the results are read from mutmut's
  ``mutants/*.meta`` files, so a stopped run is read as far as it got;
- empties the in-process memos before every test of the copy (``FRESH_MEMOS``) and skips, through
  ``MUTANT_UNDER_TEST``, the stacklevel checks mutmut's trampolines break (tests/test_bridge.py).

The counts and the verdict on every survivor: tools/mutation-report.md.

Functions compiled by numba (``@njit``) are not mutated: mutmut 3 skips decorated
functions (its trampolines would not compile).  CPU heavy: keep the budget small.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The physics core and the unit tests that exercise each module: every test file (or test) that
#: calls the module's functions, so that mutmut's stats run maps each function to a test ("no
#: tests" would otherwise be a false survivor); the quick tier only (``-m "not slow"``, below).
CORE = {
    "bridge": ["tests/test_bridge.py", "tests/test_bad_input.py", "tests/test_fe.py", "tests/test_modal.py"],
    "statics": ["tests/test_statics.py"],
    "modal": ["tests/test_modal.py", "tests/test_statics.py", "tests/test_bad_input.py",
              "tests/test_plotting.py::test_plot_modes_draws_the_shapes_and_overlays"],
    "fe": ["tests/test_fe.py"],
    "admissible": ["tests/test_admissible.py"],
    "newmark": ["tests/test_newmark.py"],
    "road": ["tests/test_road.py"],            # since the split mostly re-exports: mutate the four below
    "road_base": ["tests/test_road.py", "tests/test_road_features.py"],
    "road_profile": ["tests/test_road.py"],
    "road_function": ["tests/test_road.py", "tests/test_road_record.py"],
    "road_input": ["tests/test_road.py", "tests/test_simulate.py"],
    "beam_column": ["tests/test_statics.py"],   # the exact beam-column solution (split from statics)
    "vehicles": ["tests/test_vehicles.py"],
    "metrics": ["tests/test_metrics.py"],
    "identify": ["tests/test_identify.py"],
    "likelihood": ["tests/test_identify.py", "tests/test_likelihood.py"],   # split from identify: features,
    "pass_model": ["tests/test_identify.py", "tests/test_pass_model.py"],   # likelihood, Posterior
    "pass_batch": ["tests/test_identify.py", "tests/test_pass_batch.py"],
}

#: Extra environment per module (none now).  newmark runs compiled: mutmut forks every mutant's test
#: run from the process that ran the stats run, so the numba kernels compiled there (about 3 min
#: once, under load) are inherited, not recompiled; with NUMBA_DISABLE_JIT=1 test_newmark.py still
#: passes (23 tests) but takes 329 s interpreted, about that for every mutant of run_coupled.
ENV: dict = {}

#: Appended to the copy's tests/conftest.py (never the repository's): the in-process memos are
#: emptied before every test.  mutmut forks each mutant's test run from the process that ran the
#: stats run, so a memo filled there would hand the mutant the unmutated result (a false survivor),
#: and in the stats run only the first test to compute a basis would be mapped to the functions
#: that compute it.
FRESH_MEMOS = '''

@pytest.fixture(autouse=True)
def _mutmut_fresh_memos():
    """tools/mutate.py: every test computes its modal bases, buckling loads and likelihood tables."""
    from bvi_lib.analysis import identify
    from bvi_lib.model import fe, modal

    modal.clear_memory()
    identify.clear_memory()
    fe._BUCKLING.clear()                     # no clear function; this copy only
    yield
'''

#: Each module's file below bvi_lib/, without .py (issue 23, tools/restructure.py).
PATH = {
    "checks": "infra/checks",
    "cache": "infra/cache",
    "lock": "infra/lock",
    "cluster": "infra/cluster",
    "sweep": "infra/sweep",
    "plotting": "infra/plotting",
    "panels": "infra/panels",
    "tables": "infra/data_tables",
    "bridge": "model/bridge",
    "fe": "model/fe",
    "admissible": "model/admissible",
    "modal": "model/modal",
    "statics": "model/statics",
    "rigidity": "model/rigidity",
    "vehicles": "model/vehicles",
    "road": "model/road",
    "road_base": "model/road_base",
    "road_profile": "model/road_profile",
    "road_function": "model/road_function",
    "road_input": "model/road_input",
    "beam_column": "model/beam_column",
    "road_features": "model/road_features",
    "road_record": "model/road_record",
    "hermite": "solve/hermite",
    "newmark": "solve/newmark",
    "precompute": "solve/precompute",
    "simulate": "solve/simulate",
    "metrics": "solve/metrics",
    "forced": "solve/forced",
    "reference": "solve/reference",
    "warm": "solve/warm",
    "contact": "analysis/contact",
    "identify": "analysis/identify",
    "likelihood": "analysis/likelihood",
    "pass_model": "analysis/pass_model",
    "pass_batch": "analysis/pass_batch",
    "exercises": "present/exercises",
    "webpages": "present/webpages",
    "api": "present/api",
    "reproduce": "app/reproduce",
    "report": "app/report",
    "bench": "app/bench",
    "serve": "app/serve",
}


def copy_project(dest: Path) -> str:
    """Copy ``bvi_lib/``, ``tests/``, ``data/``, ``conftest.py`` into `dest` (the memos emptied before every
    test, :data:`FRESH_MEMOS`); returns the text of a ``pyproject.toml`` for unit tests only (no nbval)."""
    for d in ("bvi_lib", "tests", "data"):
        shutil.copytree(ROOT / d, dest / d, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy2(ROOT / "conftest.py", dest / "conftest.py")
    with open(dest / "tests" / "conftest.py", "a", encoding="utf-8") as fh:
        fh.write(FRESH_MEMOS)
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    text = text.replace('testpaths = ["tests", "notebooks"]', 'testpaths = ["tests"]')
    return text.replace("--nbval-lax --nbval-current-env ", "")


def workspace(dest: Path, module: str, tests: list) -> Path:
    """A copy of the project in `dest` configured for mutating ``bvi_lib/<module>.py`` only."""
    text = copy_project(dest)
    quoted = ", ".join(f'"{t}"' for t in tests)
    text += ("\n[tool.mutmut]\n"
             'source_paths = ["bvi_lib/"]\n'
             f'only_mutate = ["bvi_lib/{PATH[module]}.py"]\n'
             'also_copy = ["data/", "conftest.py"]\n'
             f"pytest_add_cli_args_test_selection = [{quoted}]\n"
             'pytest_add_cli_args = ["-x", "-q", "-p", "no:randomly", "-m", "not slow"]\n'
             "use_git_change_detection = false\n")
    (dest / "pyproject.toml").write_text(text, encoding="utf-8")
    return dest


def _env(cwd: Path, module: str = "") -> dict:
    env = dict(os.environ, BVI_QUIET="1", BVI_DASK_SCHEDULER="serial", PYTHONPATH=str(cwd), **ENV.get(module, {}))
    env.pop("CI", None)
    return env


class StaleCopy(RuntimeError):
    """A kept mutmut copy (``--work``) whose mutated module is not the repository's any more."""


def refresh_tests(work: Path, module: str | None = None) -> None:
    """Bring an existing mutmut copy (``--work``) up to the repository, except the mutated module.

    The tests, ``data/``, ``conftest.py`` and every other ``bvi_lib`` file are copied from the
    repository (mutmut copies the unmutated sources into its ``mutants/`` again on every run), so the
    refreshed tests never run against sources older than themselves.  The mutated module must equal
    the repository's: the finished mutants' results belong to that text; if it differs,
    :class:`StaleCopy` says so (start fresh in another ``--work``).
    """
    if module is not None:
        rel = Path("bvi_lib") / f"{PATH[module]}.py"
        if (work / rel).read_bytes() != (ROOT / rel).read_bytes():
            raise StaleCopy(f"{work / rel} is not the repository's {rel} any more: its mutants' results "
                            f"belong to older code; give another --work to start {module} fresh")
        for src in (ROOT / "bvi_lib").rglob("*"):
            if "__pycache__" in src.parts or src.is_dir() or src.relative_to(ROOT) == rel:
                continue
            dst = work / src.relative_to(ROOT)
            if not dst.exists() or dst.read_bytes() != src.read_bytes():
                dst.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dst)
        for old in (work / "bvi_lib").rglob("*.py"):      # modules removed from the repository since
            if not (ROOT / old.relative_to(work)).exists():
                old.unlink()
        shutil.copytree(ROOT / "data", work / "data", ignore=shutil.ignore_patterns("__pycache__"), dirs_exist_ok=True)
        shutil.copy2(ROOT / "conftest.py", work / "conftest.py")
    shutil.copytree(ROOT / "tests", work / "tests", ignore=shutil.ignore_patterns("__pycache__"), dirs_exist_ok=True)
    with open(work / "tests" / "conftest.py", "a", encoding="utf-8") as fh:
        fh.write(FRESH_MEMOS)


def run_module(module: str, tests: list, budget: float, out: Path, keep: Path | None = None,
               children: int = 1) -> dict:
    """Mutate one module for at most `budget` s; ``{status: [mutant names]}`` and the survivors' diffs.

    With `keep`, the copy lives in ``keep/<module>`` and is kept: a second run there resumes (finished
    mutants keep their results; the tests are refreshed from the repository, and mutmut runs the
    stats of the new tests and reruns the survivors and "no tests" mutants of the functions they call).
    """
    if keep is None:
        with tempfile.TemporaryDirectory(prefix=f"bvi-mutmut-{module}-") as tmp:
            return _run_in(workspace(Path(tmp), module, tests), module, budget, out, children)
    work = keep / module
    if (work / "mutants").is_dir():
        refresh_tests(work, module)
    else:
        work.mkdir(parents=True, exist_ok=True)
        workspace(work, module, tests)
    return _run_in(work, module, budget, out, children)


def _run_in(work: Path, module: str, budget: float, out: Path, children: int = 1) -> dict:
    """``mutmut run`` in the copy `work` for at most `budget` s (`children` mutants at a time), then
    its results and survivors."""
    log = open(out / f"{module}.run.log", "w")
    proc = subprocess.Popen([sys.executable, "-m", "mutmut", "run", "--max-children", str(children)], cwd=work,
                            env=_env(work, module), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    t0 = time.monotonic()
    try:
        proc.wait(timeout=budget)
        finished = True
    except subprocess.TimeoutExpired:
        finished = False
    finally:                                   # also on Ctrl-C / SIGTERM: never leave mutmut running
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=30)
        log.close()
    seconds = time.monotonic() - t0
    return dict(summarise(work, module, out), finished=finished, seconds=seconds)


#: Mutant script: the diffs of the named mutants of one source file, in one process (``mutmut show``
#: per mutant costs seconds each under load).
_DIFFS = ("import sys; from pathlib import Path; from mutmut.mutation.diff_apply import get_diff_for_mutant\n"
          "for n in sys.argv[2:]: print('# ' + n); print(get_diff_for_mutant(n, path=Path(sys.argv[1]))); print()")


def summarise(work: Path, module: str, out: Path) -> dict:
    """Counts and survivors of the mutmut copy `work`, read from its ``mutants/*.meta`` files (so that a
    run stopped at any point is read as far as it got); the survivors' diffs go to
    ``<out>/<module>.survivors.txt`` (written before anything slow is asked of mutmut)."""
    from mutmut.stats import status_by_exit_code

    source = f"bvi_lib/{PATH[module]}.py"
    meta = json.loads((work / "mutants" / f"{source}.meta").read_text(encoding="utf-8"))
    status = {}
    for name, code in sorted(meta["exit_code_by_key"].items()):
        status.setdefault(status_by_exit_code[code], []).append(name)
    survivors = status.get("survived", [])
    (out / f"{module}.survivors.txt").write_text("\n".join(survivors) + "\n", encoding="utf-8")
    proc = subprocess.run([sys.executable, "-c", _DIFFS, source, *survivors], cwd=work, capture_output=True,
                          text=True, timeout=600, env=_env(work, module))
    diffs = proc.stdout if proc.returncode == 0 else proc.stdout + proc.stderr
    (out / f"{module}.survivors.txt").write_text(diffs, encoding="utf-8")
    return {"module": module, "status": status, "diffs": [diffs] if survivors else []}


#: The columns of ``--summary``'s table row (after the module and its number of mutants).
TABLE = ("killed", "survived", "timeout", "no tests", "not checked")


def _stop_on_sigterm(signum, frame):
    """SIGTERM (e.g. from ``timeout``) unwinds like Ctrl-C, so the running mutmut's process group is
    stopped and its temporary copy removed (the ``finally`` blocks of :func:`run_module`)."""
    raise KeyboardInterrupt(f"signal {signum}")


def main(argv=None) -> int:
    signal.signal(signal.SIGTERM, _stop_on_sigterm)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("modules", nargs="*", help=f"modules of the physics core: {', '.join(CORE)}")
    ap.add_argument("--budget", type=float, default=300.0, help="seconds of mutmut per module (default 300)")
    ap.add_argument("--children", type=int, default=1, help="mutants tested at a time (default 1: the machine "
                    "is shared; at most the number of cores)")
    ap.add_argument("--tests", nargs="*", help="test files to run instead of the module's default ones")
    ap.add_argument("--out", default=None, help="folder for the logs and survivors (default: a temporary one)")
    ap.add_argument("--work", default=None, help="keep each module's mutmut copy in WORK/<module> (outside the "
                    "repository) and resume an existing one")
    ap.add_argument("--summary", action="store_true", help="with --work: only read the kept copies (counts and "
                    "survivors as far as their runs got), run nothing")
    ap.add_argument("--list", action="store_true", help="list the modules and their default tests")
    args = ap.parse_args(argv)
    if args.list or not args.modules:
        for mod, tests in CORE.items():
            print(f"{mod:<11} {' '.join(tests)}")
        return 0
    unknown = [m for m in args.modules if m not in CORE]
    if unknown:
        ap.error(f"not in the physics core: {', '.join(unknown)} (choose from {', '.join(CORE)})")
    if not args.budget > 0:
        ap.error(f"--budget must be > 0 s, got {args.budget}")
    cores = os.cpu_count() or 1
    if not 1 <= args.children <= cores:
        ap.error(f"--children must be an integer in [1, {cores}] (the cores of this machine), got {args.children}")
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="bvi-mutmut-"))
    out = out.resolve()
    if out == ROOT or ROOT in out.parents:
        ap.error(f"--out must lie outside the repository {ROOT} (mutation runs never write the tree)")
    out.mkdir(parents=True, exist_ok=True)
    keep = Path(args.work).resolve() if args.work else None
    if keep is not None and (keep == ROOT or ROOT in keep.parents):
        ap.error(f"--work must lie outside the repository {ROOT}")
    if args.summary and keep is None:
        ap.error("--summary reads the copies kept by --work: give --work")
    for mod in args.modules:
        if args.summary:
            r = summarise(keep / mod, mod, out)
            print(f"| {mod} | {sum(len(v) for v in r['status'].values())} | "
                  + " | ".join(str(len(r["status"].get(k, []))) for k in TABLE) + " |")
        else:
            r = run_module(mod, args.tests or CORE[mod], args.budget, out, keep, args.children)
            counts = ", ".join(f"{len(v)} {k}" for k, v in sorted(r["status"].items()))
            print(f"{mod}: {counts or 'no mutants run'} in {r['seconds']:.0f} s"
                  f"{'' if r['finished'] else ' (budget reached: the rest not run)'}")
        for d in r["diffs"]:
            print(d)
    print(f"logs and survivors: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
