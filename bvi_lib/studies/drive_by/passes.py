"""The forward model of one drive-by pass: a quarter car that has been driving on
the road before it reaches the bridge, recorded on the approach and on the bridge.

A pass, as a measurement would give it (:class:`PassRecord`):

- ``approach``: body acceleration (m/s^2) sampled every ``dt`` while the axle
  covers the last ``approach_record`` metres before the left support -- the
  car's own response to the road, which tells its frequency and damping;
- ``bridge``: the same signal from the axle reaching the left support until it
  reaches the right one, ``L / (v dt) + 1`` samples.

Before the recorded approach the car has ridden ``warm_up`` metres of the
same road from static equilibrium, so it enters the record in the random
state of that road (a damped car forgets its start within a few metres;
:func:`bvi_lib.studies.drive_by.approach_demo` shows the difference).

Superposition
-------------
With the bridge's stiffness and the car fixed, the coupled system is linear
and time-varying, so the body acceleration on the bridge is exactly

    a = gamma a_g + beta_c a_c + beta_s a_s + sum_k s_k a_k + a_road + noise,

where ``a_g`` is the response to the car's own weight on a smooth bridge at
rest, ``a_c``, ``a_s`` the responses to riding the reference bridge's camber
and self-weight sag, ``a_k`` to a unit settlement of support k (all four from
smooth-road runs, :func:`basis_responses`), and ``a_road`` the zero-mean
response to the road (:func:`road_responses`).  The coefficients are the
ridden static profile's (camber and sag levels relative to the reference,
settlements in m), and ``gamma`` the reference rigidity over the bridge's
(the car's own deflection scales with the compliance).  Neglected, and stated
wherever results are shown: that the bridge's dynamic stiffness (its
frequencies) differs between the reference and the bridge (the car's
response to a profile barely involves it: the frequencies carry about 1 % of
the information, :func:`bvi_lib.studies.drive_by.information`), and the change of the
profile's shape with the beam-column factor P/EI beyond its amplitude.

Units SI; vertical displacement and acceleration upward positive; settlement
downward positive (m); x from the left support.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np

from ...model.bridge import Bridge, Prestress
from ...infra.checks import check_choice, check_instance, check_int, check_ints, check_real
from ...model.modal import modal_analysis
from ...solve.precompute import Precomputation
from ...model.road import ISO_CLASSES, RoadProfile
from ...solve.simulate import simulate
from ...model.vehicles import QuarterCar
from .features import as_record


@dataclass(frozen=True)
class PassRecord:
    """One recorded pass (module docstring).

    Attributes
    ----------
    approach : ndarray, shape (n_approach,)
        Body acceleration (m/s^2) on the recorded approach.
    bridge : ndarray, shape (n_bridge,)
        Body acceleration (m/s^2) from the left to the right support.
    """

    approach: np.ndarray
    bridge: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "approach", as_record("approach", self.approach, min_size=2))
        object.__setattr__(self, "bridge", as_record("bridge", self.bridge, min_size=2))


@dataclass(frozen=True)
class PassSetup:
    """How passes are made and recorded: speed, sampling, approach, road statistics, noise.

    Parameters
    ----------
    speed : float
        m/s (> 0).
    dt : float
        Sampling interval and solver step (s).
    approach_record : float
        Metres of approach recorded before the bridge (>= 2 v / f_v of the
        slowest car, so that its resonance is resolved; default 100 m).
    warm_up : float
        Metres ridden before the recorded approach (default 40 m).
    road_class : str
        ISO 8608 class of the whole road (approach and bridge).
    road_spacing : float
        Shortest wavelength of the simulated roads (m).  0.25 m keeps every
        wavelength the features see (they stop below a few Hz); shorter ones
        only cost time.
    noise_std : float
        White sensor noise added to simulated passes (m/s^2).
    n_modes : int
        Bridge modes in the simulation.
    """

    speed: float = 10.0
    dt: float = 2e-3
    approach_record: float = 100.0
    warm_up: float = 40.0
    road_class: str = "A"
    road_spacing: float = 0.25
    noise_std: float = 0.0
    n_modes: int = 6

    def __post_init__(self):
        object.__setattr__(self, "speed", check_real("speed [m/s]", self.speed, 0.0, 100.0, lo_open=True))
        object.__setattr__(self, "dt", check_real("dt [s]", self.dt, 0.0, 0.05, lo_open=True))
        object.__setattr__(self, "approach_record", check_real("approach_record [m]", self.approach_record, 0.0,
                                                               5000.0, lo_open=True))
        object.__setattr__(self, "warm_up", check_real("warm_up [m]", self.warm_up, 0.0, 5000.0))
        check_choice("road_class", self.road_class, tuple(ISO_CLASSES))
        object.__setattr__(self, "road_spacing", check_real("road_spacing [m]", self.road_spacing, 0.01, 5.0))
        object.__setattr__(self, "noise_std", check_real("noise_std [m/s^2]", self.noise_std, 0.0, 100.0))
        check_int("n_modes", self.n_modes, 1, 100)
        if self.approach_record < 10 * self.speed * self.dt:
            raise ValueError(f"approach_record [m] = {self.approach_record:g} holds fewer than 10 samples at "
                             f"{self.speed:g} m/s and dt = {self.dt:g} s")

    # --- record lengths --------------------------------------------------
    @property
    def n_approach(self) -> int:
        """Samples of the recorded approach, ``approach_record / (v dt)``."""
        return int(round(self.approach_record / (self.speed * self.dt)))

    def n_bridge(self, length: float) -> int:
        """Samples on a bridge of `length` m, ``L / (v dt) + 1``."""
        length = check_real("length [m]", length, 0.0, lo_open=True)
        return int(round(length / (self.speed * self.dt))) + 1

    def key(self) -> dict:
        """Everything a table made with this setup depends on (for the cache)."""
        return dataclasses.asdict(self)

    # --- simulation --------------------------------------------------------
    def road(self, length: float, seed) -> RoadProfile:
        """The road of one pass: warm-up + recorded approach + bridge of `length` m."""
        return RoadProfile(self.road_class, self.warm_up + self.approach_record + length, seed=seed,
                           amplitude="iso", spacing=self.road_spacing)

    def simulate_pass(self, bridge: Bridge, vehicle: QuarterCar, seed, tables: Precomputation | None = None,
                      initial: str = "exact") -> PassRecord:
        """One pass of `vehicle` over `bridge` on a fresh road, with the sensor noise.

        Parameters
        ----------
        bridge : Bridge
        vehicle : QuarterCar
        seed : int, sequence of int or numpy.random.SeedSequence
            Root of the road and noise draws (two children).
        tables : Precomputation, optional
            Of `bridge` (reused across passes).
        initial : {"exact", "none"}
            Whether the car rides the bridge's static profile (camber, sag,
            settlement); "none" gives the road-only response.
        """
        check_instance("bridge", bridge, Bridge)
        check_instance("vehicle", vehicle, QuarterCar, "(drive-by passes are written for a quarter car)")
        check_choice("initial", initial, ("exact", "none"))
        ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed_entropy(seed))
        road_seed, noise_seed = ss.spawn(2)
        tables = tables or Precomputation(modal_analysis(bridge, self.n_modes))
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*coarse.*")
            res = simulate(bridge, vehicle, self.speed, dt=self.dt, modes=tables, road=self.road(bridge.length,
                           road_seed), approach_length=self.warm_up + self.approach_record, initial=initial)
        return self._cut(res, bridge.length, noise_seed)

    def _cut(self, res, length: float, noise_seed) -> PassRecord:
        a = res.vehicle_acceleration
        rec = res.bridge_record()
        nb, na = self.n_bridge(length), self.n_approach
        start = rec.start
        if start < na or start + nb > a.size + 1:
            raise RuntimeError(f"the simulated pass ({a.size} steps) does not hold the {na}-sample approach and "
                               f"the {nb}-sample bridge record")
        approach = a[start - na:start].copy()
        on = a[start:start + nb]
        on = np.pad(on, (0, nb - on.size), mode="edge")          # the last sample may round off the end
        if self.noise_std > 0:
            e = np.random.default_rng(noise_seed).normal(0.0, self.noise_std, na + nb)
            approach, on = approach + e[:na], on + e[na:]
        return PassRecord(approach, on)


def seed_entropy(seed):
    """`seed` if ``numpy.random.SeedSequence(seed)`` may take it: an int >= 0 or a sequence of them (no bool)."""
    if isinstance(seed, (list, tuple, np.ndarray)):
        return check_ints("seed", seed, 0)
    return check_int("seed", seed, 0)


def basis_bridges(reference: Bridge, supports) -> dict:
    """The smooth-road bridges of the superposition (module docstring).

    All share the reference's rigidity, mass, damping and axial force (its
    dynamics); they differ only in the static profile the car rides.

    Returns
    -------
    dict
        ``"weight"`` (no camber, no sag, no settlement), ``"camber"`` (the
        reference end moment only), ``"sag"`` (self-weight only) and
        ``("settlement", k)`` (1 mm at support k) -> Bridge.
    """
    check_instance("reference", reference, Bridge)
    P = reference.prestress.P
    bare = dataclasses.replace(reference, prestress=Prestress(P=P, Mo=0.0), gravity=False, settlement={})
    out = {"weight": bare,
           "camber": dataclasses.replace(bare, prestress=Prestress(P=P, Mo=reference.prestress.Mo)),
           "sag": dataclasses.replace(bare, gravity=True)}
    for k in supports:
        out[("settlement", int(k))] = dataclasses.replace(bare, settlement={int(k): UNIT_SETTLEMENT})
    return out


#: The settlement (m) of the basis runs: small, so that no settlement warning is raised.
UNIT_SETTLEMENT = 1e-3


def basis_responses(reference: Bridge, vehicle: QuarterCar, setup: PassSetup, supports, tables=None) -> dict:
    """Bridge-window body accelerations of the superposition's smooth runs.

    Returns
    -------
    dict
        ``"weight"``: ``a_g``; ``"camber"``, ``"sag"``: ``a_c``, ``a_s`` (the
        weight response removed); ``("settlement", k)``: ``a_k`` per metre of
        settlement.  Each ndarray, shape (n_bridge,).
    """
    check_instance("vehicle", vehicle, QuarterCar, "(drive-by passes are written for a quarter car)")
    check_instance("setup", setup, PassSetup)
    bridges = basis_bridges(reference, supports)
    tables = tables or {}
    out = {}
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*coarse.*")
        for name, b in bridges.items():
            pre = tables.get(name) or Precomputation(modal_analysis(b, setup.n_modes))
            res = simulate(b, vehicle, setup.speed, dt=setup.dt, modes=pre, initial="exact")
            a = res.vehicle_acceleration[res.bridge_record()]
            nb = setup.n_bridge(b.length)
            out[name] = np.pad(a, (0, max(0, nb - a.size)), mode="edge")[:nb]
    g = out["weight"]
    for name in list(out):
        if name != "weight":
            out[name] = (out[name] - g) / (UNIT_SETTLEMENT if isinstance(name, tuple) else 1.0)
    return out


__all__ = ["PassRecord", "PassSetup", "basis_bridges", "basis_responses", "UNIT_SETTLEMENT"]
