"""The drive-by posterior of the ridden profile (bvi_lib.studies.drive_by: features, passes, tables, posterior).

Independent checks: the DCT-II closed form for the cosine features; Monte Carlo for the white-noise
covariance; the superposition of the static profile against full simulations of the same bridge;
the settlement integral against numerical quadrature; the Hartlap factor and the simulation term of
N_eff against hand-computed values at small simulation counts; a conjugate linear-Gaussian model
for the coverage (two-sided); the fit check on data from another road class."""
import dataclasses
import warnings

import numpy as np
import pytest
from scipy import integrate, stats

import bvi_lib as bvi
from bvi_lib.studies.drive_by import features, passes, posterior, tables as T
from bvi_lib.studies.thesis.params import chapter4_bridge

CAR = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=2000.0)
SETUP = passes.PassSetup(speed=10.0, dt=2e-3, approach_record=60.0, warm_up=20.0)


def bridge_of(pct):
    return chapter4_bridge(pct, effective=True)


REF = bridge_of(100.0)


@pytest.fixture(scope="module")
def known_tables(tmp_path_factory):
    """Tables of the known base car (one node), 24 road passes (serially, as every unit test's sweeps)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("BVI_DASK_SCHEDULER", "serial")
        return T.profile_tables(REF, CAR, SETUP, n_road=24, seed=5, cache_dir=tmp_path_factory.mktemp("cache"))


def _passes(bridge, n, seed, setup=SETUP, car=CAR):
    pre = bvi.Precomputation(bvi.modal_analysis(bridge, setup.n_modes))
    return [setup.simulate_pass(bridge, car, [seed, i], tables=pre) for i in range(n)]


# --- features -------------------------------------------------------------------------------

def test_cosine_features_recover_the_amplitude_of_each_cosine():
    """DCT-II orthogonality: a record A cos(pi k (i + 1/2) / n) has feature k equal to A, the others 0."""
    n, K = 400, 8
    i = np.arange(n)
    for k, A in ((0, 0.3), (1, -0.7), (5, 1.2)):
        y = features.profile_features(A * np.cos(np.pi * k * (i + 0.5) / n), K)
        expect = np.zeros(K)
        expect[k] = A
        np.testing.assert_allclose(y, expect, atol=1e-12)


def test_features_keep_the_sign_of_the_profile():
    """Linear features: the record -a gives -y (log powers would give the same features for both)."""
    a = np.sin(np.linspace(0, 3, 500)) + 0.1
    np.testing.assert_allclose(features.profile_features(-a, 6), -features.profile_features(a, 6))


def test_white_noise_covariance_matches_monte_carlo():
    n, K, sigma = 300, 5, 0.2
    rng = np.random.default_rng(0)
    Y = np.array([features.profile_features(rng.normal(0, sigma, n), K) for _ in range(20000)])
    C = features.profile_noise_covariance(n, K, sigma)
    np.testing.assert_allclose(np.cov(Y.T), C, atol=0.05 * C.max())
    assert C[1, 1] == pytest.approx(2 * sigma**2 / n, rel=1e-9)          # (2/n)^2 * n/2 sigma^2


def test_noise_estimate_from_a_record():
    t = np.arange(5000) * 2e-3
    smooth = 0.3 * np.sin(2 * np.pi * 1.0 * t) + 0.1 * np.sin(2 * np.pi * 3.3 * t)
    rng = np.random.default_rng(3)
    for sigma in (0.02, 0.1):
        assert features.noise_std(smooth + rng.normal(0, sigma, t.size)) == pytest.approx(sigma, rel=0.06)
    assert features.noise_std(smooth) < 1e-3


# --- the forward model: superposition -------------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("level, settle", [(70.0, {}), (20.0, {1: 0.004}), (130.0, {0: 0.003})])
def test_superposition_predicts_the_full_simulation(known_tables, level, settle):
    """The mean features of the posterior's model, G [gamma, beta_c, beta_s, s_k], against a full
    simulate() of the bridge at that level (its own dynamics, exact camber, sag and settlement) on a
    smooth road.  The model keeps the reference's dynamics: the difference is what that neglects."""
    bridge = dataclasses.replace(bridge_of(level), settlement=settle)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = bvi.simulate(bridge, CAR, SETUP.speed, dt=SETUP.dt, n_modes=SETUP.n_modes, initial="exact")
    a = res.vehicle_acceleration[res.bridge_record()][:known_tables.n_bridge]
    y = features.profile_features(np.pad(a, (0, known_tables.n_bridge - a.size), mode="edge"), known_tables.K)
    st = posterior.prior_states(bridge_of, REF, np.array([level - 1, level, level + 1]),
                                posterior.BridgePriors((1, 1), (1, 1), (1, 1), n_draws=1))
    theta = np.array([st["gamma"][1, 0], st["beta_c"][1, 0], st["beta_s"][1, 0]])
    G = known_tables.basis[0]
    pred = G[:, :3] @ theta
    for k, s in settle.items():
        pred = pred + G[:, 3 + known_tables.supports.index(k)] * s
    scale = np.abs(y).max()
    assert np.max(np.abs(pred - y)) < 0.02 * scale, (pred, y)
    assert st["kappa"][1, 0] == pytest.approx(posterior.camber_level(bridge, REF), rel=2e-3)


def test_camber_level_of_the_thesis_bridges():
    """Without axial force the camber is linear in Mo/EI (beam theory): kappa = 100 (Mo/EI)/(Mo/EI)_ref
    exactly.  With the thesis's P it is that ratio times the change of the beam-column factor,
    l EI_e(100) / EI_e(l) (Eq. 4.17) within 5 % at 30-120 %."""
    ref0 = dataclasses.replace(REF, prestress=bvi.Prestress(P=0.0, Mo=REF.prestress.Mo))
    for f_mo, f_ei in ((0.5, 1.0), (1.0, 1.3), (1.2, 0.9)):
        b = dataclasses.replace(ref0, EI=REF.EI * f_ei, prestress=bvi.Prestress(P=0.0, Mo=REF.prestress.Mo * f_mo))
        assert posterior.camber_level(b, ref0) == pytest.approx(100 * f_mo / f_ei, rel=1e-9)
    for lv in (30.0, 70.0, 120.0):
        ei_ratio = bvi.effective_rigidity(5.6e9, 8e6, 4.14e7) / bvi.effective_rigidity(5.6e9, 8e6 * lv / 100, 4.14e7)
        assert posterior.camber_level(bridge_of(lv), REF) == pytest.approx(lv * ei_ratio, rel=0.05)
    assert posterior.camber_level(REF, REF) == pytest.approx(100.0, rel=1e-12)


# --- statistics: hand-computed corrections ----------------------------------------------------

def _synthetic_tables(basis, road, lines, K, edges, n_bridge=400, n_approach=300):
    f = np.linspace(edges[0], edges[-1], lines.shape[-1])
    return T.ProfileTables([CAR] * basis.shape[0], basis, road, lines, f, 1.0, np.asarray(edges), (0, 1, 2),
                           n_approach, n_bridge, K, 2e-3, {"reference": repr(REF), "seed_root": 0})


def test_hartlap_factor_hand_computed():
    assert posterior.hartlap_factor(10, 3) == pytest.approx(10 / 6)
    assert posterior.hartlap_factor(40, 9) == pytest.approx(40 / 30)
    with pytest.raises(ValueError, match="n_road"):
        posterior.hartlap_factor(5, 4)


def test_road_covariance_is_pooled_and_hartlap_scaled():
    rng = np.random.default_rng(1)
    road = rng.normal(size=(2, 8, 3))
    tab = _synthetic_tables(np.zeros((2, 3, 6)), road, np.ones((2, 8, 6), complex), 3, [0.5, 1.0, 1.5, 2.0])
    R = road - road.mean(axis=1, keepdims=True)
    nu = 2 * 7
    S = sum(R[j].T @ R[j] for j in range(2)) / nu
    np.testing.assert_allclose(posterior.road_covariance(tab), S * nu / (nu - 3 - 1), rtol=1e-12)


@pytest.mark.slow
def test_vehicle_posterior_counts_the_simulation_error_of_the_node_means(known_tables):
    """Two nodes with the same bridge model and approach tables 1 apart in log power: the posterior
    odds are exp(-N_eff/2 (d1' W d1 - d2' W d2)) with 1/N_eff = 1/N + 1/n_road (hand-computed here)."""
    tab = known_tables
    J = 2
    lines = np.concatenate([tab.lines, tab.lines * np.exp(0.5)])          # node 2: every power e times
    two = dataclasses.replace(tab, cars=[CAR, dataclasses.replace(CAR, mv=1001.0)],
                              basis=np.repeat(tab.basis, J, axis=0), road=np.repeat(tab.road, J, axis=0),
                              lines=lines)
    recs = _passes(REF, 3, 77)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        post = posterior.drive_by_posterior(recs, two, bridge_of, REF, noise_std=0.0)
    mu, C = posterior.approach_model(two, 0.0)
    W = np.linalg.inv(C)
    def z(p):
        f, X, _ = features.approach_lines(p.approach, tab.dt)
        return features.band_log_power(f, np.abs(X) ** 2, tab.edges)
    Z = np.array([z(p) for p in recs])
    d = Z.mean(axis=0)[None, :] - mu
    n_eff = 1.0 / (1.0 / 3 + 1.0 / tab.n_road)
    log_odds = -0.5 * n_eff * (d[0] @ W @ d[0] - d[1] @ W @ d[1])
    p = post.vehicle.probability
    assert np.log(p[0] / p[1]) == pytest.approx(log_odds, rel=1e-6)
    # dropping the simulation term (N_eff = N) would give another answer
    assert abs(-0.5 * 3 * (d[0] @ W @ d[0] - d[1] @ W @ d[1]) - log_odds) > 1e-3 * abs(log_odds)


def test_settlement_integral_matches_quadrature():
    """The closed-form log of int_0^S exp(-a s^2 / 2 + b s) ds against scipy's quad."""
    for a, b, S in ((4e6, 3e3, 0.02), (1e5, -200.0, 0.05), (2e8, 1e6, 0.01), (50.0, 2.0, 0.1)):
        mu, rs = b / a, np.sqrt(a)
        closed = b**2 / (2 * a) + 0.5 * np.log(2 * np.pi / a) + posterior.log_ndtr_diff(-mu * rs, (S - mu) * rs)
        shift = max(0.0, min(mu, S))
        val, _ = integrate.quad(lambda s: np.exp(-0.5 * a * (s**2 - shift**2) + b * (s - shift)), 0, S,
                                points=[shift], epsabs=0, epsrel=1e-10, limit=200)
        assert float(closed) == pytest.approx(np.log(val) - 0.5 * a * shift**2 + b * shift, rel=1e-8, abs=1e-8)


# --- coverage, unimodality, fit check -------------------------------------------------------

@pytest.mark.slow
def test_coverage_within_the_linear_gaussian_model_is_two_sided(known_tables):
    """Data drawn from the posterior's own model (Gaussian features about G theta): the 95 %
    intervals of the camber level cover 90-99 % of 120 truths; an over-wide (road covariance x9, i.e. x3
    in standard deviation) and an over-narrow (/9) posterior fail the same check."""
    tab = known_tables
    C = posterior.road_covariance(tab)
    Lc = np.linalg.cholesky(C)
    rng = np.random.default_rng(11)
    st = posterior.prior_states(bridge_of, REF, posterior.LEVELS, posterior.BridgePriors())
    recs0 = _passes(REF, 1, 3)                         # a real approach record (the vehicle part is fixed)

    def coverage(scale):
        hit = 0
        for _ in range(120):
            i, d = rng.integers(st["level"].shape[0]), rng.integers(st["level"].shape[1])
            theta = np.array([st["gamma"][i, d], st["beta_c"][i, d], st["beta_s"][i, d]])
            mean = tab.basis[0][:, :3] @ theta
            Y = mean + (Lc @ rng.standard_normal((tab.K, 10))).T
            # build passes whose features are Y: bridge records from the cosine basis (pseudo-inverse)
            B = features.cosine_basis(tab.n_bridge, tab.K)
            Bp = np.linalg.pinv(B)
            ps = [passes.PassRecord(recs0[0].approach, Bp @ y) for y in Y]
            scaled = dataclasses.replace(tab, road=tab.road * np.sqrt(scale))
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                post = posterior.drive_by_posterior(ps, scaled, bridge_of, REF, noise_std=0.0,
                                                    settlement=posterior.SettlementPrior(p_none=1.0))
            lo, hi = post.camber.interval(0.95)
            hit += lo <= st["kappa"][i, d] <= hi
        return hit / 120

    assert 0.90 <= coverage(1.0) <= 0.99
    assert coverage(9.0) > 0.99            # over-wide
    assert coverage(1 / 9.0) < 0.90        # over-narrow


@pytest.mark.slow
@pytest.mark.parametrize("truth", [0.0, 53.0, 140.0])
def test_posteriors_are_unimodal_on_both_sides_of_the_camber_sag_balance(known_tables, truth):
    recs = _passes(bridge_of(truth), 10, 1000 + int(truth))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        post = posterior.drive_by_posterior(recs, known_tables, bridge_of, REF)
    d = post.camber.density
    peaks = [i for i in range(1, d.size - 1) if d[i] > d[i - 1] and d[i] >= d[i + 1] and d[i] > 0.05 * d.max()]
    assert len(peaks) <= 1 or np.ptp(post.camber.levels[peaks]) < 10, post.camber.levels[peaks]
    kappa = posterior.camber_level(bridge_of(truth), REF)
    lo, hi = post.camber.interval(0.999)
    assert lo - 2 <= kappa <= hi + 2
    assert post.fit_pvalue > 1e-3


@pytest.mark.slow
def test_fit_check_flags_another_road_class(known_tables):
    """Class-B passes against class-A tables: the passes scatter twice as much -> fit_pvalue < 0.01."""
    setup_b = dataclasses.replace(SETUP, road_class="B")
    recs = _passes(bridge_of(70.0), 10, 2024, setup=setup_b)
    with pytest.warns(posterior.FitWarning, match="fit check"):
        post = posterior.drive_by_posterior(recs, known_tables, bridge_of, REF)
    assert post.flagged


@pytest.mark.slow
def test_settlement_of_the_centre_support_is_found(known_tables):
    """10 mm at the centre support, 10 passes: found (P > 0.95) and its size covered.  (1 mm gives a
    one-pass signal-to-scatter of about 0.17 here, so 10 mm is about 5 sigma with 10 passes.)"""
    bridge = dataclasses.replace(bridge_of(70.0), settlement={1: 0.010})
    recs = _passes(bridge, 10, 31)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        post = posterior.drive_by_posterior(recs, known_tables, bridge_of, REF)
    s = post.settlement
    assert s.p_support[1] > 0.95 and s.p_none < 0.05
    assert s.detected_support() == 1
    lo, hi = s.interval(1, 0.95)
    assert lo <= 10.0 <= hi


@pytest.mark.slow
def test_end_supports_are_confounded_as_the_curvature_says(known_tables):
    """Settling either end support of a two-span beam gives the same (triangular) moment, so the car,
    which feels the curvature, cannot tell left from right: their features are collinear, and
    opposite to a centre settlement's."""
    G = known_tables.basis[0]
    W = np.linalg.inv(posterior.road_covariance(known_tables))
    u = [G[:, 3 + known_tables.supports.index(k)] for k in (0, 1, 2)]
    corr = lambda a, b: (a @ W @ b) / np.sqrt((a @ W @ a) * (b @ W @ b))
    assert corr(u[0], u[2]) > 0.95
    assert corr(u[0], u[1]) < -0.95


@pytest.mark.slow
def test_speed_off_the_tables_is_resampled_with_a_warning(known_tables):
    fast = dataclasses.replace(SETUP, speed=10.2, approach_record=63.0)
    recs = _passes(bridge_of(70.0), 4, 8, setup=fast)
    with pytest.warns(posterior.SpeedWarning, match="faster"):
        posterior.drive_by_posterior(recs, known_tables, bridge_of, REF)


# --- keys and bad input -----------------------------------------------------------------------

def test_every_setup_field_changes_the_table_key():
    base = SETUP.key()
    for f in dataclasses.fields(passes.PassSetup):
        v = getattr(SETUP, f.name)
        new = {"road_class": "B"}.get(f.name, (v * 1.01 + 0.001) if not isinstance(v, str) else v)
        if f.name == "n_modes":
            new = v + 1
        assert dataclasses.replace(SETUP, **{f.name: new}).key() != base, f.name


@pytest.mark.parametrize("make, exc, match", [
    (lambda: T.VehiclePrior(mv=(1100.0, 900.0)), ValueError, "low <= high"),
    (lambda: T.VehiclePrior(kv="stiff"), TypeError, "kv"),
    (lambda: T.VehiclePrior(cv=(-1.0, 10.0)), ValueError, "cv"),
    (lambda: T.VehiclePrior(nodes=(2, 2)), ValueError, "three"),
    (lambda: posterior.BridgePriors(eccentricity=(1.2, 1.0)), ValueError, "eccentricity"),
    (lambda: posterior.SettlementPrior(p_none=1.5), ValueError, "p_none"),
    (lambda: posterior.SettlementPrior(max=0.0), ValueError, "max"),
    (lambda: passes.PassSetup(speed=0.0), ValueError, "speed"),
    (lambda: passes.PassSetup(road_class="Z"), ValueError, "road_class"),
    (lambda: passes.PassSetup(approach_record=0.001), ValueError, "approach_record"),
    (lambda: T.vehicle_prior(5), TypeError, "QuarterCar"),
    (lambda: features.profile_features(np.array([1 + 1j] * 40), 4), TypeError, "complex"),
    (lambda: features.profile_features(["a"] * 40, 4), TypeError, "numbers"),
    (lambda: features.profile_features(np.full(40, np.nan), 4), ValueError, "NaN"),
    (lambda: features.n_cosines(100, 1e-3, 0.0), ValueError, "f_max"),
])
def test_bad_input_names_the_parameter(make, exc, match):
    with pytest.raises(exc, match=match):
        make()


@pytest.mark.slow
def test_bad_passes_name_the_pass(known_tables):
    good = _passes(REF, 1, 4)[0]
    for bad, exc, match in ((None, TypeError, "list of PassRecord"), (5, TypeError, "list of PassRecord"),
                            ([], ValueError, "at least one"), ([(good.approach,)], TypeError, "passes\\[0\\]"),
                            ([(good.approach[:10], good.bridge)], ValueError, "approach"),
                            ([(good.approach, good.bridge[:100])], ValueError, "10 %"),
                            ([(good.approach, good.bridge * 1j)], TypeError, "complex")):
        with pytest.raises(exc, match=match):
            posterior.drive_by_posterior(bad, known_tables, bridge_of, REF)
    with pytest.raises(ValueError, match="reference"):
        posterior.drive_by_posterior([good], known_tables, bridge_of, bridge_of(90.0))


# --- studies' tables and figures from cheap results -----------------------------------------

def test_robustness_table_rules():
    """Coverage, bias and the goal (coverage >= 0.9 and |bias| <= half the half-width, or flagged >= 0.8),
    on hand-made results: a good row, a biased row that is flagged, and a biased row that is not."""
    from bvi_lib.studies.drive_by import robustness as rb
    n = 10
    k = np.linspace(20, 110, n)
    def row(shift, half, p):
        r = np.zeros((n, len(rb.COLUMNS)))
        r[:, rb.COLUMNS.index("kappa")] = k
        r[:, rb.COLUMNS.index("kappa_mean")] = k + shift
        r[:, rb.COLUMNS.index("kappa_lo")] = k + shift - half
        r[:, rb.COLUMNS.index("kappa_hi")] = k + shift + half
        r[:, rb.COLUMNS.index("level")] = k
        r[:, rb.COLUMNS.index("level_lo")] = k - 1
        r[:, rb.COLUMNS.index("level_hi")] = k + 1
        r[:, rb.COLUMNS.index("fit_pvalue")] = p
        return r
    res = rb.Robustness(("good", "biased, flagged", "biased"), np.stack([row(0.5, 4, 0.5), row(6, 4, 1e-4),
                                                                        row(6, 4, 0.5)]))
    t = res.table()
    assert t.loc["good", "coverage"] == 1.0 and t.loc["good", "goal met"]
    assert t.loc["biased", "coverage"] == 0.0 and not t.loc["biased", "goal met"]
    assert t.loc["biased, flagged", "flagged"] == 1.0 and t.loc["biased, flagged", "goal met"]
    assert t.loc["biased", "bias [points]"] == pytest.approx(6.0)
    assert t.loc["good", "half-width [points]"] == pytest.approx(4.0)
    # an over-wide posterior covers everything but misses the bias rule only when biased
    wide = rb.Robustness(("wide",), row(3, 40, 0.5)[None]).table()
    assert wide.loc["wide", "coverage"] == 1.0 and wide.loc["wide", "goal met"]


@pytest.mark.slow
def test_profile_figures_draw_their_data(known_tables):
    import matplotlib.pyplot as plt
    import pandas as pd
    from bvi_lib.studies.drive_by import profile_figures as pf
    from bvi_lib.analysis.identify import Posterior
    g = np.linspace(0, 150, 301)
    d = np.exp(-0.5 * ((g - 70) / 3) ** 2)
    post = Posterior(g, d / np.trapezoid(d, g), 10)
    fig = pf.fig_unimodal({70.0: (post, 71.0, 1)})
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), post.density)
    rec = _passes(REF, 1, 2)[0]
    fig = pf.fig_pass({"100 %": rec}, SETUP, REF.length, known_tables.K)
    lowpassed = fig.axes[0].lines[2].get_ydata()
    np.testing.assert_allclose(features.profile_features(lowpassed, known_tables.K),
                               features.profile_features(rec.bridge, known_tables.K), atol=1e-9)
    det = pd.DataFrame({"class": ["A", "A"], "speed [m/s]": [10.0, 10.0], "settlement [mm]": [0.0, 4.0],
                        "detected": [0.0, 0.6]}).set_index(["class", "speed [m/s]", "settlement [mm]"])
    fig = pf.fig_detectability(det)
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), [0.0, 0.6])
    for f in plt.get_fignums():
        for ax in plt.figure(f).axes:
            assert ax.get_xlabel() and ax.get_ylabel()
    plt.close("all")


@pytest.mark.slow
def test_averaging_over_hypotheses_gives_their_probabilities(known_tables):
    """A dict of maps: the states of each are weighed together; their probabilities sum to 1, a single
    map has probability 1, and hypothesis_probabilities returns the averaged posterior's."""
    geo = lambda pct: chapter4_bridge(pct, effective=False)
    recs = _passes(bridge_of(60.0), 3, 91)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        both = posterior.drive_by_posterior(recs, known_tables, {"effective": bridge_of, "geometric": geo}, REF)
        one = posterior.drive_by_posterior(recs, known_tables, bridge_of, REF, hypothesis="effective")
    assert set(both.hypotheses) == {"effective", "geometric"}
    assert sum(both.hypotheses.values()) == pytest.approx(1.0)
    assert one.hypotheses == {"effective": pytest.approx(1.0)}
    probs = posterior.hypothesis_probabilities(recs, known_tables, {"effective": bridge_of, "geometric": geo}, REF)
    assert probs == pytest.approx(both.hypotheses)
    assert both.camber.width() >= 0.9 * one.camber.width()      # marginalising a hypothesis cannot sharpen much


def test_every_robustness_row_perturbs_what_it_names():
    """Each row of the robustness table applied to the design bridge, car and setup changes exactly the
    quantity it names, by the stated amount (both signs)."""
    from bvi_lib.studies.drive_by import robustness as rb
    for row in rb.ROWS:
        for sign in (1, -1):
            b = row.bridge(REF, sign)
            car = row.car(rb.BASE_CAR, sign)
            st = row.setup(SETUP, sign)
            assert b.EI == pytest.approx(REF.EI * (1 + sign * row.modulus))
            assert b.m == pytest.approx(REF.m * (1 + sign * row.self_weight))
            assert b.prestress.Mo == pytest.approx(REF.prestress.Mo * (1 + sign * row.eccentricity))
            assert b.prestress.P == REF.prestress.P
            assert dict(b.settlement) == dict(row.settlement)
            assert car.mv == pytest.approx(rb.BASE_CAR.mv * (1 + sign * row.mv))
            assert car.kv == pytest.approx(rb.BASE_CAR.kv * (1 + sign * row.kv))
            assert car.cv == (rb.BASE_CAR.cv if row.cv is None else row.cv)
            assert st.speed == pytest.approx(SETUP.speed * (1 + sign * row.speed))
            assert st.road_class == (row.road_class or SETUP.road_class) and st.noise_std == row.noise


def test_profile_posterior_settings_type_and_its_keywords():
    """ProfileSettings or its fields as keywords, never both; an unknown keyword lists the valid ones
    (both refused before any table is simulated)."""
    s = posterior.ProfileSettings(n_road=8)
    assert s.n_road == 8 and s.reference is None
    with pytest.raises(TypeError, match="settings.*n_road"):
        posterior.profile_posterior([], T.VehiclePrior(), SETUP, lambda p: REF, s, n_road=8)
    with pytest.raises(TypeError, match="n_roads.*valid.*n_road"):
        posterior.profile_posterior([], T.VehiclePrior(), SETUP, lambda p: REF, n_roads=8)
