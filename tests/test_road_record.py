"""Measured roads (bvi_lib.model.road_record): CSV round trip, validation, identity, runs on and off the bridge."""
import pickle
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import thesis
from bvi_lib.model.road_record import read_csv, write_csv


def wave(s):
    return 2e-3 * np.sin(2 * np.pi * s / 3.0) + 1e-3 * np.cos(2 * np.pi * s / 1.3)


def test_csv_round_trip_equals_the_sampled_function(tmp_path):
    """Write samples of r(s) every 2 cm, read them back: the samples are bit-identical, the cubic
    spline is within the interpolation bound 5/384 h^4 max|r^(4)| of r(s) (h = 2 cm: 1.2e-9 m)
    more than 20 cm from the record's ends (its not-a-knot end conditions are less accurate), and
    a crossing with approach and exit on the record equals the crossing on the function itself."""
    L = 6.0 + 60.0 + 4.5
    x = np.arange(0.0, L + 1e-9, 0.02)
    path = write_csv(tmp_path / "profile.csv", x, wave(x), source="synthetic: 2 sines\nsecond line")
    road = read_csv(path)
    np.testing.assert_array_equal(road.x, x)
    np.testing.assert_array_equal(road.r, wave(x))
    assert road.source.startswith("synthetic: 2 sines\nsecond line") and "profile.csv" in road.source
    s = np.linspace(0.0, L, 20001)
    bound = 5 / 384 * 0.02**4 * (2e-3 * (2 * np.pi / 3.0)**4 + 1e-3 * (2 * np.pi / 1.3)**4)
    inner = (s > 0.2) & (s < L - 0.2)
    assert np.abs(road(s) - wave(s))[inner].max() < bound
    assert road == bvi.MeasuredRoad(x, wave(x)) and road.fingerprint == bvi.MeasuredRoad(x, wave(x)).fingerprint
    bridge = thesis.chapter4_bridge(100.0)
    car = thesis.table_4_2_quarter_car(1)
    kw = dict(dt=1e-3, n_modes=3, approach_length=6.0, exit_length=4.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        measured = bvi.simulate(bridge, car, 10.0, road=road, **kw)
        function = bvi.simulate(bridge, car, 10.0, road=bvi.FunctionRoad(wave, L), **kw)
    a_m, a_f = measured.vehicle_acceleration, function.vehicle_acceleration
    assert np.abs(a_m - a_f).max() < 1e-6 * np.abs(a_f).max()
    assert measured.inputs["road"]["samples"] == x.size and measured.road is road


def test_millimetre_column_and_start(tmp_path):
    p = tmp_path / "mm.csv"
    p.write_text("# profilometer, mm\nx_m,r_mm\n100.0,1.0\n100.5,2.0\n101.0,0.5\n101.5,-1.0\n102.0,0.0\n")
    road = read_csv(p, interpolation="linear")
    np.testing.assert_array_equal(road.r, [1e-3, 2e-3, 5e-4, -1e-3, 0.0])
    assert road.length == 2.0 and road(0.25)[0] == pytest.approx(1.5e-3) and road.kinked
    later = bvi.MeasuredRoad(road.x, road.r, start=100.5, interpolation="linear")
    assert later.length == 1.5 and later(0.0)[0] == pytest.approx(2e-3) and later != road
    assert road(-5.0)[0] == pytest.approx(1e-3) and road(50.0)[0] == 0.0 and road(50.0, 1)[0] == 0.0


@pytest.mark.parametrize("text, match", [
    ("x_m,r_m\n0,0\n1,nan\n2,0\n3,0\n", "non-finite"),
    ("x_m,r_m\n0,0\n1,\n2,0\n3,0\n", "line 3"),
    ("x_m,r_m\n0,0\n2,0\n1,0\n3,0\n", "unsorted"),
    ("x_m,r_m\n0,0\n1,0\n1,0\n3,0\n", "repeated"),
    ("x,r\n0,0\n1,0\n2,0\n3,0\n", "the unit is in the name"),
    ("x_m,r_m\n0,0\n1,0\n", "at least 4 samples"),
])
def test_bad_records_are_refused(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ValueError, match=match):
        read_csv(p)


def test_short_record_coarse_sampling_and_identity_in_runs():
    """A record shorter than approach + bridge + exit is refused with the lengths; a record sampled
    coarser than v/(10 f_max) warns; two records differing in one sample are different roads, also
    for a shared Precomputation (its road tables are keyed by the fingerprint)."""
    bridge = thesis.chapter4_bridge(100.0)
    car = bvi.QuarterCar(1000.0, 4.0e5, 2.0e3)                      # 3.2 Hz
    x = np.arange(0.0, 70.0, 0.05)
    road = bvi.MeasuredRoad(x, wave(x))
    with pytest.raises(ValueError, match=r"69.95 m long; approach \+ bridge \+ exit needs 6 \+ 60 \+ 5 = 71 m"):
        bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=2, road=road, approach_length=6.0, exit_length=5.0)
    coarse = bvi.MeasuredRoad(np.arange(0.0, 70.0, 0.5), wave(np.arange(0.0, 70.0, 0.5)))
    with pytest.warns(UserWarning, match="sampled every 0.5 m, coarser than the vehicle needs"):
        bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=2, road=coarse, approach_length=5.0)
    pre = bvi.Precomputation(bvi.modal_analysis(bridge, 3))
    other_r = wave(x)
    other_r[600] += 5e-3                                                    # one sample on the bridge
    other = bvi.MeasuredRoad(x, other_r)
    assert other != road and other.fingerprint != road.fingerprint
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        a1 = bvi.simulate(bridge, car, 10.0, dt=1e-3, modes=pre, road=road).vehicle_acceleration
        a2 = bvi.simulate(bridge, car, 10.0, dt=1e-3, modes=pre, road=other).vehicle_acceleration
    assert np.abs(a1 - a2).max() > 1e-3 * np.abs(a1).max()
    again = pickle.loads(pickle.dumps(road))                       # sweeps send roads to workers
    assert again == road and np.array_equal(again(x[:50]), road(x[:50]))
    key = bvi.cache.key_string({"road": road})
    assert road.fingerprint in key and key != bvi.cache.key_string({"road": other})


def test_samples_are_validated():
    x = np.arange(10.0)
    with pytest.raises(ValueError, match="same length"):
        bvi.MeasuredRoad(x, np.zeros(9))
    with pytest.raises(ValueError, match="first at index 3"):
        bvi.MeasuredRoad(x, np.where(x == 3, np.nan, 0.0))
    with pytest.raises(ValueError, match="start"):
        bvi.MeasuredRoad(x, np.zeros(10), start=9.0)
    with pytest.raises(ValueError, match="interpolation"):
        bvi.MeasuredRoad(x, np.zeros(10), interpolation="akima")


def test_a_sweep_over_a_measured_road_is_stored_under_its_fingerprint(tmp_path):
    """bvi.sweep with the road in its key: the same record reuses the stored chunks, a record that
    differs in one sample does not (the key holds road.fingerprint)."""
    bridge = thesis.chapter4_bridge(100.0)
    car = thesis.table_4_2_quarter_car(1)
    x = np.arange(0.0, 70.0, 0.05)
    calls = []

    def peak(v, road):
        calls.append(v)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            return float(np.abs(bvi.simulate(bridge, car, v, dt=2e-3, n_modes=2, road=road, approach_length=5.0,
                                             exit_length=4.0).vehicle_acceleration).max())

    def run(road):
        return bvi.sweep(lambda v: peak(v, road), {"v": [10.0, 15.0]}, client=None, progress=False,
                         store=tmp_path / "sweeps", key={"road": road})
    a = bvi.MeasuredRoad(x, wave(x))
    first = run(a)
    assert len(calls) == 2
    again = run(bvi.MeasuredRoad(x, wave(x)))
    assert len(calls) == 2 and again.result(v=15.0) == first.result(v=15.0)
    r2 = wave(x)
    r2[300] += 1e-3
    run(bvi.MeasuredRoad(x, r2))
    assert len(calls) == 4
