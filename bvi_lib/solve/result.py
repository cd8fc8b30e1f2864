"""The result of a run: :class:`SimulationResult` (thesis Sections 2.4.1, 3.4.1, 4.4.1).

A :class:`SimulationResult` holds the histories of one crossing (modal
coordinates, vehicle DOFs, contact forces) with what the run was made from, and
answers the thesis's questions: bridge displacement, velocity and acceleration
at any point, the displacement under the wheels, the body acceleration of a
vehicle, the impact factor (Eq. 2.21).  Made by :func:`bvi_lib.simulate`.

Units: SI; displacements upward positive; contact forces on the bridge,
upward positive (so a loaded tire gives a negative force, as in Table 3.2).
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

from ..infra.checks import check_int, check_positions
from ..infra.plotting import plot_crossing
from ..model.modal import ModalBasis
from ..model.road import Road
from ..model.statics import initial_deflection
from .metrics import impact_factor, static_response
from .precompute import Precomputation
from .settings import Basis, Scenario, Solver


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
        As passed to :func:`bvi_lib.simulate` (the fields of `scenario`).  With an
        approach, ``time`` starts with the front axle ``approach_length`` before
        the left support; :meth:`bridge_record` selects the steps a drive-by
        sensor records.
    basis, solver, scenario : Basis, Solver, Scenario
        The settings of the run (:mod:`bvi_lib.solve.settings`), as given or as
        built from the shorthand keywords; None for a result made without them.

    The inputs of a run are all recorded: ``bridge``, ``vehicles``, ``road``,
    ``speed``, ``dt``, the settings, ``method`` (of the modal basis) and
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
    basis: Basis | None = field(default=None, repr=False)
    solver: Solver | None = field(default=None, repr=False)
    scenario: Scenario | None = field(default=None, repr=False)

    @property
    def method(self) -> str:
        """Modal method of the run ("ritz" or "fe")."""
        return self.modes.method

    @property
    def inputs(self) -> dict:
        """What the run was made from (enough to repeat it): a dict of the inputs, the modal basis's
        size and every field of the recorded :class:`Solver` and :class:`Scenario`."""
        road = self.road
        if isinstance(road, Road):
            road = road.summary()
        out = {"bridge": self.bridge, "vehicles": list(self.vehicles), "road": road, "speed": self.speed,
               "dt": self.dt, "scheme": self.scheme, "method": self.method, "n_modes": self.modes.n_modes,
               "n_functions": self.modes.n_functions, "n_elements": self.modes.n_elements, "initial": self.initial,
               "weight": self.weight}
        for settings in (self.solver, self.scenario):       # the rest of the settings, when recorded
            if settings is not None:
                out.update((f.name, getattr(settings, f.name)) for f in fields(settings) if f.name not in out)
        return out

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

