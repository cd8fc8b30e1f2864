"""Simulated tables behind the drive-by posterior, for one reference bridge,
one vehicle prior and one pass setup (:mod:`bvi_lib.studies.drive_by.passes`).

Per vehicle node of the prior (:class:`VehiclePrior`):

- the profile features of the superposition's smooth runs (exact means:
  the model is linear in the ridden profile), shape (K, 3 + n_supports),
  columns ``weight, camber, sag, settlement at each support (per m)``;
- ``n_road`` passes on fresh roads with no static profile: their profile
  features (the road's zero-mean part) and the approach spectrum lines (the
  car's response to the road, for its frequency and damping).

Every road is drawn from a child of ``SeedSequence(seed)``, one per (node,
pass), through :func:`bvi_lib.sweep` (parallel, resumable with a store), and
the table is cached on disk keyed on everything it depends on and the code.

Units SI (kg, N/m, N s/m, m/s^2, Hz).
"""
from __future__ import annotations

import hashlib
import itertools
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...model.bridge import Bridge
from ...infra.cache import cached, key_string
from ...infra.checks import check_instance, check_int, check_real
from ...model.modal import modal_analysis
from ...solve.precompute import Precomputation
from ...infra.sweep import sweep
from ...model.vehicles import QuarterCar
from .features import approach_lines, n_cosines, profile_features
from .passes import PassSetup, basis_bridges, basis_responses


def as_range(name: str, value, lo: float, hi: float | None = None) -> tuple:
    """A (low, high) pair (or one number for both) checked to lie in [lo, hi] with low <= high."""
    if isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool):
        value = (value, value)
    try:
        a, b = value
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a (low, high) pair of numbers or one number, got {value!r:.60}") from None
    a, b = check_real(f"{name} low", a, lo, hi), check_real(f"{name} high", b, lo, hi)
    if b < a:
        raise ValueError(f"{name} must be (low, high) with low <= high, got ({a:g}, {b:g})")
    return float(a), float(b)


@dataclass(frozen=True)
class VehiclePrior:
    """Uniform prior over a quarter car's mass, stiffness and damping.

    Parameters
    ----------
    mv : (low, high) or float
        Body mass (kg).
    kv : (low, high) or float
        Suspension stiffness (N/m).
    cv : (low, high) or float
        Suspension damping (N s/m), >= 0.
    nodes : (int, int, int)
        Grid nodes per parameter (midpoints of equal bins; 1 where low == high).

    The posterior marginalises over the nodes (a midpoint rule for the uniform
    prior).  ``VehiclePrior.known(car)`` is one node.
    """

    mv: tuple = (950.0, 1050.0)
    kv: tuple = (3.6e4, 4.4e4)
    cv: tuple = (0.0, 4000.0)
    nodes: tuple = (2, 5, 4)

    def __post_init__(self):
        object.__setattr__(self, "mv", as_range("mv [kg]", self.mv, 1.0, 1e6))
        object.__setattr__(self, "kv", as_range("kv [N/m]", self.kv, 1.0, 1e10))
        object.__setattr__(self, "cv", as_range("cv [N s/m]", self.cv, 0.0, 1e9))
        try:
            nodes = tuple(check_int(f"nodes[{i}]", n, 1, 25) for i, n in enumerate(self.nodes))
        except TypeError:
            raise TypeError(f"nodes must be three ints (mv, kv, cv), got {self.nodes!r:.60}") from None
        if len(nodes) != 3:
            raise ValueError(f"nodes must be three ints (mv, kv, cv), got {self.nodes!r:.60}")
        object.__setattr__(self, "nodes", tuple(1 if r[0] == r[1] else n for r, n in
                                                zip((self.mv, self.kv, self.cv), nodes)))

    @classmethod
    def known(cls, car: QuarterCar) -> "VehiclePrior":
        """A prior holding only `car`."""
        check_instance("car", car, QuarterCar)
        return cls(car.mv, car.kv, car.cv, (1, 1, 1))

    def axes(self) -> tuple:
        """Node values of (mv, kv, cv), each ndarray."""
        return tuple(lo + (np.arange(n) + 0.5) * (hi - lo) / n for (lo, hi), n in
                     zip((self.mv, self.kv, self.cv), self.nodes))

    def cars(self) -> list:
        """The node vehicles, mv slowest-varying."""
        return [QuarterCar(mv=float(m), kv=float(k), cv=float(c)) for m, k, c in itertools.product(*self.axes())]

    def frequency_range(self) -> tuple:
        """Lowest and highest undamped frequency (Hz) the prior allows."""
        return (np.sqrt(self.kv[0] / self.mv[1]) / (2 * np.pi), np.sqrt(self.kv[1] / self.mv[0]) / (2 * np.pi))

    def covers(self, car: QuarterCar) -> bool:
        """Whether `car` lies inside the prior's ranges."""
        check_instance("car", car, QuarterCar)
        return all(lo <= v <= hi for v, (lo, hi) in ((car.mv, self.mv), (car.kv, self.kv), (car.cv, self.cv)))


def vehicle_prior(vehicle) -> VehiclePrior:
    """A VehiclePrior from a QuarterCar (known) or a VehiclePrior."""
    if isinstance(vehicle, VehiclePrior):
        return vehicle
    if isinstance(vehicle, QuarterCar):
        return VehiclePrior.known(vehicle)
    raise TypeError(f"vehicle must be a QuarterCar (known) or a VehiclePrior (ranges), got {type(vehicle).__name__}")


@dataclass(frozen=True)
class ProfileTables:
    """The simulations of one (reference, vehicle prior, setup) (module docstring).

    Attributes
    ----------
    cars : list of QuarterCar, length n_nodes
    basis : ndarray, shape (n_nodes, K, 3 + n_supports)
    road : ndarray, shape (n_nodes, n_road, K)
        Profile features of the road-only passes.
    lines : ndarray, shape (n_nodes, n_road, n_lines), complex
        Approach spectrum lines of the same passes (noise-free), those inside the bands.
    f_lines : ndarray, shape (n_lines,)
        Their frequencies (Hz).
    window_power : float
    edges : ndarray, shape (n_bands + 1,)
        Approach band edges (Hz).
    supports : tuple of int
    n_approach, n_bridge, K : int
    dt : float
        Sampling interval (s).
    settings : dict
        Everything the tables were made with (recorded for the report).
    """

    cars: list
    basis: np.ndarray
    road: np.ndarray
    lines: np.ndarray
    f_lines: np.ndarray
    window_power: float
    edges: np.ndarray
    supports: tuple
    n_approach: int
    n_bridge: int
    K: int
    dt: float
    settings: dict = field(default_factory=dict)

    @property
    def n_road(self) -> int:
        return self.road.shape[1]


_MEMO: dict = {}
MEMO_SIZE = 16


def clear_memory() -> None:
    """Forget the tables kept in memory (the disk cache stays)."""
    _MEMO.clear()


def feature_settings(prior: VehiclePrior, setup: PassSetup, length: float) -> dict:
    """K (cosines below 0.75 f_v of the softest car, at most 2 Hz) and the approach bands
    (0.5 f_lo to 2 f_hi, at least 4 lines each, 3 to 8 bands)."""
    f_lo, f_hi = prior.frequency_range()
    n_b = setup.n_bridge(length)
    K = n_cosines(n_b, setup.dt, min(0.75 * f_lo, 2.0))
    df = 1.0 / (setup.n_approach * setup.dt)
    lo, hi = 0.5 * f_lo, min(2.0 * f_hi, 0.45 / setup.dt)
    n_bands = int(np.clip(np.floor((hi - lo) / (4 * df)), 3, 8))
    return {"K": int(min(K, n_b // 2)), "edges": np.linspace(lo, hi, n_bands + 1)}


def profile_tables(reference: Bridge, vehicle, setup: PassSetup, supports=None, n_road: int = 16, seed: int = 0,
                   cache_dir=None, progress=None) -> ProfileTables:
    """Simulate (or load) the tables (module docstring).

    Parameters
    ----------
    reference : Bridge
        Its stiffness, mass and damping are the model's dynamics; its camber
        and sag are the units of the camber and sag levels.
    vehicle : QuarterCar or VehiclePrior
    setup : PassSetup
    supports : sequence of int, optional
        Supports whose settlement is modelled (default all).
    n_road : int
        Road-only passes per vehicle node (>= 4).
    seed : int
        Root of the roads' ``SeedSequence`` (recorded in ``settings``).
    cache_dir : path-like, optional
        Disk cache (and the sweep's resumable store).
    """
    check_instance("reference", reference, Bridge)
    prior = vehicle_prior(vehicle)
    check_instance("setup", setup, PassSetup)
    n_sup = reference.n_spans + 1
    supports = tuple(range(n_sup)) if supports is None else tuple(check_int("supports[i]", s, 0, n_sup - 1)
                                                                  for s in supports)
    n_road = check_int("n_road", n_road, 4, 100000)
    seed = check_int("seed", seed, 0, 2**63 - 1)
    fs = feature_settings(prior, setup, reference.length)
    K, edges = fs["K"], fs["edges"]
    key = {"reference": repr(reference), "prior": repr(prior), "setup": setup.key(), "supports": list(supports),
           "n_road": n_road, "seed": seed, "K": K, "edges": edges, "version": 2}
    memo_key = hashlib.sha256(key_string(key).encode()).hexdigest()
    if memo_key in _MEMO:
        return _MEMO[memo_key]
    cars = prior.cars()

    def compute():
        return simulate_tables(reference, cars, setup, supports, n_road, seed, K, edges, key, cache_dir, progress)

    if cache_dir is not None:
        data = cached(Path(cache_dir) / f"driveby_tables_{memo_key[:16]}.npz", key, compute)
    else:
        data = compute()
    na = setup.n_approach
    f_all = np.fft.rfftfreq(na, setup.dt)
    f_lines = f_all[(f_all >= edges[0]) & (f_all <= edges[-1])]
    window_power = float(np.sum(np.hanning(na) ** 2))
    tab = ProfileTables(cars, np.asarray(data["basis"]), np.asarray(data["road"]),
                        np.asarray(data["lines_re"]) + 1j * np.asarray(data["lines_im"]), f_lines, window_power,
                        edges, supports, na, setup.n_bridge(reference.length), K, setup.dt,
                        dict(key, reference=repr(reference), seed_root=seed))
    if len(_MEMO) >= MEMO_SIZE:
        _MEMO.pop(next(iter(_MEMO)))
    _MEMO[memo_key] = tab
    return tab


def simulate_tables(reference: Bridge, cars, setup: PassSetup, supports, n_road: int, seed: int, K: int, edges,
                    key: dict, cache_dir=None, progress=None) -> dict:
    """The simulations behind :func:`profile_tables` (one sweep over cars x runs): per car the smooth
    basis responses (run -1) and `n_road` road-only passes; returns the arrays the tables are made of,
    ``basis`` (n_cars, K, 3 + n_sup), ``road`` (n_cars, n_road, K), ``lines_re``, ``lines_im``."""
    bridges = basis_bridges(reference, supports)
    tables = {name: Precomputation(modal_analysis(b, setup.n_modes)) for name, b in bridges.items()}
    bare = tables["weight"]

    def point(j, r, seed_sequence):
        car = cars[j]
        if r < 0:                                           # the smooth runs of the superposition
            resp = basis_responses(reference, car, setup, supports, tables)
            cols = [resp["weight"], resp["camber"], resp["sag"]] + [resp[("settlement", k)] for k in supports]
            return np.concatenate([profile_features(c, K) for c in cols])
        rec = setup.simulate_pass(bare.bridge, car, seed_sequence, tables=bare, initial="none")
        y = profile_features(rec.bridge, K)
        f, X, _ = approach_lines(rec.approach, setup.dt)
        X = X[(f >= edges[0]) & (f <= edges[-1])]          # the lines of the approach bands
        return np.concatenate([y, X.real, X.imag])

    rows = sweep(point, {"j": range(len(cars)), "r": range(-1, n_road)}, seed=seed, desc="drive-by tables",
                 progress=progress, store=None if cache_dir is None else Path(cache_dir) / "sweeps", key=key)
    n_cols = 3 + len(supports)
    basis = np.array([rows.result(j=j, r=-1) for j in range(len(cars))]).reshape(len(cars), n_cols, K)
    rest = np.array([[rows.result(j=j, r=r) for r in range(n_road)] for j in range(len(cars))])
    weight_feat = basis[:, 0, :]                            # road-only = road run minus the weight response
    road = rest[..., :K] - weight_feat[:, None, :]
    n_lines = (rest.shape[-1] - K) // 2
    return {"basis": basis.transpose(0, 2, 1), "road": road, "lines_re": rest[..., K:K + n_lines],
            "lines_im": rest[..., K + n_lines:]}


__all__ = ["as_range", "VehiclePrior", "vehicle_prior", "ProfileTables", "profile_tables", "simulate_tables", "feature_settings", "clear_memory"]
