"""Tests use bvi_lib's public names only (issue 23): no ``from bvi_lib... import _x``, no
``import bvi_lib._x``, no ``obj._x`` attribute (dunder names such as ``__file__`` are public).

An AST scan of every test module.  Attributes of objects that are not bvi_lib's cannot be told
apart by the AST, so a ``._x`` attribute fails wherever it appears; a test that needs a private
name of another library lists it in :data:`ALLOWED` with its reason.
"""
import ast
import re
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent

#: (test module, private name) -> why the test may use it.
ALLOWED = {
    ("test_sweep_dask.py", "_exit"): "os._exit kills a Dask worker mid-task (the documented way to die "
                                     "without cleanup), not a bvi_lib name",
}


def private(name: str) -> bool:
    """``_x`` but not ``__x__`` (dunder names are public protocol) nor ``_repr_*_`` (IPython's
    display protocol, e.g. ``_repr_html_``)."""
    if (name.startswith("__") and name.endswith("__")) or re.fullmatch(r"_repr_[a-z]+_", name):
        return False
    return name.startswith("_")


def private_uses(tree: ast.AST):
    """Yield ``(name, line)`` for each private bvi_lib import and each private attribute access."""
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "bvi_lib":
            for parts in [node.module.split(".")] + [[a.name] for a in node.names]:
                for p in parts:
                    if private(p):
                        yield p, node.lineno
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "bvi_lib":
                    for p in a.name.split("."):
                        if private(p):
                            yield p, node.lineno
        elif isinstance(node, ast.Attribute) and private(node.attr):
            yield node.attr, node.lineno


def test_tests_use_public_names_only():
    """No test module reaches into a private name (allow-list with reasons above)."""
    found = {}
    for f in sorted(TESTS.glob("*.py")):
        for name, line in private_uses(ast.parse(f.read_text(encoding="utf-8"))):
            if (f.name, name) not in ALLOWED:
                found.setdefault(f"{f.name}: {name}", []).append(line)
    assert not found, f"tests using private names (use or make a documented public API): {found}"


@pytest.mark.parametrize("source, expected", [
    ("from bvi_lib.infra.panels import _encode\n", {"_encode"}),
    ("import bvi_lib._x\n", {"_x"}),
    ("panel._widgets['a'].value = 1\n", {"_widgets"}),
    ("from bvi_lib import panels\nx = panels.__file__\ny = obj.widget()\n", set()),
    ("from os import _exit\n", set()),
    ("html = hint._repr_html_()\n", set()),
    ("from bvi_lib.model import statics\nstatics._KH = 1\n", {"_KH"}),
])
def test_scanner_finds_private_uses(source, expected):
    """The scanner itself finds a private import and a private attribute, and passes dunders and
    public names, so the main test cannot pass by seeing nothing."""
    assert {n for n, _ in private_uses(ast.parse(source))} == expected
