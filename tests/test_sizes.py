"""Size limits of issue 23: no module of bvi_lib over :data:`MAX_MODULE_LINES` lines, no function
(or method) over :data:`MAX_FUNCTION_LINES` lines, docstring included, outside the compiled kernels.

A function is measured from its ``def`` line to its last line (``ast`` ``lineno`` .. ``end_lineno``;
decorators not counted), so a long docstring counts: split the function, or say less.  Compiled
numba kernels (decorated with ``njit``/``jit``, or listed in :data:`KERNELS` with a reason) are
exempt: inlining the step into the loop is what makes them fast, and they call named step functions.
The self-tests plant a long function and a long module in tmp_path and check the scanner finds them.
"""
import ast
from pathlib import Path

import pytest

import bvi_lib

PACKAGE = Path(bvi_lib.__file__).resolve().parent
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60

#: Compiled kernels not recognised by their decorator: (module relative to bvi_lib/, qualified name) -> reason.
KERNELS: dict = {}

#: Modules exempt from both limits, each with its reason.  An entry that no longer
#: exceeds a limit fails test_allow_list_is_not_stale, so the list cannot silently excuse a module.
BEING_SPLIT = {
    # the compiled kernels, their named steps and their compiler pass (924 lines): numba's disk cache keys a
    # kernel on its own file only, so a step function or the pass moved to another file could change without
    # the cached kernel noticing (issue 23; newmark's module docstring)
    "solve/newmark.py",
}


def is_kernel(node) -> bool:
    """True for a function decorated with numba's ``njit``/``jit`` (``@njit``, ``@numba.njit(cache=True)``)."""
    for dec in node.decorator_list:
        target = dec.func if isinstance(dec, ast.Call) else dec
        name = target.attr if isinstance(target, ast.Attribute) else getattr(target, "id", "")
        if name in ("njit", "jit"):
            return True
    return False


def long_functions(source: str, limit: int = MAX_FUNCTION_LINES) -> list:
    """``[(qualified name, lines), ...]`` of the functions of `source` longer than `limit` lines,
    compiled kernels (:func:`is_kernel`) left out."""
    found = []

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                name = prefix + child.name
                n = child.end_lineno - child.lineno + 1
                if n > limit and not is_kernel(child):
                    found.append((name, n))
                visit(child, name + ".")
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")
            else:
                visit(child, prefix)

    visit(ast.parse(source), "")
    return found


def scan(package: Path = PACKAGE) -> dict:
    """{module path relative to `package`: (lines if over the module limit else None, long functions)}
    of every module that breaks a limit."""
    out = {}
    for f in sorted(package.rglob("*.py")):
        rel = f.relative_to(package).as_posix()
        source = f.read_text(encoding="utf-8")
        n = len(source.splitlines())
        longs = [(q, k) for q, k in long_functions(source) if (rel, q) not in KERNELS]
        if n > MAX_MODULE_LINES or longs:
            out[rel] = (n if n > MAX_MODULE_LINES else None, longs)
    return out


def test_modules_and_functions_are_small():
    """Every module <= 400 lines and every function <= 60 lines (issue 23), except BEING_SPLIT."""
    over = {k: v for k, v in scan().items() if k not in BEING_SPLIT}
    assert not over, ("over the size limits (module lines, [(function, lines)]): split by concept, re-export "
                      f"the public names from the old module: {over}")


def test_allow_list_is_not_stale():
    """Each module of BEING_SPLIT exists and still breaks a limit, and each KERNELS entry exists."""
    over = scan()
    stale = sorted(m for m in BEING_SPLIT if m not in over)
    assert not stale, f"BEING_SPLIT lists modules within the limits now (remove them): {stale}"
    for (rel, qual), reason in KERNELS.items():
        assert reason and (PACKAGE / rel).is_file(), (rel, qual)


def test_the_scanner_finds_a_planted_long_function_and_module(tmp_path):
    """Self-test: a 61-line function is found (a 60-line one and an equally long njit kernel are not),
    also as a method; a 401-line module is found, a 400-line one is not."""
    def function(name, n_lines, decorator=""):
        body = "".join(f"    x{i} = {i}\n" for i in range(n_lines - 2))
        return f"{decorator}def {name}():\n{body}    return 0\n"

    src = function("long", 61) + function("fits", 60) + function("kernel", 90, "@njit(cache=True)\n") \
        + "class C:\n" + "".join("    " + line + "\n" for line in function("method", 61).splitlines())
    assert long_functions(src) == [("long", 61), ("C.method", 61)]
    assert long_functions(function("k", 80, "@numba.jit\n")) == []
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "big.py").write_text("x = 1\n" * 401)
    (pkg / "ok.py").write_text("x = 1\n" * 400)
    (pkg / "f.py").write_text(function("g", 70))
    assert scan(pkg) == {"big.py": (401, []), "f.py": (None, [("g", 70)])}


@pytest.mark.parametrize("module", sorted(BEING_SPLIT))
def test_allow_listed_modules_exist(module):
    assert (PACKAGE / module).is_file(), f"{module} is not a module of bvi_lib (fix BEING_SPLIT)"
