"""Every parameter set the thesis states (or that had to be recovered).

Bridges
-------
- :func:`table_2_1_bridge`: Table 2.1 (Chapter 2) -- E = 32 GPa, I = 0.1014 m^4,
  A = 0.76 m^2, rho = 2700 kg/m^3 (m = 2052 kg/m), spans 18 m,
  P = 3.113e6 N, Mo = 1.058e6 N m; :func:`table_2_3_bridge`: Table 2.3.
- :func:`chapter3_bridge`: Section 3.4.2 -- 18 + 18 m, EI = 3.245e9 N m^2,
  m = 2052 kg/m, zeta = 0.02, self-weight.
- :func:`chapter4_bridge`: Section 4.4.2 -- 30 + 30 m, EI_g = 5.6e9 N m^2,
  m = 1920 kg/m, P = 8.0e6 N, Mo = 8.8e6 N m, f'c = 4.14e7 Pa, EI_e (Eq. 4.17).

Vehicles
--------
- :func:`half_car`: the 4-DOF half car of Chapters 2-4 (Marchesiello [22]),
  with the recovered centre-of-gravity distances ``s1``, ``s2``;
- :func:`table_4_2_quarter_car`: the quarter cars of Table 4.2.

Ritz basis sizes
----------------
The thesis never states how many admissible functions it used.  With the
basis of :mod:`bvi_lib.model.admissible`, 16 functions reproduce Table 2.2's
"present study" columns to the printed digits and 12 functions reproduce
Table 3.1's "proposed method" column and Table 4.1 to within 0.05 %:
:data:`RITZ_FUNCTIONS` records these choices.

Units SI; signs as in :mod:`bvi_lib.model.bridge` and :mod:`bvi_lib.model.vehicles`.
"""
from __future__ import annotations

from ...model.bridge import Bridge, Prestress
from ...infra.checks import check_bool, check_int, check_real
from ...model.rigidity import effective_rigidity
from ...infra.data_tables import read_table
from ...model.vehicles import HalfCar, QuarterCar

E_T21, I_T21, A_T21, RHO_T21 = 32e9, 0.1014, 0.76, 2700.0
P_T21, MO_T21 = 3.113e6, 1.058e6
EI_CH3, M_CH3 = 3.245e9, 2052.0
#: Chapter 4 bridge (Section 4.4): gross flexural rigidity EI_g, N m^2.
EI_G_CH4 = 5.6e9
#: Chapter 4 bridge: mass per unit length, kg/m.
M_CH4 = 1920.0
#: Chapter 4 bridge: the practical prestress force P (100 % level), N.
P_CH4 = 8.0e6
#: Chapter 4 bridge: the prestress moment Mo = P e at the 100 % level, N m.
MO_CH4 = 8.8e6
#: Chapter 4 bridge: the concrete strength fc of the effective-rigidity law (bvi_lib.model.rigidity), Pa.
FC_CH4 = 4.14e7

#: Admissible functions that reproduce each chapter's Ritz frequencies.
RITZ_FUNCTIONS = {"Table 2.2": 16, "Table 3.1": 12, "Table 4.1": 12}


def _percent(name, value) -> float:
    """A percentage of the practical value, as a factor (finite, >= 0)."""
    return check_real(name, value, lo=0.0) / 100


def table_2_1_bridge(n_spans: int = 2, prestress_pct: float = 100.0, eccentricity_pct: float = 100.0,
                     zeta: float = 0.02, **kw) -> Bridge:
    """Table 2.1 bridge with `n_spans` spans of 18 m.

    `prestress_pct` and `eccentricity_pct` are P and e in percent of their
    practical values (Sections 2.4.3.2-2.4.3.3; Chapter 4 uses the same
    percentages, :func:`chapter4_bridge`).
    """
    ps = Prestress(P=P_T21, Mo=MO_T21).scaled(_percent("prestress_pct", prestress_pct),
                                              _percent("eccentricity_pct", eccentricity_pct))
    return Bridge(spans=[18.0] * check_int("n_spans", n_spans, 1, 20), EI=E_T21 * I_T21, m=RHO_T21 * A_T21,
                  zeta=zeta, prestress=ps, **kw)


def table_2_3_bridge(spans: str = "18+18", prestress_pct: float = 100.0, eccentricity_pct: float = 100.0,
                     zeta: float = 0.02, **kw) -> Bridge:
    """One of the three two-span bridges of Table 2.3 ("11+11", "18+18", "30+30").

    E = 32 GPa (Table 2.1) with the tabulated I, m, P and Mo; `prestress_pct`
    and `eccentricity_pct` as in :func:`table_2_1_bridge`.
    """
    rows = [r for r in read_table("table_2_3_bridges") if r["spans"] == spans]
    if not rows:
        raise ValueError(f"unknown Table 2.3 bridge {spans!r}; valid: 11+11, 18+18, 30+30")
    r = rows[0]
    L = float(spans.split("+")[0])
    ps = Prestress(P=r["P_kN"] * 1e3, Mo=r["Mo_kNm"] * 1e3).scaled(_percent("prestress_pct", prestress_pct),
                                                                    _percent("eccentricity_pct", eccentricity_pct))
    return Bridge(spans=[L, L], EI=E_T21 * r["I_m4"], m=float(r["m_kg_per_m"]), zeta=zeta,
                  prestress=ps, **kw)


def chapter3_bridge(settlement=None, **kw) -> Bridge:
    """Section 3.4.2 bridge (no prestress, self-weight on)."""
    kw.setdefault("gravity", True)
    kw.setdefault("zeta", 0.02)
    return Bridge(spans=[18.0, 18.0], EI=EI_CH3, m=M_CH3, settlement=settlement or {}, **kw)


def chapter4_bridge(prestress_pct: float = 100.0, effective: bool = True, **kw) -> Bridge:
    """Section 4.4.2 bridge at a percentage of the practical prestress.

    ``effective=True`` uses EI_e of Eq. (4.17) at that prestress
    (thesis convention for N/f'c, see :mod:`bvi_lib.model.rigidity`).
    """
    frac = check_real("prestress_pct [% of practical]", prestress_pct, 0.0, 200.0) / 100.0
    effective = check_bool("effective", effective)
    P = P_CH4 * frac
    EI = effective_rigidity(EI_G_CH4, P, FC_CH4) if effective else EI_G_CH4
    kw.setdefault("gravity", True)
    kw.setdefault("zeta", 0.02)
    return Bridge(spans=[30.0, 30.0], EI=EI, m=M_CH4, prestress=Prestress(P=P, Mo=MO_CH4 * frac), **kw)


#: Centre-of-gravity distances of the thesis half-car (m), which the thesis
#: never prints.  Evidence, in two steps:
#:
#: 1. Ratio.  The no-settlement row of Table 3.2 brackets the front tire force
#:    between 2.956e4 and 3.144e4 N and the rear between 5.841e4 and 6.307e4 N;
#:    the mid-ranges (3.050e4, 6.074e4 N) add up to the vehicle weight
#:    (9.124e4 vs 9.123e4 N), so they estimate the static axle loads of
#:    Eq. (2.19), giving s2/(s1+s2) = (3.050e4/g - m_f)/m_c = 0.330: the centre
#:    of gravity at one third of the wheelbase from the rear axle, s1 = 2 s2.
#: 2. Wheelbase.  Not recoverable from static loads.  Simulating the three
#:    settlement cases of Table 3.2 (30 m/s, dt = 1e-4 s, 12 Ritz functions)
#:    for wheelbases 3-8 m and ratios 0.62-0.70, the 21 cells are matched best
#:    at s1 + s2 = 4.8 m with s1/(s1+s2) = 2/3: mean relative error 1.8 %,
#:    largest 5.7 % (:func:`bvi_lib.studies.thesis.fit_half_car_geometry`).
#:
#: Table 3.2 therefore is not an independent check of this model; Table 2.4
#: (Chapter 2) is.  See data/README.md.
THESIS_S1 = 3.2
#: The other centre-of-gravity distance of the thesis half-car (m), s2 = s1 / 2: see :data:`THESIS_S1`.
THESIS_S2 = 1.6


def half_car(s1: float | None = None, s2: float | None = None) -> HalfCar:
    """The half car of Chapters 2-4 (after Marchesiello [22]).

    The thesis prints every parameter except ``s1`` and ``s2``; see
    :data:`THESIS_S1`, :data:`THESIS_S2` for the values used and their
    evidence.
    """
    return HalfCar(mc=8500.0, Ic=4.5e4, mf=300.0, mr=500.0, ks1=1.16e5, ks2=3.73e5,
                   kt1=7.85e5, kt2=1.57e6, cs1=2.5e4, cs2=3.5e4, ct1=100.0, ct2=200.0,
                   s1=THESIS_S1 if s1 is None else s1, s2=THESIS_S2 if s2 is None else s2)


#: Axial restraint of Abaqus's "Nlgeom on" runs of Table 3.1 (never stated), a FIT.
#: Geometric nonlinearity raises every mode by about the same amount, growing
#: with the square of the settlement: an axial tension T.  The membrane
#: tension of the settled shape between axially restrained ends with EA =
#: 32 GPa x 0.76 m^2 (:func:`bvi_lib.settlement_membrane_tension`) has that
#: growth, but the Abaqus shifts are 2.2-3.1 x its; one factor on it, fitted
#: by least squares to the relative errors of the 20 Nlgeom-on cells
#: (:func:`bvi_lib.studies.thesis.fit_nlgeom_restraint`: 2.636, largest error 0.03 %;
#: with the plain membrane tension 0.18 %), is used, rounded.  Table 3.1's
#: Nlgeom-on column is therefore not an independent check.
THESIS_NLGEOM_FACTOR = 2.64

#: Chapter 2 settings the thesis states (Section 2.4.3): 10 modes, dt = 5e-5 s,
#: 1 % iteration tolerance, smooth road.  Not stated: the damping ratio.
#: None is used (zeta = 0), decided by Table 2.4 (the sensitivity of notebook
#: 01): with zeta = 0 and the camber of Eq. (2.10) 23 of its 24 cells are
#: within 15 % (largest error 16.2 %; 24/24, largest 11.3 %, with the exact
#: camber), with Chapters 3-4's 0.02 two 10 m/s cells are 17-19 % low.
CH2_DT = 5e-5
#: Chapter 2's damping ratio (not stated by the thesis): 0, see :data:`CH2_DT`.
CH2_ZETA = 0.0

#: Hours the thesis's Matlab program took for one Chapter 3 crossing at each time step (Section 3.4.3.1, Fig. 3.10).
THESIS_HOURS = {1e-3: 0.5, 1e-4: 3.0, 1e-5: 22.0}

#: Chapter 3 (Section 3.4.3): point A, mid first span (m from the left end).
CH3_POINT_A = 9.0
#: Chapter 3 (Section 3.4.3): point B, mid second span (m from the left end).
CH3_POINT_B = 27.0
#: Chapter 3 (Section 3.4.3): the settlement, 0.2 % of L (m, downward positive).
CH3_SETTLEMENT = 0.072
SETTLEMENT_SUPPORT = {"No": None, "Left": 0, "Center": 1}

#: Chapter 4.  The half-car speed of Section 4.4.3 is not stated; 20 m/s is used.
CH4_HALF_CAR_SPEED = 20.0
CH4_LEVELS = (60, 80, 100)


def table_4_2_quarter_car(case: int):
    """Quarter vehicle of Table 4.2 (mass and stiffness only, no damper)."""
    case = check_int("case (Table 4.2)", case, 1, 8)
    rows = [r for r in read_table("table_4_2_quarter_cars") if r["case"] == case]
    if not rows:
        raise ValueError(f"Table 4.2 has cases 1-8, got {case!r}")
    return QuarterCar(mv=float(rows[0]["mv_kg"]), kv=float(rows[0]["kv_N_per_m"]), cv=0.0)
