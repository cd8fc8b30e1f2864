"""bvi_lib.analysis.pass_batch, the general path (PassBatch.direct False: an approach road, a road that
is not exactly the bridge's length): each pass is bvi.simulate itself with the model's settings, and of
simulate's warnings only the coarse-dt note is silenced.  Written to kill the survivors of the mutation
run of this module (tools/mutation-report.md); tests/test_identify.py checks the direct path against
simulate."""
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
