"""Vehicle models (thesis Eqs. 2.17-2.19, 3.18-3.20, 4.18-4.20, Fig. 4.16;
verification vehicles of Refs. [6] and [21]).

Every vehicle reduces to a :class:`VehicleSystem`: mass, damping and
stiffness matrices on its own degrees of freedom and a list of *axles*.
Axle ``k`` sits ``offsets[k]`` metres behind the front axle and touches the
road through a contact spring ``kc[k]`` and dashpot ``cc[k]`` attached to the
vehicle point ``a[k] @ Z``.  The contact force on the bridge (thesis
``F_t``, Eq. 2.19) is::

    F_k = kc_k (a_k.Z - u_k) + cc_k (a_k.Z' - u_k') - Ws_k

where ``u_k`` is the road elevation under the axle (initial deflection +
roughness + dynamic deflection) and ``Ws_k`` the static axle load.  The
contact springs are included in ``K`` (as the tire stiffness is in the
thesis's ``K_v``).

Signs and units
---------------
SI units.  ``Z`` is measured from the static equilibrium on a flat rigid
road, upward positive; the body pitch ``theta_c`` of the half-car and the
rigid bar is positive nose-down (the front suspension point moves by
``z_c - s1 theta_c``, the rear by ``z_c + s2 theta_c``), which is what the
thesis's ``K_v``, ``C_v`` of Eq. (2.18) imply.  Contact forces are forces on
the bridge, upward positive: a tire pressing on the deck gives a negative
force, as in Table 3.2.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bridge import G
from ..infra.checks import check_number


@dataclass(frozen=True)
class VehicleSystem:
    """Matrices and axles of one vehicle.

    Attributes
    ----------
    M, C, K : ndarray, shape (n_dof, n_dof)
        Mass, damping and stiffness (contact springs included in K, C).
    a : ndarray, shape (n_axles, n_dof)
        Contact attachment vectors.
    offsets : ndarray, shape (n_axles,)
        Distance of each axle behind the front axle (m); ``offsets[0] == 0``.
    kc, cc, Ws : ndarray, shape (n_axles,)
        Contact stiffness (N/m), damping (N s/m) and static axle load (N, > 0).
    body : int or None
        DOF whose acceleration is "the vehicle acceleration" (body heave).
    dof_names : tuple of str
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    a: np.ndarray
    offsets: np.ndarray
    kc: np.ndarray
    cc: np.ndarray
    Ws: np.ndarray
    body: int | None
    dof_names: tuple

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    @property
    def n_axles(self) -> int:
        return self.offsets.size

    @property
    def length(self) -> float:
        """Front-to-rear axle distance (m)."""
        return float(self.offsets.max())


def _contact_matrices(a, kc, cc):
    K = sum(k * np.outer(ai, ai) for ai, k in zip(a, kc))
    C = sum(c * np.outer(ai, ai) for ai, c in zip(a, cc))
    return K, C


@dataclass(frozen=True)
class MovingForce:
    """A constant downward force ``P`` (N) moving without interaction."""

    P: float

    def __post_init__(self):
        object.__setattr__(self, "P", check_number("P [N] (downward force)", self.P))

    def system(self) -> VehicleSystem:
        z = np.zeros((0, 0))
        return VehicleSystem(z, z, z, np.zeros((1, 0)), np.zeros(1), np.zeros(1), np.zeros(1),
                             np.array([self.P]), None, ())


@dataclass(frozen=True)
class QuarterCar:
    """Sprung mass ``mv`` (kg) on a spring ``kv`` (N/m) and dashpot ``cv``
    (N s/m) in contact with the road (Green & Cebon, Ref. [6]; Fig. 4.16,
    Table 4.2).  One DOF: the mass's vertical displacement."""

    mv: float
    kv: float
    cv: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "mv", check_number("mv [kg]", self.mv))
        object.__setattr__(self, "kv", check_number("kv [N/m]", self.kv))
        object.__setattr__(self, "cv", check_number("cv", self.cv, positive=False))

    @property
    def frequency_hz(self) -> float:
        """Natural frequency on a rigid road, ``sqrt(kv/mv)/(2 pi)``."""
        return float(np.sqrt(self.kv / self.mv) / (2 * np.pi))

    def system(self) -> VehicleSystem:
        a = np.array([[1.0]])
        K, C = _contact_matrices(a, [self.kv], [self.cv])
        return VehicleSystem(np.array([[self.mv]]), C, K, a, np.zeros(1), np.array([self.kv]),
                             np.array([self.cv]), np.array([self.mv * G]), 0, ("z",))


@dataclass(frozen=True)
class RigidBar:
    """Rigid bar (mass ``Mv``, pitch inertia ``Iv``) on two spring-dashpot
    units ``kv``, ``cv`` a distance ``d`` apart, massless wheels (Ref. [21]).
    DOFs: heave ``z`` at the centre, pitch ``theta`` (nose-down positive)."""

    Mv: float
    Iv: float
    kv: float
    cv: float
    d: float

    def __post_init__(self):
        for name in ("Mv", "Iv", "kv", "d"):
            object.__setattr__(self, name, check_number(name, getattr(self, name)))
        object.__setattr__(self, "cv", check_number("cv", self.cv, positive=False))

    def system(self) -> VehicleSystem:
        h = self.d / 2
        a = np.array([[1.0, -h], [1.0, h]])
        kc, cc = np.full(2, self.kv), np.full(2, self.cv)
        K, C = _contact_matrices(a, kc, cc)
        return VehicleSystem(np.diag([self.Mv, self.Iv]), C, K, a, np.array([0.0, self.d]), kc, cc,
                             np.full(2, self.Mv * G / 2), 0, ("z", "theta"))


@dataclass(frozen=True)
class HalfCar:
    """The thesis's 4-DOF half-vehicle (Eqs. 2.17-2.18, Fig. 2.2).

    DOFs ``(z_c, theta_c, z_f, z_r)``.  ``mc``, ``Ic``: half body mass and
    pitch inertia; ``mf``, ``mr``: front/rear wheel masses; ``ks*``, ``cs*``:
    suspensions; ``kt*``, ``ct*``: tires; ``s1``, ``s2``: distances of the
    centre of gravity from the front and rear axles (m).
    """

    mc: float
    Ic: float
    mf: float
    mr: float
    ks1: float
    ks2: float
    kt1: float
    kt2: float
    cs1: float
    cs2: float
    ct1: float
    ct2: float
    s1: float
    s2: float

    def __post_init__(self):
        for name in ("mc", "Ic", "mf", "mr", "ks1", "ks2", "kt1", "kt2", "s1", "s2"):
            object.__setattr__(self, name, check_number(name, getattr(self, name)))
        for name in ("cs1", "cs2", "ct1", "ct2"):
            object.__setattr__(self, name, check_number(name, getattr(self, name), positive=False))

    @property
    def static_axle_loads(self) -> np.ndarray:
        """``(m_f + m_c s2/(s1+s2)) g`` and ``(m_r + m_c s1/(s1+s2)) g`` (N), Eq. 2.19."""
        s = self.s1 + self.s2
        return np.array([(self.mf + self.mc * self.s2 / s) * G, (self.mr + self.mc * self.s1 / s) * G])

    def system(self) -> VehicleSystem:
        s1, s2 = self.s1, self.s2

        def susp(k1, k2):
            return np.array([
                [k1 + k2, s2 * k2 - s1 * k1, -k1, -k2],
                [s2 * k2 - s1 * k1, s1**2 * k1 + s2**2 * k2, s1 * k1, -s2 * k2],
                [-k1, s1 * k1, k1, 0.0],
                [-k2, -s2 * k2, 0.0, k2]])

        a = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
        kc, cc = np.array([self.kt1, self.kt2]), np.array([self.ct1, self.ct2])
        Kt, Ct = _contact_matrices(a, kc, cc)
        return VehicleSystem(np.diag([self.mc, self.Ic, self.mf, self.mr]),
                             susp(self.cs1, self.cs2) + Ct, susp(self.ks1, self.ks2) + Kt,
                             a, np.array([0.0, s1 + s2]), kc, cc, self.static_axle_loads, 0,
                             ("z_c", "theta_c", "z_f", "z_r"))


def as_systems(vehicles) -> list:
    """Vehicle or list of vehicles -> list of :class:`VehicleSystem`."""
    if isinstance(vehicles, (list, tuple)):
        vs = list(vehicles)
    else:
        vs = [vehicles]
    if not vs:
        raise ValueError("vehicles: at least one vehicle is needed")
    out = []
    for i, v in enumerate(vs):
        if isinstance(v, type):
            raise TypeError(f"vehicles[{i}]: got the class {v.__name__}, not a vehicle; create one, "
                            f"e.g. {v.__name__}(...) or bvi_lib.studies.thesis.half_car()")
        if not callable(getattr(v, "system", None)):
            raise TypeError(f"vehicles[{i}] is not a vehicle: {v!r:.60} "
                            "(use MovingForce, QuarterCar, HalfCar, RigidBar)")
        out.append(v.system())
    return out
