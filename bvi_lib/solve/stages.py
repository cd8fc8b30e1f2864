"""The stages of a run before the time stepping (thesis Sections 2.3.4, 3.3.4, 4.3.5).

:func:`bvi_lib.simulate` runs them in order: :func:`check_time_step` (a warning
for a coarse ``dt``), :meth:`Convoy.of <bvi_lib.solve.convoy.Convoy.of>`, :func:`time_grid`
(times and axle positions, refusing a run beyond :data:`MAX_RUN_BYTES`),
:func:`split_road` (what the tires ride on, on and off the bridge),
:func:`axle_tables` (mode values and slopes and the road under every axle at
every step), then :mod:`bvi_lib.solve.stepping`.

Kinematics: at ``t = 0`` the front axle of the first vehicle is
``approach_length`` before the left support (at it without an approach); axle
positions ``x_k(t) = v t - approach_length - offset_k`` (m from the left support).

Units: SI; displacements upward positive.
"""
from __future__ import annotations

import warnings

import numpy as np

from . import precompute
from ..model.modal import ModalBasis
from ..model.road import FunctionRoad, Road, RoadProfile, ShiftedProfile, check_length, road_function
from .convoy import Convoy, vehicle_frequencies_hz
from .precompute import Precomputation

#: Largest memory (bytes) a run may plan for its tables and histories; beyond
#: it :func:`simulate` refuses up front, with the estimate and what to change.
MAX_RUN_BYTES = 6 * 2**30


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



def split_road(road, L: float, approach: float, exit_len: float):
    """What the tires of a run ride on, from the `road` given to :func:`bvi_lib.simulate`.

    Returns
    -------
    recorded : Road, callable or None
        The road the run records (a class letter becomes its RoadProfile; a callable with an
        approach or an exit its :class:`~bvi_lib.model.road.FunctionRoad` of the whole road).
    on_bridge : callable or None
        The part the bridge sees, in bridge coordinates (m from the left support).
    off_road : (Road, approach, exit) or None
        The ``off_road`` argument of :func:`axle_tables` (None without approach or exit).
    """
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
