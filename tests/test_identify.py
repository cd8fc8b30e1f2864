"""Drive-by identification (bvi_lib.analysis.contact, bvi_lib.analysis.identify).

Independent checks: the closed form of Yang, Lin & Yau (2004) for the contact point of a light
vehicle on a simply supported span; the contact acceleration recovered from the body response
against that closed form; the posterior's mechanics against a conjugate Gaussian model (exact
posterior known); coverage of the 95 % intervals on a small batch of synthetic truths."""
import io
import re
import warnings

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import contact, identify, reference, thesis

L, EI, M = 25.0, 5.0e9, 2000.0
V = 10.0


def yang_run(dt=1e-4):
    """A 50 kg quarter car (f_v = 1.6 Hz) on one undamped 25 m span, one mode, smooth road, no w_0."""
    car = bvi.QuarterCar(mv=50.0, kv=50.0 * (2 * np.pi * 1.6) ** 2, cv=0.0)
    bridge = bvi.Bridge(spans=[L], EI=EI, m=M, zeta=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = bvi.simulate(bridge, car, V, dt=dt, n_modes=1, initial="none", method="fe", n_elements=40)
    return car, res


def yang_closed_form(t, car, derivative=0):
    """bvi_lib.solve.reference.yang_contact_point, checked here against the formula written out once more."""
    bridge = bvi.Bridge(spans=[L], EI=EI, m=M, zeta=0.0)
    P = car.mv * 9.81
    wb, wd = (np.pi / L) ** 2 * np.sqrt(EI / M), np.pi * V / L
    S = wd / wb
    c = -2 * P * L**3 / (np.pi**4 * EI) / (2 * (1 - S**2))
    t = np.asarray(t)
    mine = c * (1 - np.cos(2 * wd * t) - S * np.cos((wb - wd) * t) + S * np.cos((wb + wd) * t)) if derivative == 0 else \
        c * (4 * wd**2 * np.cos(2 * wd * t) + S * (wb - wd) ** 2 * np.cos((wb - wd) * t) - S * (wb + wd) ** 2 * np.cos((wb + wd) * t))
    lib = reference.yang_contact_point(bridge, P, V, t, derivative)
    np.testing.assert_allclose(lib, mine, rtol=1e-12, atol=1e-15 * np.max(np.abs(mine)))
    return lib


def test_contact_point_displacement_matches_yang_lin_yau_2004():
    car, res = yang_run()
    exact = yang_closed_form(res.time, car)
    w = res.displacement_under_wheels()[:, 0]
    on = np.isfinite(w)
    err = np.max(np.abs(w[on] - exact[on])) / np.max(np.abs(exact))
    assert err < 1e-3, err     # measured 2e-4: the light vehicle's inertia force is < 1 % of its weight
    # the closed form's lines: v/L (driving) and f_b +- v/(2L), with f_b of the exact beam
    f_b = np.pi / (2 * L**2) * np.sqrt(EI / M)
    assert f_b == pytest.approx(3.974, rel=1e-3)


def test_contact_acceleration_recovered_from_the_body_matches_the_closed_form():
    car, res = yang_run()
    uc_dd = contact.contact_acceleration(res.vehicle_acceleration, res.dt, car)
    exact = yang_closed_form(res.time, car, derivative=2)
    inner = (res.time > 0.2) & (res.time < res.time[-1] - 0.2)
    err = np.max(np.abs(uc_dd[inner] - exact[inner])) / np.max(np.abs(exact))
    assert err < 0.01, err     # measured 0.6 % (finite differences of a Newmark history)
    # the body response itself is dominated by the vehicle's own 1.6 Hz vibration, the contact one is not
    body_err = np.max(np.abs(res.vehicle_acceleration[inner] - exact[inner])) / np.max(np.abs(exact))
    assert body_err > 0.3


def test_contact_transfer_removes_the_vehicle_frequency_and_damped_recovery():
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    assert abs(contact.contact_transfer(car.frequency_hz, car)) < 1e-12
    # damped car: a body response made from a known contact motion is inverted
    damped = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=2.0e3)
    dt, t = 1e-3, np.arange(0, 20, 1e-3)
    w = 2 * np.pi * 3.0
    H = (damped.kv + 1j * w * damped.cv) / (damped.kv - damped.mv * w**2 + 1j * w * damped.cv)
    body = np.real(-w**2 * H * np.exp(1j * w * t))                 # steady state of u_c = cos(w t)
    rec = contact.contact_acceleration(body, dt, damped)
    late = t > 5.0
    np.testing.assert_allclose(rec[late], -w**2 * np.cos(w * t[late]), atol=2e-3 * w**2)


def test_posterior_matches_the_conjugate_gaussian():
    """y | level ~ N(a + b level, s^2) in one feature with a known table: the grid posterior of N
    observations (uniform prior, wide grid) is the Gaussian N(level_hat, s^2 / (N_eff b^2))."""
    a, b, s = 1.0, 0.02, 0.3
    rng = np.random.default_rng(0)
    table = np.arange(0.0, 141.0, 10.0)
    n_sims = 5000
    samples = a + b * table[:, None, None] + s * rng.standard_normal((table.size, n_sims, 1))
    lik = identify.SyntheticLikelihood.fit(table, samples)
    Y = a + b * 70.0 + s * rng.standard_normal((10, 1))
    post = identify.posterior(Y, lik, np.linspace(0.0, 140.0, 2801))          # sd ~ 5 %: the prior cuts nothing
    n_eff = 1 / (1 / 10 + 1 / n_sims)
    sd = s / (b * np.sqrt(n_eff))
    level_hat = (Y.mean() - a) / b
    assert post.mean == pytest.approx(level_hat, abs=0.05 * sd)
    lo, hi = post.interval(0.95)
    assert lo == pytest.approx(level_hat - 1.95996 * sd, abs=0.05 * sd)
    assert hi == pytest.approx(level_hat + 1.95996 * sd, abs=0.05 * sd)
    assert np.trapezoid(post.density, post.levels) == pytest.approx(1.0)


@pytest.mark.slow
def test_prestress_posterior_api_and_small_coverage(tmp_path):
    """The issue's call; then 12 synthetic truths (3 passes each) under the thesis's hypothesis: the
    95 % intervals hold the truth in at least 9 (binomial: P(< 9 | p = 0.95) = 0.2 %)."""
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    bridge_of = lambda pct: thesis.chapter4_bridge(pct, effective=True)             # noqa: E731
    road_of = lambda seed: bvi.RoadProfile("A", 60.0, seed=seed, amplitude="iso")   # noqa: E731
    model = identify.PassModel(car, 10.0, 1e-3, bridge_of, road_of)
    truth_tables = model.tables(55.0)
    passes = [model.record(truth_tables, s) for s in np.random.SeedSequence(11).spawn(10)]
    levels = np.arange(0.0, 141.0, 2.0)
    post = identify.prestress_posterior(passes, vehicle=car, speed=10.0, dt=1e-3, bridge_of=bridge_of,
                                        road_of=road_of, levels=levels, noise_std=0.0, n_sims=40,
                                        table_levels=np.arange(0.0, 141.0, 20.0), cache_dir=tmp_path)
    assert post.levels is not None and post.density.shape == levels.shape
    lo, hi = post.interval(0.95)
    assert lo <= 55.0 <= hi and hi - lo < 60.0
    assert lo <= post.mean <= hi and levels[0] <= post.map <= levels[-1]
    assert list(tmp_path.glob("likelihood_*.npz"))                                    # cached
    lik = post.likelihood
    inside = 0
    rng = np.random.default_rng(3)
    for ss in np.random.SeedSequence(5).spawn(12):
        truth = rng.uniform(0.0, 140.0)
        tab = model.tables(truth)
        Y = np.array([model.features(model.record(tab, s)) for s in ss.spawn(3)])
        lo, hi = identify.posterior(Y, lik, levels).interval(0.95)
        inside += lo <= truth <= hi
    assert inside >= 9, inside


@pytest.mark.parametrize("call, exc, match", [
    (lambda c, b, r: identify.prestress_posterior([], c, 10.0, 1e-3, b, r, np.arange(0, 141, 2.0)), ValueError, "at least one"),
    (lambda c, b, r: identify.prestress_posterior([np.zeros(50)], c, 10.0, 1e-3, b, r, np.arange(0, 141, 2.0)),
     ValueError, "6001"),
    (lambda c, b, r: identify.prestress_posterior([np.zeros(6001)], c, 10.0, 1e-3, b, r, [3, 2, 1]), ValueError, "increasing"),
    (lambda c, b, r: identify.prestress_posterior([np.zeros(6001)], thesis.half_car(), 10.0, 1e-3, b, r,
                                                  np.arange(0, 141, 2.0)), TypeError, "vehicle"),
    (lambda c, b, r: identify.prestress_posterior([np.zeros(6001)], c, 10.0, 1e-3, b, r, np.arange(0, 141, 2.0),
                                                  noise_std=-1.0), ValueError, "noise_std"),
    (lambda c, b, r: identify.features(np.full(100, np.nan), 1e-3), ValueError, "NaN"),
    (lambda c, b, r: identify.features(np.zeros(100), 1e-3, band=(0.0, 900.0)), ValueError, "Nyquist"),
    (lambda c, b, r: identify.features(np.zeros(100), 1e-3, band=(0.0, 5.0), n_bands=50), ValueError, "no spectral line"),
])
def test_bad_input(call, exc, match):
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    with pytest.raises(exc, match=match):
        call(car, lambda pct: thesis.chapter4_bridge(pct), lambda s: bvi.RoadProfile("A", 60.0, seed=s))


def test_review_fixes_inputs_that_used_to_pass_silently():
    """Found by review: a too-small table, NaN features, a record one sample off, a typo in a setting."""
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    rng = np.random.default_rng(1)
    table = np.arange(0.0, 141.0, 35.0)
    with pytest.raises(ValueError, match="raise n_sims"):
        identify.SyntheticLikelihood.fit(table, rng.standard_normal((5, 8, 52)))
    lik = identify.SyntheticLikelihood.fit(table, rng.standard_normal((5, 40, 3)))
    with pytest.raises(ValueError, match="NaN"):
        identify.posterior(np.array([[0.0, np.nan, 0.0]]), lik, np.arange(0.0, 141.0))
    with pytest.raises(ValueError, match="shape"):
        identify.posterior(np.zeros((2, 1)), lik, np.arange(0.0, 141.0))
    model = identify.PassModel(car, 10.0, 1e-3, lambda p: thesis.chapter4_bridge(p), lambda s: bvi.RoadProfile("A", 60.0, seed=s))
    assert model.n_record == 6001
    with pytest.raises(ValueError, match="6001"):
        identify.prestress_posterior([np.zeros(6000)], car, 10.0, 1e-3, model.bridge_of, model.road_of, np.arange(0.0, 141.0))
    with pytest.raises(ValueError, match="response"):
        identify.PassModel(car, 10.0, 1e-3, model.bridge_of, model.road_of, response="Contact")
    with pytest.raises(ValueError, match="table_levels"):
        identify.synthetic_likelihood(model, table_levels=[50.0], n_sims=8)


def test_retried_point_gets_the_same_draws():
    """SeedSequence.spawn changes its object: every attempt must start from a fresh copy."""
    calls = []

    def f(a, seed_sequence):
        child = seed_sequence.spawn(1)[0]
        calls.append(child.spawn_key)
        if len(calls) == 1:
            raise RuntimeError("transient")
        return np.random.default_rng(child).normal()

    rows = bvi.sweep(f, {"a": [0]}, seed=5, serial=True)
    assert calls[0] == calls[1]
    clean = bvi.sweep(lambda a, seed_sequence: np.random.default_rng(seed_sequence.spawn(1)[0]).normal(), {"a": [0]},
                      seed=5, serial=True)
    assert rows[0]["result"] == clean[0]["result"]
    assert rows[0]["seed_sequence"].n_children_spawned == 0


def test_axle_tables_are_not_reused_across_approach_lengths():
    bridge = thesis.chapter4_bridge(100.0)
    pre = bvi.Precomputation(bvi.modal_analysis(bridge, 4))
    car = thesis.table_4_2_quarter_car(3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        bvi.simulate(bridge, car, 10.0, dt=1e-3, modes=pre, approach_length=20.0)
        again = bvi.simulate(bridge, car, 10.0, dt=1e-3, modes=pre, exit_length=20.0)
        fresh = bvi.simulate(bridge, car, 10.0, dt=1e-3, n_modes=4, exit_length=20.0)
    np.testing.assert_allclose(again.vehicle_acceleration, fresh.vehicle_acceleration, rtol=0, atol=1e-12)


def test_hartlap_and_simulation_term_hand_computed_at_small_counts():
    """At 8 simulations per level both corrections are large: the covariance is the pooled, shrunk
    residual covariance times nu / (nu - p - 1) (Hartlap et al. 2007), and the log-likelihood of N
    passes uses N_eff = 1 / (1/N + 1/n_sims) -- both written out here by hand."""
    rng = np.random.default_rng(12)
    table = np.linspace(0.0, 140.0, 5)
    n_sims, p = 8, 3
    samples = rng.standard_normal((5, n_sims, p)) + table[:, None, None] / 100.0
    lik = identify.SyntheticLikelihood.fit(table, samples)
    resid = (samples - samples.mean(axis=1, keepdims=True)).reshape(-1, p)
    nu = resid.shape[0] - 5                                      # 40 residuals, 5 level means
    S = resid.T @ resid / nu
    lam = p / (p + resid.shape[0])
    shrunk = (1 - lam) * S + lam * np.diag(np.diag(S))
    np.testing.assert_allclose(lik.cov, shrunk * nu / (nu - p - 1), rtol=1e-12)
    assert nu / (nu - p - 1) == pytest.approx(35 / 31)             # 13 % here, 1e-4 at 5000 simulations
    Y = rng.standard_normal((3, p))
    d = Y.mean(axis=0) - lik.mu([70.0])[0]
    n_eff = 1.0 / (1.0 / 3 + 1.0 / n_sims)                       # 2.18, not 3
    expected = -0.5 * n_eff * d @ np.linalg.solve(lik.cov, d)
    assert lik.log_likelihood(Y, [70.0])[0] == pytest.approx(expected, rel=1e-12)


def test_every_pass_model_setting_changes_the_likelihood_key():
    """The likelihood table's cache key follows every setting of the forward model (a key that
    ignored noise_std once passed every test)."""
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    bridge_of = lambda pct: thesis.chapter4_bridge(pct)
    road_of = lambda s: bvi.RoadProfile("A", 60.0, seed=s, amplitude="iso")
    base = identify.PassModel(car, 10.0, 1e-3, bridge_of, road_of)
    key0 = repr(base.key([0.0, 100.0]))
    changes = {"vehicle": bvi.QuarterCar(mv=1001.0, kv=4.0e4, cv=0.0), "speed": 11.0, "dt": 2e-3, "noise_std": 0.01,
               "band": (0.0, 5.0), "n_bands": 20, "response": "contact", "n_modes": 5, "approach_length": 10.0,
               "initial": "none", "road_of": lambda s: bvi.RoadProfile("B", 60.0, seed=s, amplitude="iso"),
               "bridge_of": lambda pct: thesis.chapter4_bridge(pct, effective=False)}
    import dataclasses
    fields = {f.name for f in dataclasses.fields(identify.PassModel) if f.init}
    assert set(changes) == fields, fields - set(changes)
    for name, value in changes.items():
        m = dataclasses.replace(base, **{name: value})
        assert repr(m.key([0.0, 100.0])) != key0, name


def test_passes_take_a_child_stream_seed():
    """Notebook 04 draws passes with seed=[seed, 7] (a child stream of its root seed): a sequence of ints is
    a SeedSequence's entropy, so it gives exactly the passes of SeedSequence([0, 7]); an empty list or a
    negative entry is refused naming the seed."""
    import numpy as np
    from bvi_lib import drive_by
    model = drive_by.base_model("effective", speed=30.0, dt=2e-3)
    a = model.passes(70.0, 2, [0, 7])
    b = model.passes(70.0, 2, np.random.SeedSequence([0, 7]))
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    for bad in ([], [0, -1]):
        with pytest.raises(ValueError, match="seed"):
            model.passes(70.0, 1, bad)


def _small_drive_by():
    """A 12 m span whose prestress scales with the level (2 MN at 100 %, e = 0.2 m), a light quarter
    car, a 40 m class-A road: a pass of ~200 steps, so the whole pipeline runs in the quick tier."""
    car = bvi.QuarterCar(mv=800.0, kv=3.0e4, cv=400.0)
    bridge_of = lambda pct: bvi.Bridge(spans=[12.0], EI=8e8, m=1500.0, zeta=0.02,      # noqa: E731
                                       prestress=bvi.Prestress(P=2e4 * pct, e=0.2))
    road_of = lambda seed: bvi.RoadProfile("A", 40.0, seed=seed, amplitude="iso")      # noqa: E731
    return car, bridge_of, road_of


def test_prestress_posterior_is_its_documented_steps():
    """Mutation testing (identify.prestress_posterior; its own test is slow): the one-call API equals
    the steps of the module docstring done by hand -- a PassModel with every setting passed on, its
    synthetic_likelihood, the features of each pass, posterior() -- with every setting away from its
    default (so a dropped or swapped argument changes the result); a single 1-D record is one pass;
    levels beyond the simulated table warn (at the caller's line) that mu is extrapolated."""
    car, bridge_of, road_of = _small_drive_by()
    settings = dict(noise_std=0.01, band=(0.5, 6.0), n_bands=3, response="contact", n_modes=2,
                    approach_length=2.0, initial="none")
    model = identify.PassModel(car, 12.0, 4e-3, bridge_of, road_of, **settings)
    passes = model.passes(60.0, 2, 21)
    levels = np.arange(0.0, 121.0, 10.0)
    table = np.array([0.0, 30.0, 60.0, 90.0, 120.0])
    identify.clear_memory()
    post = identify.prestress_posterior(passes, car, 12.0, 4e-3, bridge_of, road_of, levels, n_sims=8,
                                        table_levels=table, seed=3, **settings)
    lik = identify.synthetic_likelihood(model, table, n_sims=8, seed=3)
    assert post.likelihood is lik                                       # the same table (memo key = settings)
    by_hand = identify.posterior(np.array([model.features(r) for r in passes]), lik, levels)
    np.testing.assert_allclose(post.density, by_hand.density, rtol=1e-12, atol=0)
    assert post.n_passes == 2 and lik.samples.shape == (5, 8, 3) and lik.settings["seed_root"] == 3
    one = identify.prestress_posterior(passes[0], car, 12.0, 4e-3, bridge_of, road_of, levels, n_sims=8,
                                       table_levels=table, seed=3, **settings)
    assert one.n_passes == 1
    np.testing.assert_allclose(one.density, identify.posterior(model.features(passes[0])[None], lik, levels).density,
                               rtol=1e-12, atol=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")                                  # levels inside the table: silent
        identify.prestress_posterior(passes, car, 12.0, 4e-3, bridge_of, road_of, levels[1:-1], n_sims=8,
                                     table_levels=table, seed=3, **settings)
    with pytest.warns(UserWarning, match=r"levels 0-130 % extend beyond the simulated table 0-120 %") as rec:
        identify.prestress_posterior(passes, car, 12.0, 4e-3, bridge_of, road_of, np.arange(0.0, 131.0, 10.0),
                                     n_sims=8, table_levels=table, seed=3, **settings)
    assert "MUTANT_UNDER_TEST" in __import__("os").environ or rec[0].filename == __file__
    with pytest.warns(UserWarning, match=r"levels 0-120 % extend beyond the simulated table 30-120 %"):
        identify.prestress_posterior(passes, car, 12.0, 4e-3, bridge_of, road_of, levels, n_sims=8,
                                     table_levels=np.linspace(30.0, 120.0, 5), seed=3, **settings)


def test_pass_batch_matches_simulate_pass_by_pass():
    """Independent method: PassBatch (the road as an exact inverse DFT of its cosines on the axle grid,
    the kernel called directly) against bvi.simulate of the same pass (a cubic-Hermite table of the
    road's FFT interpolant, relative error ~2e-6 on the shortest wavelength): records within 1e-6 of
    their peak, features (log band powers) within 1e-6 absolute; same seeds, same roads."""
    from bvi_lib.analysis.pass_batch import PassBatch
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    for speed, cls, noise in ((10.0, "A", 0.0), (30.0, "C", 0.01)):
        model = identify.PassModel(car, speed, 1e-3, lambda pct: thesis.chapter4_bridge(pct),
                                   lambda s, c=cls: bvi.RoadProfile(c, 60.0, seed=s, amplitude="iso"), noise)
        tables = model.tables(60.0)
        batch = PassBatch(tables, car, speed, 1e-3, model.road_of, "exact", 0.0, model.n_record, noise)
        assert batch.direct
        for k in range(3):
            road_seed, noise_seed = np.random.SeedSequence([4, k]).spawn(2)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                res = bvi.simulate(tables.bridge, car, speed, dt=1e-3, modes=tables, road=model.road_of(road_seed))
            ref = res.vehicle_acceleration[res.bridge_record()]
            if noise:
                ref = ref + np.random.default_rng(noise_seed).normal(0.0, noise, ref.size)
            got = model.record(tables, np.random.SeedSequence([4, k]))
            assert got.shape == ref.shape == (model.n_record,)
            assert np.max(np.abs(got - ref)) < 1e-6 * np.max(np.abs(ref))
            assert np.max(np.abs(model.features(got) - model.features(ref))) < 1e-6


def test_pass_batch_threads_give_the_serial_records_bit_for_bit(monkeypatch):
    """The kernels of a batch run in threads (nogil): each pass writes only its own arrays, so 1 thread and 3
    threads give identical records (bitwise), in the order of the seeds; BVI_PASS_THREADS is checked."""
    from bvi_lib.analysis import pass_batch
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    model = identify.PassModel(car, 20.0, 2e-3, lambda pct: thesis.chapter4_bridge(pct),
                               lambda s: bvi.RoadProfile("B", 60.0, seed=s, amplitude="iso"), 0.01)
    tables = model.tables(80.0)
    runs = {}
    for n in ("1", "3"):
        monkeypatch.setenv(pass_batch.THREADS_ENV, n)
        assert pass_batch.threads() == int(n)
        batch = pass_batch.PassBatch(tables, car, 20.0, 2e-3, model.road_of, "exact", 0.0, model.n_record, 0.01)
        runs[n] = batch.records(np.random.SeedSequence(9).spawn(5))    # fresh seeds: spawn() mutates them
    assert runs["1"].shape == (5, model.n_record)
    assert np.array_equal(runs["1"], runs["3"])
    assert len({r.tobytes() for r in runs["1"]}) == 5                    # five different roads, not one repeated
    for bad in ("0", "two", "2.5", "65"):
        monkeypatch.setenv(pass_batch.THREADS_ENV, bad)
        with pytest.raises(ValueError, match="BVI_PASS_THREADS"):
            pass_batch.threads()


def test_features_many_equals_features_record_by_record():
    """The vectorised features against the one-record function (the bincount of the band means)."""
    rng = np.random.default_rng(2)
    recs = rng.standard_normal((5, 3001))
    one = np.array([identify.features(r, 1e-3, band=(0.5, 8.0), n_bands=12) for r in recs])
    np.testing.assert_allclose(identify.features_many(recs, 1e-3, band=(0.5, 8.0), n_bands=12), one, rtol=1e-13)
    f = np.fft.rfftfreq(3001, 1e-3)
    spec = np.abs(np.fft.rfft((recs[0] - recs[0].mean()) * np.hanning(3001))) * 2.0 / np.hanning(3001).sum()
    inside = (f >= 0.0) & (f < 8.5)                      # one band per line (default band and n_bands)
    np.testing.assert_allclose(identify.features(recs[0], 1e-3), np.log(spec[inside] ** 2), rtol=1e-12)


def test_prestress_posterior_settings_types_and_legacy_keywords(tmp_path):
    """The typed call and the legacy keyword call give the same posterior; a type and one of its
    fields, or an unknown keyword, is a TypeError naming them."""
    car = bvi.QuarterCar(mv=1000.0, kv=4.0e4, cv=0.0)
    bridge_of = lambda pct: thesis.chapter4_bridge(pct)                             # noqa: E731
    road_of = lambda s: bvi.RoadProfile("A", 60.0, seed=s, amplitude="iso")         # noqa: E731
    model = identify.PassModel(car, 10.0, 1e-3, bridge_of, road_of, n_bands=6)
    passes = model.passes(50.0, 2, seed=3)
    levels = np.arange(0.0, 141.0, 5.0)
    small = identify.Likelihood(n_sims=10, table_levels=(0.0, 35.0, 70.0, 105.0, 140.0), seed=4)
    typed = identify.prestress_posterior(passes, model, levels, likelihood=small, progress=False)
    legacy = identify.prestress_posterior(passes, car, 10.0, 1e-3, bridge_of, road_of, levels, 0.0, n_bands=6, n_sims=10,
                                          table_levels=[0.0, 35.0, 70.0, 105.0, 140.0], seed=4, progress=False)
    np.testing.assert_array_equal(typed.density, legacy.density)
    with pytest.raises(TypeError, match="likelihood.*n_sims"):
        identify.prestress_posterior(passes, model, levels, likelihood=small, n_sims=10)
    with pytest.raises(TypeError, match="model.*speed"):
        identify.prestress_posterior(passes, model, levels, speed=10.0)
    with pytest.raises(TypeError, match="n_sim.*valid.*n_sims"):
        identify.prestress_posterior(passes, model, levels, n_sim=10)
    with pytest.raises(ValueError, match="n_sims"):
        identify.Likelihood(n_sims=2)


def test_the_drive_by_names_identify_re_exports_are_the_studies_objects():
    """identify keeps the old import paths of the drive-by study objects (moved to
    bvi_lib.studies.drive_by): each name is the very object of its new module; another name is an
    AttributeError naming it."""
    import importlib

    moved = {"VehiclePrior": "tables", "PassSetup": "passes", "PassRecord": "passes", "BridgePriors": "posterior",
             "SettlementPrior": "posterior", "drive_by_posterior": "posterior", "profile_posterior": "posterior",
             "settlement_posterior": "posterior", "FitWarning": "posterior"}
    for name, module in moved.items():
        assert getattr(identify, name) is getattr(importlib.import_module(f"bvi_lib.studies.drive_by.{module}"), name)
    with pytest.raises(AttributeError, match=r"^module 'bvi_lib.analysis.identify' has no attribute 'nope'$"):
        identify.nope


def test_simulate_table_is_reproducible_from_its_seed():
    """Every simulated pass of the table is seeded from SeedSequence(seed): the same seed gives the same
    features, another seed others."""
    car = bvi.QuarterCar(1000.0, 4.0e4, 2.0e3)
    model = identify.PassModel(car, 10.0, 2e-3, lambda lv: bvi.Bridge(spans=[18.0], EI=3e9, m=2e3, zeta=0.02),
                               lambda s: bvi.RoadProfile("A", 18.0, seed=s, amplitude="iso"), n_modes=4)
    a, b = (identify.simulate_table(model, [0.0, 100.0], 2, 5, progress=False) for _ in range(2))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, identify.simulate_table(model, [0.0, 100.0], 2, 6, progress=False))


def test_simulate_table_shows_its_progress_bar_only_when_asked(capsys, monkeypatch):
    """progress=True draws the "likelihood table" bar (tqdm, on cluster.notice_stream: stderr, or stdout once
    ipykernel is imported) even with BVI_QUIET=1; progress=False draws nothing even when not quiet; the default follows BVI_QUIET."""
    car = bvi.QuarterCar(1000.0, 4.0e4, 2.0e3)
    model = identify.PassModel(car, 10.0, 2e-3, lambda lv: bvi.Bridge(spans=[18.0], EI=3e9, m=2e3, zeta=0.02),
                               lambda s: bvi.RoadProfile("A", 18.0, seed=s, amplitude="iso"), n_modes=4)
    for quiet, progress, shown in [("1", True, True), ("0", False, False), ("1", None, False), ("0", None, True)]:
        monkeypatch.setenv("BVI_QUIET", quiet)
        identify.simulate_table(model, [0.0], 1, 5, progress=progress)
        seen = capsys.readouterr()
        assert ("likelihood table" in seen.out + seen.err) is shown, (quiet, progress, seen)


# --- mutation testing, session 6: the settings, refusals and bookkeeping of identify ---------------------------

class CheapPassModel(identify.PassModel):
    """A PassModel whose passes are cheap stand-ins (the physics is tested above): ``tables(level)`` is the
    level, the record of a seed sequence is ``level / 100`` plus three standard normals drawn from that seed
    (then zeros), and its features are those three numbers.  With it the bookkeeping of the likelihood table
    (defaults, seeds, the memory and disk keys, progress) is tested in milliseconds."""

    def tables(self, level):
        return float(level)

    def records(self, tables, seed_sequences):
        out = np.zeros((len(seed_sequences), self.n_record))
        for j, s in enumerate(seed_sequences):
            out[j, :3] = tables / 100.0 + np.random.default_rng(s).standard_normal(3)
        return out

    def features_many(self, records):
        return np.asarray(records)[:, :3]


def cheap_model(bridge_of=None, **settings):
    """A CheapPassModel on a 12 m span (251 samples a record at 12 m/s, dt 4 ms), a hypothesis that ignores
    the level unless `bridge_of` is given, and a class-A road."""
    bridge = bvi.Bridge(spans=[12.0], EI=8e8, m=1500.0, zeta=0.02)
    return CheapPassModel(bvi.QuarterCar(mv=800.0, kv=3.0e4, cv=400.0), 12.0, 4e-3,
                          bridge_of or (lambda pct: bridge), lambda s: bvi.RoadProfile("A", 40.0, seed=s, amplitude="iso"),
                          n_bands=3, band=(0.5, 6.0))


def cheap_passes(model, n=2, level=60.0):
    """`n` records of `model`'s length whose features are those of `level`."""
    return list(model.records(level, np.random.SeedSequence(99).spawn(n)))


@pytest.fixture
def fresh_memory():
    """No likelihood table kept in memory before or after the test (the stand-in's key is a real model's)."""
    identify.clear_memory()
    yield
    identify.clear_memory()


def exactly(message: str) -> str:
    """A pattern for pytest.raises/warns that matches `message` and nothing more."""
    return "^" + re.escape(message) + "$"


def test_likelihood_settings_are_stored_as_plain_numbers_and_default_to_15_levels():
    """Likelihood (a frozen settings type): numpy integers and an array of levels come out as int and a tuple
    of floats (so it hashes and compares like its fields); the default table is 0, 10, ..., 140 % (module
    docstring, step 2), written out here."""
    s = identify.Likelihood(n_sims=np.int64(12), table_levels=np.array([0, 35, 70, 105, 140]), seed=np.int64(3))
    assert type(s.n_sims) is int and s.n_sims == 12
    assert type(s.seed) is int and s.seed == 3
    assert type(s.table_levels) is tuple and s.table_levels == (0.0, 35.0, 70.0, 105.0, 140.0)
    assert all(type(v) is float for v in s.table_levels)
    assert hash(s) == hash(identify.Likelihood(12, (0.0, 35.0, 70.0, 105.0, 140.0), 3))
    default = identify.Likelihood().levels()
    assert default.dtype == float
    np.testing.assert_array_equal(default, [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0,
                                            110.0, 120.0, 130.0, 140.0])
    np.testing.assert_array_equal(identify.Likelihood(table_levels=[0, 10, 20, 30, 40]).levels(),
                                  [0.0, 10.0, 20.0, 30.0, 40.0])        # exactly MU_DEGREE + 1 = 5 levels: enough


@pytest.mark.parametrize("settings, exc, message", [
    (dict(n_sims=100001), ValueError, "n_sims must be an integer in [8, 100000], got 100001"),
    (dict(n_sims=7), ValueError, "n_sims must be an integer in [8, 100000], got 7"),
    (dict(seed=-1), ValueError, "seed must be an integer >= 0, got -1"),
    (dict(table_levels="abc"), TypeError, "table_levels must be an array of numbers, got str 'abc'"),
])
def test_likelihood_refuses_settings_outside_their_documented_ranges_word_for_word(settings, exc, message):
    """Each refusal of Likelihood names the field and its valid range (the class docstring: n_sims >= 8,
    at most 100000; seed >= 0; table_levels numbers)."""
    with pytest.raises(exc, match=exactly(message)):
        identify.Likelihood(**settings)


@pytest.mark.parametrize("table_levels", [[-10.0, 0.0, 10.0, 20.0, 30.0], [0.0, 10.0, 20.0, 30.0],
                                          [0.0, 10.0, 20.0, 30.0, 30.0, 0.0], [0.0, 10.0, np.nan, 30.0, 40.0, 50.0],
                                          [0.0, 10.0, 20.0, 30.0, np.inf]])
def test_table_levels_need_five_distinct_finite_non_negative_levels(table_levels):
    """mu is a degree-4 polynomial in the level, so a table needs at least 5 distinct levels, each finite and
    >= 0 %: a negative level, 4 distinct ones, NaN or inf is refused when the levels are asked for (the
    Likelihood itself is built: the message names the rule and shows the levels)."""
    s = identify.Likelihood(table_levels=table_levels)
    message = (f"table_levels must hold at least 5 distinct finite levels >= 0 % (mu is a degree-4 polynomial), "
               f"got {np.array(table_levels, dtype=float)}")
    with pytest.raises(ValueError, match=exactly(message)):
        s.levels()


VALID_FIELDS = ("vehicle, speed, dt, bridge_of, road_of, noise_std, band, n_bands, response, n_modes, approach_length, "
                "initial, n_sims, table_levels, seed")
INCREASING = "levels must be an increasing 1-D grid of at least 3 finite prestress levels (%)"


@pytest.mark.parametrize("call, exc, message", [
    # a settings type and its fields (two of them, so the list's separator shows)
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, m, lv, likelihood=identify.Likelihood(), n_sims=10, seed=1),
     TypeError, "prestress_posterior: give either likelihood= (a Likelihood) or its fields (n_sims, seed), not both"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, m, lv, speed=10.0),
     TypeError, "prestress_posterior: give either model= (a PassModel) or its fields (speed), not both"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, model="x", levels=lv),
     TypeError, "model must be a PassModel, got str 'x'"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, m, lv, likelihood="x"),
     TypeError, "likelihood must be a Likelihood, got str 'x'"),
    # the legacy form: what is missing, each model field by name with what it must be
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, vehicle=c, speed=12.0, dt=4e-3, levels=lv),
     TypeError, "prestress_posterior needs model= (a PassModel) or bridge_of, road_of"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, 12.0, 4e-3, 5, r, lv),
     TypeError, "bridge_of must be a callable level (%) -> Bridge, got int 5"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, 12.0, 4e-3, b, 5, lv),
     TypeError, "road_of must be a callable seed -> RoadProfile, got int 5"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, "fast", 4e-3, b, r, lv),
     TypeError, "speed [m/s] must be a real number > 0, got str 'fast'"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, 12.0, 0.0, b, r, lv),
     ValueError, "dt [s] must be a finite number > 0, got 0.0"),
    # positional and keyword forms mixed up
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, 12.0, 4e-3, b, r, lv, 0.0, "extra"),
     TypeError, "prestress_posterior takes at most 7 positional settings after passes (vehicle, speed, dt, "
                "bridge_of, road_of, levels, noise_std), got 8"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, 12.0, speed=12.0),
     TypeError, "prestress_posterior got speed both by position and by keyword"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, m, [3.0, 2.0, 1.0], identify.Likelihood()),
     TypeError, "prestress_posterior(passes, model, levels) takes 3 positional arguments, got 4"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, 12.0, 4e-3, b, r, lv, levels=lv),
     TypeError, "prestress_posterior got levels twice"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, m, lv, n_sim=10, seeds=1),
     TypeError, f"prestress_posterior got unknown keyword(s) n_sim, seeds; valid: model, levels, likelihood, "
                f"cache_dir, progress and the fields {VALID_FIELDS}"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, m),
     TypeError, "prestress_posterior needs levels (the prior grid, %)"),
    # the model and the levels reach the checks whether given by position or by keyword
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, model=m, levels=[3.0, 2.0, 1.0]), ValueError, INCREASING),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, m, levels=[3.0, 2.0, 1.0]), ValueError, INCREASING),
    # a one-shot iterable band is taken (made a tuple once, then checked by PassModel)
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(p, c, 12.0, 4e-3, b, r, [3.0, 2.0, 1.0],
                                                            band=(f for f in (0.5, 6.0)), n_bands=3),
     ValueError, INCREASING),
    # the passes
    (lambda p, m, c, b, r, lv: identify.prestress_posterior(5, m, lv),
     TypeError, "passes must be a list of pass records (1-D arrays, m/s^2), got int"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior("abc", m, lv),
     TypeError, "passes must be a list of pass records (1-D arrays, m/s^2), got str"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior([], m, lv),
     ValueError, "passes must hold at least one record"),
    (lambda p, m, c, b, r, lv: identify.prestress_posterior([p[0], np.full(251, np.nan)], m, lv),
     ValueError, "passes[1] must hold finite numbers only (found NaN or inf)"),
])
def test_prestress_posterior_refusals_read_exactly(call, exc, message):
    """Every refusal of prestress_posterior's argument handling, word for word: it names the function,
    the parameter (or both forms given) and what is valid; nothing is simulated before them."""
    model = cheap_model()
    with pytest.raises(exc, match=exactly(message)):
        call(cheap_passes(model), model, model.vehicle, model.bridge_of, model.road_of, np.arange(0.0, 121.0, 10.0))


def test_prestress_posterior_refuses_a_half_car_naming_the_quarter_car_it_needs():
    """The legacy form checks the vehicle first, with the reason (a quarter car model)."""
    model = cheap_model()
    prefix = "vehicle must be a QuarterCar (drive-by identification is written for a quarter car), got HalfCar "
    with pytest.raises(TypeError, match="^" + re.escape(prefix) + r".+$"):
        identify.prestress_posterior(cheap_passes(model), thesis.half_car(), 12.0, 4e-3, model.bridge_of,
                                     model.road_of, np.arange(0.0, 121.0, 10.0))


@pytest.mark.parametrize("call, exc, message", [
    (lambda m: identify.synthetic_likelihood("x"), TypeError, "model must be a PassModel, got str 'x'"),
    (lambda m: identify.synthetic_likelihood(m, cache_dir=5), TypeError,
     "cache_dir must be a folder path (str or pathlib.Path), got int 5"),
    (lambda m: identify.synthetic_likelihood(m, progress="yes"), TypeError, "progress must be True or False, got str 'yes'"),
])
def test_synthetic_likelihood_refusals_read_exactly(call, exc, message):
    """synthetic_likelihood names the argument and what it must be."""
    with pytest.raises(exc, match=exactly(message)):
        call(cheap_model())


TABLE = [0.0, 30.0, 60.0, 90.0, 120.0]


def test_synthetic_likelihood_defaults_and_seeds_are_the_documented_ones(fresh_memory):
    """Module docstring, step 2: by default 15 levels (0, 10, ..., 140 %) x 100 passes from seed 0, and
    simulation k at level i is seeded by child i * n_sims + k of SeedSequence(seed), rebuilt here with
    SeedSequence.spawn (numpy's own route to the same children); the seed is recorded."""
    lik = identify.synthetic_likelihood(cheap_model(), progress=False)
    levels = 10.0 * np.arange(15)
    children = np.random.SeedSequence(0).spawn(1500)
    expected = np.array([[lv / 100.0 + np.random.default_rng(children[i * 100 + k]).standard_normal(3)
                          for k in range(100)] for i, lv in enumerate(levels)])
    np.testing.assert_array_equal(lik.table_levels, levels)
    np.testing.assert_array_equal(lik.samples, expected)
    assert (lik.settings["n_sims"], lik.settings["seed"], lik.settings["seed_root"]) == (100, 0, 0)


def test_the_likelihood_table_is_keyed_on_every_setting(fresh_memory):
    """A table is kept in memory under its settings: the same call returns it again, and another n_sims,
    seed, set of table levels or model gives its own table -- also where the model's key alone cannot tell
    the levels apart (a hypothesis that ignores the level).  The table records the model key and its own
    settings."""
    model = cheap_model()
    base = identify.synthetic_likelihood(model, TABLE, 8, 3, progress=False)
    assert identify.synthetic_likelihood(model, TABLE, 8, 3, progress=False) is base
    assert base.settings == dict(model.key(TABLE), table_levels=TABLE, n_sims=8, seed=3, seed_root=3)
    assert identify.synthetic_likelihood(model, TABLE, 9, 3, progress=False).samples.shape == (5, 9, 3)
    other_seed = identify.synthetic_likelihood(model, TABLE, 8, 4, progress=False)
    assert not np.array_equal(other_seed.samples, base.samples)
    shifted = [10.0, 40.0, 70.0, 100.0, 130.0]
    assert model.key(shifted) == model.key(TABLE)                     # the hypothesis ignores the level
    np.testing.assert_array_equal(identify.synthetic_likelihood(model, shifted, 8, 3, progress=False).table_levels,
                                  shifted)
    import dataclasses
    noisy = identify.synthetic_likelihood(dataclasses.replace(model, noise_std=0.01), TABLE, 8, 3, progress=False)
    assert noisy is not base and noisy.settings["noise"] == 0.01


def test_the_likelihood_table_is_stored_in_cache_dir(fresh_memory, tmp_path):
    """With cache_dir the table is written there, once, as likelihood_<16 hex digits>.npz (the file name of
    the caches already on disk), holding the simulated samples; a second process (memory cleared) gets the
    same table from it; prestress_posterior passes its cache_dir on."""
    model = cheap_model()
    lik = identify.synthetic_likelihood(model, TABLE, 8, 3, cache_dir=tmp_path, progress=False)
    files = sorted(tmp_path.iterdir())
    assert len(files) == 1 and re.fullmatch(r"likelihood_[0-9a-f]{16}\.npz", files[0].name), files
    with np.load(files[0]) as stored:
        np.testing.assert_array_equal(stored["samples"], lik.samples)
    identify.clear_memory()
    again = identify.synthetic_likelihood(model, TABLE, 8, 3, cache_dir=str(tmp_path), progress=False)
    np.testing.assert_array_equal(again.samples, lik.samples)
    assert sorted(tmp_path.iterdir()) == files
    identify.clear_memory()
    other = tmp_path / "posterior"
    identify.prestress_posterior(cheap_passes(model), model, np.arange(0.0, 121.0, 10.0),
                                 likelihood=identify.Likelihood(8, TABLE, 5), cache_dir=other, progress=False)
    assert len(list(other.glob("likelihood_*.npz"))) == 1


def test_the_memory_keeps_the_last_memo_size_tables(fresh_memory, monkeypatch):
    """identify keeps the last MEMO_SIZE tables (here 2): a third pushes out the oldest, which is then
    simulated again (an equal, new table), while the newer ones are still the same objects."""
    monkeypatch.setattr(identify, "MEMO_SIZE", 2)
    model = cheap_model()
    first, second = (identify.synthetic_likelihood(model, TABLE, 8, s, progress=False) for s in (0, 1))
    assert identify.synthetic_likelihood(model, TABLE, 8, 0, progress=False) is first
    identify.synthetic_likelihood(model, TABLE, 8, 2, progress=False)
    assert identify.synthetic_likelihood(model, TABLE, 8, 1, progress=False) is second
    again = identify.synthetic_likelihood(model, TABLE, 8, 0, progress=False)
    assert again is not first
    np.testing.assert_array_equal(again.samples, first.samples)


def test_the_likelihood_table_bar_counts_the_passes_and_is_erased_when_done(fresh_memory, monkeypatch):
    """The bar of simulate_table (tqdm) is written to cluster.notice_stream(), labelled "likelihood table",
    counts n_levels x n_sims passes and is erased when the table is done (leave=False: a notebook keeps no
    finished bars); progress=True shows it even with BVI_QUIET=1, through synthetic_likelihood and
    prestress_posterior too; progress=False writes nothing."""
    from bvi_lib.infra import cluster
    stream = io.StringIO()
    monkeypatch.setattr(cluster, "notice_stream", lambda: stream)
    monkeypatch.setenv("BVI_QUIET", "1")
    model = cheap_model()

    def written():
        """What the bar wrote since the last call."""
        text = stream.getvalue()
        stream.seek(0)
        stream.truncate(0)
        return text

    identify.simulate_table(model, [0.0, 50.0], 3, 5, progress=True)
    bar = r"likelihood table: +\d+%\|[ #]{10}\| \d/6 \[[^\r\n]*\]"
    text = written()
    assert re.fullmatch(r"\rlikelihood table:   0%\|          \| 0/6 \[00:00<\?, \?it/s\]"
                        r"(\r" + bar + r")*\r +\r", text), repr(text)
    for progress in (False, None):
        identify.simulate_table(model, [0.0, 50.0], 3, 5, progress=progress)
        assert written() == ""
    identify.synthetic_likelihood(model, TABLE, 8, 3, progress=True)
    assert written().startswith("\rlikelihood table:   0%|          | 0/40 ")
    identify.prestress_posterior(cheap_passes(model), model, np.arange(0.0, 121.0, 10.0),
                                 likelihood=identify.Likelihood(8, TABLE, 4), progress=True)
    assert written().startswith("\rlikelihood table:   0%|          | 0/40 ")


@pytest.mark.parametrize("levels, warns", [
    (np.linspace(30.0, 120.0, 10), False),                                     # the table's own range
    (np.r_[30.0 - 1e-9, np.linspace(40.0, 120.0, 9)], False),                  # the 1e-9 tolerance, at its edge
    (np.r_[np.linspace(30.0, 110.0, 9), 120.0 + 1e-9], False),
    (np.r_[29.5, np.linspace(30.0, 120.0, 10)], True),                         # half a percent out, one level only
    (np.r_[np.linspace(30.0, 120.0, 10), 120.5], True),
])
def test_the_extrapolation_warning_starts_just_outside_the_table(fresh_memory, levels, warns):
    """prestress_posterior warns when the prior grid reaches outside the simulated table (30-120 % here) by
    more than 1e-9 %, at either end, even by one grid point; a grid inside, on the ends, or within the
    tolerance is silent."""
    model = cheap_model()
    call = lambda: identify.prestress_posterior(cheap_passes(model), model, levels,          # noqa: E731
                                                likelihood=identify.Likelihood(8, np.linspace(30.0, 120.0, 5), 3),
                                                progress=False)
    if warns:
        message = (f"levels {levels[0]:g}-{levels[-1]:g} % extend beyond the simulated table 30-120 %: "
                   f"mu is extrapolated there")
        with pytest.warns(UserWarning, match=exactly(message)):
            call()
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            call()
