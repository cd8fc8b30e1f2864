"""simulate(): analytical and independent references, scheme agreement,
convergence, static limit, convoys and bad input."""
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import reference, thesis

# Green & Cebon (Ref. [6]), thesis Section 2.4.2
REF6 = dict(spans=[40.0], EI=1.27e11, m=12000.0, zeta=0.02)
REF6_CAR = bvi.QuarterCar(mv=76800.0, kv=3.1e7, cv=1.54e5)
# Ref. [21] rigid bar, thesis Section 2.4.2
REF21 = dict(spans=[30.0], EI=2.94e10 * 8.65, m=3.6e4, zeta=0.0)
REF21_BAR = bvi.RigidBar(Mv=5.4e5, Iv=1.38e7, kv=4.135e7, cv=0.0, d=17.5)


@pytest.mark.parametrize("zeta", [0.0, 0.05])
@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.5, 1.0])
def test_moving_force_against_fryba(alpha, zeta):
    """Constant force on a simply supported beam: Fryba's series, within 0.5 %
    of the peak deflection (speed parameter alpha = v / (2 f1 L))."""
    bridge = bvi.Bridge(spans=[40.0], EI=1.27e11, m=12000.0, zeta=zeta)
    f1 = (np.pi / 40.0) ** 2 * np.sqrt(1.27e11 / 12000.0) / (2 * np.pi)
    v = alpha * 2 * f1 * 40.0
    res = bvi.simulate(bridge, bvi.MovingForce(1e5), speed=v, dt=5e-5, n_modes=10)
    on = res.time <= 40.0 / v
    w = res.bridge_displacement(20.0)[on]
    exact = reference.fryba_moving_force(bridge, 1e5, v, 20.0, res.time[on], n_modes=10)
    assert np.max(np.abs(w - exact)) < 0.005 * np.max(np.abs(exact))


@pytest.mark.parametrize("case", ["ref6", "ref21"])
@pytest.mark.slow
def test_verification_vehicles_against_ode_reference(case):
    """Ref. [6] quarter car (thesis Fig. 2.6) and Ref. [21] rigid bar (Figs.
    2.8-2.9): midspan deflection within 0.5 % and body acceleration within 1 %
    of the peak of an independent adaptive ODE integration of the same model."""
    kw, veh, v = (REF6, REF6_CAR, 25.6) if case == "ref6" else (REF21, REF21_BAR, 27.78)
    bridge = bvi.Bridge(**kw)
    res = bvi.simulate(bridge, veh, speed=v, dt=1e-4, n_modes=5)
    ref = reference.ode_reference(bridge, veh, v, res.time[::10], n_modes=5)
    w = res.bridge_displacement(bridge.length / 2)[::10]
    assert np.max(np.abs(w - ref.midspan)) < 0.005 * np.max(np.abs(ref.midspan))
    a = res.vehicle_acceleration[::10]
    assert np.max(np.abs(a - ref.Zdd[:, 0])) < 0.01 * np.max(np.abs(ref.Zdd[:, 0]))
    if case == "ref6":
        # the static midspan deflection P L^3 / 48 EI bounds the order of the response
        ws = 76800 * bvi.G * 40.0**3 / (48 * 1.27e11)
        assert 0.9 * ws < -w.min() < 1.5 * ws


@pytest.fixture(scope="module")
def ch3_runs():
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    car = thesis.half_car()
    return {s: bvi.simulate(bridge, car, speed=30.0, dt=1e-4, scheme=s) for s in ("coupled", "iterative")}


def test_coupled_and_iterative_agree(ch3_runs):
    """Within the iteration tolerance (1 % of the peak), in fact far closer."""
    c, i = ch3_runs["coupled"], ch3_runs["iterative"]
    for a, b in ((c.vehicle_acceleration, i.vehicle_acceleration),
                 (c.contact_forces, i.contact_forces),
                 (c.bridge_displacement(9.0), i.bridge_displacement(9.0))):
        assert np.max(np.abs(a - b)) < 0.01 * np.max(np.abs(a))


def test_iterative_scheme_iterates_to_the_coupled_solution():
    """With a tight tolerance the thesis's scheme must iterate (more than one
    pass on some steps) and then coincides with the coupled solution."""
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    car = thesis.half_car()
    c = bvi.simulate(bridge, car, speed=30.0, dt=1e-3, n_modes=4)
    i = bvi.simulate(bridge, car, speed=30.0, dt=1e-3, n_modes=4, scheme="iterative", tol=1e-10)
    assert i.iterations.max() >= 2
    a = c.vehicle_acceleration
    assert np.max(np.abs(i.vehicle_acceleration - a)) < 1e-6 * np.max(np.abs(a))


def test_convergence_in_dt():
    """Second order: halving dt reduces the change of the peak acceleration."""
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    car = thesis.half_car()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        peaks = [np.max(np.abs(bvi.simulate(bridge, car, 30.0, dt=dt).vehicle_acceleration))
                 for dt in (1e-3, 5e-4, 2.5e-4)]
    d1, d2 = abs(peaks[1] - peaks[0]), abs(peaks[2] - peaks[1])
    assert d2 < 0.5 * d1
    assert d2 < 0.01 * peaks[2]


@pytest.mark.slow
def test_convergence_in_modes():
    """Midspan deflection converges with the number of modes (10 vs 20 within 0.5 %)."""
    bridge = thesis.table_2_1_bridge(2)
    car = thesis.half_car()
    w = {n: bvi.simulate(bridge, car, 20.0, dt=1e-4, n_modes=n, method="fe").bridge_displacement(9.0)
         for n in (2, 10, 20)}
    peak = np.max(np.abs(w[20]))
    assert np.max(np.abs(w[10] - w[20])) < 0.005 * peak
    assert np.max(np.abs(w[2] - w[20])) > np.max(np.abs(w[10] - w[20]))


@pytest.mark.slow
def test_half_car_creeping_reproduces_statics():
    """v -> 0: the response equals the static deflection under the static axle
    loads and the tire forces equal those loads (Eq. 2.19 static part)."""
    bridge = thesis.table_2_1_bridge(2)
    car = thesis.half_car()
    res = bvi.simulate(bridge, car, speed=1.0, dt=2e-3, n_modes=4, method="fe")
    w = res.bridge_displacement(9.0)
    ws = res.static_displacement(9.0)[:, 0]
    assert np.max(np.abs(w - ws)) < 0.01 * np.max(np.abs(ws))
    np.testing.assert_allclose(res.contact_forces, np.broadcast_to(-car.static_axle_loads, res.contact_forces.shape), rtol=2e-3)
    # the modal static solution agrees with exact beam theory under the same loads
    ex = res.static_displacement(9.0, static="exact")[:, 0]
    assert np.max(np.abs(ws - ex)) < 0.02 * np.max(np.abs(ex))


def test_convoy_geometry_and_responses():
    bridge = thesis.table_2_1_bridge(2)
    cars = [thesis.half_car()] * 3
    res = bvi.simulate(bridge, cars, speed=20.0, dt=2e-4, gap=10.0)
    wb = cars[0].s1 + cars[0].s2
    np.testing.assert_allclose(res.axle_offsets, [0, wb, wb + 10, 2 * wb + 10, 2 * wb + 20, 3 * wb + 20])
    assert res.time[-1] == pytest.approx((36.0 + 3 * wb + 20) / 20.0, abs=2e-4)
    accs = [res.acceleration_of(i) for i in range(3)]
    assert all(np.max(np.abs(a)) > 0 for a in accs)
    # an isolated vehicle sees nothing of the others before they arrive: the third vehicle's
    # response before it enters is zero (rigid approach)
    before = res.positions[:, 4] < 0
    assert np.max(np.abs(accs[2][before])) < 1e-9


def test_absolute_displacement_adds_initial_shape():
    bridge = thesis.table_2_1_bridge(2)
    res = bvi.simulate(bridge, thesis.half_car(), speed=20.0, dt=5e-4, n_modes=6)
    w0 = bvi.initial_deflection(bridge, [9.0])[0]
    np.testing.assert_allclose(res.bridge_displacement(9.0, absolute=True), res.bridge_displacement(9.0) + w0)
    under = res.displacement_under_wheels()
    assert np.all(np.isnan(under[~res.on_bridge])) and np.all(np.isfinite(under[res.on_bridge]))


def test_settled_left_support_no_jump_at_entry():
    """The vehicle starts in equilibrium on the approach at the settled level:
    body at -0.072 m, at rest, zero body acceleration; the tire springs carry
    the static loads and only the front tire's damper feels the slope of the
    settled span it starts to climb, c_t1 v w0'(0)."""
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    car = thesis.half_car()
    res = bvi.simulate(bridge, car, speed=30.0, dt=1e-4)
    z, zd, _ = res.vehicle_dofs(0)["z_c"]
    assert z[0] == pytest.approx(-0.072, rel=1e-12) and zd[0] == 0.0
    assert res.vehicle_acceleration[0] == pytest.approx(0.0, abs=1e-12)
    from bvi_lib.model.statics import beam_column_deflection
    slope = beam_column_deflection(bridge, np.array([0.0]), q=-bridge.m * bvi.G, derivative=1)[0]
    expected = -car.static_axle_loads - np.array([car.ct1 * 30.0 * slope, 0.0])
    np.testing.assert_allclose(res.contact_forces[0], expected, rtol=1e-9)


def test_roughness_class_scaling_of_vehicle_response():
    """Linear system: on a rigid-enough road the roughness-driven part of the
    response scales with r; class C (= 2 B) doubles the difference from smooth."""
    bridge = thesis.table_2_1_bridge(2, prestress_pct=0.0)
    car = bvi.QuarterCar(mv=1000.0, kv=1e5, cv=1e3)
    a = {c: bvi.simulate(bridge, car, 20.0, dt=2e-4, road=None if c == "S" else bvi.RoadProfile(c, 36.0, seed=3)).vehicle_acceleration
         for c in ("S", "B", "C")}
    np.testing.assert_allclose(a["C"] - a["S"], 2 * (a["B"] - a["S"]), atol=1e-9 * np.abs(a["C"]).max())


@pytest.mark.parametrize("kw, exc, match", [
    (dict(speed=0.0), ValueError, "speed"),
    (dict(speed=-5.0), ValueError, "speed"),
    (dict(dt=0.0), ValueError, "dt"),
    (dict(scheme="explicit"), ValueError, "scheme"),
    (dict(gap=0.0), ValueError, "gap"),
    (dict(road="Z"), ValueError, "road_class"),
    (dict(road=lambda x: np.full_like(x, np.nan)), ValueError, "non-finite"),
    pytest.param(dict(road=lambda x: np.full_like(x, 1e305)), bvi.ConvergenceError, "diverged",
                 marks=pytest.mark.filterwarnings("ignore:the road callable reaches")),   # warned, then diverges
    (dict(scheme="iterative", tol=1e-14, max_iter=1), bvi.ConvergenceError, "did not converge"),
])
def test_bad_input(kw, exc, match):
    bridge = thesis.table_2_1_bridge(2)
    args = dict(speed=20.0, dt=1e-3, n_modes=4)
    args.update(kw)
    with pytest.raises(exc, match=match):
        bvi.simulate(bridge, thesis.half_car(), **args)


def test_coarse_time_step_warns_with_the_period():
    bridge = thesis.table_2_1_bridge(2)
    with pytest.warns(UserWarning, match=r"mode 10 .*period"):
        bvi.simulate(bridge, bvi.MovingForce(1e4), speed=20.0, dt=1e-3, n_modes=10)


def test_superposition_of_excitation_sources():
    """Linearity: response on class C road = smooth-road response + 4 x the
    response to class A roughness alone (no initial deflection, no weight)."""
    b = thesis.chapter4_bridge(100)
    md = bvi.modal_analysis(b, 10, "ritz", n_functions=12)
    car = bvi.QuarterCar(1e3, 4e4)
    full = bvi.simulate(b, car, 30.0, dt=1e-4, modes=md, road=bvi.RoadProfile("C", 60.0, seed=1))
    smooth = bvi.simulate(b, car, 30.0, dt=1e-4, modes=md)
    rough = bvi.simulate(b, car, 30.0, dt=1e-4, modes=md, road=bvi.RoadProfile("A", 60.0, seed=1),
                         initial="none", weight=False)
    a = full.vehicle_acceleration
    np.testing.assert_allclose(a, smooth.vehicle_acceleration + 4 * rough.vehicle_acceleration,
                               atol=1e-7 * np.abs(a).max())


def test_point_load_response_settles_to_the_modal_static_deflection():
    """A constant point force on a damped bridge (zeta = 0.3): the Newmark response
    (forced.point_load_response) settles to the modal static solution
    sum_i W_i(x0) W_i(x) F / omega_i^2 (statics.static_deflection with the same modes)."""
    from bvi_lib.solve.forced import point_load_response

    with pytest.warns(UserWarning, match="zeta = 0.3 is far above"):       # heavy damping on purpose
        bridge = bvi.Bridge(spans=[18.0, 18.0], EI=3.2448e9, m=2052.0, zeta=0.3)
    modes = bvi.modal_analysis(bridge, 6, n_functions=12)
    t = np.arange(0.0, 20.0, 2e-3)
    r = point_load_response(modes, 9.0, np.full(t.size, -9e4), t)
    x = np.array([5.0, 9.0, 27.0])
    static = bvi.static_deflection(bridge, x, [9.0], [-9e4], modes)
    np.testing.assert_allclose(r.displacement(x)[-1], static, rtol=1e-6, atol=1e-12)
    assert r.displacement(9.0).shape == t.shape and r.acceleration(x).shape == (t.size, 3)
    assert abs(r.acceleration(9.0)[-1]) < 1e-6 * abs(r.acceleration(9.0)).max()


def test_precomputation_cache_builds_once_per_bridge():
    """Equal bridges share one Precomputation; another bridge gets its own; the modes are those of modal_analysis."""
    from bvi_lib import thesis
    cache = bvi.PrecomputationCache(4, "ritz", n_functions=12)
    a, b = cache(thesis.chapter4_bridge(100)), cache(thesis.chapter4_bridge(100))
    c = cache(thesis.chapter4_bridge(60))
    assert a is b and a is not c and len(cache) == 2
    np.testing.assert_array_equal(a.modes.frequencies_hz,
                                  bvi.modal_analysis(thesis.chapter4_bridge(100), 4, "ritz", n_functions=12).frequencies_hz)


def _scipy_spans(table, x):
    """The former evaluation of a HermiteTable: scipy's CubicHermiteSpline of each span on its points."""
    from scipy.interpolate import CubicHermiteSpline
    splines = [CubicHermiteSpline(*span) for span in table.nodes]
    span = np.clip(np.searchsorted(table.edges, x, side="right") - 1, 0, len(splines) - 1)
    shape = (x.size,) + splines[0].c.shape[2:]
    W, dW = np.zeros(shape), np.zeros(shape)
    for s, sp in enumerate(splines):
        m = span == s
        W[m], dW[m] = sp(x[m]), sp(x[m], 1)
    return W, dW


def _awkward_points(bridge, table, rng):
    """Random points, every grid node, both sides of the inner support, the ends, a little beyond."""
    L = bridge.length
    nodes = np.concatenate([span[0] for span in table.nodes])
    return np.concatenate([rng.uniform(0.0, L, 5000), nodes, [0.0, 18.0, L, np.nextafter(18.0, 0.0),
                                                              np.nextafter(18.0, L), -1e-3, L + 1e-3]])


@pytest.mark.parametrize("method,n_modes", [("ritz", 10), ("fe", 40)])
def test_compiled_mode_tables_are_bitwise_scipy(method, n_modes):
    """HermiteTable (coefficients in numpy, evaluated compiled: the mode tables of every run) against
    scipy's CubicHermiteSpline per span (the former path): the same bits from __call__ (points in random order, every grid node,
    both sides of the inner support, the ends, slightly beyond) and from fill (axle tables: two axles
    3 m apart moving on; untouched off the bridge)."""
    from bvi_lib.solve.precompute import ModeTable
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    table = ModeTable(bvi.modal_analysis(bridge, n_modes, method))
    x = _awkward_points(bridge, table, np.random.default_rng(1))
    for got, ref in zip(table(x), _scipy_spans(table, x)):
        np.testing.assert_array_equal(got, ref)
    xs = np.sort(x)
    X = np.stack([xs, xs - 3.0], axis=1)
    on = (X >= 0.0) & (X <= bridge.length)
    W, dW = np.full(X.shape + (n_modes,), 7.0), np.full(X.shape + (n_modes,), 7.0)
    table.fill(X, on, W, dW)
    for k in range(2):
        ref_W, ref_dW = _scipy_spans(table, X[on[:, k], k])
        np.testing.assert_array_equal(W[on[:, k], k], ref_W)
        np.testing.assert_array_equal(dW[on[:, k], k], ref_dW)
        assert np.all(W[~on[:, k], k] == 7.0) and np.all(dW[~on[:, k], k] == 7.0)     # off the bridge: untouched


@pytest.mark.parametrize("road", [None, "B"])
def test_compiled_road_tables_are_bitwise_scipy(road):
    """The road table (initial deflection + roughness, scalar values) against scipy per span."""
    from bvi_lib.solve.precompute import Precomputation
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    pre = Precomputation(bvi.modal_analysis(bridge, 4))
    from bvi_lib.model.road import road_function
    table = pre.profile(road_function(None if road is None else bvi.RoadProfile(road, 36.0, seed=3), 36.0), "exact")
    x = _awkward_points(bridge, table, np.random.default_rng(2))
    u, du = table(x)
    assert u.shape == du.shape == x.shape
    for got, ref in zip((u, du), _scipy_spans(table, x)):
        np.testing.assert_array_equal(got, ref)
    assert np.all(np.isnan(table(np.array([np.nan]))[0]))


def test_plain_basis_and_n_modes_reuse_their_tables():
    """simulate without a Precomputation keeps one per basis (precompute.shared_precomputation):
    repeated calls with n_modes only, or with one ModalBasis object, reuse the same tables and
    modes, and give the same bits as a run on a fresh Precomputation; the least recently used
    of more than KEEP_BASES bases is dropped."""
    from bvi_lib import precompute
    precompute.clear_shared()
    bridge = thesis.chapter4_bridge(100)
    car = bvi.QuarterCar(1000.0, 4e5)
    r1 = bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=4)
    r2 = bvi.simulate(thesis.chapter4_bridge(100), car, 10.0, dt=1e-3, n_modes=4)      # an equal bridge
    assert r1.tables is r2.tables and r1.modes is r2.modes
    fresh = bvi.simulate(bridge, car, 10.0, dt=1e-3, modes=bvi.Precomputation(bvi.modal_analysis(bridge, 4)))
    np.testing.assert_array_equal(r2.q, fresh.q)
    np.testing.assert_array_equal(r2.contact_forces, fresh.contact_forces)
    basis = bvi.modal_analysis(bridge, 4)
    r3, r4 = (bvi.simulate(bridge, car, 10.0, dt=1e-3, modes=basis) for _ in range(2))
    assert r3.tables is r4.tables and r3.tables.modes is basis and r3.tables is not r1.tables
    np.testing.assert_array_equal(r3.q, fresh.q)
    assert bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=3).tables is not r1.tables   # other settings
    for level in (60.0, 70.0, 80.0):
        bvi.simulate(thesis.chapter4_bridge(level), car, 10.0, dt=1e-3, n_modes=4)
    assert len(precompute.SHARED) == precompute.KEEP_BASES
    assert bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=4).tables is not r1.tables    # dropped, rebuilt
    precompute.clear_shared()


def test_blockwise_axle_tables_give_the_bits_of_the_whole_table(monkeypatch):
    """A run whose axle table exceeds precompute.KEEP_AXLE_BYTES runs the coupled kernel block by
    block on tables evaluated just before use (simulate.run_kernel): the same bits as the run on the
    whole table (reference: the same run with the limit raised), here with blocks of 97 steps, an
    approach, a rough road and a convoy, and the whole table is then not built."""
    from bvi_lib import precompute
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    cars = [thesis.half_car(), bvi.QuarterCar(1000.0, 4e5)]
    pre = bvi.Precomputation(bvi.modal_analysis(bridge, 6))
    kw = dict(dt=1e-3, modes=pre, road=bvi.RoadProfile("B", 60.0, seed=3), approach_length=10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        whole = bvi.simulate(bridge, cars, 20.0, **kw)
        monkeypatch.setattr(precompute, "KEEP_AXLE_BYTES", 0)
        monkeypatch.setattr(precompute, "AXLE_BLOCK_STEPS", 97)
        built, fresh = [], bvi.Precomputation(pre.modes)
        monkeypatch.setattr(fresh, "axle_modes", lambda *a: built.append(a))
        blocks = bvi.simulate(bridge, cars, 20.0, **dict(kw, modes=fresh))
    assert not built and blocks.n_steps > 10 * 97
    for name in ("q", "qd", "qdd", "Z", "Zd", "Zdd", "contact_forces"):
        np.testing.assert_array_equal(getattr(blocks, name), getattr(whole, name))


@pytest.mark.parametrize("spans, continuous", [([17.9], True), ([20.0, 30.0], True), ([20.0, 30.0], False)])
def test_the_modal_initial_slope_table_is_the_slope_of_the_modes(spans, continuous):
    """initial="modal": w_0 = sum_i (W_i . rhs / omega_i^2) W_i (Eq. 2.8 at rest), so its slope is the same sum
    of the modes' own slopes W_i' (ModalBasis.shapes(x, 1), the derivative of the basis functions, no
    differencing).  The table's difference quotients must match it at every node: at the bridge's ends
    (where a central difference clipped to [0, L] once gave half the slope), at a hinge (the one-sided slope
    of each span; a difference across the kink gave 134 % errors) and over a continuous interior support."""
    from bvi_lib.model.bridge import G
    from bvi_lib.solve import precompute
    b = bvi.Bridge(spans=spans, EI=3e9, m=2e3, prestress=bvi.Prestress(P=1e6, e=0.3), continuous=continuous,
                   gravity=True)
    modes = bvi.modal_analysis(b, 6)
    coef = (modes.end_moment_load(b.Mo) + modes.uniform_load(-b.m * G)) / modes.omega ** 2
    for g, inner, w0, dw0 in precompute.initial_table(b, modes, "modal", 0.005):
        ref = modes.shapes(inner, 1).T @ coef
        np.testing.assert_allclose(dw0, ref, rtol=0, atol=1e-7 * np.abs(ref).max())
        np.testing.assert_allclose(w0, modes.shapes(g).T @ coef, rtol=0, atol=1e-12 * np.abs(w0).max())
