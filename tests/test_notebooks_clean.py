"""Stored notebooks stay clean: no widget state or widget views (they show "model not
found" when reopened), no tracebacks, a literal parameters cell, and outputs to check."""
import ast
from pathlib import Path

import nbformat
import pytest

from bvi_lib.app.reproduce import strip_widgets

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_stored_notebook_is_clean(path):
    text = path.read_text(encoding="utf-8")
    assert "application/vnd.jupyter.widget" not in text, "widget state or widget view stored"
    nb = nbformat.read(str(path), as_version=4)
    assert "widgets" not in nb.metadata
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert outputs, "no stored outputs: nbval would check nothing"
    assert not [o for o in outputs if o.output_type == "error"], "a stored traceback"
    params = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    assert len(params) == 1, "exactly one papermill parameters cell"
    for node in ast.parse(params[0].source).body:          # literals only
        assert isinstance(node, ast.Assign), ast.dump(node)
        ast.literal_eval(node.value)


def test_strip_widgets_removes_state_and_views_keeps_fallbacks():
    nb = nbformat.v4.new_notebook()
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}}}
    cell = nbformat.v4.new_code_cell("panel")
    cell.outputs = [nbformat.v4.new_output("execute_result", data={
        "application/vnd.jupyter.widget-view+json": {"model_id": "x"}, "text/plain": "VBox()"}, execution_count=1),
        nbformat.v4.new_output("display_data", data={"application/vnd.jupyter.widget-view+json": {"model_id": "y"}})]
    nb.cells = [cell]
    strip_widgets(nb)
    assert "widgets" not in nb.metadata
    assert [o.data for o in nb.cells[0].outputs] == [{"text/plain": "VBox()"}]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_scaffolding_out_of_view_and_exercises_unanswered(path):
    """nbval markers live in cell tags, not in the students' code; the chapter notebooks store every
    exercise unanswered (no hint shown), the solutions notebook every check right."""
    nb = nbformat.read(str(path), as_version=4)
    for c in nb.cells:
        assert "NBVAL_" not in c.source, c.source[:80]
        assert "papermill" not in c.source.lower() and "nbval" not in c.source.lower(), c.source[:80]   # tool names: not for students
    checks = [c for c in nb.cells if c.cell_type == "code" and "exercises.check_" in c.source]
    for c in checks:
        assert "nbval-check-output" in c.metadata.get("tags", [])
        text = "".join(o.get("data", {}).get("text/plain", "") for o in c.outputs if o.output_type == "execute_result")
        assert "Hint" not in text
        assert text.startswith("✔ right" if path.stem == "solutions" else "… no answer yet"), text[:80]
