"""The settings of a run as types (bvi_lib.solve.settings) and simulate's shorthand keywords.

The reference of the equivalence tests is the run itself with the settings given the other way: the
shorthand keyword and the settings object must give bit-for-bit the same histories, and a changed setting
must change them (so that a keyword silently dropped or routed to the wrong field fails).
"""
import inspect
import pickle
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib.solve import settings, simulate as sim
from bvi_lib.solve.settings import SHORTHAND, Basis, Scenario, Solver

#: The keywords of simulate before its settings had types (19 parameters, 2026 session 3).
OLD_KEYWORDS = ("n_modes", "method", "road", "scheme", "gap", "t_extra", "tol", "max_iter", "initial", "modes",
                "n_functions", "weight", "n_elements", "approach_length", "exit_length")

BRIDGE = bvi.Bridge(spans=[10.0], EI=1e9, m=1000.0, zeta=0.01, gravity=True)     # a sag: initial= matters
CAR = bvi.QuarterCar(mv=1000.0, kv=1e5, cv=1e3)
DT = 5e-4


def run(**kw):
    """A short crossing (10 m span, f1 = 15.7 Hz, f3 = 141 Hz: dt = 0.5 ms resolves 3 modes) with `kw`."""
    kw.setdefault("n_modes", 2) if not {"basis", "modes"} & set(kw) else None
    with warnings.catch_warnings():
        warnings.simplefilter("error")              # no coarse-dt or other warning hides in these runs
        return bvi.simulate(BRIDGE, kw.pop("vehicles", CAR), 20.0, DT, **kw)


def histories(res):
    return (res.time, res.q, res.qd, res.qdd, res.Z, res.Zd, res.Zdd, res.contact_forces, res.iterations)


def same(a, b) -> bool:
    return all(x.shape == y.shape and np.array_equal(x, y) for x, y in zip(histories(a), histories(b)))


# ---- validation ---------------------------------------------------------------------------------------
BAD = [
    (Basis, dict(n_modes=0), ValueError, "n_modes must be an integer in [1, 400], got 0"),
    (Basis, dict(n_modes=2.5), TypeError, "n_modes must be an integer in [1, 400]"),
    (Basis, dict(n_modes=True), TypeError, "n_modes must be an integer"),
    (Basis, dict(method="FE"), ValueError, "method must be one of 'ritz', 'fe'; got 'FE'"),
    (Basis, dict(n_functions=0), ValueError, "n_functions must be an integer in [1, 400]"),
    (Basis, dict(method="fe", n_elements=1.5), TypeError, "n_elements (per span) must be an integer in [1, 5000]"),
    (Basis, dict(modes="ritz"), TypeError, "modes must be a ModalBasis or Precomputation"),
    (Basis, dict(modes=bvi.ModalBasis), TypeError, "modes: got the class ModalBasis"),
    (Solver, dict(scheme="explicit"), ValueError, "scheme must be one of 'coupled', 'iterative'; got 'explicit'"),
    (Solver, dict(scheme=None), ValueError, "scheme must be one of"),
    (Solver, dict(tol=0.0), ValueError, "tol must be a finite number in (0, 1), got 0.0"),
    (Solver, dict(tol=1.0), ValueError, "tol must be a finite number in (0, 1)"),
    (Solver, dict(tol=np.nan), ValueError, "tol must be a finite number in (0, 1)"),
    (Solver, dict(tol="1%"), TypeError, "tol must be a real number in (0, 1)"),
    (Solver, dict(max_iter=0), ValueError, "max_iter must be an integer in [1, 100000], got 0"),
    (Solver, dict(max_iter=1.5), TypeError, "max_iter must be an integer in [1, 100000]"),
    (Scenario, dict(gap=0.0), ValueError, "gap (rear axle to next front axle) [m] must be a finite number > 0"),
    (Scenario, dict(gap=-5.0), ValueError, "gap (rear axle to next front axle) [m] must be a finite number > 0"),
    (Scenario, dict(t_extra=-1.0), ValueError, "t_extra [s] must be a finite number >= 0, got -1.0"),
    (Scenario, dict(t_extra=np.inf), ValueError, "t_extra [s] must be a finite number >= 0"),
    (Scenario, dict(approach_length=-1.0), ValueError, "approach_length [m] must be a finite number >= 0"),
    (Scenario, dict(exit_length="5"), TypeError, "exit_length [m] must be a real number >= 0"),
    (Scenario, dict(initial="thesis"), ValueError, "initial must be one of 'exact', 'modal', 'none'"),
    (Scenario, dict(weight=0), TypeError, "weight must be True or False"),
    (Scenario, dict(weight="yes"), TypeError, "weight must be True or False"),
]


@pytest.mark.parametrize("cls, kw, exc, message", BAD, ids=[f"{c.__name__}-{k}" for c, k, _, _ in BAD])
def test_bad_settings_name_the_parameter_and_range(cls, kw, exc, message):
    """Each field is checked when the object is made (bvi_lib.infra.checks): the exception type and a
    message naming the parameter and its valid range; the same through simulate's shorthand."""
    with pytest.raises(exc) as caught:
        cls(**kw)
    assert message in str(caught.value)
    with pytest.raises(exc) as through:
        bvi.simulate(BRIDGE, CAR, 20.0, DT, **kw)
    assert str(through.value) == str(caught.value)


def test_settings_are_frozen_normalised_and_default_to_the_thesis_runs():
    """Frozen value objects; numbers stored as Python float/int (a numpy scalar in, a float out); the
    defaults are the old simulate's (10 Ritz modes, coupled, 1 %, 50 iterations, a 10 m gap, no free
    vibration, approach or exit, the exact initial deflection, weight on: Table 2.4's convoy gap); they
    pickle (Dask sends them to workers) and hash by value."""
    b, s, c = Basis(n_modes=np.int64(4)), Solver(tol=np.float32(0.5)), Scenario(gap=np.int64(4))
    assert type(b.n_modes) is int and type(s.tol) is float and type(c.gap) is float and c.gap == 4.0
    with pytest.raises(AttributeError):
        b.n_modes = 5
    assert all(pickle.loads(pickle.dumps(o)) == o and hash(o) == hash(type(o)(**vars(o))) for o in (b, s, c))
    assert (Basis(), Solver(), Scenario()) == (Basis(10, "ritz"), Solver("coupled", 0.01, 50),
                                               Scenario(10.0, 0.0, 0.0, 0.0, "exact", True))
    old = dict(n_modes=10, method="ritz", scheme="coupled", gap=10.0, t_extra=0.0, tol=0.01, max_iter=50,
               initial="exact", modes=None, n_functions=None, weight=True, n_elements=None, approach_length=0.0,
               exit_length=0.0)
    for key, default in old.items():
        assert getattr(settings.GROUPS[SHORTHAND[key]](), key) == default, key


def test_every_old_keyword_is_a_shorthand_and_simulate_has_eight_named_parameters():
    """The 14 keywords of the old signature besides the road map to one field each (of the same name);
    simulate's named parameters are the 8 of NAMED, the rest is **shorthand."""
    assert set(SHORTHAND) == set(OLD_KEYWORDS) - {"road"}
    assert all(key in {f for f in settings.GROUPS[g].__dataclass_fields__} for key, g in SHORTHAND.items())
    params = inspect.signature(bvi.simulate).parameters
    named = [p for p, v in params.items() if v.kind is not inspect.Parameter.VAR_KEYWORD]
    assert tuple(named) == sim.NAMED and len(named) <= 8
    assert list(params)[-1] == "shorthand"


# ---- shorthand equivalence -----------------------------------------------------------------------------
MODES = bvi.modal_analysis(BRIDGE, 3)
PRE = bvi.Precomputation(MODES)
CASES = {                 # shorthand keywords, the same as types, and the baseline they must differ from
    "n_modes": (dict(n_modes=3), dict(basis=Basis(n_modes=3)), dict(n_modes=2)),
    "method n_elements": (dict(n_modes=2, method="fe", n_elements=12),
                          dict(basis=Basis(n_modes=2, method="fe", n_elements=12)), dict(n_modes=2)),
    "n_functions": (dict(n_modes=2, n_functions=4), dict(basis=Basis(n_modes=2, n_functions=4)), dict(n_modes=2)),
    "modes": (dict(modes=MODES), dict(basis=Basis(modes=MODES)), dict(n_modes=2)),
    "modes Precomputation": (dict(modes=PRE), dict(basis=Basis(modes=PRE)), dict(n_modes=2)),
    "scheme tol": (dict(scheme="iterative", tol=1e-4), dict(solver=Solver(scheme="iterative", tol=1e-4)),
                   dict(scheme="iterative")),
    "max_iter": (dict(scheme="iterative", max_iter=7), dict(solver=Solver("iterative", max_iter=7)), dict()),
    "gap": (dict(vehicles=[CAR, CAR], gap=3.0), dict(vehicles=[CAR, CAR], scenario=Scenario(gap=3.0)),
            dict(vehicles=[CAR, CAR])),
    "t_extra": (dict(t_extra=0.1), dict(scenario=Scenario(t_extra=0.1)), dict()),
    "approach exit road": (dict(road="C", approach_length=5.0, exit_length=4.0),
                           dict(road="C", scenario=Scenario(approach_length=5.0, exit_length=4.0)), dict(road="C")),
    "initial": (dict(initial="modal"), dict(scenario=Scenario(initial="modal")), dict()),
    "weight initial": (dict(weight=False, initial="none", road="B"),
                       dict(road="B", scenario=Scenario(weight=False, initial="none")), dict(road="B")),
}


@pytest.mark.parametrize("case", list(CASES))
def test_shorthand_and_types_give_the_same_bits(case):
    """A crossing with the settings as shorthand keywords is bitwise the crossing with them as types,
    records the same settings, and differs from the baseline without them (the setting is used).
    max_iter is the exception: 7 iterations are enough here, so it is checked to be recorded only."""
    short, typed, base = CASES[case]
    a, b = run(**dict(short)), run(**dict(typed))
    assert same(a, b)
    assert (a.basis, a.solver, a.scenario) == (b.basis, b.solver, b.scenario)
    for key, value in short.items():
        if key in SHORTHAND:
            assert getattr(getattr(a, SHORTHAND[key]), key) is value or getattr(getattr(a, SHORTHAND[key]), key) == value
    if case != "max_iter":
        assert not same(a, run(**dict(base)))


def test_defaults_and_mixed_forms_are_the_same_run():
    """No settings, the default objects, and a mix (a Basis object with Solver and Scenario shorthand)
    are the same bits; the result's fields and inputs record the settings (also those the old inputs
    dict left out: gap, t_extra, tol, max_iter, approach and exit)."""
    plain = run()
    assert same(plain, run(basis=Basis(n_modes=2), solver=Solver(), scenario=Scenario()))
    mixed = run(basis=Basis(n_modes=2), scheme="iterative", tol=0.002, gap=7.0, vehicles=[CAR, CAR])
    full = run(basis=Basis(n_modes=2), solver=Solver("iterative", 0.002), scenario=Scenario(gap=7.0),
               vehicles=[CAR, CAR])
    assert same(mixed, full)
    assert (mixed.scheme, mixed.solver, mixed.scenario.gap) == ("iterative", Solver("iterative", 0.002), 7.0)
    inputs = mixed.inputs
    assert (inputs["tol"], inputs["max_iter"], inputs["gap"], inputs["t_extra"], inputs["n_modes"]) == \
        (0.002, 50, 7.0, 0.0, 2)
    assert inputs["approach_length"] == inputs["exit_length"] == 0.0


# ---- errors of the call ----------------------------------------------------------------------------------
@pytest.mark.parametrize("group, obj, keyword, value", [
    ("basis", Basis(n_modes=2), "n_modes", 4), ("basis", Basis(), "modes", MODES),
    ("solver", Solver(), "scheme", "iterative"), ("solver", Solver(), "tol", 0.01),
    ("scenario", Scenario(), "gap", 5.0), ("scenario", Scenario(), "weight", True)])
def test_a_group_given_both_ways_is_a_type_error_naming_both(group, obj, keyword, value):
    """basis= with n_modes= (and the like) is refused before anything runs, even when the values agree."""
    with pytest.raises(TypeError) as caught:
        bvi.simulate(BRIDGE, CAR, 20.0, DT, **{group: obj, keyword: value})
    assert f"{group}=" in str(caught.value) and f"{keyword}=" in str(caught.value)


def test_an_unknown_keyword_is_a_type_error_listing_the_valid_ones():
    """As Python's own message ("f() got an unexpected keyword argument 'x'"), with the valid keywords
    and the nearest one."""
    def f(*, n_modes=1):
        return n_modes
    with pytest.raises(TypeError) as python:
        f(n_mode=4)
    with pytest.raises(TypeError) as caught:
        bvi.simulate(BRIDGE, CAR, 20.0, DT, n_mode=4)
    message = str(caught.value)
    assert str(python.value).endswith("f() got an unexpected keyword argument 'n_mode'")
    assert message.startswith("simulate() got an unexpected keyword argument 'n_mode'")
    assert "did you mean 'n_modes'?" in message
    for key in (*sim.NAMED, *SHORTHAND):
        assert key in message.split("valid keywords: ")[1].split(", ")


def test_settings_of_the_wrong_type_and_a_fifth_positional_argument_are_refused():
    """basis=Solver() is a TypeError naming basis; the road is keyword-only, so the old fifth positional
    argument (n_modes) is Python's own TypeError rather than read as a road."""
    with pytest.raises(TypeError, match="basis must be a Basis"):
        bvi.simulate(BRIDGE, CAR, 20.0, DT, basis=Solver())
    with pytest.raises(TypeError, match="scenario must be a Scenario"):
        bvi.simulate(BRIDGE, CAR, 20.0, DT, scenario=dict(gap=3.0))
    with pytest.raises(TypeError, match="positional argument"):
        bvi.simulate(BRIDGE, CAR, 20.0, DT, 4)


def test_the_split_keeps_the_old_paths_and_the_kernel_hook():
    """The parts of the split simulate.py stay importable from it (bench, tests and notebooks use them),
    the facade exports the types, and simulate calls the run_kernel of its own module, which
    bench.kernel_timer wraps."""
    from bvi_lib.solve import convoy, result, stages, stepping
    assert sim.SimulationResult is result.SimulationResult is bvi.SimulationResult
    assert sim.Convoy is convoy.Convoy and sim.time_grid is stages.time_grid
    assert sim.ConvergenceError is stepping.ConvergenceError is bvi.ConvergenceError
    assert (bvi.Basis, bvi.Solver, bvi.Scenario) == (Basis, Solver, Scenario)
    assert all(hasattr(sim, name) for name in sim.__all__)
    calls = []

    def counted(*args, **kw):
        calls.append(1)
        return stepping.run_kernel(*args, **kw)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sim, "run_kernel", counted)
        run()
    assert calls == [1]


def test_bench_kernel_timer_times_the_kernel_of_each_run():
    """bench.kernel_timer (the bench's kernel-share figures) wraps simulate's run_kernel and newmark's
    convoy kernel: one positive time per run, no longer than the run itself, and the wrappers are removed
    afterwards.  It once imported ``bvi_lib.app.simulate`` (the package path before the layers) and the
    bench stopped with ModuleNotFoundError."""
    import time

    from bvi_lib.app import bench
    from bvi_lib.solve import newmark
    kernel, runner = newmark.run_convoy, sim.run_kernel
    with bench.kernel_timer() as times:
        t0 = time.perf_counter()
        run()
        run()
        wall = time.perf_counter() - t0
    assert len(times) == 2 and all(0.0 < t for t in times) and sum(times) < wall
    assert (newmark.run_convoy, sim.run_kernel) == (kernel, runner)
