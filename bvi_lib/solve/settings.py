"""The settings of a run as types: :class:`Basis`, :class:`Solver`, :class:`Scenario`.

:func:`bvi_lib.simulate` takes the bridge, the vehicles, the speed, the time step
and the road, and its other settings in three frozen value objects, grouped by
what changing them means:

- :class:`Basis`: how the bridge is discretised (the modal basis).  A numerical
  choice: more modes or functions converge to the same answer.
- :class:`Solver`: how the coupled equations are integrated in time (scheme,
  iteration tolerance and cap).  A numerical choice too: the two schemes solve
  the same equations (tested against each other).
- :class:`Scenario`: what is being simulated beyond the bridge, the vehicles
  and the road: convoy spacing, free vibration after the crossing, the road
  before and after the bridge, the initial deflection the tires ride on and
  whether the vehicles' weight loads the bridge.  Changing these changes the
  physical problem, not its accuracy.

Each field can also be given to :func:`bvi_lib.simulate` as a keyword of its own
(the *shorthand*, :data:`SHORTHAND`; the keywords of the 19-parameter
``simulate`` of before): ``simulate(b, car, 20.0, n_modes=4, scheme="iterative")``
is ``simulate(b, car, 20.0, basis=Basis(n_modes=4), solver=Solver(scheme="iterative"))``,
bit for bit.  :func:`resolve_settings` builds the three objects from either form
and refuses a group given both ways, or an unknown keyword.

Every field is validated when the object is made (:mod:`bvi_lib.infra.checks`:
``TypeError`` for the wrong kind, ``ValueError`` outside the range, naming the
parameter and the range).

Units: SI (m, s); displacements upward positive.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, fields

from ..infra.checks import check_bool, check_choice, check_instance, check_int, check_number, check_real
from ..model.bridge import Bridge
from ..model.modal import ModalBasis
from .precompute import Precomputation, shared_precomputation

#: The modal methods of :func:`bvi_lib.modal_analysis`, the schemes of the time stepping and the
#: initial deflections a run can ride on.
METHODS = ("ritz", "fe")
SCHEMES = ("coupled", "iterative")
INITIAL = ("exact", "modal", "none")


@dataclass(frozen=True)
class Basis:
    """The modal basis of a run (how the bridge is discretised).

    Parameters
    ----------
    n_modes : int
        Modes kept, 1 .. 400 (default 10, the thesis's).
    method : {"ritz", "fe"}
        Rayleigh-Ritz with admissible functions, or finite elements
        (:func:`bvi_lib.modal_analysis`).
    n_functions : int, optional
        Ritz admissible functions, 1 .. 400 (``method="ritz"`` only; default
        :data:`bvi_lib.model.modal.DEFAULT_RITZ_FUNCTIONS`).
    n_elements : int, optional
        Finite elements per span, 1 .. 5000 (``method="fe"`` only).
    modes : ModalBasis or Precomputation, optional
        A basis computed for this bridge, reused (the other fields are then not
        used); a :class:`~bvi_lib.solve.precompute.Precomputation` also reuses
        its interpolation tables (sweeps: build it once).  Compared by identity.
    """

    n_modes: int = 10
    method: str = "ritz"
    n_functions: int | None = None
    n_elements: int | None = None
    modes: ModalBasis | Precomputation | None = None

    def __post_init__(self):
        object.__setattr__(self, "n_modes", check_int("n_modes", self.n_modes, 1, 400))
        check_choice("method", self.method, METHODS)
        if self.n_functions is not None:
            check_int("n_functions", self.n_functions, 1, 400)
        if self.n_elements is not None:
            check_int("n_elements (per span)", self.n_elements, 1, 5000)
        if self.modes is not None:
            check_instance("modes", self.modes, (ModalBasis, Precomputation),
                           "(from bvi_lib.modal_analysis, or a Precomputation)")

    def precomputation(self, bridge: Bridge) -> Precomputation:
        """The interpolation tables of this basis on `bridge`: `modes` itself if it is a
        Precomputation, otherwise the shared one (:func:`~bvi_lib.solve.precompute.shared_precomputation`,
        kept across calls).  ValueError if `modes` belongs to another bridge."""
        if isinstance(self.modes, Precomputation):
            tables = self.modes
        else:
            tables = shared_precomputation(bridge, self.n_modes, self.method, self.n_functions, self.n_elements,
                                           self.modes)
        if tables.modes.bridge != bridge:
            raise ValueError("modes were computed for a different bridge")
        return tables


@dataclass(frozen=True)
class Solver:
    """The time stepping of a run (:mod:`bvi_lib.solve.newmark`, Newmark-beta, average acceleration).

    Parameters
    ----------
    scheme : {"coupled", "iterative"}
        One linear solve per step of bridge and vehicles together, or the
        thesis's vehicle-bridge iteration (Fig. 2.3).
    tol : float
        Iterative scheme: relative tolerance, in (0, 1) (default 1 %).  A step is
        accepted when the changes of the deflection under the wheels (Eq. 2.20,
        against ``max(|w|, 1e-9 m)``), of the contact forces (against
        ``max(|F|, static axle load)``) and of the modal state, and the
        equilibrium residual, are all within ``tol``
        (:func:`bvi_lib.solve.newmark.run_iterative`).
    max_iter : int
        Iterative scheme: iterations allowed per step, 1 .. 100000.
    """

    scheme: str = "coupled"
    tol: float = 0.01
    max_iter: int = 50

    def __post_init__(self):
        check_choice("scheme", self.scheme, SCHEMES)
        object.__setattr__(self, "tol", check_real("tol", self.tol, 0.0, 1.0, lo_open=True, hi_open=True))
        object.__setattr__(self, "max_iter", check_int("max_iter", self.max_iter, 1, 100000))


@dataclass(frozen=True)
class Scenario:
    """What a run simulates besides the bridge, the vehicles, the speed and the road.

    Parameters
    ----------
    gap : float
        Rear axle to next front axle in a convoy (m), > 0 (Table 2.4: 10 m).
    t_extra : float
        Free-vibration time after the last axle leaves (s), >= 0.
    approach_length, exit_length : float
        Road before and after the bridge (m), >= 0 (default 0: the thesis's
        runs, which start with the front axle at the left support and a flat
        road off the bridge).  The vehicle starts `approach_length` before the
        bridge in static equilibrium and rides the same profile onto and off
        the bridge, so that a damped vehicle enters in the random steady state
        of the road instead of at rest; the run ends `exit_length` beyond it.
    initial : {"exact", "modal", "none"}
        Initial deflection the vehicle rides on: exact beam theory, the
        thesis's truncated modal sum (Eqs. 2.10, 3.11, 4.10), or none (to
        separate the excitation sources, Section 4.4.4).
    weight : bool
        Apply the vehicles' static axle loads to the bridge (default).  With
        ``weight=False, initial="none"`` the run is the response to the
        roughness alone; by linearity the full response is the sum of that and
        a smooth-road run (tested).
    """

    gap: float = 10.0
    t_extra: float = 0.0
    approach_length: float = 0.0
    exit_length: float = 0.0
    initial: str = "exact"
    weight: bool = True

    def __post_init__(self):
        for name, label, positive in (("gap", "gap (rear axle to next front axle) [m]", True),
                                      ("t_extra", "t_extra [s]", False),
                                      ("approach_length", "approach_length [m]", False),
                                      ("exit_length", "exit_length [m]", False)):
            object.__setattr__(self, name, check_number(label, getattr(self, name), positive=positive))
        check_choice("initial", self.initial, INITIAL)
        object.__setattr__(self, "weight", check_bool("weight", self.weight))


#: The settings types by the keyword that passes one to :func:`bvi_lib.simulate`.
GROUPS = {"basis": Basis, "solver": Solver, "scenario": Scenario}

#: Shorthand keyword of :func:`bvi_lib.simulate` -> the settings keyword whose field it sets
#: (the field has the keyword's name): ``n_modes=4`` is ``basis=Basis(n_modes=4)``.
SHORTHAND = {f.name: group for group, cls in GROUPS.items() for f in fields(cls)}


def check_crossing(bridge, speed, dt) -> tuple:
    """``(speed, dt)`` as floats, after checking `bridge` is a Bridge, speed (m/s) > 0 and dt (s) > 0."""
    check_instance("bridge", bridge, Bridge, "(bvi_lib.Bridge)")
    return check_number("speed [m/s]", speed), check_number("dt [s]", dt)


def resolve_settings(basis=None, solver=None, scenario=None, shorthand=None, caller: str = "simulate",
                     named=()) -> tuple:
    """The :class:`Basis`, :class:`Solver` and :class:`Scenario` of a call.

    Parameters
    ----------
    basis, solver, scenario : settings object or None
        Given objects; None: built from the `shorthand` keywords of its fields (defaults otherwise).
    shorthand : dict, optional
        Keywords of single fields (:data:`SHORTHAND`).
    caller, named : str, sequence of str
        The function's name and its named parameters, for the messages.

    Returns
    -------
    (Basis, Solver, Scenario)

    Raises
    ------
    TypeError
        For a keyword that is neither named nor a shorthand (listing the valid ones, as Python's own
        message would), for a group given both as an object and by shorthand keywords (naming both),
        and for a settings object of the wrong type.
    """
    shorthand = dict(shorthand or {})
    for key in shorthand:
        if key not in SHORTHAND:
            valid = [*named, *SHORTHAND]
            near = difflib.get_close_matches(key, valid, n=1)
            raise TypeError(f"{caller}() got an unexpected keyword argument {key!r}"
                            f"{f' (did you mean {near[0]!r}?)' if near else ''}; valid keywords: {', '.join(valid)}")
    given = {"basis": basis, "solver": solver, "scenario": scenario}
    out = []
    for group, cls in GROUPS.items():
        keys = {k: v for k, v in shorthand.items() if SHORTHAND[k] == group}
        obj = given[group]
        if obj is None:
            obj = cls(**keys)
        else:
            check_instance(group, obj, cls, f"(bvi_lib.{cls.__name__})")
            if keys:
                both = ", ".join(f"{k}=" for k in keys)
                raise TypeError(f"{caller}() got both {group}= and {both}: {both} is a field of {cls.__name__}; "
                                f"give it in {group}={cls.__name__}(...) or as a keyword, not both")
        out.append(obj)
    return tuple(out)
