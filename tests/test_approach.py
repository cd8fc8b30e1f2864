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
    (dict(approach_length=10.0, road=bvi.RoadProfile), TypeError, "RoadProfile"),
    (dict(approach_length=10.0, road=3.0), TypeError, "a Road"),
    (dict(exit_length=5.0, road=bvi.FunctionRoad(lambda s: 1e-3 * np.sin(s), 60.0)), ValueError, "needs 0 \\+ 60 \\+ 5 = 65 m"),
    (dict(approach_length=10.0, road=bvi.RoadProfile("A", 60.0)), ValueError, "needs 10 \\+ 60 \\+ 0 = 70 m"),
])
def test_bad_approach_arguments(kw, exc, match):
    with pytest.raises(exc, match=match):
        bvi.simulate(thesis.chapter4_bridge(100.0), thesis.table_4_2_quarter_car(1), 10.0, dt=1e-3, n_modes=2, **kw)


def rigid_road_response(vehicle, road, speed, t, approach):
    """The vehicle's DOFs on a rigid road, integrated by scipy's solve_ivp (RK45, rtol 1e-10)
    from its static equilibrium: M Z'' + C Z' + K Z = A^T (kc u + cc u'), u_k(t) = r(v t - d_k)
    with the road coordinate of axle k (independent of the bridge, Newmark and the road tables)."""
    from scipy.integrate import solve_ivp

    sys_ = vehicle.system()
    n = sys_.n_dof
    Minv = np.linalg.inv(sys_.M)

    def rhs(time, y):
        s = speed * time - sys_.offsets
        u, du = road(s), speed * road(s, 1)
        f = sys_.a.T @ (sys_.kc * u + sys_.cc * du)
        return np.concatenate([y[n:], Minv @ (f - sys_.C @ y[n:] - sys_.K @ y[:n])])

    s0 = -sys_.offsets
    y0 = np.concatenate([np.linalg.solve(sys_.K, sys_.a.T @ (sys_.kc * road(s0))), np.zeros(n)])
    sol = solve_ivp(rhs, (t[0], t[-1]), y0, t_eval=t, rtol=1e-10, atol=1e-12, max_step=2e-3)
    acc = np.array([rhs(ti, yi)[n:] for ti, yi in zip(sol.t, sol.y.T)])
    return sol.y[:n].T, acc


def test_half_car_on_a_sinusoid_through_the_exit_matches_an_independent_integration():
    """The issue's peer case: a half car over a sinusoidal road that goes on past a two-span bridge.
    On a bridge 10^6 times stiffer than chapter 4's (no weight, no camber: the deck stays flat
    within 1e-9 m) the run must equal the half car on the rigid road r(s), integrated by solve_ivp,
    along the approach, the bridge and the exit -- front axle on the exit, rear still on the bridge
    included.  The same run with the road cut at the bridge end (the thesis's flat exit) differs by
    far more: the test can tell the two apart."""
    base = thesis.chapter4_bridge(100.0)
    stiff = bvi.Bridge(spans=list(base.spans), EI=1e6 * base.EI, m=base.m, zeta=0.02, continuous=True)
    car = thesis.half_car()
    v, a, e = 15.0, 10.0, 12.0
    lam, amp = 4.0, 5e-3

    def r(s):
        return amp * np.sin(2 * np.pi * s / lam)
    road = bvi.FunctionRoad(r, a + stiff.length + e, slope=lambda s: amp * 2 * np.pi / lam * np.cos(2 * np.pi * s / lam))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)            # dt is coarse for the stiff deck's modes
        res = bvi.simulate(stiff, car, v, dt=2e-4, n_modes=2, road=road, approach_length=a, exit_length=e,
                           weight=False, initial="none")
        cut = bvi.simulate(stiff, car, v, dt=2e-4, n_modes=2, road=lambda x: r(x + a), approach_length=0.0,
                           weight=False, initial="none", t_extra=e / v)
    Z, acc = rigid_road_response(car, road, v, res.time, a)
    body = acc[:, 0]
    peak = np.abs(body).max()
    exit_steps = res.positions[:, 0] > stiff.length                      # front axle on the exit
    np.testing.assert_allclose(res.Z, Z, atol=1e-4 * np.abs(Z).max())                  # measured 8e-6
    assert np.abs(res.vehicle_acceleration - body).max() < 2e-4 * peak                 # measured 2.7e-5
    assert np.abs(res.vehicle_acceleration[exit_steps] - body[exit_steps]).max() < 2e-4 * peak   # 1.9e-6
    rec = res.bridge_record()
    n = min(cut.n_steps, res.n_steps - rec.start)
    flat_exit = np.abs(cut.vehicle_acceleration[:n] - body[rec.start:rec.start + n]).max()
    assert flat_exit > 0.5 * peak                                                     # measured 1.0


def test_plain_callable_runs_on_the_approach_and_exit_as_its_function_road():
    """A callable with approach/exit is read in road coordinates s (from the start of the approach)
    and recorded as the FunctionRoad it becomes; the same run with that FunctionRoad is identical."""
    bridge = thesis.chapter4_bridge(100.0)
    car = thesis.table_4_2_quarter_car(1)
    f = lambda s: 2e-3 * np.cos(2 * np.pi * s / 3.0)       # noqa: E731
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=3, road=f, approach_length=6.0, exit_length=4.5)
        again = bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=3, road=bvi.FunctionRoad(f, 70.5),
                             approach_length=6.0, exit_length=4.5)
    assert isinstance(res.road, bvi.FunctionRoad) and res.road.length == 70.5
    assert res.road == again.road and res.inputs["road"]["fingerprint"] == again.road.fingerprint
    np.testing.assert_array_equal(res.vehicle_acceleration, again.vehicle_acceleration)
