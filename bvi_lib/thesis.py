"""The thesis's parameter sets and the reproduction of its frequency tables.

Bridges
-------
- :func:`table_2_1_bridge`: Table 2.1 (Chapter 2) -- E = 32 GPa, I = 0.1014 m^4,
  A = 0.76 m^2, rho = 2700 kg/m^3 (m = 2052 kg/m), spans 18 m,
  P = 3.113e6 N, Mo = 1.058e6 N m.
- :func:`chapter3_bridge`: Section 3.4.2 -- 18 + 18 m, EI = 3.245e9 N m^2,
  m = 2052 kg/m, zeta = 0.02, self-weight.
- :func:`chapter4_bridge`: Section 4.4.2 -- 30 + 30 m, EI_g = 5.6e9 N m^2,
  m = 1920 kg/m, P = 8.0e6 N, Mo = 8.8e6 N m, f'c = 4.14e7 Pa, EI_e (Eq. 4.17).

Ritz basis sizes
----------------
The thesis never states how many admissible functions it used.  With the
basis of :mod:`bvi_lib.admissible`, 16 functions reproduce Table 2.2's
"present study" columns to the printed digits and 12 functions reproduce
Table 3.1's "proposed method" column and Table 4.1 to within 0.05 %:
:data:`RITZ_FUNCTIONS` records these choices.

Tolerances (relative) used by :func:`frequency_table`
-----------------------------------------------------
- exact / Abaqus columns against ``method="fe"``: 0.1 % (the printed digits
  of the thesis carry 0.05 % at 6.10 Hz);
- the thesis's own Ritz columns against ``method="ritz"``: 1 % for modes
  1-6 and 3 % for modes 7-10 (the Ritz frequencies of the symmetric modes
  depend strongly on the unstated basis size; see the admissible module).
"""
from __future__ import annotations

import numpy as np

from .bridge import Bridge, Prestress
from .checks import check_bool, check_int, check_real
from .modal import modal_analysis
from .rigidity import effective_rigidity
from .statics import settlement_membrane_tension
from .tables import read_table

E_T21, I_T21, A_T21, RHO_T21 = 32e9, 0.1014, 0.76, 2700.0
P_T21, MO_T21 = 3.113e6, 1.058e6
EI_CH3, M_CH3 = 3.245e9, 2052.0
EI_G_CH4, M_CH4, P_CH4, MO_CH4, FC_CH4 = 5.6e9, 1920.0, 8.0e6, 8.8e6, 4.14e7

#: Admissible functions that reproduce each chapter's Ritz frequencies.
RITZ_FUNCTIONS = {"Table 2.2": 16, "Table 3.1": 12, "Table 4.1": 12}

TOL_EXACT = 1e-3


def tol_ritz(mode: int) -> float:
    """1 % for modes 1-6, 3 % for modes 7-10 (the issue's acceptance)."""
    return 0.01 if mode <= 6 else 0.03


def table_2_1_bridge(n_spans: int = 2, force: float = 1.0, eccentricity: float = 1.0,
                     zeta: float = 0.02, **kw) -> Bridge:
    """Table 2.1 bridge with `n_spans` spans of 18 m.

    `force` and `eccentricity` scale P and e (Sections 2.4.3.2-2.4.3.3).
    """
    ps = Prestress(P=P_T21, Mo=MO_T21).scaled(force, eccentricity)
    return Bridge(spans=[18.0] * check_int("n_spans", n_spans, 1, 20), EI=E_T21 * I_T21, m=RHO_T21 * A_T21,
                  zeta=zeta, prestress=ps, **kw)


def table_2_3_bridge(spans: str = "18+18", force: float = 1.0, eccentricity: float = 1.0,
                     zeta: float = 0.02, **kw) -> Bridge:
    """One of the three two-span bridges of Table 2.3 ("11+11", "18+18", "30+30").

    E = 32 GPa (Table 2.1) with the tabulated I, m, P and Mo; `force` and
    `eccentricity` scale P and e as in :func:`table_2_1_bridge`.
    """
    rows = [r for r in read_table("table_2_3_bridges") if r["spans"] == spans]
    if not rows:
        raise ValueError(f"unknown Table 2.3 bridge {spans!r}; valid: 11+11, 18+18, 30+30")
    r = rows[0]
    L = float(spans.split("+")[0])
    ps = Prestress(P=r["P_kN"] * 1e3, Mo=r["Mo_kNm"] * 1e3).scaled(force, eccentricity)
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
    (thesis convention for N/f'c, see :mod:`bvi_lib.rigidity`).
    """
    frac = check_real("prestress_pct [% of practical]", prestress_pct, 0.0, 200.0) / 100.0
    effective = check_bool("effective", effective)
    P = P_CH4 * frac
    EI = effective_rigidity(EI_G_CH4, P, FC_CH4) if effective else EI_G_CH4
    kw.setdefault("gravity", True)
    kw.setdefault("zeta", 0.02)
    return Bridge(spans=[30.0, 30.0], EI=EI, m=M_CH4, prestress=Prestress(P=P, Mo=MO_CH4 * frac), **kw)


# ----------------------------------------------------------------------
_REF19_NOTE = ("Ref. [19]'s frequencies are a uniform 1.0132 x the exact ones on every mode "
               "(EI/m 2.7 % above Table 2.1's; m = 2000 kg/m instead of 2052 would give 1.0129): "
               "a different beam, not reproducible from Table 2.1")


def _nlgeom_note(T, T_abaqus):
    return (f"Nlgeom on: Abaqus shifts every mode by about the same amount, the signature of an axial "
            f"tension T = 4 pi sqrt(m EI) df = {T_abaqus / 1e3:.0f} kN; the membrane tension of the settled "
            f"shape with EA = 32 GPa x 0.76 m^2 and restrained ends is {T / 1e3:.0f} kN (used here). "
            f"The Abaqus model's axial restraint and EA are not stated")


def _column_spec(name: str, row: dict):
    """(bridge, method, n_functions, tolerance, note) reproducing one table cell."""
    mode = row["mode"]
    if name == "Table 2.2":
        n_sp = 1 if row["beam"] == "single-span" else 2
        bridge = table_2_1_bridge(n_sp, force=row["P_kN"] / 3113.0)
        if row["column"] == "present study":
            return bridge, "ritz", RITZ_FUNCTIONS[name], tol_ritz(mode), ""
        note = _REF19_NOTE if row["column"] == "Ref. [19]" else ""
        return bridge, "fe", None, TOL_EXACT, note
    if name == "Table 3.1":
        if row["column"] == "proposed method":
            return chapter3_bridge(), "ritz", RITZ_FUNCTIONS[name], tol_ritz(mode), ""
        pct = float(row["settlement_pct_L"])
        bridge = chapter3_bridge(settlement={1: pct / 100.0 * 36.0} if pct else None)
        if row["nlgeom"] == "on" and pct > 0:
            T = settlement_membrane_tension(bridge, E_T21 * A_T21)
            return bridge.with_(prestress=Prestress(P=-T)), "fe", None, TOL_EXACT, ("nlgeom", T)
        return bridge, "fe", None, TOL_EXACT, ""
    if name == "Table 4.1":
        bridge = chapter4_bridge(row["prestress_pct"], effective=row["rigidity"] == "EI_e")
        return bridge, "ritz", RITZ_FUNCTIONS[name], tol_ritz(mode), ""
    raise ValueError(f"unknown frequency table {name!r}; known: Table 2.2, Table 3.1, Table 4.1")


_FILES = {"Table 2.2": "table_2_2_frequencies", "Table 3.1": "table_3_1_frequencies",
          "Table 4.1": "table_4_1_frequencies"}


def frequency_table(name: str) -> list:
    """Every cell of a thesis frequency table with its reproduction.

    Parameters
    ----------
    name : {"Table 2.2", "Table 3.1", "Table 4.1"}

    Returns
    -------
    list of dict
        The CSV row plus ``reproduced`` (Hz), ``method``, ``n_functions``,
        ``tolerance`` (relative), ``within`` and ``note``.
    """
    if name not in _FILES:
        raise ValueError(f"unknown frequency table {name!r}; known: {sorted(_FILES)}")
    rows = read_table(_FILES[name])
    cache, out = {}, []
    for row in rows:
        bridge, method, nf, tol, note = _column_spec(name, row)
        key = (repr(bridge), method, nf)
        if key not in cache:
            cache[key] = modal_analysis(bridge, 10, method, n_functions=nf).frequencies_hz
        f = cache[key][row["mode"] - 1]
        within = abs(f - row["f_hz"]) <= tol * abs(row["f_hz"])
        if isinstance(note, tuple):               # Table 3.1, Nlgeom on
            df = row["f_hz"] - _abaqus_off(rows, row)
            T_ab = 4 * np.pi * np.sqrt(bridge.m * bridge.EI) * df
            note = _nlgeom_note(note[1], T_ab)
        out.append(dict(row, reproduced=float(f), method=method, n_functions=nf,
                        tolerance=tol, within=bool(within), note=note if not within else ""))
    return out


def _abaqus_off(rows, row):
    """The Nlgeom-off Abaqus value of the same mode (Table 3.1)."""
    for r in rows:
        if r["column"] == "Abaqus" and r["nlgeom"] == "off" and r["mode"] == row["mode"] \
                and r["settlement_pct_L"] == row["settlement_pct_L"]:
            return r["f_hz"]
    raise KeyError(row)


def describe(row: dict, name: str) -> str:
    """A readable ``item`` label for a frequency-table row."""
    if name == "Table 2.2":
        return f"{row['beam']}, P = {row['P_kN']} kN, mode {row['mode']}, {row['column']} [Hz]"
    if name == "Table 3.1":
        if row["column"] == "proposed method":
            return f"mode {row['mode']}, proposed method [Hz]"
        return (f"mode {row['mode']}, Abaqus, settlement {row['settlement_pct_L']} % of L, "
                f"Nlgeom {row['nlgeom']} [Hz]")
    return f"mode {row['mode']}, {row['rigidity']}, {row['prestress_pct']} % prestress [Hz]"


# ----------------------------------------------------------------------
#: Table 3.2 (p. 64): vehicle acceleration (m/s^2) min/max/RMS and tire forces
#: (1e4 N) front min/max, rear min/max, as printed ("min" is the smaller
#: magnitude of a negative force).
TABLE_3_2 = {"No": (-0.294, 0.316, 0.179, -2.956, -3.144, -5.841, -6.307),
             "Left": (-0.787, 0.660, 0.409, -2.789, -3.343, -5.494, -6.551),
             "Center": (-1.103, 1.102, 0.573, -2.549, -3.340, -5.243, -6.929)}
TABLE_3_2_COLUMNS = ("acceleration min [m/s^2]", "acceleration max [m/s^2]", "acceleration RMS [m/s^2]",
                     "front tire force min [1e4 N]", "front tire force max [1e4 N]",
                     "rear tire force min [1e4 N]", "rear tire force max [1e4 N]")
_SETTLEMENT_MODES = {"No": None, "Left": {0: 0.072}, "Center": {1: 0.072}}


def table_3_2_cells(car=None, speed: float = 30.0, dt: float = 1e-4, modes_cache=None) -> dict:
    """Reproduce the 7 cells of each Table 3.2 row with `car` (default thesis half-car).

    Returns {settlement mode: tuple of 7 floats in the units of TABLE_3_2}.
    """
    from .metrics import rms
    from .simulate import simulate
    from .vehicles import HalfCar

    car = car or HalfCar.thesis()
    cache = {} if modes_cache is None else modes_cache
    out = {}
    for name, settle in _SETTLEMENT_MODES.items():
        bridge = chapter3_bridge(settlement=settle)
        key = repr(bridge)
        if key not in cache:
            cache[key] = modal_analysis(bridge, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 3.1"])
        r = simulate(bridge, car, speed, dt=dt, modes=cache[key])
        a, F = r.vehicle_acceleration, r.contact_forces / 1e4
        out[name] = (float(a.min()), float(a.max()), rms(a), float(F[:, 0].max()), float(F[:, 0].min()),
                     float(F[:, 1].max()), float(F[:, 1].min()))
    return out


def fit_half_car_geometry(wheelbases, ratios, dt: float = 1e-4) -> list:
    """Mean and largest relative error against Table 3.2 for each geometry.

    Returns a list of (mean_error, max_error, wheelbase, s1/(s1+s2)), best first.
    """
    from .vehicles import HalfCar

    cache, rows = {}, []
    for wb in wheelbases:
        for ratio in ratios:
            car = HalfCar.thesis(s1=ratio * wb, s2=(1 - ratio) * wb)
            cells = table_3_2_cells(car, dt=dt, modes_cache=cache)
            e = [abs(cells[k][i] / TABLE_3_2[k][i] - 1) for k in TABLE_3_2 for i in range(7)]
            rows.append((float(np.mean(e)), float(np.max(e)), float(wb), float(ratio)))
    return sorted(rows)


#: Chapter 2 settings the thesis states (Section 2.4.3): 10 modes, dt = 5e-5 s,
#: 1 % iteration tolerance, smooth road.  Not stated: the damping ratio;
#: 0.02 is used, the value of Chapters 3 and 4.
CH2_DT, CH2_ZETA = 5e-5, 0.02


def table_2_4_cells(zeta: float = CH2_ZETA, initial: str = "modal", dt: float = CH2_DT,
                    n_modes: int = 10) -> list:
    """Every cell of Table 2.4 with its reproduction (max |body acceleration|).

    Table 2.1 bridge, thesis half-car, convoys of 1-3 vehicles 10 m apart.
    Returns the CSV rows plus ``reproduced`` (m/s^2).
    """
    from .simulate import simulate
    from .vehicles import HalfCar

    bridge = table_2_1_bridge(2, zeta=zeta)
    modes = modal_analysis(bridge, n_modes, "ritz", n_functions=RITZ_FUNCTIONS["Table 2.2"])
    car = HalfCar.thesis()
    rows = read_table("table_2_4_max_acceleration")
    runs = {}
    for r in rows:
        key = (r["speed_m_s"], r["n_vehicles"])
        if key not in runs:
            res = simulate(bridge, [car] * r["n_vehicles"], float(r["speed_m_s"]), dt=dt, modes=modes,
                           gap=10.0, initial=initial)
            runs[key] = [float(np.abs(res.acceleration_of(i)).max()) for i in range(r["n_vehicles"])]
        r["reproduced"] = runs[key][r["vehicle"] - 1]
    return rows


# ----------------------------------------------------------------------
#: Chapter 3 (Section 3.4.3): points A and B (mid spans), settlement 0.2 % of L.
CH3_POINT_A, CH3_POINT_B, CH3_SETTLEMENT = 9.0, 27.0, 0.072
SETTLEMENT_SUPPORT = {"No": None, "Left": 0, "Center": 1}


def chapter3_crossing(mode: str = "No", speed: float = 30.0, road=None, dt: float = 1e-4,
                      continuous: bool = True, settlement: float = CH3_SETTLEMENT, x_if=None,
                      keep: bool = False, modes_cache: dict | None = None, car=None) -> dict:
    """One Chapter 3 crossing and its summary.

    Parameters
    ----------
    mode : {"No", "Left", "Center"}
        Settlement mode (Fig. 3.7): none, left support, centre support.
    road : None or RoadProfile or class letter
    continuous : bool
        False: two simply supported spans (Section 3.4.3.4).
    x_if : array_like, optional
        Where to compute the impact factor distribution (default every metre
        from 1 to 35 m except the centre support).
    keep : bool
        Also return decimated time histories.

    Returns
    -------
    dict: IF_A, IF_B, IF_x (impact factors, %), a_min, a_max, a_rms,
    F_front_min/max, F_rear_min/max (N); with keep: t, x_front, wA, wB, a,
    F_front, F_rear (every 10th step).
    """
    from .metrics import rms
    from .simulate import simulate
    from .vehicles import HalfCar

    if mode not in SETTLEMENT_SUPPORT:
        raise ValueError(f"mode must be one of {sorted(SETTLEMENT_SUPPORT)}, got {mode!r}")
    sup = SETTLEMENT_SUPPORT[mode]
    bridge = chapter3_bridge(settlement=None if sup is None else {sup: settlement}, continuous=continuous)
    cache = {} if modes_cache is None else modes_cache
    key = repr(bridge)
    if key not in cache:
        cache[key] = modal_analysis(bridge, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 3.1"])
    res = simulate(bridge, car or HalfCar.thesis(), speed, dt=dt, modes=cache[key], road=road)
    x_if = np.setdiff1d(np.arange(1.0, 36.0), [18.0]) if x_if is None else np.asarray(x_if, dtype=float)
    IF = res.impact_factor(np.concatenate([[CH3_POINT_A, CH3_POINT_B], x_if]))
    a, F = res.vehicle_acceleration, res.contact_forces
    out = {"IF_A": float(IF[0]), "IF_B": float(IF[1]), "IF_x": IF[2:], "x_if": x_if,
           "a_min": float(a.min()), "a_max": float(a.max()), "a_rms": rms(a),
           "F_front_min": float(F[:, 0].max()), "F_front_max": float(F[:, 0].min()),
           "F_rear_min": float(F[:, 1].max()), "F_rear_max": float(F[:, 1].min())}
    if keep:
        s = slice(None, None, 10)
        out.update(t=res.time[s], x_front=res.positions[s, 0], wA=res.bridge_displacement(CH3_POINT_A)[s],
                   wB=res.bridge_displacement(CH3_POINT_B)[s], a=a[s], F_front=F[s, 0], F_rear=F[s, 1])
    return out


def roughness_monte_carlo(seeds, classes=("A", "B", "C"), modes=("No", "Left", "Center"),
                          speeds=(30.0, 40.0), dt: float = 1e-4, settlement: float = CH3_SETTLEMENT,
                          progress=None) -> dict:
    """Impact factors at A and B over many roughness realizations.

    Returns arrays ``IF_A``, ``IF_B`` of shape (n_classes, n_modes, n_speeds,
    n_seeds) plus the axes ``seeds``, ``classes``, ``modes``, ``speeds``.
    """
    from .road import RoadProfile
    from .sweep import sweep

    seeds, classes, modes, speeds = list(seeds), list(classes), list(modes), list(speeds)
    cache = {}
    IF_A = np.zeros((len(classes), len(modes), len(speeds), len(seeds)))
    IF_B = np.zeros_like(IF_A)
    rows = sweep(lambda seed, ci, mi, si: chapter3_crossing(modes[mi], speeds[si], RoadProfile(classes[ci], 36.0, seed=seed),
                                                             dt=dt, settlement=settlement, x_if=[], modes_cache=cache),
                 {"seed": seeds, "ci": range(len(classes)), "mi": range(len(modes)), "si": range(len(speeds))},
                 progress=progress, desc="roughness Monte Carlo")
    for r in rows:
        k = seeds.index(r["seed"])
        IF_A[r["ci"], r["mi"], r["si"], k] = r["result"]["IF_A"]
        IF_B[r["ci"], r["mi"], r["si"], k] = r["result"]["IF_B"]
    return {"IF_A": IF_A, "IF_B": IF_B, "seeds": np.array(seeds), "classes": np.array(classes),
            "modes": np.array(modes), "speeds": np.array(speeds)}


# ----------------------------------------------------------------------
#: Chapter 4.  The half-car speed of Section 4.4.3 is not stated; 20 m/s is used.
CH4_HALF_CAR_SPEED = 20.0
CH4_LEVELS = (60, 80, 100)


def table_4_2_quarter_car(case: int):
    """Quarter vehicle of Table 4.2 (mass and stiffness only, no damper)."""
    from .vehicles import QuarterCar

    case = check_int("case (Table 4.2)", case, 1, 8)
    rows = [r for r in read_table("table_4_2_quarter_cars") if r["case"] == case]
    if not rows:
        raise ValueError(f"Table 4.2 has cases 1-8, got {case!r}")
    return QuarterCar(mv=float(rows[0]["mv_kg"]), kv=float(rows[0]["kv_N_per_m"]), cv=0.0)


def quarter_car_spectra(seeds, cases=range(1, 9), speeds=(10.0, 30.0), classes=("A", "B", "C"),
                        levels=CH4_LEVELS, dt: float = 1e-4, fmax: float = 20.0, progress=None) -> dict:
    """Amplitude spectra of the quarter-car accelerations of Section 4.4.4
    over many roughness realizations.

    By linearity (tested in tests/test_simulate.py) the acceleration on a
    rough road is the smooth-road acceleration (initial deflection + weight)
    plus ``s_c`` times the response to the class A roughness alone, with
    ``s_c = 1, 2, 4`` for A, B, C (same phases).  So each (case, speed,
    level, seed) costs one roughness-only run instead of three.

    Returns
    -------
    dict with, for each speed index i: ``f{i}`` (n_f,) Hz and ``S{i}`` of
    shape (n_cases, n_classes, n_levels, n_seeds, n_f) amplitudes (m/s^2),
    ``smooth{i}`` (n_cases, n_levels, n_f) smooth-road spectra; and the axes.
    """
    from .metrics import amplitude_spectrum
    from .road import ISO_CLASSES, RoadProfile
    from .simulate import simulate
    from .sweep import sweep

    seeds, cases, speeds, classes, levels = (list(a) for a in (seeds, cases, speeds, classes, levels))
    scale = [np.sqrt(ISO_CLASSES[c] / ISO_CLASSES["A"]) for c in classes]
    bridges = {lv: chapter4_bridge(lv) for lv in levels}
    modes = {lv: modal_analysis(b, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 4.1"]) for lv, b in bridges.items()}
    cars = {c: table_4_2_quarter_car(c) for c in cases}
    out = {"seeds": np.array(seeds), "cases": np.array(cases), "speeds": np.array(speeds),
           "classes": np.array(classes), "levels": np.array(levels)}
    for i, v in enumerate(speeds):
        smooth = {}
        for c in cases:
            for lv in levels:
                smooth[(c, lv)] = simulate(bridges[lv], cars[c], v, dt=dt, modes=modes[lv]).vehicle_acceleration
        f, _ = amplitude_spectrum(next(iter(smooth.values())), dt)
        keep = f <= fmax
        S = np.zeros((len(cases), len(classes), len(levels), len(seeds), keep.sum()))
        rows = sweep(lambda seed, ci, li: simulate(bridges[levels[li]], cars[cases[ci]], v, dt=dt, modes=modes[levels[li]],
                                                   road=RoadProfile("A", 60.0, seed=seed), initial="none",
                                                   weight=False).vehicle_acceleration,
                     {"seed": seeds, "ci": range(len(cases)), "li": range(len(levels))}, progress=progress,
                     desc=f"quarter cars, {v:g} m/s")
        for r in rows:
            a0 = smooth[(cases[r["ci"]], levels[r["li"]])]
            for k, s in enumerate(scale):
                S[r["ci"], k, r["li"], seeds.index(r["seed"])] = amplitude_spectrum(a0 + s * r["result"], dt)[1][keep]
        out[f"f{i}"] = f[keep]
        out[f"S{i}"] = S
        out[f"smooth{i}"] = np.array([[amplitude_spectrum(smooth[(c, lv)], dt)[1][keep] for lv in levels] for c in cases])
    return out


def detectability(S: np.ndarray, lo: int = 0, hi: int = -1) -> np.ndarray:
    """Detectability index of prestress loss from acceleration spectra.

    ``D = |mu_hi - mu_lo| / sigma``: the distance between the mean spectra at
    two prestress levels (default the lowest and highest), relative to the
    root-mean-square scatter of single spectra about their level's mean over
    the roughness realizations (Euclidean norms over frequency).  D > 2 means
    a single drive separates the two levels against the road noise.

    Parameters
    ----------
    S : ndarray, shape (..., n_levels, n_seeds, n_f)

    Returns
    -------
    ndarray, shape (...)
    """
    S = np.asarray(S, dtype=float)
    a, b = S[..., lo, :, :], S[..., hi, :, :]
    mu_a, mu_b = a.mean(axis=-2), b.mean(axis=-2)
    sep = np.linalg.norm(mu_b - mu_a, axis=-1)
    var = 0.5 * (np.mean(np.sum((a - mu_a[..., None, :]) ** 2, axis=-1), axis=-1)
                 + np.mean(np.sum((b - mu_b[..., None, :]) ** 2, axis=-1), axis=-1))
    return sep / np.sqrt(var)
