"""Vehicle-bridge interaction: set-up, time stepping and results
(thesis Sections 2.3.4, 2.4.1, 3.3.4, 3.4.1, 4.3.5, 4.4.1).

Kinematics
----------
``t = 0`` when the front axle of the first vehicle reaches the left
support; the vehicles move to the right at constant ``speed``; a convoy
keeps ``gap`` metres between the rear axle of a vehicle and the front axle
of the next.  By default the run ends when the last axle leaves the bridge
(``t_extra`` adds free vibration).

What the tires ride on
----------------------
``u(x, t) = w_0(x) + r(x) + w(x, t)``: initial deflection (camber,
self-weight, settlement; :mod:`bvi_lib.model.statics`), roughness and the dynamic
deflection ``w = sum W_i(x) q_i(t)``, with the contact velocity
``du/dt = v (w_0' + r') + sum W_i q_i' + v sum W_i' q_i``.  Off the bridge
the road is rigid and flat at the level of the bridge end (entry level
``w_0(0) + r(0)``, exit level ``w_0(L) + r(L)``), so a settled left support
gives no jump: the vehicle starts in static equilibrium on the approach.
With ``approach_length``/``exit_length`` and a :class:`~bvi_lib.model.road.Road`
of the whole road the tires follow it off the bridge too, at
``w_0(0) + r(s)`` on the approach and ``w_0(L) + r(s)`` on the exit
(``s`` the road coordinate from the start of the approach).

Precomputation
--------------
Mode shapes, the initial deflection and the roughness are evaluated once on
grids (1 cm; with roughness, 1/20 of the profile's shortest wavelength)
and interpolated with cubic Hermite splines from their values and slopes at
the axle positions of every step (error ~ (h k)^4 / 384: below 1e-8 relative
for the tenth mode of an 18 m span); the time loop itself is compiled
(:mod:`bvi_lib.solve.newmark`).  A run whose mode table under the axles would exceed
:data:`~bvi_lib.solve.precompute.KEEP_AXLE_BYTES` (40 modes at dt = 1e-5: 174 MB) is
stepped in blocks of :data:`~bvi_lib.solve.precompute.AXLE_BLOCK_STEPS` steps, each
block's table evaluated just before it is used (the same bits, :func:`run_kernel`).

Units: SI; displacements upward positive; contact forces on the bridge,
upward positive (so a loaded tire gives a negative force, as in Table 3.2).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from . import newmark
from ..model.bridge import Bridge
from ..infra.checks import check_bool, check_choice, check_instance, check_int, check_number, check_positions, check_real
from .metrics import impact_factor, static_response
from ..model.modal import ModalBasis
from ..infra.plotting import plot_crossing
from . import precompute
from .precompute import Precomputation, shared_precomputation
from ..model.road import FunctionRoad, Road, RoadProfile, ShiftedProfile, check_length, check_sampling, road_function
from ..model.statics import initial_deflection
from ..model.vehicles import as_systems

#: Largest memory (bytes) a run may plan for its tables and histories; beyond
#: it :func:`simulate` refuses up front, with the estimate and what to change.
MAX_RUN_BYTES = 6 * 2**30


class ConvergenceError(RuntimeError):
    """The iterative scheme did not converge, or the run diverged."""


# ----------------------------------------------------------------------
@dataclass
class SimulationResult:
    """Everything a run produced; methods answer the thesis's questions.

    Attributes
    ----------
    time : ndarray, shape (n_steps,)
    speed, dt : float
    bridge : Bridge
    modes : ModalBasis
    vehicles : list
        The vehicle objects passed in (one per vehicle).
    axle_offsets : ndarray, shape (n_axles,)
        Distance of each axle behind the convoy's front axle (m).
    axle_vehicle : ndarray of int, shape (n_axles,)
        Vehicle index of each axle.
    q, qd, qdd : ndarray, shape (n_steps, n_modes)
        Modal coordinates and their rates (relative to static equilibrium).
    Z, Zd, Zdd : ndarray, shape (n_steps, n_vehicle_dofs)
        All vehicle DOFs, vehicles stacked in order.
    contact_forces : ndarray, shape (n_steps, n_axles)
        Tire forces on the bridge including the static part (N, up +).
    iterations : ndarray of int, shape (n_steps,)
        Iterations per step (iterative scheme; ones for coupled).
    scheme : str
    road : None, Road or callable
        The road the run used (a class letter becomes its RoadProfile, with
        ``road.seed`` recorded; a plain callable with an approach or an exit
        its :class:`~bvi_lib.model.road.FunctionRoad`).
    initial, weight, approach_length, exit_length
        As passed to :func:`simulate`.  With an approach, ``time`` starts
        with the front axle ``approach_length`` before the left support;
        :meth:`bridge_record` selects the steps a drive-by sensor records.

    The inputs of a run are all recorded: ``bridge``, ``vehicles``, ``road``,
    ``speed``, ``dt``, ``scheme``, ``method`` (of the modal basis) and
    :attr:`inputs` summarises them.
    """

    time: np.ndarray
    speed: float
    dt: float
    bridge: object
    modes: ModalBasis
    vehicles: list
    systems: list = field(repr=False)
    axle_offsets: np.ndarray = field(repr=False)
    axle_vehicle: np.ndarray = field(repr=False)
    dof_offsets: np.ndarray = field(repr=False)
    q: np.ndarray = field(repr=False)
    qd: np.ndarray = field(repr=False)
    qdd: np.ndarray = field(repr=False)
    Z: np.ndarray = field(repr=False)
    Zd: np.ndarray = field(repr=False)
    Zdd: np.ndarray = field(repr=False)
    contact_forces: np.ndarray = field(repr=False)
    iterations: np.ndarray = field(repr=False)
    scheme: str = "coupled"
    tables: Precomputation = field(default=None, repr=False)
    initial: str = "exact"
    weight: bool = True
    road: object = None
    approach_length: float = 0.0
    exit_length: float = 0.0

    @property
    def method(self) -> str:
        """Modal method of the run ("ritz" or "fe")."""
        return self.modes.method

    @property
    def inputs(self) -> dict:
        """What the run was made from (enough to repeat it)."""
        road = self.road
        if isinstance(road, Road):
            road = road.summary()
        return {"bridge": self.bridge, "vehicles": list(self.vehicles), "road": road, "speed": self.speed,
                "dt": self.dt, "scheme": self.scheme, "method": self.method, "n_modes": self.modes.n_modes,
                "n_functions": self.modes.n_functions, "n_elements": self.modes.n_elements, "initial": self.initial, "weight": self.weight}

    def plot(self, x: float, axes=None, absolute: bool = False, **line_kw):
        """Bridge displacement at `x`, body acceleration and contact forces against time;
        returns the 3 axes (pass them back to overlay a run).  See :func:`bvi_lib.infra.plotting.plot_crossing`."""
        return plot_crossing(self, x, axes, absolute, **line_kw)

    # --- kinematics -------------------------------------------------------
    @property
    def n_steps(self) -> int:
        return self.time.size

    @property
    def positions(self) -> np.ndarray:
        """Axle positions x_k(t) (m, from the left support), shape (n_steps, n_axles)."""
        return self.speed * self.time[:, None] - self.approach_length - self.axle_offsets[None, :]

    @property
    def on_bridge(self) -> np.ndarray:
        """Mask of axles on the bridge, shape (n_steps, n_axles)."""
        x = self.positions
        return (x >= 0) & (x <= self.bridge.length)

    # --- bridge responses -------------------------------------------------
    def _field(self, coords, x):
        scalar = np.ndim(x) == 0
        W = self.modes.shapes(check_positions("x", x, 0.0, self.bridge.length))   # (n_modes, n_x)
        out = coords @ W
        return out[:, 0] if scalar else out

    def bridge_displacement(self, x, absolute: bool = False) -> np.ndarray:
        """Bridge displacement at x (m, up +): shape (n_steps,) for scalar x,
        (n_steps, n_x) otherwise.  Relative to the static equilibrium without
        vehicles; ``absolute=True`` adds the initial deflection w_0(x)."""
        w = self._field(self.q, x)
        if absolute:
            w = w + (self.initial_shape(np.atleast_1d(x))[0] if np.ndim(x) == 0 else self.initial_shape(x)[None, :])
        return w

    def bridge_velocity(self, x) -> np.ndarray:
        """Bridge velocity at x (m/s), shapes as :meth:`bridge_displacement`."""
        return self._field(self.qd, x)

    def bridge_acceleration(self, x) -> np.ndarray:
        """Bridge acceleration at x (m/s^2), shapes as :meth:`bridge_displacement`."""
        return self._field(self.qdd, x)

    def initial_shape(self, x) -> np.ndarray:
        """w_0(x) used in this run (m), exact or modal as requested."""
        x = check_positions("x", x, 0.0, self.bridge.length)
        if self.initial == "none":
            return np.zeros(x.size)
        if self.initial == "exact":
            return initial_deflection(self.bridge, x)
        return initial_deflection(self.bridge, x, self.modes)

    def displacement_under_wheels(self, absolute: bool = False) -> np.ndarray:
        """Bridge displacement under each axle, shape (n_steps, n_axles);
        NaN while the axle is off the bridge."""
        x = self.positions
        on = self.on_bridge
        out = np.full(x.shape, np.nan)
        for k in range(x.shape[1]):
            xk = x[on[:, k], k]
            W, _ = self.tables.mode_table(xk)
            w = np.einsum("nm,nm->n", W, self.q[on[:, k]])
            if absolute:
                w = w + self.initial_shape(xk)
            out[on[:, k], k] = w
        return out

    # --- vehicle responses -----------------------------------------------
    def _vehicle(self, i) -> int:
        return check_int("i (vehicle index)", i, 0, len(self.vehicles) - 1)

    def vehicle_dofs(self, i: int = 0) -> dict:
        """DOF histories of vehicle i: {name: (Z, Zd, Zdd)} each (n_steps,)."""
        i = self._vehicle(i)
        sys_ = self.systems[i]
        o = self.dof_offsets[i]
        return {nm: (self.Z[:, o + j], self.Zd[:, o + j], self.Zdd[:, o + j])
                for j, nm in enumerate(sys_.dof_names)}

    def acceleration_of(self, i: int) -> np.ndarray:
        """Body vertical acceleration of vehicle i (m/s^2), shape (n_steps,)."""
        i = self._vehicle(i)
        sys_ = self.systems[i]
        if sys_.body is None:
            raise ValueError(f"vehicle {i} ({type(self.vehicles[i]).__name__}) has no body DOF")
        return self.Zdd[:, self.dof_offsets[i] + sys_.body]

    @property
    def vehicle_acceleration(self) -> np.ndarray:
        """Body vertical acceleration of the first vehicle (m/s^2), (n_steps,)."""
        return self.acceleration_of(0)

    def axles_of(self, i: int) -> np.ndarray:
        """Global axle indices of vehicle i."""
        i = self._vehicle(i)
        return np.nonzero(self.axle_vehicle == i)[0]

    def bridge_record(self) -> slice:
        """The steps from the front axle reaching the left support until the last axle
        leaves the bridge (what a drive-by record holds), as a slice of the histories."""
        x = self.positions
        L = self.bridge.length
        first = int(np.argmax(x[:, 0] >= -1e-9 * L))
        after = np.flatnonzero(x[:, -1] > L * (1 + 1e-12))
        return slice(first, int(after[0]) if after.size else self.n_steps)

    def on_bridge_window(self, i: int = 0) -> np.ndarray:
        """Mask of the steps during which any axle of vehicle i is on the bridge."""
        return np.any(self.on_bridge[:, self.axles_of(i)], axis=1)

    # --- metrics (see bvi_lib.solve.metrics) -----------------------------------
    def impact_factor(self, x, static: str = "modal") -> np.ndarray:
        """Impact factor (%) at x, Eq. (2.21); see :func:`bvi_lib.solve.metrics.impact_factor`."""
        return impact_factor(self, x, static=static)

    def static_displacement(self, x, static: str = "modal") -> np.ndarray:
        """Quasi-static displacement at x under the axle loads, (n_steps, n_x)."""
        return static_response(self, x, static=static)


# ----------------------------------------------------------------------
def _validate(bridge, speed, dt, scheme, gap, t_extra, tol, initial, max_iter, weight, n_modes, method):
    check_instance("bridge", bridge, Bridge, "(bvi_lib.Bridge)")
    out = dict(speed=check_number("speed [m/s]", speed), dt=check_number("dt [s]", dt),
               gap=check_number("gap (rear axle to next front axle) [m]", gap),
               t_extra=check_number("t_extra [s]", t_extra, positive=False),
               tol=check_real("tol", tol, 0.0, 1.0, lo_open=True, hi_open=True),
               max_iter=check_int("max_iter", max_iter, 1, 100000), weight=check_bool("weight", weight),
               n_modes=check_int("n_modes", n_modes, 1, 400))
    check_choice("scheme", scheme, ("coupled", "iterative"))
    check_choice("initial", initial, ("exact", "modal", "none"))
    check_choice("method", method, ("ritz", "fe"))
    return out


def estimate_bytes(n_steps: int, n_axles: int, n_modes: int, n_vehicle_dofs: int, length: float,
                   grid_step: float = 1e-2) -> int:
    """Memory a run plans for (bytes): axle tables, histories and interpolation grids.

    Axle tables ``phi, dphi`` (n_steps, n_axles, n_modes) and road samples
    (n_steps, n_axles), histories q, qd, qdd, Z, Zd, Zdd, F, and the
    cubic-Hermite grids of the modes (4 coefficients per node and mode).
    """
    tables = 8 * n_steps * n_axles * (2 * n_modes + 2)
    histories = 8 * n_steps * (3 * n_modes + 3 * n_vehicle_dofs + n_axles + 2)
    grids = 8 * (length / grid_step) * (4 * n_modes + 8) * 2
    return int(tables + histories + grids)


def vehicle_frequencies_hz(systems) -> np.ndarray:
    """Natural frequencies (Hz) of the vehicles on a rigid road (contact springs included)."""
    out = []
    for sys_ in systems:
        if sys_.n_dof:
            w2 = np.linalg.eigvals(np.linalg.solve(sys_.M, sys_.K)).real
            out.extend(np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi))
    return np.asarray(out)


def check_time_step(modes: ModalBasis, dt: float, points_per_period: float = 10.0, systems=()):
    """Warn when dt resolves the highest bridge mode kept, or the highest
    vehicle frequency, with fewer than `points_per_period` steps per period
    (Newmark's average acceleration is unconditionally stable, but its period
    error grows as (omega dt)^2/12: a stiff light wheel at a coarse dt is
    silently wrong otherwise)."""
    f_b = modes.frequencies_hz[-1]
    f_v = vehicle_frequencies_hz(systems)
    f_max, what = f_b, f"mode {modes.n_modes} ({f_b:.2f} Hz)"
    if f_v.size and f_v.max() > f_b:
        f_max, what = f_v.max(), f"the vehicle's highest frequency ({f_v.max():.2f} Hz)"
    T = 1.0 / f_max
    if dt > T / points_per_period:
        warnings.warn(f"dt = {dt:g} s is coarse for {what}, period {T:.4g} s: fewer than "
                      f"{points_per_period:g} steps per period; use dt <= {T / points_per_period:.3g} s",
                      UserWarning, stacklevel=3)


# ----------------------------------------------------------------------
# The stages of a run: convoy layout, time grid, axle tables, initial state, kernel.
@dataclass(frozen=True)
class Convoy:
    """The vehicles of a run assembled on one set of DOFs and axles.

    Attributes
    ----------
    offsets : ndarray, shape (n_axles,)
        Distance of each axle behind the convoy's front axle (m).
    owner : ndarray of int, shape (n_axles,)
        Vehicle index of each axle.
    dof_offsets : ndarray of int, shape (n_vehicles,)
        First DOF of each vehicle.
    M, C, K : ndarray, shape (n_dof, n_dof)
        Block-diagonal vehicle matrices (contact springs and dashpots included).
    A : ndarray, shape (n_axles, n_dof)
        Contact attachment vectors.
    kc, cc, Ws : ndarray, shape (n_axles,)
        Contact stiffness, damping and static axle loads (zero with ``weight=False``).
    """

    offsets: np.ndarray
    owner: np.ndarray
    dof_offsets: np.ndarray
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    A: np.ndarray
    kc: np.ndarray
    cc: np.ndarray
    Ws: np.ndarray

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    def blocks(self) -> tuple:
        """The vehicles as independent blocks, the ``blocks`` argument of
        :func:`bvi_lib.solve.newmark.run_convoy`: ``(dof_lo, dof_hi)`` the DOF range of the vehicle
        of each DOF, shape (n_dof,), ``(adof_lo, adof_hi)`` that of each axle and
        ``(axle_lo, axle_hi)`` the axles of each axle's vehicle, shape (n_axles,) (int64)."""
        nv, na = self.n_dof, self.offsets.size
        ends = np.append(self.dof_offsets, nv).astype(np.int64)
        dof_lo, dof_hi = np.zeros(nv, dtype=np.int64), np.zeros(nv, dtype=np.int64)
        for i in range(self.dof_offsets.size):
            dof_lo[ends[i]:ends[i + 1]], dof_hi[ends[i]:ends[i + 1]] = ends[i], ends[i + 1]
        owner = np.asarray(self.owner, dtype=np.int64)
        first = np.searchsorted(owner, owner, side="left").astype(np.int64)
        last = np.searchsorted(owner, owner, side="right").astype(np.int64)
        return dof_lo, dof_hi, ends[owner], ends[owner + 1], first, last

    @classmethod
    def of(cls, systems, gap: float, weight: bool = True) -> "Convoy":
        """Vehicles in order, `gap` metres from a rear axle to the next front axle."""
        offsets, owner, front = [], [], 0.0
        for i, s in enumerate(systems):
            offsets.extend(front + s.offsets)
            owner.extend([i] * s.n_axles)
            front += s.length + gap
        offsets, owner = np.asarray(offsets), np.asarray(owner)
        nv = sum(s.n_dof for s in systems)
        dof_off = np.cumsum([0] + [s.n_dof for s in systems])[:-1]
        M, C, K = (np.zeros((nv, nv)) for _ in range(3))
        A = np.zeros((offsets.size, nv))
        kc, cc, Ws = (np.concatenate([getattr(s, f) for s in systems]) for f in ("kc", "cc", "Ws"))
        if not weight:
            Ws = np.zeros_like(Ws)
        k = 0
        for s, o in zip(systems, dof_off):
            sl = slice(o, o + s.n_dof)
            M[sl, sl], C[sl, sl], K[sl, sl] = s.M, s.C, s.K
            A[k:k + s.n_axles, sl] = s.a
            k += s.n_axles
        return cls(offsets, owner, dof_off, M, C, K, A, kc, cc, Ws)


def time_grid(length: float, convoy: Convoy, speed: float, dt: float, t_extra: float, n_modes: int,
              approach: float = 0.0, exit_len: float = 0.0):
    """Times (n_steps,), axle positions x and on-bridge mask (n_steps, n_axles) of a run
    starting with the front axle `approach` m before the left support and ending when
    the last axle is `exit_len` m beyond the bridge (plus `t_extra`); refuses a run beyond
    :data:`MAX_RUN_BYTES` up front."""
    t_end = (approach + length + convoy.offsets.max() + exit_len) / speed + t_extra
    ns = int(np.ceil(t_end / dt - 1e-9)) + 1
    need = estimate_bytes(ns, convoy.offsets.size, n_modes, convoy.n_dof, length)
    if need > MAX_RUN_BYTES:
        raise ValueError(f"this run would need about {need / 2**30:.1f} GiB ({ns} steps x {convoy.offsets.size} "
                         f"axles x {n_modes} modes, {length:g} m of interpolation grid); the limit is "
                         f"{MAX_RUN_BYTES / 2**30:.0f} GiB: raise dt (now {dt:g} s), shorten t_extra "
                         f"(now {t_extra:g} s) or the bridge, or keep fewer modes")
    t = np.arange(ns) * dt
    x = speed * t[:, None] - approach - convoy.offsets[None, :]
    return t, x, (x >= 0) & (x <= length)


def axle_tables(tables: Precomputation, road, initial: str, x, on, speed: float, dt: float, offsets,
                off_road=None, modes_table: bool = True):
    """What the kernels read under every axle at every step.

    Parameters
    ----------
    modes_table : bool
        False: return None for ``phi, dphi`` (the kernel then evaluates them block by
        block, :meth:`~bvi_lib.solve.precompute.Precomputation.axle_rows`).
    off_road : (Road, approach, exit), optional
        The whole road when it continues beyond the bridge: off the bridge
        the tires then follow it, ``u0 = w0(end) + r(x + approach) - r(end +
        approach)`` (continuous at the supports), flat beyond its ends.
        Without it the road is flat off the bridge at the level of the
        bridge end (the thesis).

    Returns
    -------
    phi, dphi : ndarray, shape (n_steps, n_axles, n_modes)
        Mode values and slopes (zero off the bridge).
    u0, du0 : ndarray, shape (n_steps, n_axles)
        Road elevation without the dynamic deflection (initial deflection +
        roughness; off the bridge, the level of the bridge end) and its time
        rate.  For a road with slope discontinuities (``road.kinked``: joints,
        potholes, linearly interpolated records) the rate is the step-centred
        secant ``(u0(t + dt/2) - u0(t - dt/2))/dt``: Newmark's trapezoidal rule
        then integrates the damper force ``c u0'`` to the increments of ``u0``
        across a kink, where the exact one-sided slope left an error of up to
        ``c |jump of u0'| dt`` in the impulse (30 % of a joint's response at
        dt = 1e-4 s, tested).
    """
    L = tables.bridge.length
    profile = tables.profile(road, initial)
    phi, dphi = tables.axle_modes(x, on, axle_key(x, speed, dt, offsets)) if modes_table else (None, None)
    u0, du0 = road_levels(profile, x, on, L, speed, off_road)
    if getattr(road, "kinked", False):
        h = 0.5 * speed * dt
        ahead, behind = x + h, x - h
        du0 = (road_levels(profile, ahead, (ahead >= 0) & (ahead <= L), L, speed, off_road)[0]
               - road_levels(profile, behind, (behind >= 0) & (behind <= L), L, speed, off_road)[0]) / dt
    return phi, dphi, u0, du0


def axle_key(x, speed: float, dt: float, offsets) -> tuple:
    """What identifies the axle positions of a run (speed, dt, steps, offsets, approach: x[0, 0])."""
    return speed, dt, x.shape[0], tuple(offsets), float(x[0, 0])


def blockwise_axles(tables: Precomputation, scheme: str, x, speed: float, dt: float, offsets) -> bool:
    """Whether the coupled kernel evaluates the axle tables block by block (:func:`run_kernel`):
    when the whole table is beyond :data:`~bvi_lib.solve.precompute.KEEP_AXLE_BYTES` (it would not be
    kept) and is not the one kept.  The iterative scheme reads the whole table (its floor of q)."""
    return (scheme == "coupled" and tables.axle_bytes(*x.shape) > precompute.KEEP_AXLE_BYTES
            and not tables.has_axles(axle_key(x, speed, dt, offsets)))


def road_levels(profile, x, on, L: float, speed: float, off_road=None):
    """Road elevation ``u0`` under the axles at positions `x` (on the bridge from the
    :func:`~bvi_lib.solve.precompute.profile_table` `profile`, off it flat or following `off_road`,
    see :func:`axle_tables`) and its time rate ``du0``, each of x's shape (n_steps, n_axles)."""
    u0 = np.zeros(x.shape)
    du0 = np.zeros_like(u0)
    u_in, _ = profile(np.array([0.0]))
    u_out, _ = profile(np.array([L]))
    for kk in range(x.shape[1]):
        m = on[:, kk]
        u, du = profile(x[m, kk])
        u0[m, kk], du0[m, kk] = u, speed * du
        u0[~m & (x[:, kk] < 0), kk] = u_in[0]
        u0[~m & (x[:, kk] > L), kk] = u_out[0]
    if off_road is not None:
        _follow_off_road(u0, du0, x, on, L, speed, u_in[0], u_out[0], *off_road)
    return u0, du0


def _follow_off_road(u0, du0, x, on, L, speed, u_in, u_out, profile, approach, exit_len):
    """Road under the axles off the bridge on the approach and exit (see :func:`axle_tables`), in place."""
    s_in, s_out = np.array([approach]), np.array([approach + L])
    jump_in = u_in - profile.fast(s_in)[0]
    jump_out = u_out - profile.fast(s_out)[0]
    for kk in range(x.shape[1]):
        for side, level in ((~on[:, kk] & (x[:, kk] < 0), jump_in), (~on[:, kk] & (x[:, kk] > L), jump_out)):
            s = np.clip(x[side, kk] + approach, 0.0, approach + L + exit_len)
            inside = (x[side, kk] + approach >= 0) & (x[side, kk] + approach <= approach + L + exit_len)
            u0[side, kk] = level + profile.fast(s)
            du0[side, kk] = np.where(inside, speed * profile.fast(s, 1), 0.0)


def initial_state(convoy: Convoy, n_modes: int, phi0, u00, du00):
    """Bridge at rest, vehicles in static equilibrium on the approach: X0, X0', X0''
    each of shape (n_modes + n_dof,)."""
    nb, nv = n_modes, convoy.n_dof
    A, kc, cc = convoy.A, convoy.kc, convoy.cc
    X0 = np.zeros(nb + nv)
    Xd0 = np.zeros_like(X0)
    Xdd0 = np.zeros_like(X0)
    with np.errstate(over="ignore", invalid="ignore"):
        if nv:
            X0[nb:] = np.linalg.solve(convoy.K, A.T @ (kc * u00))
            Xdd0[nb:] = np.linalg.solve(convoy.M, A.T @ (kc * u00 + cc * du00) - convoy.K @ X0[nb:])
        F0 = kc * (A @ X0[nb:] - u00) - cc * du00 - convoy.Ws
        Xdd0[:nb] = phi0.T @ F0
    if not (np.all(np.isfinite(X0)) and np.all(np.isfinite(Xdd0))):
        raise ConvergenceError("the simulation diverged at t = 0 (non-finite initial state: "
                               "check the road profile and the vehicle parameters)")
    return X0, Xd0, Xdd0


def run_kernel(scheme, modes, convoy: Convoy, phi, dphi, u0, du0, speed, dt, X0, Xd0, Xdd0, tol, max_iter, t,
               rows=None):
    """Time stepping (:mod:`bvi_lib.solve.newmark`); the histories q, qd, qdd, Z, Zd, Zdd, F
    and the iterations per step, or ConvergenceError saying where and why.

    With ``phi = dphi = None`` (coupled scheme only) ``rows(lo, hi)`` gives the mode
    values and slopes of the steps ``lo:hi``, and the kernel runs on blocks of
    :data:`~bvi_lib.solve.precompute.AXLE_BLOCK_STEPS` steps, each starting from the last
    state of the one before: bit for bit the run on the whole table (the kernel's
    first step of a block only records the state it is given), without that table.
    """
    ns, na = u0.shape
    nb = modes.n_modes
    nv = convoy.n_dof
    out = dict(q=np.zeros((ns, nb)), qd=np.zeros((ns, nb)), qdd=np.zeros((ns, nb)),
               Z=np.zeros((ns, nv)), Zd=np.zeros((ns, nv)), Zdd=np.zeros((ns, nv)), F=np.zeros((ns, na)))
    iters = np.ones(ns, dtype=np.int64)
    bridge = (modes.omega**2, 2 * modes.bridge.zeta * modes.omega)
    vehicle = (convoy.M, convoy.C, convoy.K, convoy.A, convoy.kc, convoy.cc, convoy.Ws)
    k = newmark.newmark_constants(dt)
    hist = (out["q"], out["qd"], out["qdd"], out["Z"], out["Zd"], out["Zdd"], out["F"])
    if scheme == "coupled":
        blocks = convoy.blocks()
        if phi is not None:
            status, step = newmark.run_convoy(bridge, vehicle, blocks, (phi, dphi, u0, du0), speed, k,
                                              (X0, Xd0, Xdd0), hist)
        else:
            lo, state = 0, (X0, Xd0, Xdd0)
            while True:
                hi = min(lo + precompute.AXLE_BLOCK_STEPS, ns)
                p, dp = rows(lo, hi)
                status, step = newmark.run_convoy(bridge, vehicle, blocks, (p, dp, u0[lo:hi], du0[lo:hi]), speed,
                                                  k, state, tuple(h[lo:hi] for h in hist))
                step += lo
                if status != newmark.OK or hi == ns:
                    break
                state = tuple(np.concatenate((out[b][hi - 1], out[v][hi - 1]))
                              for b, v in (("q", "Z"), ("qd", "Zd"), ("qdd", "Zdd")))
                lo = hi - 1
    else:
        status, step = newmark.run_iterative(bridge, vehicle, (phi, dphi, u0, du0), speed, k, (X0, Xd0, Xdd0),
                                             (float(tol), 1e-9, int(max_iter)), hist, iters)
    hint = "; the coupled scheme solves the same equations without iterating: use scheme='coupled'"
    if status == newmark.DIVERGED:
        raise ConvergenceError(f"the simulation diverged at t = {t[step]:.6g} s (step {step})"
                               + (" (the vehicle-bridge iteration)" + hint if scheme == "iterative" else ""))
    if status == newmark.NOT_CONVERGED:
        raise ConvergenceError(
            f"the iterative scheme did not converge to tol = {tol:g} within {max_iter} iterations "
            f"at t = {t[step]:.6g} s (step {step}): contact forces, bridge state and equilibrium must all "
            f"settle; reduce dt or raise max_iter, or (stiff tires, a vehicle heavy against the bridge)" + hint)
    return out, iters



def simulate(bridge, vehicles, speed: float = 20.0, dt: float = 1e-4, n_modes: int = 10,
             method: str = "ritz", road=None, scheme: str = "coupled", gap: float = 10.0,
             t_extra: float = 0.0, tol: float = 0.01, max_iter: int = 50,
             initial: str = "exact", modes: ModalBasis | None = None,
             n_functions: int | None = None, weight: bool = True, n_elements: int | None = None,
             approach_length: float = 0.0, exit_length: float = 0.0) -> SimulationResult:
    """Simulate vehicles crossing the bridge.

    Parameters
    ----------
    bridge : Bridge
    vehicles : vehicle or list of vehicles
        MovingForce, QuarterCar, HalfCar, RigidBar (a list is a convoy, first
        vehicle in front).
    speed : float
        m/s, > 0.
    dt : float
        Time step (s).  A warning is issued if it is coarse for the highest mode.
    n_modes, method, n_functions, n_elements
        Modal basis (see :func:`bvi_lib.modal_analysis`; n_functions for
        ritz, n_elements for fe); or pass `modes`.
    road : None, "A".."H", Road or callable r(s)
        Roughness (m, up +): any :class:`~bvi_lib.model.road.Road` (an ISO
        :class:`~bvi_lib.model.road.RoadProfile`, a :class:`~bvi_lib.model.road.FunctionRoad`,
        a :class:`~bvi_lib.model.road_record.MeasuredRoad`, local features of
        :mod:`bvi_lib.model.road_features` and sums of these) or a callable of the road
        coordinate ``s`` (m from the start of the road: the start of the approach,
        the left support without one).  With an approach or an exit it is the
        whole road, approach first, and must be at least approach + bridge + exit
        long (a class letter or a callable is made that long).  A measured record
        sampled too coarsely for the vehicle at this speed gives a warning
        (:func:`bvi_lib.model.road.check_sampling`).
    scheme : {"coupled", "iterative"}
    gap : float
        Rear axle to next front axle in a convoy (m), > 0 (Table 2.4: 10 m).
    t_extra : float
        Free-vibration time after the last axle leaves (s).
    tol, max_iter
        Iterative scheme: relative tolerance (default 1 %) and the iteration
        cap.  A step is accepted when the changes of the deflection under the
        wheels (Eq. 2.20, against ``max(|w|, 1e-9 m)``), of the contact forces
        (against ``max(|F|, static axle load)``) and of the modal state, and
        the equilibrium residual, are all within ``tol``
        (:func:`bvi_lib.solve.newmark.run_iterative`).
    initial : {"exact", "modal", "none"}
        Initial deflection the vehicle rides on: exact beam theory, the
        thesis's truncated modal sum (Eqs. 2.10, 3.11, 4.10), or none (to
        separate the excitation sources, Section 4.4.4).
    weight : bool
        Apply the vehicles' static axle loads to the bridge (default).  With
        ``weight=False, initial="none"`` the run is the response to the
        roughness alone; by linearity the full response is the sum of that
        and a smooth-road run (tested).
    approach_length, exit_length : float
        Road before and after the bridge (m, default 0: the thesis's runs,
        which start with the front axle at the left support and a flat road
        off the bridge).  The vehicle starts `approach_length` before the
        bridge in static equilibrium and rides the same profile onto and
        off the bridge, so that a damped vehicle enters in the random
        steady state of the road instead of at rest; the run ends
        `exit_length` beyond it.  :meth:`SimulationResult.bridge_record`
        selects the on-bridge steps.
    modes : ModalBasis or Precomputation, optional
        Reuse a basis computed for this bridge; a
        :class:`~bvi_lib.solve.precompute.Precomputation` also reuses its
        interpolation tables (sweeps: build it once).  Without one, the
        tables of the last few bases (and the modal analyses for `n_modes`)
        are kept between calls (:func:`bvi_lib.solve.precompute.shared_precomputation`).

    Returns
    -------
    SimulationResult
    """
    v_ = _validate(bridge, speed, dt, scheme, gap, t_extra, tol, initial, max_iter, weight, n_modes, method)
    speed, dt, gap, t_extra, tol, max_iter = (v_[k] for k in ("speed", "dt", "gap", "t_extra", "tol", "max_iter"))
    vlist = list(vehicles) if isinstance(vehicles, (list, tuple)) else [vehicles]
    systems = as_systems(vlist)
    L = bridge.length
    if isinstance(modes, Precomputation):
        tables = modes
    else:                              # kept across calls (bvi_lib.solve.precompute.shared_precomputation)
        tables = shared_precomputation(bridge, v_["n_modes"], method, n_functions, n_elements,
                                       None if modes is None else check_instance(
                                           "modes", modes, ModalBasis, "(from bvi_lib.modal_analysis, or a Precomputation)"))
    modes = tables.modes
    if modes.bridge != bridge:
        raise ValueError("modes were computed for a different bridge")
    check_time_step(modes, dt, systems=systems)
    if speed > 100.0 and any(sys_.n_dof for sys_ in systems):
        warnings.warn(f"speed = {speed:g} m/s ({3.6 * speed:.0f} km/h) is beyond any road vehicle's; "
                      "is it in km/h instead of m/s?", UserWarning, stacklevel=2)

    convoy = Convoy.of(systems, gap, v_["weight"])
    a, e = (check_number(n, val, positive=False) for n, val in
            (("approach_length [m]", approach_length), ("exit_length [m]", exit_length)))
    t, x, on = time_grid(L, convoy, speed, dt, t_extra, modes.n_modes, a, e)
    rfun, on_bridge_road, off_road = _roads(road, L, a, e)
    check_sampling(rfun, speed, float(np.max(vehicle_frequencies_hz(systems), initial=0.0)))
    blockwise = blockwise_axles(tables, scheme, x, speed, dt, convoy.offsets)
    phi, dphi, u0, du0 = axle_tables(tables, on_bridge_road, initial, x, on, speed, dt, convoy.offsets, off_road,
                                     modes_table=not blockwise)
    rows = (lambda lo, hi: tables.axle_rows(x, on, lo, hi)) if blockwise else None
    X0, Xd0, Xdd0 = initial_state(convoy, modes.n_modes, (rows(0, 1)[0] if blockwise else phi)[0], u0[0], du0[0])
    out, iters = run_kernel(scheme, modes, convoy, phi, dphi, u0, du0, speed, dt, X0, Xd0, Xdd0, tol, max_iter, t,
                            rows)
    return SimulationResult(time=t, speed=speed, dt=dt, bridge=bridge, modes=modes,
                            vehicles=vlist, systems=systems, axle_offsets=convoy.offsets,
                            axle_vehicle=convoy.owner, dof_offsets=convoy.dof_offsets, q=out["q"], qd=out["qd"],
                            qdd=out["qdd"], Z=out["Z"], Zd=out["Zd"], Zdd=out["Zdd"],
                            contact_forces=out["F"], iterations=iters, scheme=scheme,
                            tables=tables, initial=initial, weight=v_["weight"],
                            road=rfun if isinstance(rfun, Road) or rfun is None else road,
                            approach_length=a, exit_length=e)


def _roads(road, L: float, approach: float, exit_len: float):
    """The road the run records (a :class:`Road`, a callable or None), the part the bridge
    sees (bridge coordinates) and the ``off_road`` argument of :func:`axle_tables` (None
    without approach or exit)."""
    if approach == 0.0 and exit_len == 0.0:
        rfun = road_function(road, L)
        return (rfun.profile if isinstance(rfun, ShiftedProfile) and isinstance(road, Road) else rfun), rfun, None
    total = approach + L + exit_len
    if road is None:
        return None, None, None                   # smooth everywhere: nothing to follow off the bridge
    if isinstance(road, str):
        rfun = RoadProfile(road, total)
    elif isinstance(road, Road):
        rfun = road
    elif callable(road) and not isinstance(road, (type, ShiftedProfile)):
        rfun = FunctionRoad(road, total)          # s from the start of the approach
    else:
        raise TypeError("road: with approach_length or exit_length, give a Road (RoadProfile, FunctionRoad, "
                        "MeasuredRoad, features, sums), a class letter or a callable r(s) of the whole road "
                        f"(approach + bridge + exit = {total:g} m), got {type(road).__name__}")
    check_length(rfun, approach, L, exit_len)
    shifted = ShiftedProfile(rfun, approach) if approach > 0 or not isinstance(rfun, RoadProfile) else rfun
    return rfun, shifted, (rfun, approach, exit_len)
