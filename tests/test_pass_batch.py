"""bvi_lib.analysis.pass_batch, the general path (PassBatch.direct False: an approach road, a road that
is not exactly the bridge's length): each pass is bvi.simulate itself with the model's settings, and of
simulate's warnings only the coarse-dt note is silenced; and the direct path (PassBatch.direct True: the
road as an inverse DFT of its cosines, the coupled kernel called directly) against independent
computations: the cosine sum itself, bvi.simulate pass by pass, serial vs threaded runs.  Written to kill
the survivors of the mutation runs of this module (tools/mutation-report.md); tests/test_identify.py also
checks the direct path against simulate."""
import time
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib.analysis.pass_model import PassModel

CAR = bvi.QuarterCar(1000.0, 4.0e4, 2.0e3)


def span18(level):
    return bvi.Bridge(spans=[18.0], EI=3e9, m=2e3, zeta=0.02)


def test_the_general_path_is_simulate_with_every_setting_of_the_model():
    """Independent call: bvi.simulate with the model's dt, modes (6, from its tables), road (the first
    child of the pass's seed), approach length and initial state gives the record exactly.  The 6th mode
    (214 Hz) is coarse for dt = 2 ms: simulate warns, the pass model does not (warnings are errors here)."""
    road_of = lambda s: bvi.RoadProfile("A", 40.0, seed=s, amplitude="iso")         # noqa: E731
    model = PassModel(CAR, 10.0, 2e-3, span18, road_of, approach_length=10.0, initial="none", n_modes=6)
    tables = model.tables(50.0)
    assert not model.batch(tables).direct
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = model.record(tables, np.random.SeedSequence(3))
    with pytest.warns(UserWarning, match=r"dt = 0\.002 s is coarse for mode 6"):
        road = road_of(np.random.SeedSequence(3).spawn(2)[0])                   # the pass's road seed
        res = bvi.simulate(tables.bridge, CAR, 10.0, dt=2e-3, modes=tables, road=road, approach_length=10.0,
                           initial="none")
    ref = res.vehicle_acceleration[res.bridge_record()]
    assert got.shape == ref.shape == (model.n_record,)
    np.testing.assert_array_equal(got, ref)


def test_a_road_shorter_than_the_bridge_still_warns_through_the_pass_model():
    """Issue 21.5: a 5 m road on an 18 m bridge once gave silently wrong posteriors; simulate's warning
    must reach the caller through PassModel.record."""
    model = PassModel(CAR, 10.0, 2e-3, span18, lambda s: bvi.RoadProfile("A", 5.0, seed=s, amplitude="iso"),
                      n_modes=6)
    with pytest.warns(UserWarning, match=r"the road profile is 5 m long, shorter than the bridge \(18 m\)"):
        model.record(model.tables(50.0), np.random.SeedSequence(3))


def test_the_general_path_passes_the_initial_state_on():
    """No approach, a 40 m road on an 18 m prestressed span with camber (end moment 1 MN m; so not the
    direct path): the record with initial="none" is simulate's with initial="none", and differs from
    simulate's default start (the exact initial deflection)."""
    road_of = lambda s: bvi.RoadProfile("A", 40.0, seed=s, amplitude="iso")         # noqa: E731
    cambered = lambda level: bvi.Bridge(spans=[18.0], EI=3e9, m=2e3, zeta=0.02,      # noqa: E731
                                        prestress=bvi.Prestress(P=1e6, Mo=1e6))
    model = PassModel(CAR, 10.0, 2e-3, cambered, road_of, initial="none", n_modes=6)
    tables = model.tables(50.0)
    assert not model.batch(tables).direct
    got = model.record(tables, np.random.SeedSequence(4))
    road = road_of(np.random.SeedSequence(4).spawn(2)[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        runs = [bvi.simulate(tables.bridge, CAR, 10.0, dt=2e-3, modes=tables, road=road, **init)
                for init in ({"initial": "none"}, {})]
    ref, default = (r.vehicle_acceleration[r.bridge_record()] for r in runs)
    np.testing.assert_array_equal(got, ref)
    assert not np.allclose(got, default)


# ---- the direct path (PassBatch.direct True), against independent computations -------------------------
# A short span and a coarse step keep these fast: 18 m (P = L / (v dt) = 180 samples, even) and 17.9 m
# (P = 179, odd) at 25 m/s and dt = 4 ms, 3 modes.  With the default spacing (0.1 m) a road has L/0.1 = P
# cosines k = 1..P on its DFT grid: k = P aliases to bin 0, k = P/2 lies on the Nyquist bin (P even) or just
# below it (P odd), and k > P/2 fold onto P - k, so every branch of PassBatch.roads is exercised.
DAMPED = bvi.QuarterCar(1000.0, 4.0e4, 2.0e3)          # cv > 0: the road's rate du0 enters the record


def _setup(L, initial="none", speed=25.0, dt=4e-3, car=DAMPED, noise_std=None, n_record=None, cls="C",
           taper=1.0):
    from bvi_lib.analysis.pass_batch import PassBatch
    road_of = lambda s: bvi.RoadProfile(cls, L, seed=s, amplitude="iso", taper=taper)   # noqa: E731
    model = PassModel(car, speed, dt, lambda level: bvi.Bridge(spans=[L], EI=3e9, m=2e3, zeta=0.02,
                                                               prestress=bvi.Prestress(P=1e6, Mo=1e6)),
                      road_of, n_modes=3, initial=initial)
    tables = model.tables(50.0)
    extra = {} if noise_std is None else {"noise_std": noise_std}
    batch = PassBatch(tables, car, speed, dt, road_of, initial, 0.0,
                      model.n_record if n_record is None else n_record, **extra)
    return model, tables, batch, road_of


def _simulated(tables, road, initial, speed=25.0, dt=4e-3, car=DAMPED):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)          # the coarse-dt note of the 3rd mode
        res = bvi.simulate(tables.bridge, car, speed, dt=dt, modes=tables, road=road, initial=initial)
    return res.vehicle_acceleration[res.bridge_record()]


@pytest.mark.parametrize("L, P", [(18.0, 180), (17.9, 179)])
def test_roads_are_the_cosine_sums_of_eq_3_22_on_the_axle_grid(L, P):
    """Independent method: RoadProfile.__call__, the direct sum of the road's cosines (Eq. 3.22) times its
    end taper, and its slope, at the axle positions x_n = v n dt; initial="none" (w_0 = 0), so the rows of
    PassBatch.roads must be r(x_n) and v r'(x_n) to round-off (1e-11 of the peak).  P even and odd, with
    cosines folded from above P/2, on P/2 and on bin 0 (module comment above)."""
    model, tables, batch, road_of = _setup(L)
    assert batch.direct and batch.P == P and model.n_record == P + 1
    roads = [road_of(np.random.SeedSequence([7, j])) for j in range(2)]
    n = roads[0].components[0] * L
    assert n.size == P and n.max() == P                       # every bin, and beyond the Nyquist one
    u0, du0 = batch.roads(roads)
    x = 25.0 * 4e-3 * np.arange(P + 1)
    assert u0.shape == du0.shape == (2, P + 1)
    for j, road in enumerate(roads):
        r, dr = road(x), 25.0 * road(x, 1)
        assert np.max(np.abs(u0[j] - r)) < 1e-11 * np.max(np.abs(r))
        assert np.max(np.abs(du0[j] - dr)) < 1e-11 * np.max(np.abs(dr))


def test_run_is_the_coupled_kernel_of_simulate():
    """Independent path: bvi.simulate (coupled scheme) on a cubic road r(s) = 2 mm (s/L)^2 (1 - s/L) given
    with its slope (a FunctionRoad: its Hermite tables hold a cubic exactly), initial="none"; PassBatch.run
    on the same levels u0 = r(x_n), du0 = v r'(x_n) must give the record within 1e-7 of its peak (measured
    2e-9; the iterative scheme's tolerance 0.01 leaves errors ~1e-5)."""
    L = 18.0
    _, tables, batch, _ = _setup(L)
    r = lambda s: 2e-3 * (s / L) ** 2 * (1 - s / L)                        # noqa: E731
    dr = lambda s: 2e-3 * (2 * s / L**2 - 3 * s**2 / L**3)                 # noqa: E731
    ref = _simulated(tables, bvi.FunctionRoad(r, L, slope=dr), "none")
    x = 25.0 * 4e-3 * np.arange(181)
    got = batch.run(r(x), 25.0 * dr(x))
    assert got.shape == ref.shape == (181,)
    assert np.max(np.abs(got - ref)) < 1e-7 * np.max(np.abs(ref))


@pytest.mark.parametrize("initial", ["none", "exact", "modal"])
def test_records_follow_simulate_pass_by_pass_with_a_damped_car(initial):
    """Independent path: bvi.simulate of each pass (its road the first child of the pass's seed) with a
    damped car (cv = 2 kN s/m: the road's rate and the taper's slope enter) on each initial state; records
    of four seeds in one call within 1e-3 of the peak (simulate reads a cubic-Hermite table of the road,
    off by ~1e-4 here; a start from the road's rate at the second sample is off by 2e-3 to 0.13)."""
    L = 18.0
    model, tables, batch, road_of = _setup(L, initial)
    seeds = np.random.SeedSequence(11).spawn(4)
    got = batch.records(np.random.SeedSequence(11).spawn(4))
    assert got.shape == (4, model.n_record)
    for j, s in enumerate(seeds):
        ref = _simulated(tables, road_of(s.spawn(2)[0]), initial)
        assert np.max(np.abs(got[j] - ref)) < 1e-3 * np.max(np.abs(ref)), j


def test_records_are_batched_in_seed_order_each_road_built_once(monkeypatch):
    """Records of five seeds in batches of 2 (BATCH lowered) are, row by row, those of each seed alone
    (bitwise), and road_of is called once per pass after the one check at construction, which is given
    SeedSequence(0) (class docstring)."""
    from bvi_lib.analysis import pass_batch
    L, calls = 18.0, []

    def road_of(s):
        calls.append(s)
        return bvi.RoadProfile("C", L, seed=s, amplitude="iso")

    model, tables, _, _ = _setup(L)
    batch = pass_batch.PassBatch(tables, DAMPED, 25.0, 4e-3, road_of, "none", 0.0, model.n_record)
    assert len(calls) == 1 and calls[0].entropy == 0 and calls[0].spawn_key == ()
    alone = np.array([batch.records([s])[0] for s in np.random.SeedSequence(12).spawn(5)])
    del calls[:]
    monkeypatch.setattr(pass_batch, "BATCH", 2)
    got = batch.records(np.random.SeedSequence(12).spawn(5))
    assert len(calls) == 5
    assert np.array_equal(got, alone)
    assert len({row.tobytes() for row in got}) == 5


def test_records_noise_default_padding_and_a_record_too_long():
    """noise_std defaults to 0 (no noise: the record of noise_std=0.0, bitwise); a record one sample longer
    than the pass (L/(v dt) + 2) repeats the last sample (edge padding); two longer is refused with both
    counts."""
    L = 18.0
    model, tables, quiet, _ = _setup(L, noise_std=0.0)
    seeds = lambda: np.random.SeedSequence(13).spawn(2)                     # noqa: E731
    ref = quiet.records(seeds())
    _, _, default, _ = _setup(L)
    np.testing.assert_array_equal(default.records(seeds()), ref)
    _, _, longer, _ = _setup(L, n_record=model.n_record + 1)
    got = longer.records(seeds())
    assert got.shape == (2, model.n_record + 1)
    np.testing.assert_array_equal(got[:, :-1], ref)
    np.testing.assert_array_equal(got[:, -1], ref[:, -1])
    _, _, too_long, _ = _setup(L, n_record=model.n_record + 2)
    with pytest.raises(ValueError, match=r"^a simulated pass has 181 samples, expected 183$"):
        too_long.records(seeds())


def test_an_axle_grid_that_divides_the_road_is_direct_up_to_round_off_and_one_that_does_not_is_simulate():
    """17.9 m at 5 m/s and dt = 1 ms: L / (v dt) = 3579.9999999999995 in floating point, the integer
    3580 up to round-off (direct path); 18 m at 25 m/s, dt = 2.8 ms: 257.14 samples, not an integer, so
    each pass is bvi.simulate itself (bitwise)."""
    _, _, batch, _ = _setup(17.9, speed=5.0, dt=1e-3)
    assert batch.direct and batch.P == 3580
    model, tables, batch, road_of = _setup(18.0, dt=2.8e-3)
    assert not batch.direct
    seed = np.random.SeedSequence(14)
    got = batch.records([np.random.SeedSequence(14)])[0]
    np.testing.assert_array_equal(got, _simulated(tables, road_of(seed.spawn(2)[0]), "none", dt=2.8e-3))


def test_batches_of_two_speeds_on_one_bridge_keep_their_own_axle_tables():
    """Two PassBatches on the same Precomputation, at 25 and 20 m/s (181 and 226 steps), built one after
    the other: each one's records follow bvi.simulate at its own speed (1e-3 of the peak), i.e. the second
    did not reuse the first one's mode values under the axle."""
    L = 18.0
    model, tables, first, road_of = _setup(L)
    from bvi_lib.analysis.pass_batch import PassBatch
    second = PassBatch(tables, DAMPED, 20.0, 4e-3, road_of, "none", 0.0, int(round(L / 0.08)) + 1)
    assert second.direct and second.P == 225
    road = road_of(np.random.SeedSequence(15).spawn(2)[0])                  # the pass's road
    for batch, speed in ((first, 25.0), (second, 20.0)):
        got = batch.records([np.random.SeedSequence(15)])[0]
        ref = _simulated(tables, road, "none", speed=speed)
        assert got.shape == ref.shape
        assert np.max(np.abs(got - ref)) < 1e-3 * np.max(np.abs(ref))


def test_the_kernels_run_in_bvi_pass_threads_as_many_as_asked(monkeypatch):
    """BVI_PASS_THREADS=2: the passes of a batch run in the pool's two threads, named bvi-pass_0 and
    bvi-pass_1 (the first two passes meet at a barrier, so both threads are used; each pass is then held
    20 ms, so that a larger pool would show); 1: in the calling thread; inside a Dask worker 1 whatever the
    variable says.  The records are the same bitwise."""
    import threading
    from bvi_lib.analysis import pass_batch
    _, _, batch, _ = _setup(18.0)
    run, names, lock, pool = batch.run, [], threading.Lock(), {}

    def held(u0, du0):
        with lock:
            names.append(threading.current_thread().name)
            first_two = len(names) <= 2
        if first_two and pool["n"] == "2":
            pool["barrier"].wait()                      # 5 s timeout: BrokenBarrierError if run serially
        time.sleep(0.02)
        return run(u0, du0)

    batch.run = held
    records = {}
    for n in ("2", "1"):
        monkeypatch.setenv(pass_batch.THREADS_ENV, n)
        pool.update(n=n, barrier=threading.Barrier(2, timeout=5.0))
        del names[:]
        records[n] = batch.records(np.random.SeedSequence(16).spawn(6))
        expected = {"bvi-pass_0", "bvi-pass_1"} if n == "2" else {threading.current_thread().name}
        assert len(names) == 6 and set(names) == expected, names
    np.testing.assert_array_equal(records["1"], records["2"])
    monkeypatch.setenv(pass_batch.THREADS_ENV, "3")
    assert pass_batch.threads() == 3
    monkeypatch.setattr(pass_batch, "on_worker", lambda: True)
    assert pass_batch.threads() == 1


@pytest.mark.parametrize("taper", [1.0, 0.0])
def test_a_last_step_past_the_support_by_round_off_is_off_the_bridge_as_in_simulate(taper):
    """22.4 m at 20 m/s, dt = 4 ms: the last axle position v (280 dt) is 22.4 m + 3.6e-15 m, off the bridge
    for simulate (flat road at the bridge end's level, rate 0).  Independent path: bvi.simulate of the pass,
    exact initial deflection (slope 4e-3 at the support), damped car, with and without the road's end taper;
    every sample within 1e-4 of the peak (measured 2e-6; the on-bridge rate v w_0'(L) at the last step was
    4e-2 off before PassBatch.roads zeroed it there)."""
    L = 22.4
    model, tables, batch, road_of = _setup(L, "exact", speed=20.0, taper=taper)
    assert batch.direct and batch.P == 280 and 20.0 * (280 * 4e-3) > L
    road = road_of(np.random.SeedSequence(17).spawn(2)[0])
    got = batch.records([np.random.SeedSequence(17)])[0]
    ref = _simulated(tables, road, "exact", speed=20.0)
    assert got.shape == ref.shape == (281,)
    assert np.max(np.abs(got - ref)) < 1e-4 * np.max(np.abs(ref))


def test_the_initial_deflection_table_is_simulates_own():
    """17.9 m at 5 m/s, dt = 1 ms (an axle sample every 5 mm, between the nodes of a 1 cm table), the
    thesis's modal initial deflection, damped car.  Independent path: bvi.simulate of the pass, whose w_0
    table has the road's grid step (5 mm); records within 3e-4 of the peak (measured 4e-5; the rest is
    simulate's Hermite table of the road).  Before the modal slope at the supports was fixed
    (precompute.initial_table), a w_0 table on a 1 cm grid was 2e-3 off."""
    model, tables, batch, road_of = _setup(17.9, "modal", speed=5.0, dt=1e-3)
    assert batch.direct and batch.P == 3580
    road = road_of(np.random.SeedSequence(18).spawn(2)[0])
    got = batch.records([np.random.SeedSequence(18)])[0]
    ref = _simulated(tables, road, "modal", speed=5.0, dt=1e-3)
    assert got.shape == ref.shape == (3581,)
    assert np.max(np.abs(got - ref)) < 3e-4 * np.max(np.abs(ref))


def test_a_non_finite_road_level_stops_the_pass_naming_the_time_and_step():
    """No silent NaN: a NaN in the road level at step 5 (t = 5 dt = 0.02 s) makes the coupled kernel
    report divergence there, and PassBatch.run raises simulate's ConvergenceError with that time and step."""
    _, _, batch, _ = _setup(18.0)
    u0, du0 = np.zeros(181), np.zeros(181)
    u0[5] = np.nan
    with pytest.raises(bvi.ConvergenceError, match=r"^the simulation diverged at t = 0\.02 s \(step 5\)$"):
        batch.run(u0, du0)
