"""bvi_lib.analysis.pass_model: the cache key of a likelihood table follows the road realizations it is
built from, and the forward model's entry points name their arguments word for word.  Written to kill
the survivors of the mutation run of this module (tools/mutation-report.md); tests/test_identify.py
checks the simulated passes themselves."""
import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib.analysis.pass_model import PassModel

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
