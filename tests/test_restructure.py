"""tools/restructure.py (issue 23): the rewriting rules on hand-written examples (each expected text
written out by hand here), and the refusal of a dirty or half-moved tree on a git copy in tmp_path.
The whole move is proven by running it on a copy of the tree and the quick tier there (the issue's
closing note); this file keeps the rules from drifting."""
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("restructure", ROOT / "tools" / "restructure.py")
rs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(rs)


def test_relative_names():
    assert rs.relative("bvi_lib.studies.thesis", "bvi_lib.infra.data_tables") == "...infra.data_tables"
    assert rs.relative("bvi_lib.studies.drive_by", "bvi_lib.studies.drive_by.features") == ".features"
    assert rs.relative("bvi_lib.app", "bvi_lib.studies.drive_by") == "..studies.drive_by"
    assert rs.relative("bvi_lib", "bvi_lib.model.bridge") == ".model.bridge"
    assert rs.relative("bvi_lib.model", "bvi_lib.model") == "."


def test_module_map():
    assert rs.map_module("bvi_lib.vehicles") == "bvi_lib.model.vehicles"
    assert rs.map_module("bvi_lib.thesis.params") == "bvi_lib.studies.thesis.params"
    assert rs.map_module("bvi_lib.tables") == "bvi_lib.infra.data_tables"
    assert rs.map_module("bvi_lib") == "bvi_lib"
    assert rs.map_module("numpy.linalg") == "numpy.linalg"


@pytest.mark.parametrize("text, expected", [
    ("from bvi_lib.simulate import axle_tables", "from bvi_lib.solve.simulate import axle_tables"),
    ("import bvi_lib.simulate as sim", "import bvi_lib.solve.simulate as sim"),
    ("see :func:`bvi_lib.simulate` and bvi_lib.sweep.", "see :func:`bvi_lib.simulate` and bvi_lib.sweep."),
    (":mod:`bvi_lib.sweep` is", ":mod:`bvi_lib.infra.sweep` is"),
    ('importlib.import_module("bvi_lib.sweep")', 'importlib.import_module("bvi_lib.infra.sweep")'),
    ("bvi_lib.simulate.check_time_step(x)", "bvi_lib.solve.simulate.check_time_step(x)"),
    ("from bvi_lib.thesis import half_car", "from bvi_lib.studies.thesis import half_car"),
    ("bvi_lib.road.RoadProfile, bvi_lib.road_record", "bvi_lib.model.road.RoadProfile, bvi_lib.model.road_record"),
    ("bvi.road.RoadProfile, my_bvi_lib.road", "bvi.road.RoadProfile, my_bvi_lib.road"),
    ("bvi_lib.model.road", "bvi_lib.model.road"),                             # idempotent
    ("see bvi_lib/vehicles.py and bvi_lib/thesis/", "see bvi_lib/model/vehicles.py and bvi_lib/studies/thesis/"),
    ('root / "bvi_lib" / "cache.py"', 'root / "bvi_lib" / "infra" / "cache.py"'),
    # API-reference links in Markdown (notebook cells, README): a module page and a page inside a package
    ("[`bvi.simulate`](../output/html/api/bvi_lib/simulate.html#simulate)",
     "[`bvi.simulate`](../output/html/api/bvi_lib/solve/simulate.html#simulate)"),
    ("([`THESIS_S1`](../output/html/api/bvi_lib/thesis/params.html#THESIS_S1))",
     "([`THESIS_S1`](../output/html/api/bvi_lib/studies/thesis/params.html#THESIS_S1))"),
    ("`../output/html/api/bvi_lib/<module>.html#<name>`", "`../output/html/api/bvi_lib/<module>.html#<name>`"),
    ("api/bvi_lib.html api/bvi_lib/solve/simulate.html", "api/bvi_lib.html api/bvi_lib/solve/simulate.html"),
    ("myapi/bvi_lib/simulate.html", "myapi/bvi_lib/simulate.html"),
])
def test_names_and_paths(text, expected):
    assert rs.rewrite_names(text)[0] == expected


def test_relative_imports_of_a_moved_module(tmp_path):
    """A flat-tree module with a module-level, a parenthesized and a function-level import, and a
    `from . import` of modules that go to two layers."""
    pkg = tmp_path / "bvi_lib"
    (pkg / "thesis").mkdir(parents=True)
    for name in ("__init__", "checks", "cluster", "warm", "simulate", "bridge"):
        (pkg / f"{name}.py").write_text("")
    (pkg / "thesis" / "__init__.py").write_text("")
    (pkg / "thesis" / "params.py").write_text("")
    src = ("from ..checks import check_real\n"
           "from ..bridge import (Bridge,\n"
           "                      Prestress)\n"
           "from . import params\n"
           "def f():\n"
           "    from .. import cluster, warm as w\n")
    path = pkg / "thesis" / "studies.py"
    path.write_text(src)
    got, changes = rs.rewrite_relative_imports(tmp_path, path, src, "bvi_lib.studies.thesis")
    assert got == ("from ...infra.checks import check_real\n"
                   "from ...model.bridge import (Bridge,\n"
                   "                             Prestress)\n"
                   "from . import params\n"
                   "def f():\n"
                   "    from ...infra import cluster\n"
                   "    from ...solve import warm as w\n")
    assert len(changes) == 4


def test_file_depth():
    got, _ = rs.rewrite_file_depth('DATA = Path(__file__).resolve().parent.parent / "data"', 1)
    assert got == 'DATA = Path(__file__).resolve().parents[2] / "data"'
    got, _ = rs.rewrite_file_depth("P = Path(__file__).resolve().parent", 1)
    assert got == "P = Path(__file__).resolve().parents[1]"
    # the indexed form (a module inside a moved subpackage): it once became "parents[1]s[2]"
    got, _ = rs.rewrite_file_depth('T = Path(__file__).resolve().parents[2] / "data"', 1)
    assert got == 'T = Path(__file__).resolve().parents[3] / "data"'


def _git(cwd, *args):
    subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True)


def test_refuses_a_dirty_tree_and_a_module_it_does_not_know(tmp_path):
    """On a git clone of this checkout in tmp_path: an untracked change is refused, so is a module
    that MAPPING does not place; neither run changes a file (independent check: git status)."""
    clone = tmp_path / "c"
    _git(tmp_path, "clone", "-q", str(ROOT), str(clone))
    if not (clone / "bvi_lib" / "vehicles.py").is_file():
        pytest.skip("the committed tree is layered already")
    (clone / "bvi_lib" / "brand_new.py").write_text('"""a module added by a merge"""\n')
    run = subprocess.run([sys.executable, "tools/restructure.py"], cwd=clone, capture_output=True, text=True, timeout=120)
    assert run.returncode != 0 and "modules not in MAPPING: ['brand_new']" in run.stderr
    (clone / "bvi_lib" / "brand_new.py").unlink()
    (clone / "README.md").write_text("changed\n")
    run = subprocess.run([sys.executable, "tools/restructure.py"], cwd=clone, capture_output=True, text=True, timeout=120)
    assert run.returncode != 0 and "not clean" in run.stderr
    status = subprocess.run(["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True).stdout
    assert status.strip() == "M README.md"


def test_api_links_in_a_notebooks_markdown_cell():
    """The lead fixed these links by hand after the first run (commit dfd558f): a Markdown cell's
    API links and dotted names are rewritten, a code cell's source too, outputs are untouched
    (expected texts written out by hand)."""
    import json
    nb = {"cells": [
        {"cell_type": "markdown", "metadata": {}, "source": [
            "| $w_0$ | camber | [`bvi.prestress_camber`](../output/html/api/bvi_lib/statics.html#prestress_camber) |\n",
            "see [`bvi_lib.thesis.params.THESIS_S1`](../output/html/api/bvi_lib/thesis/params.html#THESIS_S1)"]},
        {"cell_type": "code", "metadata": {}, "execution_count": 1, "source": ["import bvi_lib.road as r"],
         "outputs": [{"output_type": "stream", "name": "stdout", "text": ["api/bvi_lib/road.html\n"]}]}],
        "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    got, changes = rs.rewrite_notebook(json.dumps(nb, indent=1))
    cells = json.loads(got)["cells"]
    assert cells[0]["source"] == [
        "| $w_0$ | camber | [`bvi.prestress_camber`](../output/html/api/bvi_lib/model/statics.html#prestress_camber) |\n",
        "see [`bvi_lib.studies.thesis.params.THESIS_S1`](../output/html/api/bvi_lib/studies/thesis/params.html#THESIS_S1)"]
    assert cells[1]["source"] == ["import bvi_lib.model.road as r"]
    assert cells[1]["outputs"][0]["text"] == ["api/bvi_lib/road.html\n"]
    assert len(changes) == 4
