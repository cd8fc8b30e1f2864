"""Every name a Python file of the repository reads is bound somewhere in that file (or is a builtin).

A file-scoped version of pyflakes' "undefined name" check, written out so that it needs no extra
dependency: a name bound anywhere in the file (assignment, def, class, import, argument, except, for,
with, match) counts as defined.  It therefore misses scope errors, but it never raises a false alarm, and
it catches the defect it was written for: a refactor of tools/browser_panels.py dropped the line
``def _run(...)`` while ``run`` still called it, and only the slow browser test in CI found it.
"""
import ast
import builtins
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODULE_NAMES = {"__file__", "__name__", "__doc__", "__spec__", "__path__", "__package__", "__builtins__",
                "__loader__", "__dict__", "__annotations__"}


def undefined_names(source: str) -> list:
    """``[(name, line), ...]`` read in `source` but bound nowhere in it, sorted."""
    tree = ast.parse(source)
    bound = set(dir(builtins)) | MODULE_NAMES
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            bound.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            bound.update((a.asname or a.name).split(".")[0] for a in node.names)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, (ast.Store, ast.Del)):
            bound.add(node.id)
        elif isinstance(node, ast.arg):
            bound.add(node.arg)
        elif isinstance(node, ast.ExceptHandler) and node.name:
            bound.add(node.name)
        elif isinstance(node, (ast.Global, ast.Nonlocal)):
            bound.update(node.names)
        elif isinstance(node, (ast.MatchAs, ast.MatchStar)) and node.name:
            bound.add(node.name)
    return sorted({(n.id, n.lineno) for n in ast.walk(tree)
                   if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load) and n.id not in bound})


def test_the_check_finds_a_dropped_definition():
    """The check can fail: the browser tool's defect, rebuilt in three lines."""
    source = "def run(out):\n    return _run(out)\n"
    assert undefined_names(source) == [("_run", 2)]
    assert undefined_names(source + "def _run(out):\n    return out\n") == []


def test_every_python_file_binds_the_names_it_reads():
    files = subprocess.run(["git", "ls-files", "*.py"], cwd=ROOT, capture_output=True, text=True,
                           check=True, timeout=60).stdout.split()
    assert len(files) > 50
    bad = {f: u for f in files if (u := undefined_names((ROOT / f).read_text(encoding="utf-8")))}
    assert not bad, f"names read but never bound: {bad}"
