"""tools/mutate.py's maps follow the package: every module it can mutate is a file of bvi_lib, and every
physics-core module names test files that exist.  After the size-limit splits (issue 23) the map still
named model/road and model/statics, which had become mostly re-exports, so a mutation run of "road"
would have mutated almost nothing."""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import mutate  # noqa: E402


def test_every_mapped_module_is_a_file_and_every_core_test_exists():
    missing = [m for m, rel in mutate.PATH.items() if not (ROOT / "bvi_lib" / f"{rel}.py").is_file()]
    assert not missing, f"tools/mutate.py PATH names modules that do not exist: {missing}"
    assert set(mutate.CORE) <= set(mutate.PATH)
    absent = [t for tests in mutate.CORE.values() for t in tests if not (ROOT / t.split("::")[0]).is_file()]
    assert not absent, f"tools/mutate.py CORE names test files that do not exist: {absent}"


def test_the_split_physics_modules_can_be_mutated():
    """The modules the road, statics and identify code moved to are in the core map."""
    for module in ("road_base", "road_profile", "road_function", "road_input", "beam_column",
                   "likelihood", "pass_model", "pass_batch"):
        assert module in mutate.CORE, module
