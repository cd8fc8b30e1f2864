"""Studies of the profile posterior on the chapter-4 bridge (notebook 05):
the worked example, unimodality across the prior, the fit check's flags,
settlement detectability, which stiffness hypothesis holds, and the P-e ridge.

Every truth and road comes from a ``SeedSequence`` child of the study's seed
(through :func:`bvi_lib.sweep` where a study has many); the seeds of these
studies are disjoint from the tables'.  Calibrated within the model: the
passes come from the same solver as the tables.  Units: % levels, mm
settlement, m/s, SI elsewhere.
"""
from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from ...model.bridge import Bridge, Prestress
from ...infra.checks import check_choice, check_instance, check_int, check_ints, check_path, check_real, check_reals
from ...model.modal import modal_analysis
from ...model.road import ISO_CLASSES
from ...solve.precompute import Precomputation
from ...infra.sweep import sweep
from ..thesis.params import EI_G_CH4, M_CH4, MO_CH4, chapter4_bridge
from ...model.vehicles import QuarterCar
from .passes import PassSetup, seed_entropy
from .posterior import camber_level, drive_by_posterior, hypothesis_probabilities, profile_coefficients
from .robustness import BASE_CAR
from .tables import ProfileTables, VehiclePrior, profile_tables

#: Unit of the camber level: the thesis's design bridge (effective rigidity, 100 %).
REFERENCE = chapter4_bridge(100.0)


def internal_tendon_bridge(pct: float) -> Bridge:
    """The chapter-4 bridge when the prestress force leaves the frequencies unchanged (a bonded
    tendon: no net compression of the beam-column, Dall'Asta & Dezi 1996): gross rigidity, no axial
    force, the end moment ``Mo`` of the level only."""
    pct = check_real("pct [% of practical prestress]", pct, 0.0, 200.0)
    return Bridge(spans=[30.0, 30.0], EI=EI_G_CH4, m=M_CH4, zeta=0.02, gravity=True,
                  prestress=Prestress(P=0.0, Mo=MO_CH4 * float(pct) / 100.0))


#: The three stiffness hypotheses (level -> Bridge).
HYPOTHESIS_MAPS = {
    "effective": lambda pct: chapter4_bridge(pct, effective=True),
    "geometric": lambda pct: chapter4_bridge(pct, effective=False),
    "P leaves the frequencies": internal_tendon_bridge,
}


def base_setup(**kw) -> PassSetup:
    """10 m/s, dt = 2 ms, 100 m of recorded approach after 40 m of warm-up, class-A road, no noise."""
    return PassSetup(**kw)


def base_tables(cache_dir=None, vehicle=None, setup=None, n_road: int = 16, seed: int = 1, progress=None):
    """The estimator's tables: the default VehiclePrior (950-1050 kg, 3.6-4.4e4 N/m, 0-4000 N s/m)
    on the base setup, the design bridge as reference."""
    return profile_tables(REFERENCE, vehicle if vehicle is not None else VehiclePrior(), setup or base_setup(),
                          n_road=n_road, seed=seed, cache_dir=cache_dir, progress=progress)


def make_passes(bridge: Bridge, n: int, seed, setup: PassSetup | None = None, car: QuarterCar = BASE_CAR) -> list:
    """`n` passes of `car` over `bridge` on fresh roads, roads and noise from the children of `seed`
    (a ``SeedSequence``, or the entropy of one)."""
    check_instance("bridge", bridge, Bridge)
    n = check_int("n (passes)", n, 1)
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed_entropy(seed))
    setup = base_setup() if setup is None else check_instance("setup", setup, PassSetup)
    check_instance("car", car, QuarterCar)
    pre = Precomputation(modal_analysis(bridge, setup.n_modes))
    return [setup.simulate_pass(bridge, car, s, tables=pre) for s in root.spawn(int(n))]


def _posterior(recs, tables, bridge_of, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return drive_by_posterior(recs, tables, bridge_of, REFERENCE, **kw)


def unimodality(tables, truths=(0.0, 20.0, 40.0, 53.0, 60.0, 80.0, 100.0, 120.0, 140.0), n_passes: int = 10,
                seed: int = 5150) -> dict:
    """Camber-level posteriors of truths across the prior (effective hypothesis, base car).

    Returns
    -------
    dict
        ``{truth: (camber Posterior, true camber level, number of modes)}``; a mode is a local maximum
        above 5 % of the peak, modes closer than 5 points counted once.
    """
    truths = check_reals("truths", truths, 0.0, 200.0)
    n_passes = check_int("n_passes", n_passes, 1)
    check_int("seed", seed, 0)
    check_instance("tables", tables, ProfileTables, "(from base_tables or profile_tables)")
    out = {}
    bridge_of = HYPOTHESIS_MAPS["effective"]
    for lv in truths:
        bridge = bridge_of(float(lv))
        post = _posterior(make_passes(bridge, n_passes, [seed, int(10 * lv)]), tables, bridge_of)
        d, g = post.camber.density, post.camber.levels
        peaks = [g[i] for i in range(1, d.size - 1) if d[i] > d[i - 1] and d[i] >= d[i + 1] and d[i] > 0.05 * d.max()]
        if d[0] > d[1] and d[0] > 0.05 * d.max():
            peaks.insert(0, g[0])
        modes = 1 + int(np.sum(np.diff(peaks) > 5.0)) if peaks else 1
        out[float(lv)] = (post.camber, camber_level(bridge, REFERENCE), modes)
    return out


def fit_cases(tables, undamped_tables, n_cases: int = 10, n_passes: int = 10, seed: int = 6160,
              progress=None) -> pd.DataFrame:
    """How often the fit check flags (p < 0.01) each case, and the camber level's coverage.

    Cases: as modelled; class-B road data (estimator: A); a damped car (the base car, zeta = 0.16)
    fitted as the known undamped car (`undamped_tables`); data under the geometric hypothesis fitted
    with the effective one, and the same data with the estimator averaging over :data:`HYPOTHESIS_MAPS`.
    """
    n_cases = check_int("n_cases", n_cases, 1)
    n_passes = check_int("n_passes", n_passes, 1)
    check_int("seed", seed, 0)
    check_instance("tables", tables, ProfileTables, "(from base_tables or profile_tables)")
    check_instance("undamped_tables", undamped_tables, ProfileTables, "(from base_tables or profile_tables)")
    eff, geo = HYPOTHESIS_MAPS["effective"], HYPOTHESIS_MAPS["geometric"]
    cases = {"as modelled": (eff, base_setup(), tables, eff),
             "road class B (estimator: A)": (eff, base_setup(road_class="B"), tables, eff),
             "damped car fitted as undamped": (eff, base_setup(), undamped_tables, eff),
             "geometric bridge, effective estimator": (geo, base_setup(), tables, eff),
             "geometric bridge, estimator averaging the hypotheses": (geo, base_setup(), tables, HYPOTHESIS_MAPS)}
    specs = list(cases.values())

    def one(i, j):
        data = min(i, 3)                                  # the averaging case reads the 4th case's data
        truth_map, setup, tab, estimator = specs[i]
        ss = np.random.SeedSequence([seed, data, j])
        lv = float(np.random.default_rng(ss.spawn(1)[0]).uniform(10.0, 130.0))
        bridge = truth_map(lv)
        post = _posterior(make_passes(bridge, n_passes, [seed, data, j, 1], setup), tab, estimator)
        k = camber_level(bridge, REFERENCE)
        lo, hi = post.camber.interval(0.95)
        return np.array([post.flagged, lo <= k <= hi, post.camber.mean - k], dtype=float)

    res = sweep(one, {"i": range(len(specs)), "j": range(n_cases)}, desc="fit check cases", progress=progress)
    R = np.array([r["result"] for r in res]).reshape(len(specs), n_cases, 3)
    rows = [(name, *R[i].mean(axis=0)) for i, name in enumerate(cases)]
    return pd.DataFrame(rows, columns=["case", "flagged", "camber coverage", "camber bias [points]"]).set_index("case")


def settlement_detection(cache_dir=None, classes=("A", "B"), speeds=(10.0, 20.0), magnitudes_mm=(0.0, 1.0, 2.0, 4.0, 8.0),
                  n_truths: int = 5, n_passes: int = 10, seed: int = 7170, progress=None) -> pd.DataFrame:
    """Settlement of the centre support found from `n_passes` passes of the known base car.

    For each road class, speed and magnitude, `n_truths` bridges (level drawn from 20-120 %,
    effective hypothesis) give the posterior probability that the centre support settled.

    Returns
    -------
    pandas.DataFrame
        Index (class, speed [m/s], settlement [mm]); columns ``detected`` (fraction of truths with
        P(centre) >= 0.95), ``median P(centre)``, ``median P(none)``, ``mean estimate [mm]``.
    """
    if isinstance(classes, (str, bytes)) or not hasattr(classes, "__iter__"):
        raise TypeError(f"classes must be a sequence of ISO 8608 classes such as ('A', 'B'), got {classes!r:.40}")
    for i, c in enumerate(classes):
        check_choice(f"classes[{i}]", c, tuple(ISO_CLASSES))
    check_reals("speeds [m/s]", speeds, 0.0, 100.0, lo_open=True)
    check_reals("magnitudes_mm", magnitudes_mm, 0.0, 1000.0)
    check_int("n_truths", n_truths, 1)
    check_int("n_passes", n_passes, 1)
    check_int("seed", seed, 0)
    if cache_dir is not None:
        check_path("cache_dir", cache_dir)
    bridge_of = HYPOTHESIS_MAPS["effective"]
    rows = []
    for cls in classes:
        for v in speeds:
            setup = base_setup(speed=float(v), road_class=cls)
            tab = profile_tables(REFERENCE, BASE_CAR, setup, n_road=24, seed=2, cache_dir=cache_dir, progress=progress)

            one = _settlement_point(setup, tab, bridge_of, n_passes)
            res = sweep(one, {"s_mm": list(magnitudes_mm), "j": range(n_truths)}, seed=[seed, ord(cls), int(v)],
                        desc=f"settlement {cls} {v:g} m/s", progress=progress,
                        store=None if cache_dir is None else Path(cache_dir) / "sweeps",
                        key={"tables": tab.settings, "setup": setup.key(), "n_passes": n_passes, "version": 1})
            R = np.array([r["result"] for r in res]).reshape(len(magnitudes_mm), n_truths, 3)
            for i, s in enumerate(magnitudes_mm):
                rows.append((cls, float(v), float(s), float(np.mean(R[i, :, 0] >= 0.95)), float(np.median(R[i, :, 0])),
                             float(np.median(R[i, :, 1])), float(np.mean(R[i, :, 2]))))
    return pd.DataFrame(rows, columns=["class", "speed [m/s]", "settlement [mm]", "detected", "median P(centre)",
                                       "median P(none)", "mean estimate [mm]"]
                        ).set_index(["class", "speed [m/s]", "settlement [mm]"])


def _settlement_point(setup, tab, bridge_of, n_passes):
    """The settlement-detection study's point function for one (class, speed): closes over its setup and tables
    (described in the sweep's key)."""
    def one(s_mm, j, seed_sequence):
        lv_seed, pass_seed = seed_sequence.spawn(2)
        lv = float(np.random.default_rng(lv_seed).uniform(20.0, 120.0))
        bridge = dataclasses.replace(bridge_of(lv), settlement={1: s_mm * 1e-3} if s_mm > 0 else {})
        post = _posterior(make_passes(bridge, n_passes, pass_seed, setup), tab, bridge_of)
        st = post.settlement
        return np.array([st.p_support.get(1, 0.0), st.p_none, st.mean(1)])
    return one


def smallest_detected(table: pd.DataFrame, rate: float = 0.8) -> pd.Series:
    """Per (class, speed): the smallest settlement (mm) detected in at least `rate` of the truths (NaN if none)."""
    check_real("rate", rate, 0.0, 1.0)
    check_instance("table", table, pd.DataFrame, "(from settlement_detection)")
    out = {}
    for (cls, v), sub in table.groupby(level=[0, 1]):
        s = sub.reset_index()
        ok = s[(s["settlement [mm]"] > 0) & (s["detected"] >= rate)]
        out[(cls, v)] = float(ok["settlement [mm]"].min()) if len(ok) else np.nan
    return pd.Series(out, name="smallest settlement found [mm]").rename_axis(["class", "speed [m/s]"])


def hypothesis_separation(tables, truths=(("effective", 50.0), ("effective", 100.0), ("geometric", 50.0),
                                          ("geometric", 100.0)), n_passes=(1, 3, 10, 30), seed: int = 8180
                          ) -> pd.DataFrame:
    """Posterior probability of the true hypothesis among :data:`HYPOTHESIS_MAPS` against the number of passes.

    Returns
    -------
    pandas.DataFrame
        Index (true hypothesis, level, passes); one column per hypothesis (probability).
    """
    if isinstance(truths, (str, bytes)) or not hasattr(truths, "__iter__"):
        raise TypeError(f"truths must be a sequence of (hypothesis, level) pairs, got {truths!r:.40}")
    for i, t in enumerate(truths):
        if isinstance(t, (str, bytes)) or not hasattr(t, "__len__") or len(t) != 2:
            raise TypeError(f"truths[{i}] must be a (hypothesis, level) pair, got {t!r:.40}")
        check_choice(f"truths[{i}] hypothesis", t[0], tuple(HYPOTHESIS_MAPS))
        check_real(f"truths[{i}] level [%]", t[1], 0.0, 200.0)
    n_passes = check_ints("n_passes", n_passes, 1)
    check_int("seed", seed, 0)
    check_instance("tables", tables, ProfileTables, "(from base_tables or profile_tables)")
    rows = []
    for i, (h, lv) in enumerate(truths):
        recs = make_passes(HYPOTHESIS_MAPS[h](float(lv)), max(n_passes), [seed, i])
        for n in n_passes:
            p = hypothesis_probabilities(recs[:n], tables, HYPOTHESIS_MAPS, REFERENCE)
            rows.append({"truth": h, "level [%]": lv, "passes": n, **p})
    return pd.DataFrame(rows).set_index(["truth", "level [%]", "passes"])


def ridge(bridge_of=None, levels=np.arange(0.0, 141.0, 2.0), eccentricity=np.linspace(0.5, 1.5, 51)) -> dict:
    """Camber level (%) over prestress level x eccentricity factor (modulus and self-weight at design):
    the P-e ridge that one camber level leaves open.  Returns ``levels``, ``eccentricity``, ``kappa``
    (n_levels, n_e)."""
    bridge_of = bridge_of or HYPOTHESIS_MAPS["effective"]
    e = np.asarray(eccentricity, dtype=float)
    f = np.stack([e, np.ones_like(e), np.ones_like(e)], axis=1)
    return {"levels": np.asarray(levels, float), "eccentricity": e,
            "kappa": profile_coefficients(bridge_of, REFERENCE, levels, f)["kappa"]}


#: The old name of :func:`settlement_detection` (``bvi_lib.solve.metrics.detectability`` is another
#: thing: the spectral separation of two prestress levels over road realizations).
detectability = settlement_detection

__all__ = ["REFERENCE", "HYPOTHESIS_MAPS", "internal_tendon_bridge", "base_setup", "base_tables", "make_passes",
           "unimodality", "fit_cases", "settlement_detection", "detectability", "smallest_detected", "hypothesis_separation", "ridge"]
