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

Settings
--------
Besides the bridge, the vehicles, the speed, the time step and the road, a
run takes three settings objects (:mod:`bvi_lib.solve.settings`):
:class:`~bvi_lib.solve.settings.Basis` (the modal basis),
:class:`~bvi_lib.solve.settings.Solver` (the time stepping) and
:class:`~bvi_lib.solve.settings.Scenario` (convoy gap, free vibration, approach
and exit, initial deflection, weight).  Each of their fields may be given as a
keyword of its own instead (the shorthand: ``n_modes=4`` is
``basis=Basis(n_modes=4)``), as before the settings had types.

Where the parts are
-------------------
This module is the entry point; the public names of the parts are importable
from here too: :mod:`~bvi_lib.solve.result` (:class:`SimulationResult`),
:mod:`~bvi_lib.solve.convoy` (:class:`Convoy`), :mod:`~bvi_lib.solve.stages`
(time grid, road, axle tables), :mod:`~bvi_lib.solve.stepping` (initial state,
kernels, :class:`ConvergenceError`), :mod:`~bvi_lib.solve.settings`.
"""
from __future__ import annotations

import warnings

import numpy as np

from ..model.road import Road, check_sampling
from ..model.vehicles import as_systems
from .convoy import Convoy, vehicle_frequencies_hz
from .result import SimulationResult
from .settings import Basis, Scenario, Solver, check_crossing, resolve_settings
from .stages import (MAX_RUN_BYTES, axle_key, axle_tables, blockwise_axles, check_time_step, estimate_bytes,
                     road_levels, split_road, time_grid)
from .stepping import ConvergenceError, initial_state, run_kernel

__all__ = ["simulate", "SimulationResult", "ConvergenceError", "Basis", "Solver", "Scenario", "Convoy",
           "MAX_RUN_BYTES", "estimate_bytes", "vehicle_frequencies_hz", "check_time_step", "time_grid",
           "split_road", "axle_tables", "axle_key", "blockwise_axles", "road_levels", "initial_state", "run_kernel"]

#: The named parameters of :func:`simulate` (its other keywords are the shorthand of the settings).
NAMED = ("bridge", "vehicles", "speed", "dt", "road", "basis", "solver", "scenario")


def simulate(bridge, vehicles, speed: float = 20.0, dt: float = 1e-4, *, road=None, basis: Basis | None = None,
             solver: Solver | None = None, scenario: Scenario | None = None, **shorthand) -> SimulationResult:
    """Simulate vehicles crossing the bridge.

    Parameters
    ----------
    bridge : Bridge
    vehicles : vehicle or list of vehicles
        MovingForce, QuarterCar, HalfCar, RigidBar (a list is a convoy, first vehicle in front).
    speed, dt : float
        Speed (m/s) and time step (s), > 0; warnings for a speed beyond 100 m/s (km/h given?) and
        for a dt coarse for the highest mode or vehicle frequency kept.
    road : None, "A".."H", Road or callable r(s)
        Roughness (m, up +): a :class:`~bvi_lib.model.road.Road` (ISO profile, function, measured record,
        features, sums) or a callable of ``s`` (m from the start of the road: of the approach, or the
        left support without one).  With an approach or an exit it is the whole road and must be that
        long (a letter or a callable is made that long); a record too coarse for the vehicle is warned
        of (:func:`~bvi_lib.model.road.check_sampling`).
    basis, solver, scenario : Basis, Solver, Scenario, optional
        The settings (:mod:`bvi_lib.solve.settings`; defaults: 10 Ritz modes, their tables kept between
        calls, the coupled scheme, no approach or exit, the exact initial deflection, weight on).
    **shorthand
        One field of a settings object each, by its name: ``n_modes, method, n_functions, n_elements, modes``
        (Basis), ``scheme, tol, max_iter`` (Solver), ``gap, t_extra, approach_length, exit_length, initial,
        weight`` (Scenario).  A group given both ways, or an unknown keyword, is a TypeError.

    Returns
    -------
    SimulationResult
        With the settings of the run in its ``basis``, ``solver`` and ``scenario``.
    """
    speed, dt = check_crossing(bridge, speed, dt)
    basis, solver, scenario = resolve_settings(basis, solver, scenario, shorthand, "simulate", NAMED)
    vlist = list(vehicles) if isinstance(vehicles, (list, tuple)) else [vehicles]
    systems = as_systems(vlist)
    tables = basis.precomputation(bridge)
    modes, L = tables.modes, bridge.length
    check_time_step(modes, dt, systems=systems)
    if speed > 100.0 and any(sys_.n_dof for sys_ in systems):
        warnings.warn(f"speed = {speed:g} m/s ({3.6 * speed:.0f} km/h) is beyond any road vehicle's; "
                      "is it in km/h instead of m/s?", UserWarning, stacklevel=2)
    convoy = Convoy.of(systems, scenario.gap, scenario.weight)
    a, e, scheme = scenario.approach_length, scenario.exit_length, solver.scheme
    t, x, on = time_grid(L, convoy, speed, dt, scenario.t_extra, modes.n_modes, a, e)
    rfun, on_bridge_road, off_road = split_road(road, L, a, e)
    check_sampling(rfun, speed, float(np.max(vehicle_frequencies_hz(systems), initial=0.0)))
    blockwise = blockwise_axles(tables, scheme, x, speed, dt, convoy.offsets)
    phi, dphi, u0, du0 = axle_tables(tables, on_bridge_road, scenario.initial, x, on, speed, dt, convoy.offsets,
                                     off_road, modes_table=not blockwise)
    rows = (lambda lo, hi: tables.axle_rows(x, on, lo, hi)) if blockwise else None
    X0, Xd0, Xdd0 = initial_state(convoy, modes.n_modes, (rows(0, 1)[0] if blockwise else phi)[0], u0[0], du0[0])
    out, iters = run_kernel(scheme, modes, convoy, phi, dphi, u0, du0, speed, dt, X0, Xd0, Xdd0, solver.tol,
                            solver.max_iter, t, rows)            # looked up here: bench's kernel_timer wraps it
    return SimulationResult(time=t, speed=speed, dt=dt, bridge=bridge, modes=modes, vehicles=vlist, systems=systems,
                            axle_offsets=convoy.offsets, axle_vehicle=convoy.owner, dof_offsets=convoy.dof_offsets,
                            q=out["q"], qd=out["qd"], qdd=out["qdd"], Z=out["Z"], Zd=out["Zd"], Zdd=out["Zdd"],
                            contact_forces=out["F"], iterations=iters, scheme=scheme, tables=tables,
                            initial=scenario.initial, weight=scenario.weight,
                            road=rfun if isinstance(rfun, Road) or rfun is None else road,
                            approach_length=a, exit_length=e, basis=basis, solver=solver, scenario=scenario)
