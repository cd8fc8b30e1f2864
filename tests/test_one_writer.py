"""Every file bvi_lib writes goes through :func:`bvi_lib.infra.cache.write_atomic` (issue 23).

An AST scan of every module of the package: a call that writes, copies or moves a file
(``write_text``, ``write_bytes``, ``open(..., "w"/"a"/"x"/"+")``, ``os.open``, ``savefig``,
``np.savez``, ``json.dump``, ``nbformat.write``, ``shutil.copy*``, ``os.replace``, ``.rename``,
``os.pwrite``, ``.tofile``, ``.to_csv``...) is allowed only inside a call of ``write_atomic`` /
``save_atomic`` (the lambda that fills its temporary file) or at a place of :data:`ALLOWED`, each
with the reason why it is not an atomic whole-file write.  A new writer elsewhere fails this test.
"""
import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "bvi_lib"

#: Names of calls that write a file (attribute or bare name).
WRITERS = {"write_text", "write_bytes", "savefig", "savez", "savez_compressed", "save", "dump",
           "tofile", "to_csv", "to_json", "to_parquet", "to_pickle", "pwrite", "fdopen", "mkstemp",
           "imwrite", "imsave"}
#: ``shutil.<name>`` calls that copy or move files (``dict.copy`` and the like are not meant).
SHUTIL = {"copy", "copy2", "copyfile", "copytree", "move"}
#: Moves: ``os.<name>(...)``, or ``path.<name>(target)`` with one argument (``Path.rename``);
#: ``str.replace(a, b)``, ``dataclasses.replace(x, k=v)`` and ``DataFrame.rename(columns=...)`` differ.
MOVES = {"replace", "rename"}
#: Wrappers whose arguments may write (into the temporary file they hand over).
ATOMIC = {"write_atomic", "save_atomic"}

#: (module path under bvi_lib, enclosing function, call name) -> why it is not write_atomic.
ALLOWED = {
    ("infra/cache.py", "write_atomic", "mkstemp"): "the atomic writer itself: its temporary file",
    ("infra/cache.py", "write_atomic", "fdopen"): "the atomic writer itself: fills its temporary file",
    ("infra/cache.py", "write_atomic", "replace"): "the atomic writer itself: the rename over the target",
    ("infra/lock.py", "_try_lock", "os.open"): "the lock file: flock holds an inode, a rename would "
                                              "replace it and let two holders in",
    ("infra/lock.py", "folder_lock", "pwrite"): "the holder's note inside the flocked lock file (same inode)",
    ("infra/sweep_store.py", "ChunkStore.quarantine", "replace"): "moves an unreadable chunk aside (a rename, "
                                                            "no bytes written)",
    ("infra/sweep.py", "_execute", "save"): "ChunkStore.save, which writes through write_atomic",
    ("infra/panels.py", "encode_png", "save"): "PIL writes into an in-memory BytesIO, not a file",
    ("app/report.py", "_append_item", "open"): "append of one JSON line to the items file that several notebook "
                                         "kernels share; one O_APPEND write is atomic, a rewrite would lose items",
    ("app/bench_solver.py", "cold_start_section", "copytree"): "a scratch copy of the package in a TemporaryDirectory",
    ("present/webpages.py", "copy_assets", "copytree"): "MathJax copied into a temporary folder that is "
                                                        "then renamed into place (a folder-level atomic write)",
    ("present/webpages.py", "copy_assets", "rename"): "the folder-level rename of that temporary MathJax copy",
}


def call_name(func) -> str:
    """``os.open`` for ``os.open(...)``, ``savefig`` for ``fig.savefig(...)``, ``open`` for ``open(...)``."""
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        if isinstance(func.value, ast.Name) and func.value.id == "os" and func.attr == "open":
            return "os.open"
        return func.attr
    return ""


def receiver(func) -> str:
    """``shutil`` for ``shutil.copy(...)``; "" when the call is not ``name.attr(...)``."""
    return func.value.id if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) else ""


def writes(node: ast.Call) -> bool:
    """Whether the call writes, copies or moves a file."""
    name, owner = call_name(node.func), receiver(node.func)
    if name in WRITERS or name == "os.open":
        return True
    if name == "open":
        return opens_for_writing(node)
    if name == "write":
        return owner in ("nbformat", "json", "os")
    if name in SHUTIL:
        return owner == "shutil"
    if name in MOVES and isinstance(node.func, ast.Attribute):
        return owner == "os" or (len(node.args) == 1 and not node.keywords
                                 and not isinstance(node.args[0], ast.Constant))
    return False


def opens_for_writing(node: ast.Call) -> bool:
    """``open(path, mode)`` / ``path.open(mode)`` with a mode that writes (w, a, x or +)."""
    args = node.args[1:] if isinstance(node.func, ast.Name) else node.args[:1]
    modes = [a for a in args[:1]] + [k.value for k in node.keywords if k.arg == "mode"]
    return any(isinstance(m, ast.Constant) and isinstance(m.value, str) and set(m.value) & set("wax+")
               for m in modes)


def writers(tree: ast.AST):
    """Yield ``(enclosing function, call name, line)`` of each writing call outside an atomic wrapper."""

    def visit(node, where, inside_atomic):
        if isinstance(node, ast.ClassDef) and not where:
            where = node.name + "."                    # methods are named Class.method
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and (not where or where.endswith(".")):
            where += node.name                         # a nested function counts as its enclosing one
        if isinstance(node, ast.Call):
            name = call_name(node.func)
            if name in ATOMIC:
                inside_atomic = True
            elif not inside_atomic and writes(node):
                yield where, name, node.lineno
        for child in ast.iter_child_nodes(node):
            yield from visit(child, where, inside_atomic)

    yield from visit(tree, "", False)


def scan() -> dict:
    found = {}
    for f in sorted(PACKAGE.rglob("*.py")):
        rel = f.relative_to(PACKAGE).as_posix()
        for where, name, line in writers(ast.parse(f.read_text(encoding="utf-8"))):
            found.setdefault((rel, where, name), []).append(line)
    return found


def test_no_writer_outside_write_atomic():
    """The package's only file writers are write_atomic and the allow-listed places (reasons above)."""
    extra = {k: v for k, v in scan().items() if k not in ALLOWED}
    assert not extra, ("files written without bvi_lib.infra.cache.write_atomic (use it, or allow-list "
                       f"the place with a reason): {extra}")


def test_allow_list_is_not_stale():
    """Each allow-listed place still exists, so the list cannot silently excuse a later writer."""
    stale = set(ALLOWED) - set(scan())
    assert not stale, f"allow-listed writers no longer in the code (remove them): {stale}"


@pytest.mark.parametrize("source, expected", [
    ("def f(p):\n    p.write_text('x')\n", {("f", "write_text")}),
    ("def f(p):\n    open(p, 'a').write('x')\n", {("f", "open")}),
    ("def f(p):\n    open(p).read()\n", set()),
    ("def f(p):\n    write_atomic(p, lambda fh: fig.savefig(fh))\n", set()),
    ("def f(p, q):\n    shutil.copyfile(p, q)\n    p.rename(q)\n    s.replace('a', 'b')\n", {("f", "copyfile"), ("f", "rename")}),
    ("class C:\n    def g(self, p):\n        json.dump({}, p)\n", {("C.g", "dump")}),
])
def test_scanner_finds_writers(source, expected):
    """The scanner itself: a write_text / open('a') / json.dump is found (with its function), a read
    or a savefig inside write_atomic is not -- the main test cannot pass by seeing nothing."""
    assert {(w, n) for w, n, _ in writers(ast.parse(source))} == expected
