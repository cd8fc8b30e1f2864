"""Roads that continue beyond the bridge (simulate(approach_length=, exit_length=)).

Independent checks: the closed-form steady state of a damped quarter car on the
superposed cosines of the ISO profile (Eq. 3.22) on the approach; a vehicle at rest
on a smooth approach enters exactly as in a run without approach; run length and
the drive-by record window from the kinematics."""
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import thesis


@pytest.mark.slow
def test_damped_quarter_car_reaches_the_closed_form_steady_state_on_the_approach():
    """Body displacement z(t) = sum_i a_i |H(w_i)| cos(w_i t + phi_i + arg H(w_i)), w_i = 2 pi n_i v,
    H = (k + i w c)/(k - m w^2 + i w c), once the start transient has decayed (zeta = 0.3, 6 s)."""
    m, k = 1000.0, 4.0e4
    c = 2 * 0.3 * np.sqrt(k * m)
    car = bvi.QuarterCar(mv=m, kv=k, cv=c)
    bridge = thesis.chapter4_bridge(100.0)
    v, a = 10.0, 80.0
    road = bvi.RoadProfile("B", a + bridge.length + 5.0, seed=3, spacing=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = bvi.simulate(bridge, car, v, dt=1e-4, n_modes=3, road=road, approach_length=a, exit_length=5.0)
    n, amp, phase = road.components
    w = 2 * np.pi * n * v
    H = (k + 1j * w * c) / (k - m * w**2 + 1j * w * c)
    t = res.time
    window = (t >= 6.0) & (t <= 7.5)                        # front axle 20 m to 5 m before the bridge
    exact = (amp[:, None] * np.abs(H)[:, None] * np.cos(w[:, None] * t[None, window]
                                                        + (phase + np.angle(H))[:, None])).sum(axis=0)
    z = res.Z[window, 0]
    assert np.max(np.abs(z - exact)) < 1e-4 * np.max(np.abs(exact))      # measured 4.5e-6
    assert np.max(np.abs(exact)) > 1e-4                      # a real road response, not zeros


def test_vehicle_at_rest_on_a_smooth_approach_enters_as_without_approach():
    bridge = thesis.chapter4_bridge(100.0)
    car = thesis.table_4_2_quarter_car(1)
    v, dt = 10.0, 1e-3
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        plain = bvi.simulate(bridge, car, v, dt=dt, n_modes=4)
        longer = bvi.simulate(bridge, car, v, dt=dt, n_modes=4, approach_length=20.0, exit_length=10.0)
    rec = longer.bridge_record()
    assert rec.start == 2000                                   # 20 m at 10 m/s, dt = 1 ms
    a_plain, a_long = plain.vehicle_acceleration, longer.vehicle_acceleration[rec]
    assert a_long.size == a_plain.size
    np.testing.assert_allclose(a_long, a_plain, rtol=0, atol=1e-9 * np.max(np.abs(a_plain)))
    assert longer.time[-1] == pytest.approx((20.0 + bridge.length + 10.0) / v, abs=dt)
    assert np.all(longer.positions[rec, 0] >= -1e-9) and np.all(longer.positions[rec, -1] <= bridge.length + 1e-9)
    # the default record is the whole run, as before
    assert plain.bridge_record() == slice(0, plain.n_steps)


def test_rough_approach_makes_the_entry_state_random():
    """On a rough approach the damped vehicle arrives moving; the on-bridge road is the same profile."""
    bridge = thesis.chapter4_bridge(100.0)
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=4.0e3)
    road = bvi.RoadProfile("A", 30.0 + bridge.length, seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=3, road=road, approach_length=30.0)
        rest = bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=3, road="A")
    entry = res.bridge_record().start
    assert abs(res.Zd[entry, 0]) > 1e-4 and rest.Zd[0, 0] == 0.0


@pytest.mark.parametrize("kw, exc, match", [
    (dict(approach_length=-1.0), ValueError, "approach_length"),
    (dict(exit_length=float("nan")), ValueError, "exit_length"),
    (dict(approach_length=10.0, road=lambda x: 0 * x), TypeError, "RoadProfile"),
    (dict(approach_length=10.0, road=bvi.RoadProfile("A", 60.0)), ValueError, "needs 10 \\+ 60 \\+ 0 = 70 m"),
])
def test_bad_approach_arguments(kw, exc, match):
    with pytest.raises(exc, match=match):
        bvi.simulate(thesis.chapter4_bridge(100.0), thesis.table_4_2_quarter_car(1), 10.0, dt=1e-3, n_modes=2, **kw)
