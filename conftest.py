"""Test-session settings shared by the unit tests and nbval (the notebook kernels inherit
this environment): quiet progress bars, and static panels (bvi_lib.infra.panels), so that no
widget is created while nbval executes the notebooks.

Tests never write the repository tree (issue 21.3): nbval's kernels start in a folder outside
it (``nbval_kernel_dir``), so the notebooks' ``../output/figures`` and ``../output/cache`` lie
there, not in the repository's ``output/``.  The folder is kept between sessions (under
``$XDG_CACHE_HOME`` or ``~/.cache``, one per checkout) so the notebooks' caches -- keyed on code
and parameters, self-healing -- are reused as they were in ``output/cache``; ``BVI_NBVAL_DIR``
chooses another.

The quick tier (README): ``python3 -m pytest -m "not slow"`` deselects the tests marked
``slow`` and every notebook (nbval items are marked ``slow`` here).
"""
import hashlib
import os
from pathlib import Path

import pytest

os.environ.setdefault("BVI_QUIET", "1")
os.environ["BVI_PANELS"] = "static"
# BVI_DASK_SCHEDULER is left alone here, so the notebook kernels nbval starts run their long sweeps
# (notebook 04's likelihood tables and calibrations) on a local cluster as a user's would; the unit
# tests run theirs serially (tests/conftest.py).

ROOT = Path(__file__).resolve().parent


def nbval_kernel_dir() -> Path:
    """Where nbval's kernels start: ``<base>/notebooks`` with `base` from ``BVI_NBVAL_DIR`` or
    ``~/.cache/bvi-lab/nbval-<hash of this checkout's path>`` (never inside the repository)."""
    base = os.environ.get("BVI_NBVAL_DIR")
    if not base:
        cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
        base = cache / "bvi-lab" / f"nbval-{hashlib.sha256(str(ROOT).encode()).hexdigest()[:12]}"
    base = Path(base).resolve()
    if base == ROOT or ROOT in base.parents:
        raise ValueError(f"BVI_NBVAL_DIR must lie outside the repository {ROOT}, got {base}")
    (base / "notebooks").mkdir(parents=True, exist_ok=True)
    return base / "notebooks"


def pytest_configure(config):
    opt = config.option
    if getattr(opt, "nbval", False) or getattr(opt, "nbval_lax", False):
        import nbval.plugin

        kernel_dir = str(nbval_kernel_dir())
        started = nbval.plugin.RunningKernel

        class KernelOutsideTheTree(started):
            """nbval's kernel (nbval 0.11 starts it in the notebook's folder), started in `kernel_dir`."""

            def __init__(self, kernel_name, cwd=None, startup_timeout=60):
                super().__init__(kernel_name, cwd=kernel_dir, startup_timeout=startup_timeout)

        nbval.plugin.RunningKernel = KernelOutsideTheTree


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Mark every notebook cell (nbval) ``slow``: the quick tier runs the unit tests only."""
    for item in items:
        if item.path.suffix == ".ipynb":
            item.add_marker(pytest.mark.slow)
