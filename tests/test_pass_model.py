"""bvi_lib.analysis.pass_model: the cache key of a likelihood table follows the road realizations it is
built from, and the forward model's entry points name their arguments word for word.  Written to kill
the survivors of the mutation run of this module (tools/mutation-report.md); tests/test_identify.py
checks the simulated passes themselves."""
import json
import re

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib.analysis.pass_model import PassModel
from bvi_lib.infra.cache import key_string

CAR = bvi.QuarterCar(1000.0, 4.0e4, 2.0e3)


def span18(level):
    """``level -> Bridge``: an 18 m simple span (cheap), the level unused."""
    return bvi.Bridge(spans=[18.0], EI=3e9, m=2e3, zeta=0.02)


def road(seed):
    return bvi.RoadProfile("A", 18.0, seed=seed, amplitude="iso")


def road_other_at(entropy):
    """The road statistics of :func:`road`, but another realization for the seed of that entropy only."""
    return lambda s: road(99 if s.entropy == entropy else s)


def test_the_key_follows_the_realizations_of_the_first_two_seeds():
    """Two road_of with equal statistics that differ in the realization of SeedSequence(0), or of
    SeedSequence(1), give different keys (a table simulated from other roads is another table); the
    same road_of gives the same key."""
    key = repr(PassModel(CAR, 10.0, 2e-3, span18, road).key([0.0, 100.0]))
    assert repr(PassModel(CAR, 10.0, 2e-3, span18, road).key([0.0, 100.0])) == key
    for entropy in (0, 1):
        assert repr(PassModel(CAR, 10.0, 2e-3, span18, road_other_at(entropy)).key([0.0, 100.0])) != key, entropy


def test_pass_model_entry_points_name_their_arguments():
    model = PassModel(CAR, 10.0, 2e-3, span18, road)
    tables = model.tables(50.0)
    cases = [
        (lambda: PassModel(CAR, 10.0, 2e-3, span18, lambda s: 5).key([0.0]), TypeError,
         r"^road_of\(seed\) must be a RoadProfile \(a RoadProfile of the road statistics\), got int 5$"),
        (lambda: model.passes(50.0, 0, 1), ValueError, r"^n must be an integer in \[1, 100000\], got 0$"),
        (lambda: model.passes(50.0, 100001, 1), ValueError, r"^n must be an integer in \[1, 100000\], got 100001$"),
        (lambda: model.passes(50.0, 1, "x"), TypeError, r"^seed must be an integer >= 0, got str 'x'$"),
        (lambda: model.record(tables, 5), TypeError, r"^seed_sequence must be a SeedSequence, got int 5$"),
        (lambda: model.records(tables, [np.random.SeedSequence(1), 5]), TypeError,
         r"^seed_sequences\[1\] must be a SeedSequence, got int 5$"),
    ]
    for call, exc, match in cases:
        with pytest.raises(exc, match=match):
            call()


def pm(**kw):
    """The base model of these tests, with the settings `kw` changed."""
    return PassModel(**dict(dict(vehicle=CAR, speed=10.0, dt=2e-3, bridge_of=span18, road_of=road), **kw))


def test_pass_model_refusals_name_the_parameter_and_its_range():
    """Every refusal of the constructor names its parameter (with its unit) and the valid range or
    choices, word for word (the user-visible contract of bvi_lib.infra.checks); dt = 2 ms gives the
    Nyquist frequency 1 / (2 dt) = 250 Hz, which bounds the band."""
    cases = [
        (dict(vehicle=5), TypeError,
         "vehicle must be a QuarterCar (drive-by identification is written for a quarter car), got int 5"),
        (dict(speed=0), ValueError, "speed must be a finite number > 0, got 0"),
        (dict(dt=-1e-3), ValueError, "dt must be a finite number > 0, got -0.001"),
        (dict(noise_std=-0.1), ValueError, "noise_std [m/s^2] must be a finite number >= 0, got -0.1"),
        (dict(approach_length=-1.0), ValueError, "approach_length [m] must be a finite number >= 0, got -1.0"),
        (dict(response="x"), ValueError, "response must be one of 'body', 'contact'; got 'x'"),
        (dict(initial="x"), ValueError, "initial must be one of 'exact', 'modal', 'none'; got 'x'"),
        (dict(n_modes=0), ValueError, "n_modes must be an integer in [1, 400], got 0"),
        (dict(n_modes=401), ValueError, "n_modes must be an integer in [1, 400], got 401"),
        (dict(n_bands=0), ValueError, "n_bands must be an integer in [1, 4096], got 0"),
        (dict(n_bands=4097), ValueError, "n_bands must be an integer in [1, 4096], got 4097"),
        (dict(band=(0.0, 300.0)), ValueError,
         "band must satisfy 0 <= f_lo < f_hi < Nyquist = 250 Hz, got (0.0, 300.0)"),
        (dict(band="x"), TypeError, "band must be a pair (f_lo, f_hi) of frequencies in Hz, got str 'x'"),
        (dict(bridge_of=5), TypeError, "bridge_of must be a callable level (%) -> Bridge, got int 5"),
        (dict(road_of=5), TypeError, "road_of must be a callable seed -> RoadProfile, got int 5"),
        (dict(bridge_of=lambda level: level), TypeError,
         "bridge_of(0.0) must be a Bridge (bridge_of maps a level to a Bridge), got float 0.0"),
    ]
    for kw, exc, message in cases:
        with pytest.raises(exc, match="^" + re.escape(message) + "$"):
            pm(**kw)


def test_pass_model_accepts_the_ends_of_each_range():
    """The ends of the documented ranges are legal: 1 and 400 modes, 1 and 4096 bands, every initial
    state ("modal" too), a band up to just below Nyquist (249.9 of 250 Hz), zero noise and approach."""
    for kw in (dict(n_modes=1), dict(n_modes=400), dict(n_bands=1), dict(n_bands=4096), dict(initial="modal"),
               dict(initial="none"), dict(response="contact"), dict(band=(0.0, 249.9)),
               dict(noise_std=0.0, approach_length=0.0)):
        model = pm(**kw)
        for name, value in kw.items():
            assert getattr(model, name) == value, name


def test_the_key_is_the_same_for_the_same_settings_written_otherwise():
    """The same settings written as ints, numpy scalars or a list give the same likelihood key, as text
    (bvi_lib.infra.cache.key_string, the disk cache) and as repr (identify's in-memory memo): the model
    stores every number as a Python float or int and the band as a tuple of floats."""
    floats = pm(speed=10.0, noise_std=0.0, approach_length=0.0, band=(0.0, 8.5), n_bands=20, n_modes=6)
    others = pm(speed=np.float64(10.0), noise_std=0, approach_length=np.int64(0), band=[0, np.float32(8.5)],
                n_bands=np.int64(20), n_modes=np.int32(6))
    for name in ("speed", "noise_std", "approach_length"):
        assert type(getattr(others, name)) is float, name
    for name in ("n_bands", "n_modes"):
        assert type(getattr(others, name)) is int, name
    assert type(others.band) is tuple and all(type(f) is float for f in others.band)
    assert key_string(others.key([0, 100])) == key_string(floats.key([0.0, 100.0]))
    assert repr(others.key([0, 100])) == repr(floats.key([0.0, 100.0]))


def test_the_key_names_each_setting_and_is_plain_data():
    """The key is stored as readable JSON with each cached table: it holds every setting under its own
    name, and only plain data (str, float, int, None, lists, dicts), so its text is the same in every
    process and every run (no object addresses, no hash order).  Expected values are written out from
    the settings; the realizations are the fingerprints of road_of at SeedSequence(0) and (1)."""
    model = pm(noise_std=0.05, band=(0.5, 6.0), n_bands=3, response="contact", n_modes=2, approach_length=5.0,
               initial="none")
    key = model.key([0.0, 100.0])
    assert key == {
        "vehicle": "QuarterCar(mv=1000.0, kv=40000.0, cv=2000.0)", "speed": 10.0, "dt": 2e-3, "noise": 0.05,
        "band": [0.5, 6.0], "n_bands": 3, "response": "contact", "n_modes": 2, "approach": 5.0, "initial": "none",
        "road": {"road_class": "A", "length": 18.0, "spacing": 0.1, "taper": 1.0, "amplitude": "iso", "n0": 0.1,
                 "waviness": 2.0,
                 "realizations": [road(np.random.SeedSequence(s)).fingerprint for s in (0, 1)]},
        "bridges": [repr(span18(0.0))] * 2}
    assert json.loads(json.dumps(key)) == key


def stiffening(level):
    """``level -> Bridge``: the 18 m span whose EI grows with the level, EI = 3e9 (1 + level/100) N m^2."""
    return bvi.Bridge(spans=[18.0], EI=3e9 * (1 + level / 100), m=2e3, zeta=0.02)


def test_tables_are_the_modes_of_the_bridge_at_the_level_asked():
    """tables(level) holds the n_modes modes of bridge_of(level): for a simple span the closed form
    omega_n = (n pi / L)^2 sqrt(EI / m) (Euler-Bernoulli), at levels 0 and 50 (EI x 1.5)."""
    model = pm(bridge_of=stiffening, n_modes=3)
    for level in (0.0, 50, 50.0):
        omega = model.tables(level).modes.omega
        n = np.arange(1, 4)
        exact = (n * np.pi / 18.0) ** 2 * np.sqrt(3e9 * (1 + level / 100) / 2e3)
        np.testing.assert_allclose(omega, exact, rtol=1e-6)


def test_tables_and_batch_refusals_read_exactly():
    """tables(level) refuses a negative level and a bridge_of that gives no Bridge at that level;
    batch(tables) refuses what is not a Precomputation; each names the argument, word for word."""
    model = pm()
    odd = pm(bridge_of=lambda level: span18(level) if level == 0 else "x")
    cases = [(lambda: model.tables(-1), ValueError, "level [%] must be a finite number >= 0, got -1"),
             (lambda: odd.tables(50), TypeError, "bridge_of(50) must be a Bridge, got str 'x'"),
             (lambda: model.batch(5), TypeError,
              "tables must be a Precomputation (from PassModel.tables(level)), got int 5")]
    for call, exc, message in cases:
        with pytest.raises(exc, match="^" + re.escape(message) + "$"):
            call()


def test_each_model_gets_a_batch_of_its_own_settings():
    """Models that differ in one setting a pass depends on (vehicle, speed, dt, road, initial state,
    approach, noise) get, on the same tables, PassBatches holding their own settings, never another
    model's.  An approach of 5 m keeps every batch on the cheap general path."""
    tables = pm(approach_length=5.0).tables(0.0)
    other_road = lambda s: bvi.RoadProfile("B", 18.0, seed=s, amplitude="iso")
    car2 = bvi.QuarterCar(1200.0, 4.0e4, 2.0e3)
    changes = [("vehicle", "vehicle", car2), ("speed", "speed", 12.0), ("dt", "dt", 1e-3),
               ("road_of", "road_of", other_road), ("initial", "initial", "none"),
               ("approach_length", "approach", 7.0), ("noise_std", "noise_std", 0.1)]
    assert pm(approach_length=5.0).batch(tables).vehicle is CAR
    for field, attribute, value in changes:
        model = pm(**dict(dict(approach_length=5.0), **{field: value}))
        batch = model.batch(tables)
        assert getattr(batch, attribute) is value or getattr(batch, attribute) == value, field
        assert batch.n_record == model.n_record, field


def test_batch_keeps_the_four_latest_batches_of_each_tables():
    """At most 4 PassBatches are kept per tables (bounded memory); a fifth model drops the oldest, and
    the others stay the same objects (no rebuild)."""
    tables = pm(approach_length=5.0).tables(0.0)
    models = [pm(approach_length=5.0, noise_std=0.01 * (j + 1)) for j in range(5)]
    batches = [m.batch(tables) for m in models]
    assert all(models[j].batch(tables) is batches[j] for j in (4, 3, 2, 1))
    assert models[0].batch(tables) is not batches[0]
    assert models[0].batch(tables).noise_std == 0.01
