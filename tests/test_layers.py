"""The layers of :mod:`bvi_lib` (issue 23) and the old module paths.

The package is layered bottom up (each layer may import its own and the layers below it, never a
layer above):

=========  ==================================================================================
infra      validation, cache, lock, sweeps, the Dask cluster, plot style, the panel toolkit,
           reading data/ -- code that knows no physics
model      bridge, FE, admissible functions, modes, statics, rigidity, vehicles, roads
solve      Hermite tables, Newmark kernels, precomputation, simulate, metrics of a response,
           forced response, independent references, the kernels' warm-up
analysis   the contact point, the spectral identification
studies    thesis/ and drive_by/
present    exercises, web pages
app        reproduce, report, bench
=========  ==================================================================================

``bvi_lib/__init__.py`` (the public facade) and ``__main__.py`` (the command line) sit on top,
outside the layers (a layer module importing ``bvi_lib`` itself counts as importing ``app``);
``moved.py`` (the old paths) imports nothing of the package.

The import test reads every module's source (AST: ``import``/``from`` statements at any depth,
and ``importlib.import_module`` of a literal or f-string ``bvi_lib.`` name), so it fails on an
upward import anywhere, also inside a function.  It skips on the flat tree (before
``tools/restructure.py`` has run); the test of the cluster's warm-up hook and of the alias
mechanism run on both trees.
"""
import ast
import importlib
import pickle
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import bvi_lib as bvi
from bvi_lib import cluster, moved

PACKAGE = Path(bvi.__file__).resolve().parent

#: The layers, bottom up.
LAYERS = ("infra", "model", "solve", "analysis", "studies", "present", "app")

#: Allowed upward reaches, each with its reason (module -> target package).
ALLOWED_UPWARD = {
    # identify's lazy module __getattr__ re-exports drive_by's posterior names for its old users
    # (``identify.VehiclePrior``); nothing is imported unless such a name is asked for.
    ("bvi_lib.analysis.identify", "bvi_lib.studies.drive_by"),
}

layered = pytest.mark.skipif(not (PACKAGE / "infra").is_dir(),
                             reason="flat tree: issue 23's layer folders do not exist yet (tools/restructure.py)")


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_module(name: str) -> bool:
    """True if `name` is a module or package file of this tree (not an alias, not an attribute)."""
    rel = Path(*name.split("."))
    return (PACKAGE.parent / rel).with_suffix(".py").is_file() or (PACKAGE.parent / rel / "__init__.py").is_file()


def imported(path: Path) -> list:
    """``(line, module name)`` of every bvi_lib module the source at `path` imports."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names if a.name.split(".")[0] == "bvi_lib"]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(base + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            if base.split(".")[0] != "bvi_lib":
                continue
            subs = [f"{base}.{a.name}" for a in node.names if is_module(f"{base}.{a.name}")]
            out += [(node.lineno, s) for s in subs] or [(node.lineno, base)]
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) == "import_module" \
                and node.args:
            arg = node.args[0]
            text = arg.value if isinstance(arg, ast.Constant) and isinstance(arg.value, str) else \
                arg.values[0].value if isinstance(arg, ast.JoinedStr) and arg.values and \
                isinstance(arg.values[0], ast.Constant) else ""
            if text.startswith("bvi_lib."):
                out.append((node.lineno, text.rstrip(".")))     # f"bvi_lib.pkg.{name}": at least bvi_lib.pkg
    return out


def layer_of(name: str) -> int:
    """The rank of the layer module `name` belongs to; the facade ``bvi_lib`` counts as the top."""
    parts = name.split(".")
    if parts[1:2] == ["moved"]:
        return -1                                        # the alias table: below everything
    if len(parts) == 1 or parts[1] == "__main__":
        return LAYERS.index("app")                       # the facade imports every layer: only app may use it
    if parts[1] not in LAYERS:
        raise AssertionError(f"{name} lies outside the layers {LAYERS}")
    return LAYERS.index(parts[1])


@layered
def test_every_module_lies_in_a_layer():
    """The tree is the layers: bvi_lib/ holds only the facade, __main__, moved, the layer folders and
    the package data of api_templates/ (pdoc's template, no code)."""
    top = sorted(p.name for p in PACKAGE.iterdir() if p.name != "__pycache__" and not p.name.startswith("."))
    assert top == sorted(["__init__.py", "__main__.py", "moved.py", "api_templates", *LAYERS]), top
    assert not list((PACKAGE / "api_templates").glob("*.py"))
    for layer in LAYERS:
        assert (PACKAGE / layer / "__init__.py").is_file(), layer


@layered
def test_no_import_runs_upward():
    """Every import (any depth, and import_module of a bvi_lib name) goes to the module's own layer or
    one below it, and to a module that exists (no old alias path inside the package)."""
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        src = module_name(path)
        if src.split(".")[1:2] and src.split(".")[1] not in LAYERS:
            continue                                     # facade, __main__, moved: on top
        for line, target in imported(path):
            rel = path.relative_to(PACKAGE.parent)
            if not (is_module(target) or is_module(target.rpartition(".")[0])):
                bad.append(f"{rel}:{line} imports {target}, which is no module of the tree (an old path?)")
            elif layer_of(target) > layer_of(src) and not any(
                    src == a and (target == b or target.startswith(b + ".")) for a, b in ALLOWED_UPWARD):
                bad.append(f"{rel}:{line} ({LAYERS[layer_of(src)]}) imports {target} "
                           f"({LAYERS[layer_of(target)]})")
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_the_layer_test_sees_an_upward_import(tmp_path, monkeypatch):
    """The checker itself (independent of the tree): a model module importing solve, from inside a
    function, is found; one importing infra is not."""
    pkg = tmp_path / "bvi_lib"
    for d in ("infra", "model", "solve"):
        (pkg / d).mkdir(parents=True)
        (pkg / d / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "infra" / "checks.py").write_text("")
    (pkg / "solve" / "simulate.py").write_text("")
    (pkg / "model" / "bridge.py").write_text(textwrap.dedent("""
        from ..infra.checks import x
        def f():
            from ..solve import simulate
            import importlib
            importlib.import_module(f"bvi_lib.solve.{'simulate'}")
        """))
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", pkg)
    got = imported(pkg / "model" / "bridge.py")
    assert [t for _, t in got] == ["bvi_lib.infra.checks", "bvi_lib.solve.simulate", "bvi_lib.solve"]
    assert [layer_of(t) > layer_of("bvi_lib.model.bridge") for _, t in got] == [False, True, True]


def test_cluster_knows_no_physics():
    """Issue 23: the cluster imports no bvi_lib module outside infra/, and those it imports (its local
    workers) import none at all; the kernels' warm-up reaches the workers as a hook the package
    registers (cluster.WARM_UP_HOOKS), and warm_worker runs it."""
    path = Path(cluster.__file__)
    targets = [t for _, t in imported(path)]
    assert all(t.startswith("bvi_lib.infra.") for t in targets), targets
    for t in targets:
        assert [u for _, u in imported(PACKAGE.parent / (t.replace(".", "/") + ".py"))] == [], t
    assert bvi.warm.warm_worker in cluster.WARM_UP_HOOKS
    calls = []
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(cluster, "WARM_UP_HOOKS", [lambda: calls.append(1), lambda: calls.append(2)])
        assert cluster.warm_worker() is True
    assert calls == [1, 2]
    with pytest.raises(TypeError, match="hook must be a function"):
        cluster.add_warm_up("bvi_lib.warm.warm_worker")


def test_an_old_path_is_the_same_module():
    """The alias mechanism (bvi_lib.moved) on a mapping given here, so it is tested on either tree:
    the old name imports the very module object of the new one (monkeypatching either is seen by
    both), submodules of an aliased package resolve, the module keeps its own name and spec, and an
    alias named like a function of the facade does not replace the function."""
    bridge, thesis = bvi.Bridge.__module__, bvi.thesis.__name__      # their real names, on either tree
    finder = moved.install(moved.MovedFinder({"bvi_lib.old_bridge_23": bridge, "bvi_lib.old_thesis_23": thesis}))
    try:
        import bvi_lib.old_bridge_23 as old
        from bvi_lib.old_thesis_23.params import half_car
        assert old is importlib.import_module(bridge)
        assert old.__name__ == old.__spec__.name == bridge
        assert half_car is bvi.thesis.params.half_car
        assert sys.modules["bvi_lib.old_thesis_23.params"] is bvi.thesis.params
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr("bvi_lib.old_bridge_23.G", 1.0)
            assert sys.modules[bridge].G == 1.0
        if moved.new_name("bvi_lib.simulate"):           # layered tree: an old path named like a function
            sys.modules.pop("bvi_lib.simulate", None)
            importlib.import_module("bvi_lib.simulate")
            assert callable(bvi.simulate) and not isinstance(bvi.simulate, type(sys))
    finally:
        sys.meta_path.remove(finder)
        for k in [k for k in sys.modules if "_23" in k]:
            del sys.modules[k]


@layered
def test_every_old_path_still_imports():
    """Every old path of bvi_lib.moved.MOVED imports, in a fresh process, as the module of its new
    name; the public names of the README keep working; a class pickles under its new module name and
    an instance pickled by an old module name loads (cloudpickle, for Dask, pickles closures by value
    and modules by name)."""
    code = textwrap.dedent("""
        import importlib, pickle, sys
        import cloudpickle
        import bvi_lib as bvi
        from bvi_lib import moved, drive_by, thesis
        from bvi_lib.thesis import chapter3_bridge
        for old, new in moved.MOVED.items():
            assert importlib.import_module(old) is importlib.import_module(new), old
        assert callable(bvi.simulate) and callable(bvi.sweep)
        assert bvi.thesis.params is importlib.import_module("bvi_lib.studies.thesis.params")
        assert bvi.identify is importlib.import_module("bvi_lib.analysis.identify")
        import bvi_lib.vehicles as v
        car = v.QuarterCar(mv=1000.0, kv=1e5)
        assert type(car).__module__ == "bvi_lib.model.vehicles"
        assert pickle.loads(pickle.dumps(car)) == car
        old = pickle.dumps(car, protocol=2).replace(b"bvi_lib.model.vehicles", b"bvi_lib.vehicles")
        assert pickle.loads(old) == car
        f = cloudpickle.loads(cloudpickle.dumps(lambda: bvi.QuarterCar(mv=1000.0, kv=1e5)))
        assert f() == car
        print("ok")
    """)
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         cwd=str(PACKAGE.parent))
    assert run.returncode == 0 and run.stdout.strip() == "ok", run.stderr[-3000:]
