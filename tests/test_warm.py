"""Cold start: what ``import bvi_lib`` loads, and ``python3 -m bvi_lib warm`` (bvi_lib.solve.warm).

The reference for "nothing compiled twice" is numba's own accounting of each
kernel's disk cache (``dispatcher.stats``): after ``warm`` has run once, a new
process that runs crossings of other bridges, vehicles, roads and both schemes
must load every kernel from the cache (hits) and compile none (no misses).
Each case runs in a subprocess with an empty ``NUMBA_CACHE_DIR`` under
``tmp_path``, so the repository's own cache is neither used nor written.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import bvi_lib as bvi
from bvi_lib import warm as warm_mod

ROOT = Path(bvi.__file__).resolve().parents[1]


def _python(code, tmp_path, timeout=600):
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=timeout,
                          cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_import_loads_no_plotting_widgets_or_tables(tmp_path):
    """``import bvi_lib`` brings none of matplotlib, pandas, ipywidgets, IPython, tqdm, dask; the
    lazily imported names still resolve, and ``bvi_lib.sweep`` stays the function even after a
    module has imported the submodule of that name (which sets the package attribute)."""
    out = _python("import sys, json, bvi_lib as bvi\n"
                  "heavy = ['matplotlib', 'pandas', 'ipywidgets', 'IPython', 'tqdm', 'dask']\n"
                  "loaded = [m for m in heavy if m in sys.modules]\n"
                  "from bvi_lib.studies.thesis import studies\n"
                  "print(json.dumps({'loaded': loaded, 'sweep': callable(bvi.sweep) and bvi.sweep.__module__,\n"
                  "                  'half_car': type(bvi.thesis.half_car()).__name__,\n"
                  "                  'lazy': [bvi.thesis.chapter3_crossing.__name__, bvi.SweepResult.__name__,\n"
                  "                           bvi.plotting.__name__, bvi.identify.__name__]}))", tmp_path)
    got = json.loads(out)
    assert got["loaded"] == []
    assert got["sweep"] == "bvi_lib.infra.sweep"
    assert got["half_car"] == "HalfCar"
    assert got["lazy"] == ["chapter3_crossing", "SweepResult", "bvi_lib.infra.plotting", "bvi_lib.analysis.identify"]


def test_unknown_attribute_is_an_attribute_error():
    for module in (bvi, bvi.thesis):
        try:
            module.no_such_name
        except AttributeError as err:
            assert "no_such_name" in str(err)
        else:
            raise AssertionError(f"{module.__name__}.no_such_name did not raise AttributeError")


def test_after_warm_no_crossing_compiles(tmp_path):
    """``python3 -m bvi_lib warm`` into an empty cache compiles both kernels; a new process then
    runs other crossings (chapter-3 half car on a rough road, both schemes; a moving force; a
    two-vehicle convoy) with cache hits only and no compilation."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    first = subprocess.run([sys.executable, "-m", "bvi_lib", "warm"], env=env, capture_output=True, text=True,
                           timeout=900, cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    assert first.stdout.count("compiled and cached") == 3, first.stdout     # two kernels, the axle tables
    out = _python(
        "import json, warnings, bvi_lib as bvi\n"
        "from bvi_lib.solve.warm import KERNELS\n"
        "warnings.simplefilter('ignore')\n"
        "br = bvi.thesis.chapter3_bridge(settlement={0: 0.072})\n"
        "for scheme in ('coupled', 'iterative'):\n"
        "    bvi.simulate(br, bvi.thesis.half_car(), 30.0, dt=1e-3, scheme=scheme, road=bvi.RoadProfile('B', 36.0, seed=1))\n"
        "bvi.simulate(br, bvi.MovingForce(1e5), 30.0, dt=1e-3, n_modes=3)\n"
        "bvi.simulate(br, [bvi.thesis.half_car(), bvi.QuarterCar(1e3, 4e5)], 30.0, dt=1e-3)\n"
        "print(json.dumps({s: [sum(k.stats.cache_hits.values()), sum(k.stats.cache_misses.values())]\n"
        "                  for s, k in KERNELS.items()}))", tmp_path)
    got = json.loads(out)
    assert got == {"coupled": [1, 0], "iterative": [1, 0], "axle tables": [1, 0]}, got


def test_warm_twice_compiles_once():
    """A second warm in the same process finds both kernels loaded: compiled=False for both."""
    warm_mod.warm(verbose=False)
    report = warm_mod.warm(verbose=False)
    assert set(report) == {"coupled", "iterative", "axle tables", "seconds"}
    assert not any(report[name]["compiled"] for name in warm_mod.KERNELS)
