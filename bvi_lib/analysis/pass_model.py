"""The forward model of a drive-by pass for the synthetic likelihood (:mod:`bvi_lib.analysis.identify`,
step 2): vehicle, speed, time step, the hypothesis ``level -> Bridge``, the road statistics, the sensor
noise and the features.  Passes are simulated by :class:`~bvi_lib.analysis.pass_batch.PassBatch`.

Units: % of the practical prestress for levels, m/s, s, m/s^2; upward positive displacement.
"""
from __future__ import annotations

import weakref
from dataclasses import dataclass, field

import numpy as np

from ..infra.checks import (check_band, check_callable, check_choice, check_entropy, check_instance, check_int,
                            check_number, check_real)
from ..model.bridge import Bridge
from ..model.modal import modal_analysis
from ..model.road import RoadProfile
from ..model.vehicles import QuarterCar
from ..solve.precompute import Precomputation
from .likelihood import features, features_many
from .pass_batch import PassBatch

#: The PassBatches of each Precomputation (dropped with it).
_BATCHES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()



@dataclass(frozen=True)
class PassModel:
    """How one pass is simulated: the vehicle, speed, dt, hypothesis, road statistics, noise, features.

    ``bridge_of(level)`` -> Bridge is the hypothesis; ``road_of(seed)`` ->
    RoadProfile gives the road statistics (a realization per seed).
    ``n_record`` (set from the bridge length) is the number of samples of a
    pass record, ``L / (v dt) + 1``.
    """

    vehicle: QuarterCar
    speed: float
    dt: float
    bridge_of: object
    road_of: object
    noise_std: float = 0.0
    band: tuple = (0.0, 8.5)
    n_bands: int | None = None
    response: str = "body"
    n_modes: int = 6
    approach_length: float = 0.0
    initial: str = "exact"
    n_record: int = field(default=0, init=False, repr=False, compare=False)

    def __post_init__(self):
        check_instance("vehicle", self.vehicle, QuarterCar, "(drive-by identification is written for a quarter car)")
        for name in ("speed", "dt"):
            object.__setattr__(self, name, check_number(name, getattr(self, name)))
        object.__setattr__(self, "noise_std", check_number("noise_std [m/s^2]", self.noise_std, positive=False))
        object.__setattr__(self, "approach_length", check_number("approach_length [m]", self.approach_length,
                                                                 positive=False))
        check_choice("response", self.response, ("body", "contact"))
        check_choice("initial", self.initial, ("exact", "modal", "none"))
        # the checked Python ints are kept: n_modes=np.int64(6) and 6 are one setting with one key
        object.__setattr__(self, "n_modes", check_int("n_modes", self.n_modes, 1, 400))
        if self.n_bands is not None:
            object.__setattr__(self, "n_bands", check_int("n_bands", self.n_bands, 1, 4096))
        object.__setattr__(self, "band", check_band("band", self.band, 0.5 / self.dt))
        check_callable("bridge_of", self.bridge_of, "level (%) -> Bridge")
        check_callable("road_of", self.road_of, "seed -> RoadProfile")
        # level 0: the length of any level, without the buckling load a prestressed Bridge computes
        bridge = check_instance("bridge_of(0.0)", self.bridge_of(0.0), Bridge, "(bridge_of maps a level to a Bridge)")
        # samples of a pass record, entry to exit of the axle: L / (v dt) + 1 (computed once: a Bridge costs ms)
        object.__setattr__(self, "n_record", int(round(bridge.length / (self.speed * self.dt))) + 1)

    def tables(self, level: float) -> Precomputation:
        level = check_real("level [%]", level, 0.0)
        return Precomputation(modal_analysis(check_instance(f"bridge_of({level:g})", self.bridge_of(level), Bridge),
                                             self.n_modes))

    def batch(self, tables: Precomputation) -> PassBatch:
        """The :class:`~bvi_lib.analysis.pass_batch.PassBatch` of this model on `tables` (kept with them)."""
        check_instance("tables", tables, Precomputation, "(from PassModel.tables(level))")
        key = (repr(self.vehicle), self.speed, self.dt, self.road_of, self.initial, self.approach_length,
               self.n_record, self.noise_std)
        kept = _BATCHES.setdefault(tables, {})
        if key not in kept:
            if len(kept) >= 4:
                kept.pop(next(iter(kept)))
            kept[key] = PassBatch(tables, self.vehicle, self.speed, self.dt, self.road_of, self.initial,
                                  self.approach_length, self.n_record, self.noise_std)
        return kept[key]

    def record(self, tables: Precomputation, seed_sequence) -> np.ndarray:
        """One simulated pass record (body acceleration on the bridge + noise), seeded: the road
        from the first child of `seed_sequence`, the noise from the second."""
        check_instance("seed_sequence", seed_sequence, np.random.SeedSequence)
        return self.batch(tables).records([seed_sequence])[0]

    def records(self, tables: Precomputation, seed_sequences) -> np.ndarray:
        """:meth:`record` of every seed sequence, (n, n_record), simulated as one batch."""
        for j, s in enumerate(seed_sequences):
            check_instance(f"seed_sequences[{j}]", s, np.random.SeedSequence)
        return self.batch(tables).records(list(seed_sequences))

    def features(self, record) -> np.ndarray:
        """:func:`~bvi_lib.analysis.likelihood.features` of one record, (n_bands,)."""
        return features(record, self.dt, self.band, self.n_bands, self.response, self.vehicle)

    def features_many(self, records) -> np.ndarray:
        """:func:`~bvi_lib.analysis.likelihood.features_many` of records (n, n_record), (n, n_bands)."""
        return features_many(records, self.dt, self.band, self.n_bands, self.response, self.vehicle)

    def passes(self, level: float, n: int, seed) -> list:
        """`n` synthetic pass records (each (n_record,)) at `level`, roads and noise from the
        children of ``SeedSequence(seed)``."""
        n = check_int("n", n, 1, 100000)
        seed = check_entropy("seed", seed)
        root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        return list(self.records(self.tables(level), root.spawn(n)))

    def key(self, levels) -> dict:
        """What a likelihood table depends on (exact, for the cache)."""
        road = self.road_of(np.random.SeedSequence(0))
        check_instance("road_of(seed)", road, RoadProfile, "(a RoadProfile of the road statistics)")
        stats = {k: getattr(road, k) for k in ("road_class", "length", "spacing", "taper", "amplitude", "n0",
                                               "waviness")}
        stats["realizations"] = [road.fingerprint, self.road_of(np.random.SeedSequence(1)).fingerprint]
        return {"vehicle": repr(self.vehicle), "speed": self.speed, "dt": self.dt, "noise": self.noise_std,
                "band": list(self.band), "n_bands": self.n_bands, "response": self.response,
                "n_modes": self.n_modes, "approach": self.approach_length, "initial": self.initial, "road": stats,
                "bridges": [repr(self.bridge_of(float(lv))) for lv in levels]}

