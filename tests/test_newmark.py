"""The compiled Newmark kernels on single-degree-of-freedom oscillators.

Both kernels are run with one bridge mode and one vehicle DOF on a rigid
road (no axle on the bridge): two independent oscillators.  References:
the exact discrete Newmark response (average acceleration: period
elongation tan(Omega dt/2) = omega dt/2, no amplitude error) and the exact
continuous damped response (second-order convergence).

Then the iterative scheme's convergence test, against the coupled scheme (an
exact solve of the same step equations): stiff tires, soft to moderately
stiff vehicles, a vehicle too heavy for the iteration, and iteration counts.
"""
import contextlib
import dataclasses
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import thesis
from bvi_lib import newmark
from bvi_lib.solve.reference import newmark_sdof_free


def _run(scheme, omega_b, zeta_b, m, k, c, dt, n, x0b=1.0, x0v=0.02):
    phi = np.zeros((n, 1, 1)); dphi = np.zeros_like(phi)
    u0 = np.zeros((n, 1)); du0 = np.zeros_like(u0)
    A = np.array([[1.0]])
    X0 = np.array([x0b, x0v]); Xd0 = np.zeros(2)
    Xdd0 = np.array([-omega_b**2 * x0b, -k / m * x0v])
    outs = [np.zeros((n, 1)) for _ in range(6)] + [np.zeros((n, 1))]
    args = ((np.array([omega_b**2]), np.array([2 * zeta_b * omega_b])),
            (np.array([[m]]), np.array([[c]]), np.array([[k]]), A, np.array([k]), np.array([c]), np.array([0.0])),
            (phi, dphi, u0, du0), 10.0, newmark.newmark_constants(dt), (X0, Xd0, Xdd0))
    if scheme == "coupled":
        status, _ = newmark.run_coupled(*args, tuple(outs))
    else:
        status, _ = newmark.run_iterative(*args, (1e-10, 1e-12, 50), tuple(outs), np.zeros(n, dtype=np.int64))
    assert status == newmark.OK
    return outs[0][:, 0], outs[3][:, 0]


@pytest.mark.parametrize("scheme", ["coupled", "iterative"])
@pytest.mark.slow
def test_undamped_matches_exact_discrete_newmark(scheme):
    wb, m, k, dt, n = 2 * np.pi * 3.0, 300.0, 7.85e5, 2e-3, 2000
    qb, zv = _run(scheme, wb, 0.0, m, k, 0.0, dt, n)
    np.testing.assert_allclose(qb, newmark_sdof_free(wb, dt, n, 1.0), atol=1e-10)
    np.testing.assert_allclose(zv, newmark_sdof_free(np.sqrt(k / m), dt, n, 0.02), atol=1e-12)


@pytest.mark.parametrize("scheme", ["coupled", "iterative"])
def test_a_one_dof_vehicle_steps_as_the_exact_discrete_newmark(scheme):
    """The quick tier's check of the vehicle's own step in both kernels (the slow test above runs 2000
    steps): a one-DOF vehicle decoupled from the bridge (phi = 0), 200 steps, against newmark_sdof_free,
    the closed form of the average-acceleration recurrence (reference.py)."""
    wb, m, k, dt, n = 2 * np.pi * 3.0, 300.0, 7.85e5, 2e-3, 200
    _, zv = _run(scheme, wb, 0.0, m, k, 0.0, dt, n)
    np.testing.assert_allclose(zv, newmark_sdof_free(np.sqrt(k / m), dt, n, 0.02), atol=1e-12)


@pytest.mark.parametrize("scheme", ["coupled", "iterative"])
def test_damped_converges_to_exact_at_second_order(scheme):
    """x = e^{-z w t}(cos wd t + z w/wd sin wd t): error falls 4x per halving of dt."""
    wb, zb = 2 * np.pi * 3.0, 0.05
    T = 2.0
    errs = []
    for dt in (4e-3, 2e-3, 1e-3):
        n = int(round(T / dt)) + 1
        t = dt * np.arange(n)
        qb, _ = _run(scheme, wb, zb, 300.0, 7.85e5, 100.0, dt, n)
        wd = wb * np.sqrt(1 - zb**2)
        exact = np.exp(-zb * wb * t) * (np.cos(wd * t) + zb * wb / wd * np.sin(wd * t))
        errs.append(np.max(np.abs(qb - exact)))
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.1)
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.1)
    assert errs[2] < 2e-3


def test_divergence_is_reported():
    n = 50
    phi = np.full((n, 1, 1), 0.01); dphi = np.zeros_like(phi)
    u0 = np.full((n, 1), 1e305); du0 = np.zeros_like(u0)
    outs = [np.zeros((n, 1)) for _ in range(7)]
    status, step = newmark.run_coupled((np.array([1.0]), np.array([0.0])),
                                       (np.array([[1.0]]), np.array([[0.0]]), np.array([[1e6]]), np.array([[1.0]]),
                                        np.array([1e6]), np.array([0.0]), np.array([0.0])),
                                       (phi, dphi, u0, du0), 1.0, newmark.newmark_constants(1e-3),
                                       (np.zeros(2), np.zeros(2), np.zeros(2)), tuple(outs))
    assert status == newmark.DIVERGED and step == 1


# ----------------------------------------------------------------------
# The iterative scheme against the coupled one.  The coupled scheme solves the
# same discrete equations (same Newmark step, same contact model) exactly at
# every step, without iteration, so it is an independent reference: a converged
# iterative run must reproduce it to within the iteration tolerance.
CAR = thesis.half_car()


@contextlib.contextmanager
def _coarse_dt_allowed():
    """The rigid-contact cases run at dt = 2e-4 s on purpose (coarse for their
    kHz contact frequency, but the same discrete equations for both schemes):
    silence that warning only."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"dt = .* is coarse for the vehicle", category=UserWarning)
        yield


def _tires(factor):
    return dataclasses.replace(CAR, kt1=factor * CAR.kt1, kt2=factor * CAR.kt2)


def _bridge_residual(res):
    """Residual of the bridge's equation of motion with the contact forces the
    run returns (those implied by its final vehicle and bridge states),
    ``max_n ||q'' + 2 zeta omega q' + omega^2 q - sum_k W(x_k) F_k||`` relative to
    the peak modal load ``max_n ||sum_k |W(x_k)| max(|F_k|, Ws_k)||``."""
    om, zeta = res.modes.omega, res.bridge.zeta
    Ws = np.concatenate([s.Ws for s in res.systems])
    x, on, F = res.positions, res.on_bridge, res.contact_forces
    load = np.zeros_like(res.q); scale = np.zeros_like(res.q)
    for kk in range(x.shape[1]):
        m = on[:, kk]
        W = res.modes.shapes(x[m, kk]).T                     # (n_on, n_modes)
        load[m] += W * F[m, kk, None]
        scale[m] += np.abs(W) * np.maximum(np.abs(F[m, kk]), Ws[kk])[:, None]
    r = res.qdd + 2 * zeta * om * res.qd + om**2 * res.q - load
    return np.max(np.linalg.norm(r, axis=1)) / np.max(np.linalg.norm(scale, axis=1))


@pytest.fixture(scope="module")
def stiff_runs():
    """Tires 1e12 N/m (rigid) on the Chapter 3 bridge at dt = 2e-4 s.  The thesis's
    test on the relative change of w passed here with contact forces ~280x the
    coupled ones: kc |dw| is enormous while |dw| << |w|."""
    bridge = thesis.chapter3_bridge()
    veh = dataclasses.replace(CAR, kt1=1e12, kt2=1e12)
    with _coarse_dt_allowed():
        runs = {"coupled": bvi.simulate(bridge, veh, 30.0, dt=2e-4)}
        for tol in (1e-2, 1e-4):
            try:
                runs[tol] = bvi.simulate(bridge, veh, 30.0, dt=2e-4, scheme="iterative", tol=tol)
            except bvi.ConvergenceError as e:
                runs[tol] = e
    return runs


@pytest.mark.parametrize("tol", [1e-2, 1e-4])
def test_stiff_tires_never_silently_wrong(stiff_runs, tol):
    """Stiff tires: the iterative scheme either raises ConvergenceError or its
    contact forces (and body acceleration) agree with the coupled scheme's within
    10 tol of their peaks; and the returned state satisfies the bridge's equation
    of motion with the returned forces within tol.  Each step's force mismatch
    is below tol; in this almost undamped stiff-contact system the per-step
    errors add up along the run (measured 2.7 tol at tol = 1e-2, 5.7 tol at 1e-4)."""
    res = stiff_runs[tol]
    # this case converges today (2.7 tol and 5.7 tol measured): a change that makes it raise
    # is allowed by the specification but must be a deliberate decision, so it fails here
    assert not isinstance(res, bvi.ConvergenceError), f"now raises: {res}"
    c = stiff_runs["coupled"]
    Fc, ac = c.contact_forces, c.vehicle_acceleration
    assert np.max(np.abs(res.contact_forces - Fc)) < 10 * tol * np.max(np.abs(Fc))
    assert np.max(np.abs(res.vehicle_acceleration - ac)) < 10 * tol * np.max(np.abs(ac))
    assert _bridge_residual(res) < tol
    assert _bridge_residual(c) < 1e-6


VEHICLES = {
    "quarter kv=1e5": bvi.QuarterCar(1e3, 1e5, 1e3),
    "quarter kv=1e6": bvi.QuarterCar(1e3, 1e6, 1e3),
    "quarter kv=1e7": bvi.QuarterCar(1e3, 1e7, 1e3),
    "quarter 10 t kv=1e8": bvi.QuarterCar(1e4, 1e8, 1e4),
    "half car (thesis)": CAR,
    "half car, tires x10": _tires(10.0),
    "half car, tires x100": _tires(100.0),
}


@pytest.mark.parametrize("name", list(VEHICLES))
def test_iterative_matches_coupled_soft_to_moderately_stiff(name):
    """Soft to moderately stiff vehicles on the settled Chapter 3 bridge: the
    iterative scheme converges at tol = 1e-4 and its contact forces and body
    acceleration agree with the coupled scheme's within tol of their peaks
    (measured at most 2e-6 of the peaks)."""
    tol = 1e-4
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    veh = VEHICLES[name]
    c = bvi.simulate(bridge, veh, 30.0, dt=2e-4)
    i = bvi.simulate(bridge, veh, 30.0, dt=2e-4, scheme="iterative", tol=tol)
    Fc, ac = c.contact_forces, c.vehicle_acceleration
    assert np.max(np.abs(i.contact_forces - Fc)) < tol * np.max(np.abs(Fc))
    assert np.max(np.abs(i.vehicle_acceleration - ac)) < tol * np.max(np.abs(ac))
    assert _bridge_residual(i) < tol


@pytest.mark.parametrize("max_iter, match", [(50, "did not converge"), (1000, "diverged")])
def test_iterative_raises_when_the_vehicle_outweighs_the_bridge(max_iter, match):
    """A 20 t mass on a rigid spring (1e13 N/m) on the 74 t Chapter 3 bridge: about
    1 m onto the span the iteration gain (the vehicle's dynamic stiffness at the
    contact over the bridge's under it, ~ m_v (sum_i W_i^2) for small dt) passes 1,
    and the partitioned iteration cannot converge at any dt.  The coupled scheme
    solves the same equations without trouble.  With the default cap the step
    where the gain is ~1 exhausts it; with a large cap the growth is detected."""
    bridge = thesis.chapter3_bridge()
    veh = bvi.QuarterCar(2e4, 1e13)
    with _coarse_dt_allowed():
        c = bvi.simulate(bridge, veh, 30.0, dt=2e-4)
        assert np.all(np.isfinite(c.contact_forces))
        with pytest.raises(bvi.ConvergenceError, match=match):
            bvi.simulate(bridge, veh, 30.0, dt=2e-4, scheme="iterative", max_iter=max_iter)


def _coupled_sdof(mv, kv, max_iter, tol=1e-8, n=20):
    """One bridge mode (omega^2 = 100, mode value 0.01 under the axle from the
    first step) and a mass mv on a spring kv; returns (status, step)."""
    phi = np.full((n, 1, 1), 0.01); dphi = np.zeros_like(phi)
    u0 = np.zeros((n, 1)); du0 = np.zeros_like(u0)
    outs = [np.zeros((n, 1)) for _ in range(7)]
    return newmark.run_iterative((np.array([100.0]), np.array([0.0])),
                                 (np.array([[mv]]), np.array([[0.0]]), np.array([[kv]]), np.array([[1.0]]),
                                  np.array([kv]), np.array([0.0]), np.array([0.0])),
                                 (phi, dphi, u0, du0), 1.0, newmark.newmark_constants(1e-3),
                                 (np.zeros(2), np.array([1.0, 0.0]), np.zeros(2)), (tol, 1e-12, max_iter),
                                 tuple(outs), np.zeros(n, dtype=np.int64))


def test_kernel_reports_divergence_early():
    """Iteration gain 20 (the exact gain of this model, kv m a0 / (kv + m a0) phi^2 / kb):
    DIVERGED at the first step within 10 iterations, while the iterate is still
    finite (20^10 ~ 1e13), i.e. from the growth of the change, not an overflow."""
    assert _coupled_sdof(1e6, 1e12, max_iter=10) == (newmark.DIVERGED, 1)


def test_kernel_slow_convergence_is_not_called_divergence():
    """Gain 0.96: convergent but too slow for tol = 1e-8 within 50 iterations
    (needs ~450): NOT_CONVERGED, not DIVERGED; gain 2e-5 converges."""
    assert _coupled_sdof(1e4, 1e12, max_iter=50) == (newmark.NOT_CONVERGED, 1)
    assert _coupled_sdof(1.0, 1e6, max_iter=50) == (newmark.OK, 20)


def _still_bridge(mode_value, n=50, dt=0.01, w_floor=1e-3, tol=1e-6):
    """One bridge mode (omega^2 = 100 (rad/s)^2) whose value under the axle is `mode_value` at every
    step, a 10 kg mass on a 1e4 N/m spring carrying a 1 N axle load, at rest at t = 0 (the load is
    applied suddenly).  Returns (status, iterations per step, w under the axle)."""
    phi = np.full((n, 1, 1), mode_value); dphi = np.zeros_like(phi)
    u0 = np.zeros((n, 1)); du0 = np.zeros_like(u0)
    outs = [np.zeros((n, 1)) for _ in range(7)]
    iters = np.zeros(n, dtype=np.int64)
    kv = 1e4
    status, _ = newmark.run_iterative((np.array([100.0]), np.array([0.0])),
                                      (np.array([[10.0]]), np.array([[0.0]]), np.array([[kv]]), np.array([[1.0]]),
                                       np.array([kv]), np.array([0.0]), np.array([1.0])),
                                      (phi, dphi, u0, du0), 1.0, newmark.newmark_constants(dt),
                                      (np.zeros(2), np.zeros(2), np.zeros(2)), (tol, w_floor, 200),
                                      tuple(outs), iters)
    return status, iters, mode_value * outs[0][:, 0]


@pytest.mark.parametrize("mode_value", [1e-3, -1e-3])
def test_the_modal_state_floor_is_w_floor_over_the_largest_mode_value(mode_value):
    """Test 3 of run_iterative, ``||dq|| <= tol max(||q||, w_floor / max ||phi||)``, on a bridge that
    barely moves: |w| ~ 2e-8 m, far below w_floor = 1 mm.  Eq. (2.20) and the force test (scale: the
    1 N axle load) hold at the first iteration; with |phi| = 1e-3 the floor of q is 1 m, above the
    predictor's error ~ (omega dt)^2 |q| ~ 2e-7 m by far, so every step takes exactly one iteration.
    The mode's sign is a convention (phi -> -phi, q -> -q): it must change neither the iterations nor
    w.  (A floor from sum(phi) instead of sum(phi^2) is 45 times smaller for phi > 0 and undefined
    for phi < 0: it costs extra iterations, 86 for 49 steps.)"""
    status, iters, w = _still_bridge(mode_value)
    assert status == newmark.OK
    assert 0 < np.abs(w).max() < 1e-6
    assert iters[1:].tolist() == [1] * 49
    _, _, w_flipped = _still_bridge(-mode_value)
    np.testing.assert_allclose(w, w_flipped, rtol=1e-12, atol=0.0)


def test_thesis_half_car_iterations_stay_few():
    """The thesis case (settled Chapter 3 bridge, 30 m/s, dt = 1e-4 s, tol = 1 %):
    the extra tests cost almost nothing, ~1 iteration per step as with Eq. (2.20)
    alone (mean 1.0000 before, 1.0004 after; at most 2)."""
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    res = bvi.simulate(bridge, CAR, 30.0, dt=1e-4, scheme="iterative")
    it = res.iterations[1:]
    assert it.mean() < 1.01
    assert it.max() <= 2


def test_integrate_linear_is_the_exact_discrete_newmark_oscillator():
    """integrate_linear (used by forced.py and reference.py) with the kernels' update: an
    undamped oscillator under Newmark's average acceleration rule is x_n = cos(n Omega dt)
    exactly, with tan(Omega dt / 2) = omega dt / 2 (no amplitude error, period elongation)."""
    from bvi_lib.solve.newmark import integrate_linear, newmark_constants

    omega, dt, n = 2 * np.pi * 3.0, 0.02, 400
    a0 = newmark_constants(dt)[0]
    keff = omega**2 + a0
    x, v, a = integrate_linear(lambda r: r / keff, lambda y: y, lambda y: 0.0 * y, np.zeros((n, 1)), dt,
                               np.ones(1), np.zeros(1), -omega**2 * np.ones(1))
    Omega = 2 / dt * np.arctan(omega * dt / 2)
    np.testing.assert_allclose(x[:, 0], np.cos(Omega * dt * np.arange(n)), atol=1e-12)
    np.testing.assert_allclose(a[:, 0], -omega**2 * x[:, 0], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("n_modes, cars", [
    (10, "half, quarter, half"),          # 5 axles <= 10 modes: Woodbury on the bridge block
    (4, "half, quarter, half"),           # 5 axles > 4 modes: the bridge block solved directly
    (6, "quarter x 9"),                   # 9 one-axle vehicles
])
def test_convoy_block_solve_equals_the_dense_solve(n_modes, cars):
    """The coupled kernel eliminates the vehicles block by block (newmark.run_convoy) and solves the
    bridge block by Woodbury (axles <= modes) or directly (axles > modes).  Independent method: the
    dense coupled system assembled and solved by numpy at every step (bench.naive_coupled, the same
    Newmark update), on the same axle tables; a multi-vehicle convoy on a rough road."""
    import importlib
    from bvi_lib.app.bench import naive_coupled
    stages = importlib.import_module("bvi_lib.solve.simulate")          # the module (bvi.simulate is the function)
    bridge = thesis.chapter3_bridge(settlement={0: 0.072})
    vehicles = ([CAR, bvi.QuarterCar(1200.0, 5e5, cv=2e3), CAR] if cars.startswith("half")
                else [bvi.QuarterCar(1000.0 + 50 * i, 4e5, cv=1e3) for i in range(9)])
    road, speed, dt = bvi.RoadProfile("B", 36.0, seed=5), 20.0, 2e-3
    pre = bvi.Precomputation(bvi.modal_analysis(bridge, n_modes))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = bvi.simulate(bridge, vehicles, speed, dt=dt, modes=pre, road=road, gap=4.0)
    convoy = stages.Convoy.of(bvi.vehicles.as_systems(vehicles), 4.0)
    t, x, on = stages.time_grid(bridge.length, convoy, speed, dt, 0.0, n_modes)
    phi, dphi, u0, du0 = stages.axle_tables(pre, bvi.road.road_function(road, bridge.length), "exact", x, on,
                                            speed, dt, convoy.offsets)
    X0, Xd0, Xdd0 = stages.initial_state(convoy, n_modes, phi[0], u0[0], du0[0])
    omega = pre.modes.omega
    q = naive_coupled(omega**2, 2 * bridge.zeta * omega, convoy.M, convoy.C, convoy.K, convoy.A, convoy.kc,
                      convoy.cc, convoy.Ws, phi, dphi, u0, du0, speed, newmark.newmark_constants(dt), X0, Xd0, Xdd0)
    assert convoy.offsets.size == (5 if cars.startswith("half") else 9)
    assert np.abs(res.q).max() > 0
    np.testing.assert_allclose(res.q, q, rtol=0, atol=1e-9 * np.abs(q).max())
    print(f"max |q - q_dense| / max |q| = {np.abs(res.q - q).max() / np.abs(q).max():.1e}")


def test_one_vehicle_blocks_are_the_documented_int_arrays():
    """Mutation testing (newmark.one_vehicle): run_convoy's ``blocks`` for one vehicle, as its
    docstring defines them -- every DOF j couples to DOFs 0:n_dof, every axle is attached to DOFs
    0:n_dof and the vehicle's axles are 0:n_axles -- as int64 arrays (the kernel's index type)."""
    blocks = newmark.one_vehicle(3, 2)
    expected = ([0, 0, 0], [3, 3, 3], [0, 0], [3, 3], [0, 0], [2, 2])
    assert len(blocks) == 6
    for got, want in zip(blocks, expected):
        assert got.dtype == np.int64
        np.testing.assert_array_equal(got, want)


def test_integrate_linear_damped_oscillator_converges_to_the_exact_response():
    """Mutation testing (newmark.integrate_linear): a damped oscillator released from x = 1 at rest,
    x = e^{-z w t} (cos w_d t + z w / w_d sin w_d t) (closed form): the returned x, v, a start at the
    given state and their errors fall 4x per halving of dt (second order, average acceleration);
    integer initial values give the float result."""
    from bvi_lib.solve.newmark import integrate_linear, newmark_constants

    w, z, T = 4.0, 0.1, 3.0
    wd = w * np.sqrt(1 - z**2)

    def exact(t):
        e = np.exp(-z * w * t)
        x = e * (np.cos(wd * t) + z * w / wd * np.sin(wd * t))
        v = -e * (w**2 / wd) * np.sin(wd * t)
        return x, v, -w**2 * x - 2 * z * w * v

    def run(dt, x0=np.ones(1), v0=np.zeros(1), a0=-w**2 * np.ones(1)):
        n = int(round(T / dt)) + 1
        k = newmark_constants(dt)
        keff = w**2 + k[0] + k[1] * 2 * z * w
        return integrate_linear(lambda r: r / keff, lambda y: y, lambda y: 2 * z * w * y, np.zeros((n, 1)), dt,
                                x0, v0, a0), dt * np.arange(n)

    errs = []
    for dt in (0.04, 0.02, 0.01):
        (x, v, a), t = run(dt)
        assert (x[0, 0], v[0, 0], a[0, 0]) == (1.0, 0.0, -w**2)
        errs.append([np.max(np.abs(got[:, 0] - ref)) for got, ref in zip((x, v, a), exact(t))])
    errs = np.array(errs)
    np.testing.assert_array_less(errs[-1], 1e-3 * np.array([1.0, w, w**2]))     # x, v, a: < 0.1 % of their peaks
    ratios = errs[:-1] / errs[1:]
    assert np.all((ratios > 3.5) & (ratios < 4.5)), ratios
    (xi, vi, ai), _ = run(0.02, np.array([1]), np.array([0]), np.array([-16]))       # ints: w = 4
    (xf, vf, af), _ = run(0.02)
    np.testing.assert_array_equal(np.stack([xi, vi, ai]), np.stack([xf, vf, af]))


def test_coupled_kernel_with_more_axles_than_modes_matches_the_iterative_scheme():
    """A two-axle rigid bar (bounce and pitch) on a one-mode span: more axles than modes, so the
    coupled kernel assembles and solves the bridge block itself instead of the Woodbury update.
    Reference: the iterative scheme (fixed-point iteration of the same step equations to 1e-12), a
    different solution method; the default blocks of run_coupled must equal one_vehicle's (a mutant
    that read the number of axles from the number of modes survived mutation testing, issue 21.6)."""
    n, dt, v, L = 400, 1e-3, 10.0, 20.0
    t = np.arange(n) * dt
    x = np.stack([v * t, v * t - 2.0], axis=1)                         # front and rear axle (m)
    on = (x >= 0) & (x <= L)
    phi = (np.sin(np.pi * x / L) * on)[:, :, None]                      # (n, 2 axles, 1 mode)
    dphi = (np.pi / L * np.cos(np.pi * x / L) * on)[:, :, None]
    u0 = np.zeros((n, 2)); du0 = np.zeros((n, 2))
    m, J, kt, ct = 2000.0, 1500.0, 2e5, 3e3
    A = np.array([[1.0, 1.0], [1.0, -1.0]])                             # axle k: bounce +- 1 m x pitch
    Mv = np.diag([m, J]); Kv = A.T @ np.diag([kt, kt]) @ A; Cv = A.T @ np.diag([ct, ct]) @ A
    vehicle = (Mv, Cv, Kv, A, np.array([kt, kt]), np.array([ct, ct]), np.array([-m / 2 * 9.81] * 2))
    bridge = (np.array([(2 * np.pi * 4.0) ** 2]), np.array([2 * 0.02 * 2 * np.pi * 4.0]))
    state0 = (np.zeros(3), np.zeros(3), np.zeros(3))
    k = newmark.newmark_constants(dt)

    def outs():
        return tuple([np.zeros((n, 1)) for _ in range(3)] + [np.zeros((n, 2)) for _ in range(3)] + [np.zeros((n, 2))])
    default, explicit, iterative = outs(), outs(), outs()
    assert newmark.run_coupled(bridge, vehicle, (phi, dphi, u0, du0), v, k, state0, default)[0] == newmark.OK
    assert newmark.run_coupled(bridge, vehicle, (phi, dphi, u0, du0), v, k, state0, explicit,
                               newmark.one_vehicle(2, 2))[0] == newmark.OK
    status, _ = newmark.run_iterative(bridge, vehicle, (phi, dphi, u0, du0), v, k, state0, (1e-12, 1e-14, 200),
                                      iterative, np.zeros(n, dtype=np.int64))
    assert status == newmark.OK
    for a, b in zip(default, explicit):
        np.testing.assert_array_equal(a, b)
    assert np.abs(default[0]).max() > 1e-6                              # the span does deflect
    for a, b in zip(default, iterative):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-7 * max(np.abs(b).max(), 1e-30))


@pytest.mark.parametrize("A, b, x", [
    ([[1.0, 2.0], [1.0, 3.0]], [3.0, 4.0], [1.0, 1.0]),             # multiplier exactly 1 (a pivot tie)
    ([[2.0, 1.0], [0.0, 4.0]], [3.0, 4.0], [1.0, 1.0]),             # multiplier exactly 0 (skipped)
    ([[0.0, 1.0], [2.0, 0.0]], [1.0, 4.0], [2.0, 1.0]),             # zero pivot: a row swap is needed
    ([[1.0, -1.0, 0.0], [-1.0, 1.0, 1.0], [1.0, 1.0, 1.0]], [0.0, 1.0, 3.0], [1.0, 1.0, 1.0]),  # tie, then swap
])
def test_solve_in_place_on_systems_with_exact_ties_zeros_and_swaps(A, b, x):
    """Gaussian elimination with partial pivoting, against solutions worked by hand (each b = A x
    for the x given): a multiplier exactly 1 or 0, a zero pivot.  b is overwritten by x."""
    A = np.array(A); b = np.array(b); A0, b0 = A.copy(), b.copy()
    out = newmark.solve_in_place(A, b)
    assert out is b
    np.testing.assert_allclose(b, x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(A0 @ b, b0, rtol=0, atol=1e-15)


def test_solve_in_place_matches_numpy_on_random_systems():
    """Against numpy.linalg.solve (LAPACK gesv, an independent implementation) on 20 seeded random
    systems of 1 to 12 unknowns, condition numbers below 1e4."""
    rng = np.random.default_rng(20261217)
    for _ in range(20):
        n = int(rng.integers(1, 13))
        A = rng.standard_normal((n, n)) + n * np.eye(n) * rng.choice([-1.0, 1.0])
        assert np.linalg.cond(A) < 1e4
        b = rng.standard_normal(n)
        expected = np.linalg.solve(A, b)
        np.testing.assert_allclose(newmark.solve_in_place(A.copy(), b.copy()), expected, rtol=1e-10, atol=1e-12)
