"""The bridge: a multi-span Euler-Bernoulli beam with eccentric prestress,
self-weight and support settlement (thesis Sections 2.3.1, 3.3.1, 4.3.1).

Units and signs
---------------
SI units throughout (m, N, kg, s).  ``x`` runs along the bridge from the
left end support (x = 0).  Vertical displacement ``w`` is **upward
positive**, as in the thesis.  Supports are numbered ``0 .. n_spans`` from
the left.  A settlement is given in metres **downward** (a positive
settlement lowers the support, i.e. prescribes ``w = -settlement``).

The prestress is an axial force ``P`` (compression positive, N) together
with the end moment ``Mo`` (N m) it produces through its eccentricity,
``Mo = P * e``.  A positive ``Mo`` (tendon below the centroid) produces an
upward camber: it acts as a hogging moment ``M = -Mo`` at the beam ends
(sagging bending moment ``M = EI w''`` positive).  A negative ``P`` is an
axial tension; it is allowed (membrane stiffening studies), a compressive
``P`` at or beyond the buckling load is not.

Continuous and simply supported bridges
---------------------------------------
``continuous=True`` is one beam continuous over the interior supports (the
thesis's continuous bridges).  ``continuous=False`` hinges the beam over the
piers: every span is then an independent simply supported member (thesis
Section 3.4.3.4), each with its own prestress ``P`` and end moments ``Mo``.
Each independent beam is called a *segment* here.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping

import numpy as np

from . import fe
from ..infra.checks import check_bool, check_instance, check_int, check_number, check_real

#: Gravitational acceleration used throughout (m/s^2).  The thesis never
#: states its value; 9.81 is the conventional engineering choice.
G = 9.81

#: Angular distortion (settlement / adjacent span) beyond which a warning is
#: given: AASHTO LRFD (10.5.2.2) tolerates 0.004 for continuous spans and
#: 0.008 for simple spans.  Beyond :data:`MAX_DISTORTION` the small-deflection
#: beam theory of the model no longer applies and the value is refused.
DISTORTION_LIMIT = {True: 0.004, False: 0.008}
MAX_DISTORTION = 0.05

#: Fraction of the buckling load above which a warning is given (the
#: amplification 1/(1 - P/P_cr) of the camber exceeds 10).
NEAR_BUCKLING = 0.9

#: Longest span accepted (m); the longest concrete girder spans are ~300 m.
MAX_SPAN = 1000.0


@dataclass(frozen=True)
class Prestress:
    """Eccentric prestress: axial force and end moment.

    Parameters
    ----------
    P : float
        Axial force in N, compression positive (thesis ``P``).
    Mo : float, optional
        End moment in N m produced by the eccentric tendon (thesis ``M_o``);
        positive gives upward camber.
    e : float, optional
        Eccentricity in m (tendon below the centroid positive).  Give either
        ``Mo`` or ``e``; ``Mo = P * e``.
    """

    P: float = 0.0
    Mo: float | None = None
    e: float | None = None

    def __post_init__(self):
        P = check_real("P [N] (compression positive)", self.P)
        if self.Mo is not None:
            check_real("Mo [N m]", self.Mo)
        if self.e is not None:
            e = check_real("e [m]", self.e)
            if abs(e) > 10.0:
                raise ValueError(f"e [m] (tendon eccentricity) must satisfy |e| <= 10 m, got {self.e!r}")
        if self.Mo is not None and self.e is not None:
            if not np.isclose(float(self.Mo), P * float(self.e), rtol=1e-9, atol=1e-9):
                raise ValueError("give either Mo or e (Mo = P*e), not two inconsistent values")
        if self.e is not None:
            e = float(self.e)
            object.__setattr__(self, "e", e)
            object.__setattr__(self, "Mo", P * e)
        Mo = 0.0 if self.Mo is None else float(self.Mo)
        object.__setattr__(self, "P", P)
        object.__setattr__(self, "Mo", Mo)
        if self.e is None and P != 0.0:
            object.__setattr__(self, "e", Mo / P)

    def scaled(self, P_factor: float = 1.0, e_factor: float = 1.0) -> "Prestress":
        """Prestress with ``P`` multiplied by `P_factor` and ``e`` by `e_factor`.

        Used for the thesis's "percentage of practical prestress" studies
        (Sections 2.4.3.2-2.4.3.3, where 60 % is ``P_factor = 0.6``): scaling
        the force at constant eccentricity scales ``Mo`` at the same rate.
        Both factors must be finite and >= 0.
        """
        P_factor = check_number("P_factor", P_factor, positive=False)
        e_factor = check_number("e_factor", e_factor, positive=False)
        P = self.P * P_factor
        if self.P != 0.0:
            return Prestress(P=P, Mo=self.Mo * P_factor * e_factor)
        return Prestress(P=P, Mo=self.Mo * e_factor)


@dataclass(frozen=True)
class Segment:
    """One independent beam of the bridge (the whole bridge when continuous).

    Attributes
    ----------
    x0, x1 : float
        Ends of the segment (m, global coordinate).
    supports : ndarray, shape (n_supports,)
        Global x of every support on the segment, ends included, ascending.
    support_ids : tuple of int
        Bridge support numbers of those supports.
    """

    x0: float
    x1: float
    supports: np.ndarray = field(repr=False)
    support_ids: tuple

    @property
    def length(self) -> float:
        return self.x1 - self.x0


@dataclass(frozen=True)
class Bridge:
    """A prestressed multi-span beam bridge.

    Parameters
    ----------
    spans : sequence of float
        Span lengths in m, left to right (the thesis uses 1-3 spans).
    EI : float
        Flexural rigidity in N m^2.  For Chapter 4 pass the effective
        rigidity, see :func:`bvi_lib.effective_rigidity`.
    m : float
        Mass per unit length in kg/m (thesis ``m-bar``).
    zeta : float
        Modal damping ratio, the same for every mode (thesis ``zeta_i``).
    prestress : Prestress, optional
        Axial force and end moment; none by default.
    settlement : mapping {support number: metres downward}, optional
        Settled supports, numbered ``0 .. n_spans`` from the left.
    gravity : bool
        Include the self-weight ``m g`` in the initial deflection
        (Chapters 3 and 4).  The dynamic response is always measured from
        the static equilibrium, as in the thesis.
    continuous : bool
        Continuous over the piers (True) or simply supported spans (False).
    """

    spans: tuple
    EI: float
    m: float
    zeta: float = 0.0
    prestress: Prestress = field(default_factory=Prestress)
    settlement: Mapping[int, float] = field(default_factory=dict)
    gravity: bool = False
    continuous: bool = True

    def __post_init__(self):
        raw = self.spans
        if isinstance(raw, (str, bytes, dict)) or raw is None:
            raise TypeError(f"spans must be a sequence of span lengths in m, got {raw!r:.60}")
        raw = list(raw) if np.ndim(raw) else [raw]
        if not raw:
            raise ValueError("spans must be a non-empty sequence of span lengths in m")
        spans = [check_real(f"spans[{i}] [m]", s, 0.0, MAX_SPAN, lo_open=True) for i, s in enumerate(raw)]
        if len(spans) > 20:
            raise ValueError(f"spans: at most 20 spans are supported, got {len(spans)}")
        object.__setattr__(self, "spans", tuple(spans))
        object.__setattr__(self, "EI", check_number("EI [N m^2]", self.EI))
        object.__setattr__(self, "m", check_number("m [kg/m]", self.m))
        zeta = check_real("zeta", self.zeta, 0.0, 1.0, hi_open=True)
        if zeta > 0.2:
            warnings.warn(f"zeta = {zeta:g} is far above the 0.01-0.05 of bridges", UserWarning, stacklevel=3)
        object.__setattr__(self, "zeta", zeta)
        ps = self.prestress
        if ps is None:
            ps = Prestress()
        check_instance("prestress", ps, Prestress, "(bvi_lib.Prestress, or None)")
        object.__setattr__(self, "prestress", ps)
        object.__setattr__(self, "gravity", check_bool("gravity", self.gravity))
        object.__setattr__(self, "continuous", check_bool("continuous", self.continuous))
        object.__setattr__(self, "settlement", self._checked_settlement(spans))
        if ps.P > 0.0:
            P_cr = self.buckling_load
            if ps.P >= P_cr:
                raise ValueError(
                    f"prestress P = {ps.P:.6g} N is at or beyond the buckling load "
                    f"P_cr = {P_cr:.6g} N of this bridge; P must satisfy P < P_cr"
                )
            if ps.P > NEAR_BUCKLING * P_cr:
                warnings.warn(f"prestress P = {ps.P:.6g} N is {100 * ps.P / P_cr:.4g} % of the buckling load "
                              f"P_cr = {P_cr:.6g} N: deflections are amplified {1 / (1 - ps.P / P_cr):.3g}x",
                              UserWarning, stacklevel=3)

    def _checked_settlement(self, spans) -> dict:
        """Settlements by support number, checked against the support count and the
        angular-distortion limits (warning beyond the code limit, error beyond
        :data:`MAX_DISTORTION`)."""
        raw = self.settlement
        if raw is None:
            return {}
        if not isinstance(raw, Mapping):
            raise TypeError(f"settlement must be a mapping {{support number: metres downward}}, got {raw!r:.60}")
        n_sup = len(spans) + 1
        clean = {}
        for k, v in raw.items():
            k = check_int("settlement support number", k, 0, n_sup - 1)
            clean[k] = check_real(f"settlement of support {k} [m]", v)
        for k, v in clean.items():
            adjacent = [spans[i] for i in (k - 1, k) if 0 <= i < len(spans)]
            distortion = abs(v) / min(adjacent)
            if distortion > MAX_DISTORTION:
                raise ValueError(f"settlement of support {k} [m] must satisfy |s| <= {MAX_DISTORTION:g} x the "
                                 f"adjacent span ({MAX_DISTORTION * min(adjacent):.3g} m) for the beam model; "
                                 f"got {v!r}")
            limit = DISTORTION_LIMIT[self.continuous]
            if distortion > limit * (1 + 1e-9):
                warnings.warn(f"settlement of support {k}: angular distortion {distortion:.4g} exceeds the "
                              f"AASHTO limit {limit:g} for {'continuous' if self.continuous else 'simple'} spans",
                              UserWarning, stacklevel=4)
        return clean

    # --- geometry -----------------------------------------------------------
    @property
    def n_spans(self) -> int:
        return len(self.spans)

    @property
    def length(self) -> float:
        """Total length in m."""
        return float(sum(self.spans))

    @property
    def supports(self) -> np.ndarray:
        """x of the supports 0..n_spans, shape (n_spans + 1,)."""
        return np.concatenate([[0.0], np.cumsum(self.spans)])

    @property
    def P(self) -> float:
        return self.prestress.P

    @property
    def Mo(self) -> float:
        return self.prestress.Mo

    @cached_property
    def segments(self) -> tuple:
        """The independent beams, tuple of :class:`Segment`."""
        xs = self.supports
        if self.continuous:
            return (Segment(0.0, float(xs[-1]), xs.copy(), tuple(range(len(xs)))),)
        return tuple(
            Segment(float(xs[i]), float(xs[i + 1]), xs[i:i + 2].copy(), (i, i + 1))
            for i in range(self.n_spans)
        )

    def support_displacement(self, support: int) -> float:
        """Prescribed displacement of a support (m, upward positive)."""
        return -self.settlement.get(support, 0.0)

    @cached_property
    def buckling_load(self) -> float:
        """Smallest compressive axial force that buckles the bridge (N).

        Computed from the finite-element eigenproblem ``K v = P K_G1 v``
        (Hermite cubics, 40 elements per span; converged to < 1e-6).
        """
        return fe.buckling_load(self)

    def with_(self, **changes) -> "Bridge":
        """Copy with some fields changed (``bridge.with_(prestress=...)``)."""
        return dataclasses.replace(self, **changes)
