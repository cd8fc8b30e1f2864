"""Issue 23: move the modules of bvi_lib into layer folders, and rewrite everything that names them.

Usage (from anywhere; it works on the git checkout it lies in, or on ``--root``)::

    python3 tools/restructure.py            # refuses a dirty tree; moves, rewrites, stages (git add)
    python3 tools/restructure.py --dry-run  # prints the plan, changes nothing
    python3 tools/restructure.py --commit   # also commits the result

then ``python3 -m bvi_lib warm`` (the kernels' numba cache lies next to their new source files),
the quick tier and a reproduce.  Running it again on the restructured tree does nothing
("already applied").  After a failed run: ``git reset --hard && git clean -fd`` and start again.

What it does (the layers are documented in tests/test_layers.py, which enforces them):

1. ``git mv`` every module of :data:`MAPPING` (old name -> layer/new name) and the subpackages
   ``thesis/`` and ``drive_by/`` to ``studies/``; writes each layer's ``__init__.py``;
2. rewrites the relative imports inside bvi_lib (from the AST: every ``from .x import`` at any depth,
   computed from the file's old and new place), ``from . import a, b`` split by target package;
3. rewrites the absolute names ``bvi_lib.<old>`` (``import``/``from`` statements, dotted uses,
   ``:mod:`` roles, docstrings), paths ``bvi_lib/<old>.py`` and API-reference links
   ``api/bvi_lib/<old>.html`` (:data:`API_RE`) in bvi_lib/, tests/, tools/,
   README.md, data/README.md, conftest.py and the notebooks' *source* cells (outputs untouched);
   ``bvi_lib.simulate``/``bvi_lib.sweep`` only where they name the module (the facade's
   functions keep their names);
4. fixes what locates files by ``__file__`` (``Path(__file__).resolve().parent...`` in every moved
   module gets the extra levels; the tests' and tools' few known spots by explicit patches);
5. the facade: ``bvi_lib/moved.py``'s :data:`MOVED` table (every old path -> new), the facade's
   lazy names, pyproject's package list, the README's module table (grouped by layer);
6. prints every step; stages everything with ``git add -A``.
"""
from __future__ import annotations

import argparse
import ast
import json
import re
import subprocess
import sys
import textwrap
from pathlib import Path

#: The layers, bottom up, with the one-line description their ``__init__.py`` and the README get.
LAYERS = {
    "infra": "infrastructure that knows no physics: input checks, the disk cache, locks, sweeps and the "
             "Dask cluster, the plot style, the live-panel toolkit, reading data/",
    "model": "the physical model: bridge, finite elements, admissible functions, modes, statics, "
             "effective rigidity, vehicles, roads",
    "solve": "solving a crossing: Hermite tables, the Newmark kernels, precomputation, simulate and its "
             "result, the metrics of a response, forced response, independent references, the kernels' warm-up",
    "analysis": "reading responses: the contact point, the spectral identification",
    "studies": "the studies: the thesis (thesis/) and drive-by identification (drive_by/)",
    "present": "presenting: the notebooks' exercises, the web pages, the API reference",
    "app": "the application: reproduce (the runner), the report, the bench, serving the dashboard",
}

#: Module of the flat tree (relative to bvi_lib, dotted) -> its new place.  Subpackages move whole.
MAPPING = {
    # infra
    "checks": "infra.checks",
    "cache": "infra.cache",
    "lock": "infra.lock",
    "cluster": "infra.cluster",
    "sweep": "infra.sweep",
    "plotting": "infra.plotting",
    "panels": "infra.panels",
    "tables": "infra.data_tables",        # reads data/*.csv; no longer a namesake of thesis/tables.py
    # model
    "bridge": "model.bridge",
    "fe": "model.fe",
    "admissible": "model.admissible",
    "modal": "model.modal",
    "statics": "model.statics",
    "rigidity": "model.rigidity",
    "vehicles": "model.vehicles",
    "road": "model.road",
    "road_features": "model.road_features",
    "road_record": "model.road_record",
    # solve
    "hermite": "solve.hermite",
    "newmark": "solve.newmark",
    "precompute": "solve.precompute",
    "simulate": "solve.simulate",
    "metrics": "solve.metrics",           # simulate's result uses impact_factor/static_response
    "forced": "solve.forced",
    "reference": "solve.reference",
    "warm": "solve.warm",
    # analysis
    "contact": "analysis.contact",
    "identify": "analysis.identify",
    # studies (packages)
    "thesis": "studies.thesis",
    "drive_by": "studies.drive_by",
    # present
    "exercises": "present.exercises",
    "webpages": "present.webpages",
    "api": "present.api",                 # the API reference (pdoc); its templates stay in bvi_lib/api_templates
    # app
    "reproduce": "app.reproduce",
    "report": "app.report",
    "bench": "app.bench",
    "serve": "app.serve",
}

#: Modules that stay at the top of bvi_lib (outside the layers).
ROOT_MODULES = ("__init__", "__main__", "moved")

#: Folders of package data that stay at the top of bvi_lib (pyproject's package-data names them there).
ROOT_DATA = ("api_templates",)

#: Names of the facade that are functions, though an old module has the same name.
FACADE_FUNCTIONS = ("simulate", "sweep")

#: Files whose old names are meant: the alias table and the tests of old paths (and this script).
KEEP_OLD_NAMES = ("bvi_lib/moved.py", "tests/test_layers.py", "tests/test_restructure.py", "tools/restructure.py")

PKG = "bvi_lib"


def say(msg: str) -> None:
    print(msg, flush=True)


def git(root: Path, *args: str, check: bool = True) -> str:
    run = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True)
    if check and run.returncode != 0:
        raise SystemExit(f"git {' '.join(args)} failed: {run.stderr.strip()}")
    return run.stdout


# -- the plan ---------------------------------------------------------------------------------

#: The subpackages of the flat tree (they move whole).
PACKAGES = ("thesis", "drive_by")


def old_path(root: Path, old: str) -> Path:
    """The file or package folder of flat-tree module `old`."""
    base = root / PKG / Path(*old.split("."))
    return base if old in PACKAGES else base.with_suffix(".py")


def new_path(root: Path, old: str) -> Path:
    base = root / PKG / Path(*MAPPING[old].split("."))
    return base if old in PACKAGES else base.with_suffix(".py")


def map_module(name: str) -> str:
    """Absolute dotted name in the flat tree -> in the layered tree (unchanged if not moved)."""
    parts = name.split(".")
    if parts[0] != PKG or len(parts) == 1:
        return name
    for i in range(len(parts), 1, -1):
        head = ".".join(parts[1:i])
        if head in MAPPING:
            return ".".join([PKG, *MAPPING[head].split("."), *parts[i:]])
    return name


def module_of(root: Path, path: Path) -> tuple:
    """(dotted module name, its package) of a .py file below bvi_lib/."""
    rel = path.relative_to(root).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
        return ".".join(parts), ".".join(parts)
    return ".".join(parts), ".".join(parts[:-1])


def is_old_module(root: Path, name: str) -> bool:
    """`name` is a module or package of the flat tree (not an attribute)."""
    rel = Path(*name.split("."))
    return (root / rel).with_suffix(".py").is_file() or (root / rel / "__init__.py").is_file()


def relative(from_package: str, target: str) -> str:
    """The relative module text (``..solve.simulate``) that names `target` from `from_package`."""
    a, b = from_package.split("."), target.split(".")
    n = 0
    while n < min(len(a), len(b)) and a[n] == b[n]:
        n += 1
    return "." * (len(a) - n + 1) + ".".join(b[n:])


# -- 2. relative imports inside bvi_lib -------------------------------------------------------

def rewrite_relative_imports(root: Path, path: Path, text: str, new_package: str) -> tuple:
    """`text` (the source of flat-tree file `path`) with every relative import pointing at the new
    place of its target, as seen from `new_package`; and the list of changes."""
    _, old_package = module_of(root, path)
    lines = text.splitlines(keepends=True)
    edits = []                                                  # (line index, col, old text, new text)
    for node in ast.walk(ast.parse(text)):
        if not (isinstance(node, ast.ImportFrom) and node.level):
            continue
        base_parts = old_package.split(".")[:len(old_package.split(".")) - node.level + 1]
        base = ".".join(base_parts + ([node.module] if node.module else []))
        src_module = "." * node.level + (node.module or "")
        line = lines[node.lineno - 1]
        m = re.compile(r"from\s+(" + re.escape(src_module) + r")\s+import\s+").match(line, node.col_offset)
        if m is None:
            raise SystemExit(f"{path}:{node.lineno}: cannot find 'from {src_module} import' in {line!r}")
        names = node.names
        # `from <base> import a, b`: a name that is itself a module goes where that module goes
        targets = {}
        for a in names:
            full = f"{base}.{a.name}"
            if is_old_module(root, full):
                new_full = map_module(full)
                targets.setdefault(new_full.rpartition(".")[0], []).append((a, new_full.rpartition(".")[2]))
            else:
                targets.setdefault(map_module(base), []).append((a, a.name))
        if len(targets) == 1:
            (new_base, group), = targets.items()
            renamed = [(a, n) for a, n in group if n != a.name]
            new_text = relative(new_package, new_base)
            if renamed:                                         # e.g. `from . import tables` (renamed module)
                if node.lineno != node.end_lineno:
                    raise SystemExit(f"{path}:{node.lineno}: multi-line import of a renamed module")
                body = ", ".join(f"{n} as {a.asname or a.name}" if n != a.name else
                                 (f"{n} as {a.asname}" if a.asname else n) for a, n in group)
                end = node.end_col_offset
                edits.append((node.lineno - 1, m.start(), line[m.start():end], f"from {new_text} import {body}"))
            elif new_text != src_module:
                edits.append((node.lineno - 1, m.start(1), src_module, new_text))
                # continuation lines aligned after the opening parenthesis move with it
                paren = line.find("(", m.end(1))
                delta = len(new_text) - len(src_module)
                for i in range(node.lineno, node.end_lineno) if paren >= 0 and delta else ():
                    cont = lines[i]
                    indent = len(cont) - len(cont.lstrip(" "))
                    if indent > paren and cont.strip():
                        edits.append((i, 0, cont[:indent], " " * max(paren + 1, indent + delta)))
        else:                                                   # split into one statement per package
            if node.lineno != node.end_lineno:
                raise SystemExit(f"{path}:{node.lineno}: multi-line 'from {src_module} import' across layers")
            indent = line[:node.col_offset]
            stmts = []
            for new_base, group in targets.items():
                body = ", ".join(f"{n} as {a.asname}" if a.asname else
                                 (f"{n} as {a.name}" if n != a.name else n) for a, n in group)
                stmts.append(f"from {relative(new_package, new_base)} import {body}")
            end = node.end_col_offset
            edits.append((node.lineno - 1, node.col_offset, line[node.col_offset:end],
                          ("\n" + indent).join(stmts)))
    changes = []
    for i, col, old, new in sorted(edits, key=lambda e: (e[0], -e[1])):
        line = lines[i]
        assert line[col:col + len(old)] == old, (path, i, old)
        lines[i] = line[:col] + new + line[col + len(old):]
        changes.append(f"{old} -> {new}")
    return "".join(lines), changes


# -- 3. absolute names and paths, in any text -------------------------------------------------

def _old_names() -> list:
    return sorted(MAPPING, key=len, reverse=True)


NAME_RE = re.compile(r"(?P<pre>(?:(?<![\w.])import\s+|:mod:`~?|import_module\([\"'])?)(?<![\w.])bvi_lib\.(?P<old>" + "|".join(
    re.escape(n) for n in _old_names()) + r")(?P<post>(?![\w])(?:\.[A-Za-z_]|\s+import\b)?)")

PATH_RE = re.compile(r"(?<![\w/])bvi_lib/(?P<old>" + "|".join(re.escape(n) for n in _old_names()) +
                     r")(?P<suffix>\.py\b|/)")

#: Links into the API reference (pdoc's pages mirror the module tree): ``api/bvi_lib/<old>.html`` and
#: ``api/bvi_lib/<old package>/...``, in the notebooks' Markdown cells and the README
#: (``../output/html/api/bvi_lib/simulate.html#simulate``).  PATH_RE leaves them alone: it wants a
#: ``.py`` or a folder, and no ``/`` before ``bvi_lib``.
API_RE = re.compile(r"(?<![\w])api/bvi_lib/(?P<old>" + "|".join(re.escape(n) for n in _old_names()) +
                    r")(?P<suffix>\.html\b|/)")

JOINED_RE = re.compile(r'"bvi_lib"\s*/\s*"(?P<old>' + "|".join(re.escape(n) for n in _old_names()) +
                       r')(?P<suffix>\.py)?"')


def rewrite_names(text: str) -> tuple:
    """`text` with every ``bvi_lib.<old module>`` and ``bvi_lib/<old>.py`` path at its new place."""
    changes = []

    def name(m):
        old = m.group("old")
        if old in FACADE_FUNCTIONS and not (m.group("pre") or m.group("post")):
            return m.group(0)                       # bvi_lib.simulate / bvi_lib.sweep: the function
        new = f"{m.group('pre')}bvi_lib.{MAPPING[old]}{m.group('post')}"
        changes.append(f"bvi_lib.{old} -> bvi_lib.{MAPPING[old]}")
        return new

    def path(m):
        changes.append(f"bvi_lib/{m.group('old')} -> bvi_lib/{MAPPING[m.group('old')].replace('.', '/')}")
        return f"bvi_lib/{MAPPING[m.group('old')].replace('.', '/')}{m.group('suffix')}"

    def joined(m):
        parts = MAPPING[m.group("old")].split(".")
        changes.append(f'"bvi_lib" / "{m.group("old")}" -> {"/".join(parts)}')
        return '"bvi_lib" / ' + " / ".join(f'"{p}"' for p in parts[:-1]) + f' / "{parts[-1]}{m.group("suffix") or ""}"'

    def api_link(m):
        changes.append(f"api/bvi_lib/{m.group('old')} -> api/bvi_lib/{MAPPING[m.group('old')].replace('.', '/')}")
        return f"api/bvi_lib/{MAPPING[m.group('old')].replace('.', '/')}{m.group('suffix')}"

    text = NAME_RE.sub(name, text)
    text = PATH_RE.sub(path, text)
    text = API_RE.sub(api_link, text)
    text = JOINED_RE.sub(joined, text)
    return text, changes


def rewrite_notebook(text: str) -> tuple:
    """The notebook JSON `text` with :func:`rewrite_names` applied to its source cells only, written
    back in the layout nbformat writes (indent 1, non-ASCII kept, final newline)."""
    nb = json.loads(text)
    changes = []
    for cell in nb["cells"]:
        src = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
        new, ch = rewrite_names(src)
        if ch:
            changes += ch
            cell["source"] = new.splitlines(keepends=True) if isinstance(cell["source"], list) else new
    if not changes:
        return text, []
    out = json.dumps(nb, indent=1, ensure_ascii=False) + "\n"
    return out, changes


# -- 4. files located through __file__ --------------------------------------------------------

FILE_RE = re.compile(r"Path\(__file__\)\.resolve\(\)(?P<chain>\.parents\[(?P<n>\d+)\]|(?:\.parent(?!s))+)")


def rewrite_file_depth(text: str, extra: int) -> tuple:
    """``Path(__file__).resolve().parent...`` in a module moved `extra` folders deeper."""
    changes = []

    def sub(m):
        n = int(m.group("n")) + 1 if m.group("n") is not None else m.group("chain").count(".parent")
        new = f"Path(__file__).resolve().parents[{n - 1 + extra}]"
        changes.append(f"{m.group(0)} -> {new}")
        return new

    return FILE_RE.sub(sub, text), changes


#: Explicit patches: (file in the flat tree, old text, new text), applied to the rewritten text before
#: anything is moved.  Each must apply, else the script stops (before changing anything) naming it.
PATCHES = [
    # the cache module's folder is now bvi_lib/infra: the tree copy above it
    ("tests/test_sweep_cache.py", "src = Path(cache.__file__).resolve().parent.parent",
     "src = Path(cache.__file__).resolve().parents[2]"),
    # the module of the function bvi.sweep (a bare "bvi_lib.sweep" is the function's name elsewhere)
    ("tests/test_warm.py", 'assert got["sweep"] == "bvi_lib.sweep"', 'assert got["sweep"] == "bvi_lib.infra.sweep"'),
    # identify's lazy re-export of drive_by's names: its package is no longer bvi_lib
    ("bvi_lib/identify.py", 'importlib.import_module(f"{__package__}.drive_by.{_DRIVE_BY[name]}")',
     'importlib.import_module(f"bvi_lib.studies.drive_by.{_DRIVE_BY[name]}")'),
    # the facade's lazily imported names
    ("bvi_lib/__init__.py", '_LAZY = {"sweep": "sweep", "SweepError": "sweep", "SweepResult": "sweep"}',
     '_LAZY = {"sweep": "infra.sweep", "SweepError": "infra.sweep", "SweepResult": "infra.sweep"}'),
    # the numba cache lies next to the kernels' sources
    ("bvi_lib/warm.py", "(``bvi_lib/__pycache__``", "(``bvi_lib/solve/__pycache__``"),
]


def mutate_patch(text: str) -> str:
    """tools/mutate.py names a module of the physics core by its file ``bvi_lib/<module>.py``: give it
    each module's new path (its command line keeps the module names)."""
    old = """f'only_mutate = ["bvi_lib/{module}.py"]\\n'"""
    if old not in text:
        raise SystemExit(f"tools/mutate.py: {old} not found (adapt mutate_patch); nothing was changed")
    paths = "{\n" + "".join(f'    "{m}": "{n.replace(".", "/")}",\n' for m, n in MAPPING.items() if m not in PACKAGES) + "}"
    text = text.replace(old, """f'only_mutate = ["bvi_lib/{PATH[module]}.py"]\\n'""")
    return text.replace("\n\ndef workspace(", "\n#: Each module's file below bvi_lib/, without .py (issue 23, tools/restructure.py).\n"
                        f"PATH = {paths}\n\n\ndef workspace(", 1)


# -- 5. the facade, pyproject, README ---------------------------------------------------------

def write_moved_table(root: Path) -> None:
    p = root / PKG / "moved.py"
    text = p.read_text(encoding="utf-8")
    table = "MOVED: dict = {\n" + "".join(f'    "bvi_lib.{o}": "bvi_lib.{n}",\n' for o, n in MAPPING.items()) + "}"
    new, n = re.subn(r"MOVED: dict = \{[^}]*\}", lambda _: table, text, count=1)
    if n != 1:
        raise SystemExit(f"{p}: no 'MOVED: dict = {{...}}' table to fill")
    new = new.replace("#: Old module name -> new module name (filled by tools/restructure.py; empty on the flat tree).",
                      "#: Old module name -> new module name (written by tools/restructure.py).")
    p.write_text(new, encoding="utf-8")


def layer_init(layer: str, modules: list) -> str:
    listing = "\n".join(f"- :mod:`.{m}`" for m in modules)
    about = textwrap.fill(f"{LAYERS[layer][0].upper()}{LAYERS[layer][1:]}.", width=96)
    return (f'"""Layer ``{layer}`` of :mod:`bvi_lib`.\n\n{about}\n\n'
            f"Its modules may import this layer and the layers below it only (tests/test_layers.py):\n\n"
            f"{listing}\n\nNothing is imported here: each module is imported on its own first use.\n\"\"\"\n")


def packages(root: Path) -> list:
    return sorted(".".join(p.parent.relative_to(root).parts) for p in (root / PKG).rglob("__init__.py")
                  if "__pycache__" not in p.parts)


def patch_pyproject(root: Path) -> str:
    p = root / "pyproject.toml"
    text = p.read_text(encoding="utf-8")
    new = re.sub(r'packages = \[[^\]]*\]', "packages = [" + ", ".join(f'"{n}"' for n in packages(root)) + "]",
                 text, count=1)
    p.write_text(new, encoding="utf-8")
    return "packages = " + ", ".join(packages(root))


def readme_table(root: Path) -> list:
    """The README's module table: every module cell at its new place (``model/bridge.py``), rows
    grouped under one header row per layer, bottom up."""
    p = root / "README.md"
    lines = p.read_text(encoding="utf-8").splitlines(keepends=True)
    try:
        start = next(i for i, l in enumerate(lines) if re.match(r"\|\s*module\s*\|", l))
    except StopIteration:
        return ["README.md: no '| module |' table found (not changed)"]
    end = start + 2
    while end < len(lines) and lines[end].startswith("|"):
        end += 1
    rows = lines[start + 2:end]
    if any(r.startswith("| **") for r in rows):
        return ["README.md: the module table is grouped already"]
    cell_re = re.compile(r"`(?P<old>[\w]+)(?P<suffix>\.py|/)`")
    by_layer = {k: [] for k in LAYERS}
    other = []
    for r in rows:
        first, rest = r.split("|")[1], "|".join(r.split("|")[2:])
        layers = [MAPPING[m.group("old")].split(".")[0] for m in cell_re.finditer(first) if m.group("old") in MAPPING]
        first = cell_re.sub(lambda m: f"`{MAPPING[m.group('old')].replace('.', '/')}{m.group('suffix')}`"
                            if m.group("old") in MAPPING else m.group(0), first)
        (by_layer[layers[0]] if layers else other).append(f"|{first}|{rest}")
    out = []
    for layer, rs in by_layer.items():
        out.append(f"| **`{layer}/`** | *{LAYERS[layer]}* |\n")
        out += rs
    out += other
    out.append("| `moved.py` | the module paths from before the layers (`bvi_lib.vehicles`, `bvi_lib.thesis`...) "
               "as aliases of the moved modules (the same module objects) |\n")
    lines[start + 2:end] = out
    p.write_text("".join(lines), encoding="utf-8")
    return [f"README.md: module table regrouped by layer ({len(rows)} rows, {len(other)} outside a layer)"]


# -- the run ----------------------------------------------------------------------------------

def text_files(root: Path) -> list:
    """Every tracked text file whose bvi_lib names are rewritten (the notebooks separately)."""
    tracked = git(root, "ls-files").splitlines()
    keep = []
    for f in tracked:
        if f.endswith((".py", ".md", ".toml", ".txt", ".cfg", ".ini")) or f in (".ci/run",):
            keep.append(root / f)
    return keep


def check_flat(root: Path) -> str:
    """'flat', 'layered' or a reason the tree is neither."""
    pkg = root / PKG
    done = [o for o in MAPPING if new_path(root, o).exists() and not old_path(root, o).exists()]
    todo = [o for o in MAPPING if old_path(root, o).exists() and not new_path(root, o).exists()]
    if len(done) == len(MAPPING):
        return "layered"
    if len(todo) == len(MAPPING):
        extra = sorted(p.stem for p in pkg.glob("*.py") if p.stem not in MAPPING and p.stem not in ROOT_MODULES)
        extra += sorted(p.name for p in pkg.iterdir() if p.is_dir() and p.name != "__pycache__"
                        and p.name not in MAPPING and p.name not in LAYERS and p.name not in ROOT_DATA)
        if extra:
            return (f"modules not in MAPPING: {extra}; add each to MAPPING in {Path(__file__).name} "
                    "(the layer its imports allow), then run again")
        files = sorted(f for f in git(root, "ls-files", PKG).splitlines()
                       if not f.endswith(".py") and f.count("/") == 1)
        if files:
            return (f"files other than modules at the top of {PKG}/: {files}; the module that reads "
                    "each one must find it after the move (move it with that module and extend this script)")
        return "flat"
    return f"half restructured (moved: {done}; not moved: {todo}); git reset --hard && git clean -fd, then run again"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[1],
                    help="the checkout to restructure (default: the one this script lies in)")
    ap.add_argument("--dry-run", action="store_true", help="print the plan, change nothing")
    ap.add_argument("--commit", action="store_true", help="commit the result")
    args = ap.parse_args(argv)
    root = args.root.resolve()
    if not (root / PKG / "__init__.py").is_file():
        raise SystemExit(f"{root} holds no {PKG}/ package")
    state = check_flat(root)
    if state == "layered":
        say(f"{root}: already applied (every module of MAPPING is in its layer); nothing to do")
        return 0
    if state != "flat":
        raise SystemExit(f"{root}: {state}")
    dirty = git(root, "status", "--porcelain")
    if dirty.strip() and not args.dry_run:
        raise SystemExit(f"{root}: the tree is not clean (commit or stash first):\n{dirty}")

    # plan: the new text of every file, computed on the flat tree
    pkg_files = sorted(p for p in (root / PKG).rglob("*.py") if "__pycache__" not in p.parts)
    new_text, new_place, log = {}, {}, []
    for path in pkg_files:
        mod, _ = module_of(root, path)
        new_mod = map_module(mod)
        is_init = path.name == "__init__.py"
        new_pkg = new_mod if is_init else new_mod.rpartition(".")[0]
        text = path.read_text(encoding="utf-8")
        text, ch1 = rewrite_relative_imports(root, path, text, new_pkg)
        text, ch2 = rewrite_names(text) if str(path.relative_to(root)) not in KEEP_OLD_NAMES else (text, [])
        extra = len(new_mod.split(".")) - len(mod.split("."))
        text, ch3 = rewrite_file_depth(text, extra) if extra else (text, [])
        dest = root / Path(*new_mod.split(".")) / "__init__.py" if is_init else \
            (root / Path(*new_mod.split("."))).with_suffix(".py")
        new_text[path], new_place[path] = text, dest
        if ch1 or ch2 or ch3 or dest != path:
            log.append(f"{path.relative_to(root)} -> {dest.relative_to(root)}: "
                       f"{len(ch1)} relative imports, {len(ch2)} names, {len(ch3)} __file__ paths")
    others = {}
    for path in text_files(root):
        if path.is_relative_to(root / PKG) or str(path.relative_to(root)) in KEEP_OLD_NAMES:
            continue
        text = path.read_text(encoding="utf-8")
        new, ch = rewrite_names(text)
        if ch:
            others[path] = new
            log.append(f"{path.relative_to(root)}: {len(ch)} names ({', '.join(sorted(set(ch)))})")
    for path in sorted((root / "notebooks").glob("*.ipynb")) if (root / "notebooks").is_dir() else []:
        new, ch = rewrite_notebook(path.read_text(encoding="utf-8"))
        if ch:
            others[path] = new
            log.append(f"{path.relative_to(root)}: {len(ch)} names in source cells ({', '.join(sorted(set(ch)))})")
    for rel, old, new in PATCHES:
        path = root / rel
        texts = new_text if path in new_text else others
        text = texts.get(path, path.read_text(encoding="utf-8") if path.is_file() else "")
        if old not in text:
            raise SystemExit(f"patch of {rel} does not apply: {old!r} not found (adapt PATCHES in "
                             f"{Path(__file__).name}); nothing was changed")
        texts[path] = text.replace(old, new)
        log.append(f"patch {rel}: {old!r} -> {new!r}")
    mutate = root / "tools" / "mutate.py"
    if mutate.is_file():
        others[mutate] = mutate_patch(others.get(mutate, mutate.read_text(encoding="utf-8")))
        log.append("tools/mutate.py: each module's new file (PATH) in its only_mutate setting")
    for line in log:
        say(line)
    if args.dry_run:
        say("dry run: nothing changed")
        return 0

    # 1. move
    for layer in LAYERS:
        (root / PKG / layer).mkdir(exist_ok=True)
    for old in MAPPING:
        src, dst = old_path(root, old), new_path(root, old)
        dst.parent.mkdir(parents=True, exist_ok=True)
        git(root, "mv", str(src.relative_to(root)), str(dst.relative_to(root)))
        say(f"git mv {src.relative_to(root)} {dst.relative_to(root)}")
    # 2.-4. the rewritten texts, at their new places
    for path, text in new_text.items():
        new_place[path].write_text(text, encoding="utf-8")
    for path, text in others.items():
        path.write_text(text, encoding="utf-8")
    for layer in LAYERS:
        mods = sorted(n.split(".", 1)[1] for n in MAPPING.values() if n.split(".")[0] == layer)
        (root / PKG / layer / "__init__.py").write_text(layer_init(layer, mods), encoding="utf-8")
        say(f"wrote {PKG}/{layer}/__init__.py ({', '.join(mods)})")
    # 5. facade, pyproject, README
    write_moved_table(root)
    say(f"wrote {PKG}/moved.py: {len(MAPPING)} old paths")
    say(f"pyproject.toml: {patch_pyproject(root)}")
    for line in readme_table(root):
        say(line)
    left = [p.relative_to(root) for p in (root / PKG).glob("*.py") if p.stem not in ROOT_MODULES]
    if left:
        raise SystemExit(f"modules left at the top of {PKG}/: {left}")
    git(root, "add", "-A")
    say(git(root, "status", "--short").rstrip())
    if args.commit:
        git(root, "commit", "-q", "-m", "Issue 23: the layers in the folder tree (tools/restructure.py): "
            "infra/ model/ solve/ analysis/ studies/ present/ app/; old module paths kept by bvi_lib.moved")
        say("committed")
    say("done: now run `python3 -m bvi_lib warm`, the quick tier and `python3 -m bvi_lib reproduce --only 00-getting-started`")
    return 0


if __name__ == "__main__":
    sys.exit(main())
