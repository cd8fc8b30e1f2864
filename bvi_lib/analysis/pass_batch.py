"""Many drive-by passes of one quarter car over one bridge, each on its own road realization.

The synthetic likelihood of :mod:`bvi_lib.analysis.identify` needs 100 passes at each of 15
levels.  Everything but the road is the same in the passes of one level: the modal basis, the
axle positions ``x_n = v n dt``, the mode values under the axle, the initial deflection
``w_0(x_n)`` and the coupled-system constants.  :class:`PassBatch` builds those once and then
runs only what a road changes:

1. The road under the axle.  An ISO 8608 :class:`~bvi_lib.model.road.RoadProfile` is a sum of
   cosines on the frequencies ``n_i = k_i / L_p`` (Eq. 3.22); on the axle grid
   ``x_n = n L_p / P`` (``P = L_p / (v dt)``, an integer for the speeds and steps used) its
   elevation and slope are *exactly* the real parts of a length-``P`` inverse DFT with the
   coefficients ``a_i exp(i phi_i)`` (and ``2 pi i n_i a_i exp(i phi_i)``) in the bins
   ``k_i mod P``, computed for all roads of a batch in one FFT; times the road's end taper
   (:meth:`~bvi_lib.model.road.RoadProfile.window`).  :func:`~bvi_lib.solve.simulate.simulate`
   instead reads a cubic-Hermite table of a cubic-Hermite interpolant of the same sum (relative
   error ~2e-6 on the shortest wavelength, tested there): the two agree to that accuracy
   (tests/test_identify.py).
2. The coupled Newmark kernel (:func:`bvi_lib.solve.simulate.run_kernel`, coupled scheme) from
   the static equilibrium of the car on the road at the left support
   (:func:`bvi_lib.solve.simulate.initial_state`), as in ``simulate``.

Cases this does not cover -- an approach road, a road that is not one RoadProfile over the
bridge, an axle grid that does not divide the road length -- are run through ``simulate``
itself (:attr:`PassBatch.direct` is then False), with the same seeds.

Convention: upward positive displacement, SI units (m, s, m/s^2).
"""
from __future__ import annotations

import os
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..infra.checks import check_int
from ..infra.cluster import n_cores, on_worker
from ..model.road import RoadProfile
from ..solve.precompute import Precomputation, initial_table, profile_step, profile_table
from ..solve.simulate import Convoy, axle_key, initial_state, run_kernel, simulate, time_grid
from ..model.vehicles import as_systems

#: Passes per FFT / kernel batch (bounds the work arrays: 64 x 6001 complex = 6 MB).
BATCH = 64

#: Environment variable: threads that step the passes of a batch (default: the cores this process may use).
THREADS_ENV = "BVI_PASS_THREADS"


def threads() -> int:
    """Threads for the kernels of a batch: ``BVI_PASS_THREADS`` (1-64) or the cores this process may use;
    1 inside a Dask worker (its cores are the cluster's)."""
    if on_worker():
        return 1
    raw = os.environ.get(THREADS_ENV, "").strip()
    if raw:
        try:
            return check_int(THREADS_ENV, int(raw), 1, 64)
        except ValueError:
            raise ValueError(f"{THREADS_ENV} must be a whole number of threads, 1-64, got {raw!r}") from None
    return n_cores()


class PassBatch:
    """The fixed part of the passes at one bridge (module docstring); :meth:`records` runs them.

    Parameters
    ----------
    tables : Precomputation
        Modal basis and tables of the bridge.
    vehicle : QuarterCar
    speed, dt : float
        m/s, s.
    road_of : callable seed -> RoadProfile
        The road statistics (``road_of(SeedSequence(0))`` is checked once).
    initial : {"exact", "modal", "none"}
        The deflection the car rides (:func:`~bvi_lib.solve.simulate.simulate`).
    approach_length : float
        m; > 0 runs every pass through ``simulate``.
    n_record : int
        Samples of a record (entry to exit, ``L / (v dt) + 1``).
    noise_std : float
        Sensor noise (m/s^2), white, added to each record from its own seed.
    """

    def __init__(self, tables: Precomputation, vehicle, speed: float, dt: float, road_of, initial: str,
                 approach_length: float, n_record: int, noise_std: float = 0.0):
        self.tables, self.vehicle, self.speed, self.dt = tables, vehicle, float(speed), float(dt)
        self.road_of, self.initial, self.approach = road_of, initial, float(approach_length)
        self.n_record, self.noise_std = int(n_record), float(noise_std)
        bridge = tables.bridge
        L = bridge.length
        template = road_of(np.random.SeedSequence(0))
        P = L / (self.speed * self.dt)
        self.direct = (self.approach == 0.0 and type(template) is RoadProfile and template.length == L
                       and abs(P - round(P)) < 1e-9 * P and not getattr(template, "kinked", False))
        if not self.direct:
            return
        self.P = int(round(P))
        self.convoy = Convoy.of(as_systems([vehicle]), 10.0, True)
        self.body = as_systems([vehicle])[0].body
        self.t, x, on = time_grid(L, self.convoy, self.speed, self.dt, 0.0, tables.modes.n_modes)
        self.phi, self.dphi = tables.axle_modes(x, on, axle_key(x, self.speed, self.dt, self.convoy.offsets))
        step = profile_step(template)
        w0 = profile_table(bridge, tables.modes, None, initial, initial_table(bridge, tables.modes, initial, step))
        xs = np.clip(x[:, 0], 0.0, L)
        self.on = on[:, 0]                       # the last x can be L plus round-off: off the bridge there
        self.w0, self.dw0 = w0(xs)
        self.win, self.dwin = template.window(xs), template.window(xs, 1)
        self.grid = np.rint(xs * self.P / L).astype(int) % self.P            # DFT sample of each step

    def roads(self, roads) -> tuple:
        """Elevation ``u0`` and its time rate ``du0`` under the axle, each (n_roads, n_steps): initial
        deflection plus the tapered roughness of each RoadProfile in `roads` (module docstring, step 1);
        at a step whose axle is past the right support (``x_n = L`` up to round-off, e.g. 22.4 m at
        20 m/s and dt = 4 ms) the road is flat at the bridge end's level, ``du0 = 0``, as in ``simulate``."""
        P, L = self.P, self.tables.bridge.length
        h = np.zeros((len(roads), P // 2 + 1), dtype=complex)                    # half spectra (irfft)
        dh = np.zeros_like(h)
        for j, road in enumerate(roads):
            n, amp, phase = road.components
            z = amp * np.exp(1j * phase)
            k = np.rint(n * L).astype(int) % P
            k = np.where(k > P // 2, P - k, k)                                   # cos is even: fold to k <= P/2
            z = np.where(np.rint(n * L).astype(int) % P > P // 2, np.conj(z), z)
            dz = 2j * np.pi * n * amp * np.exp(1j * phase)
            dz = np.where(np.rint(n * L).astype(int) % P > P // 2, np.conj(dz), dz)
            np.add.at(h[j], k, z)
            np.add.at(dh[j], k, dz)
        # irfft(H)_m = (H_0 + 2 Re sum_k H_k e^{2 pi i k m / P} + H_{P/2} (-1)^m) / P: the cosine sum is
        # P/2 irfft of H with the bins 1..P/2-1 (0 and P/2 carry no component of a road shorter than P/2 samples)
        scale = np.where((np.arange(P // 2 + 1) == 0) | (2 * np.arange(P // 2 + 1) == P), P, P / 2)
        r = np.fft.irfft(h * scale, n=P, axis=1)[:, self.grid]
        dr = np.fft.irfft(dh * scale, n=P, axis=1)[:, self.grid]
        u0 = self.w0 + r * self.win
        du0 = self.speed * (self.dw0 + dr * self.win + r * self.dwin)
        du0[:, ~self.on] = 0.0                   # flat beyond the bridge, as in simulate (its road_levels)
        return u0, du0

    def run(self, u0, du0) -> np.ndarray:
        """Body acceleration (m/s^2), (n_steps,), of one pass on the road levels `u0`, `du0` (n_steps,)."""
        modes = self.tables.modes
        u0, du0 = np.ascontiguousarray(u0).reshape(-1, 1), np.ascontiguousarray(du0).reshape(-1, 1)
        X0, Xd0, Xdd0 = initial_state(self.convoy, modes.n_modes, self.phi[0], u0[0], du0[0])
        out, _ = run_kernel("coupled", modes, self.convoy, self.phi, self.dphi, u0, du0, self.speed, self.dt,
                            X0, Xd0, Xdd0, 0.01, 50, self.t)
        return out["Zdd"][:, self.body]

    def run_all(self, u0, du0) -> list:
        """:meth:`run` of every pass (rows of `u0`, `du0`), in :func:`threads` threads: the kernel holds
        no GIL, and each pass writes only its own arrays, so the records are those of a serial loop."""
        n = len(u0)
        workers = min(threads(), n)
        if workers < 2:
            return [self.run(u0[j], du0[j]) for j in range(n)]
        with ThreadPoolExecutor(workers, thread_name_prefix="bvi-pass") as pool:
            return list(pool.map(self.run, u0, du0))

    def simulated(self, road) -> np.ndarray:
        """Body acceleration on the bridge of one pass through ``simulate`` (the general case)."""
        with warnings.catch_warnings():
            # coarse-dt notes for modes above the band; every other warning (a road shorter than the bridge) passes
            warnings.filterwarnings("ignore", message=r"dt = .* is coarse for", category=UserWarning)
            res = simulate(self.tables.bridge, self.vehicle, self.speed, dt=self.dt, modes=self.tables, road=road,
                           approach_length=self.approach, initial=self.initial)
        return res.vehicle_acceleration[res.bridge_record()]

    def records(self, seed_sequences) -> np.ndarray:
        """Records of the passes, (n, n_record): pass ``j`` spawns two children of
        ``seed_sequences[j]``, the road's and the noise's (as :meth:`PassModel.record`)."""
        seeds = [s.spawn(2) for s in seed_sequences]
        out = np.empty((len(seeds), self.n_record))
        for lo in range(0, len(seeds), BATCH):
            chunk = seeds[lo:lo + BATCH]
            roads = [self.road_of(road_seed) for road_seed, _ in chunk]
            if self.direct:
                u0, du0 = self.roads(roads)
                accs = self.run_all(u0, du0)
            else:
                accs = [self.simulated(road) for road in roads]
            for j, a in enumerate(accs):
                if a.size < self.n_record - 1:
                    raise ValueError(f"a simulated pass has {a.size} samples, expected {self.n_record}")
                out[lo + j] = np.pad(a, (0, max(0, self.n_record - a.size)), mode="edge")[:self.n_record]
        if self.noise_std > 0:
            for j, (_, noise_seed) in enumerate(seeds):
                out[j] += np.random.default_rng(noise_seed).normal(0.0, self.noise_std, self.n_record)
        return out
