"""Exercises of the chapter notebooks: a check per exercise that says *right* or
*not yet*, names a recognised mistake, and gives hints one step at a time.

Each ``check_<chapter>_<k>(answer)`` computes its reference with ``bvi_lib``
by an independent route where one exists (e.g. the finite-element modes for
a closed form the student derives), compares, and returns a :class:`Verdict`
that shows one line: the word *right* (green, ✔) or *not yet* (orange, ✘).

- ``answer=None`` (the stub in the notebooks) says "no answer yet" and shows
  no hint, so a stored notebook shows every exercise unanswered.
- A wrong answer names the mistake when it recognises one -- a wrong sign, a
  unit (mm for m, rad/s for Hz, kN for N, km/h for m/s), a factor of 2 -- and
  otherwise says only "too high" or "too low" and roughly by how much; then it
  gives the next hint of the exercise's :attr:`Exercise.hints` (the first after
  the first wrong attempt, the second after the second, ...).  A right answer
  starts the hints of that exercise afresh; :func:`reset` starts all afresh.
- Answers are normalised: numbers may be numpy scalars, one-element arrays or
  lists, or numeric strings; words are trimmed and compared without case.
  An answer that is no number (or no allowed word) raises ``TypeError``
  (``ValueError``) naming the parameter.

Worked solutions are in ``notebooks/solutions.ipynb``.  Units SI, as
everywhere in :mod:`bvi_lib`.
"""
from __future__ import annotations

import html
from dataclasses import dataclass

import numpy as np

from ..model.bridge import G
from ..model.modal import modal_analysis
from ..model.road import RoadProfile
from ..model.statics import settlement_deflection
from ..studies.thesis.params import EI_G_CH4, chapter3_bridge, chapter4_bridge, half_car, table_2_1_bridge, table_4_2_quarter_car
from ..studies.thesis.studies import chapter2_crossing, chapter3_crossing

#: The colour and symbol of each status (the word is always shown too).
STATUS_STYLE = {"right": ("#1a7f37", "✔"), "not yet": ("#b35900", "✘"), "no answer yet": ("#57606a", "…")}


@dataclass(frozen=True)
class Verdict:
    """Outcome of a check.

    Attributes
    ----------
    ok : bool
        The answer is right.
    status : {"right", "not yet", "no answer yet"}
    message : str
        What follows the status word (diagnosis, hint).
    """

    ok: bool
    status: str
    message: str

    def __post_init__(self):
        if self.status not in STATUS_STYLE:
            raise ValueError(f"status must be one of {list(STATUS_STYLE)}, got {self.status!r}")

    def __str__(self) -> str:
        symbol = STATUS_STYLE[self.status][1]
        return f"{symbol} {self.status}: {self.message}" if self.message else f"{symbol} {self.status}"

    __repr__ = __str__

    def _repr_html_(self) -> str:
        colour, symbol = STATUS_STYLE[self.status]
        word = f'<b style="color:{colour}">{symbol} {self.status}</b>'
        return f"<span>{word}: {html.escape(self.message)}</span>" if self.message else f"<span>{word}</span>"

    def __bool__(self) -> bool:
        return self.ok


@dataclass(frozen=True)
class Exercise:
    """An exercise's name and its hints, in the order they are given."""

    name: str
    hints: tuple


_attempts: dict = {}          # exercise name -> wrong attempts since the last right one


def reset(name: str | None = None) -> None:
    """Start the hints afresh: of exercise `name` (e.g. ``"2.1"``) or of all."""
    if name is None:
        _attempts.clear()
    else:
        _attempts.pop(name, None)


def _unanswered() -> Verdict:
    return Verdict(False, "no answer yet", "replace None by your answer and run the cell again")


def _right(ex: Exercise, text: str) -> Verdict:
    reset(ex.name)
    return Verdict(True, "right", text)


def _not_yet(ex: Exercise, diagnosis: str) -> Verdict:
    n = _attempts.get(ex.name, 0) + 1
    _attempts[ex.name] = n
    k = min(n, len(ex.hints))
    more = " (that is the last hint; the worked solution is in solutions.ipynb)" if n >= len(ex.hints) else ""
    return Verdict(False, "not yet", f"{diagnosis} Hint {k} of {len(ex.hints)}: {ex.hints[k - 1]}{more}")


def as_number(answer, name: str = "answer") -> float:
    """`answer` as a finite float: a number, numpy scalar, one-element array or list, or numeric string.

    Raises
    ------
    TypeError
        If it is no number (or a bool, or has more than one element).
    ValueError
        If it is NaN or infinite.
    """
    value = answer
    if isinstance(value, str):
        value = value.strip()
    elif not isinstance(value, (bool, np.bool_)):
        arr = np.asarray(value, dtype=object) if not np.isscalar(value) else None
        if arr is not None:
            if arr.size != 1:
                raise TypeError(f"{name} must be one number, got {arr.size} values {answer!r:.80}")
            value = arr.reshape(-1)[0]
            if isinstance(value, np.generic):
                value = value.item()
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be a number, got {answer!r}")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number, got {answer!r}") from None
    if not np.isfinite(out):
        raise ValueError(f"{name} must be finite, got {answer!r}")
    return out


def as_word(answer, options, name: str = "answer") -> str:
    """`answer` trimmed and in lower case, if it is one of `options`; else ``ValueError`` naming them."""
    value = answer
    if not isinstance(value, str):
        arr = np.asarray(value, dtype=object)
        if arr.size == 1:
            value = arr.reshape(-1)[0]
    if not isinstance(value, (str, np.str_)):
        raise TypeError(f"{name} must be one of {list(options)} (a string), got {answer!r}")
    word = str(value).strip().lower()
    if word not in options:
        raise ValueError(f"{name} must be one of {list(options)}, got {answer!r}")
    return word


#: Unit mistakes by the unit the answer is asked in: (factor on the reference, what it means).
UNIT_MISTAKES = {
    "m": [(1e3, "this looks like millimetres; the answer is asked in metres")],
    "Hz": [(2 * np.pi, "this looks like rad/s (an angular frequency); the answer is asked in Hz, f = omega / (2 pi)")],
    "N": [(1e-3, "this looks like kN; the answer is asked in N")],
    "m/s": [(3.6, "this looks like km/h; the answer is asked in m/s")],
}


def diagnose(answer: float, reference: float, tol: float, unit: str = "", mistakes=()) -> str | None:
    """Name the mistake that turns `reference` into `answer` (within `tol`), if it is a common one.

    Tried, in this order: the exercise's own `mistakes` (pairs of a value and what it means),
    then sign, unit (:data:`UNIT_MISTAKES` of `unit`) and factor-of-2 errors and their
    combinations with a wrong sign.  None if none fits.
    """
    for value, meaning in mistakes:
        if abs(answer - value) <= tol * abs(value):
            return meaning
    sign = [(1.0, ""), (-1.0, "the sign is wrong")]
    factors = [(f, m) for f, m in UNIT_MISTAKES.get(unit, [])] + [
        (2.0, "this is twice the right value (a factor of 2 too many)"),
        (0.5, "this is half the right value (a factor of 2 missing)")]
    for s, s_text in sign[1:]:
        if abs(answer - s * reference) <= tol * abs(reference):
            return s_text + " (the size is right)"
    for f, f_text in factors:
        for s, s_text in sign:
            if abs(answer - s * f * reference) <= tol * abs(f * reference):
                return f_text + (f", and {s_text}" if s_text else "")
    return None


def _compare(ex: Exercise, answer, reference: float, tol: float, unit: str, mistakes=()) -> Verdict:
    if answer is None:
        return _unanswered()
    a = as_number(answer)
    shown = f"{a:.5g} {unit}".strip()
    if abs(a - reference) <= tol * abs(reference):
        return _right(ex, f"{shown} (reference {reference:.5g} {unit}".strip() + f", within {100 * tol:g} %)")
    found = diagnose(a, reference, tol, unit, mistakes)
    if found is None:
        off = abs(a / reference - 1) if reference != 0 else np.inf
        side = "too high" if a > reference else "too low"
        size = "by less than 5 %" if off < 0.05 else "by 5 to 30 %" if off < 0.3 else "by more than 30 %"
        found = f"{side}, {size}"
    return _not_yet(ex, f"{shown}: {found}" + ("" if found.endswith(("?", ".")) else "."))


# ---------------------------------------------------------------- Chapter 2

EX_2_1 = Exercise("2.1", (
    "the span is simply supported, so the first mode is a half sine, w = sin(pi x / L) sin(omega t).",
    "put it into EI w'''' + P w'' + m w_tt = 0 (P > 0 in compression): "
    "EI (pi/L)^4 - P (pi/L)^2 - m omega^2 = 0.",
    "solve for omega, then f = omega / (2 pi); with P_cr = pi^2 EI / L^2 it reads "
    "f = (pi / (2 L^2)) sqrt(EI / m) sqrt(1 - P / P_cr).",
))


def check_2_1(f1_hz) -> Verdict:
    """First natural frequency (Hz) of one 18 m simply supported span of Table 2.1 under P = 3113 kN.

    Reference: the finite-element modes (``modal_analysis(..., "fe")``), not the closed form the
    student derives, so the check tests the derivation.
    """
    b = table_2_1_bridge(1)
    ref = float(modal_analysis(b, 1, "fe").frequencies_hz[0])
    no_p = np.pi / (2 * b.length ** 2) * np.sqrt(b.EI / b.m)
    return _compare(EX_2_1, f1_hz, ref, 0.005, "Hz",
                    mistakes=[(no_p, "this is the frequency without the axial force P; what does compression do?"),
                              (2 * np.pi * no_p, "this is omega without the axial force, in rad/s")])


EX_2_2 = Exercise("2.2", (
    "the impact factor comes out of a simulation; no closed form picks the speed.",
    "thesis.chapter2_crossing(thesis.table_2_1_bridge(2), v).IF is the impact factor (%) at mid first span "
    "for the speed v (m/s).",
    "compute it for every speed of the grid and take the speed of the largest one.",
))


def check_2_2(speed, speeds=(5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0)) -> Verdict:
    """The speed (m/s, on the grid `speeds`) that maximises the impact factor at mid first span
    of the two-span Table 2.1 bridge (thesis half car, Chapter 2 settings)."""
    if speed is None:
        return _unanswered()
    v = as_number(speed, "speed")
    IF = {s: chapter2_crossing(table_2_1_bridge(2), s).IF for s in speeds}
    best = max(IF, key=IF.get)
    if v == best:
        return _right(EX_2_2, f"{best:g} m/s gives the largest impact factor, {IF[best]:.2f} %")
    if v not in IF:
        kmh = [s for s in speeds if abs(v - 3.6 * s) <= 1e-6 * v]
        if kmh:
            return _not_yet(EX_2_2, f"{v:g} is {kmh[0]:g} m/s in km/h; the answer is asked in m/s.")
        return _not_yet(EX_2_2, f"{v:g} m/s is not on the grid {list(speeds)}.")
    return _not_yet(EX_2_2, f"at {v:g} m/s the impact factor is {IF[v]:.2f} %; another speed of the grid gives more.")


EX_2_3 = Exercise("2.3", (
    "write down the initial moment Mo = P e of both cases (P and e as percentages of the Table 2.1 values).",
    "simulate both: thesis.chapter2_crossing(thesis.table_2_1_bridge(2, prestress_pct=..., eccentricity_pct=...), "
    "20.0).a_max, and divide.",
))


def check_2_3(ratio) -> Verdict:
    """Ratio of the maximum body acceleration with (150 % P, 66.7 % e) to that with (100 % P, 100 % e), 20 m/s."""
    a1 = chapter2_crossing(table_2_1_bridge(2, prestress_pct=150.0, eccentricity_pct=200.0 / 3.0), 20.0).a_max
    a0 = chapter2_crossing(table_2_1_bridge(2), 20.0).a_max
    return _compare(EX_2_3, ratio, a1 / a0, 0.02, "",
                    mistakes=[(1.5, "1.5 scales with the force P alone; what does the camber depend on?"),
                              (1 / 1.5, "this scales with the eccentricity alone; what does the camber depend on?")])


# ---------------------------------------------------------------- Chapter 3

EX_3_1 = Exercise("3.1", (
    "up is positive, so the settled centre support sits at w = -0.072 m; with no load, each span bends into a cubic.",
    "no moment at the pinned end, w''(0) = 0, removes the x^2 term: w = a x/L + b (x/L)^3.",
    "w(L) = -0.072 m and, by symmetry, w'(L) = 0 give a and b; evaluate at x = 9 m.",
))


def check_3_1(w_mid_m) -> Verdict:
    """Deflection (m, up +) at mid first span (9 m) of the 18 + 18 m continuous bridge whose centre
    support settles 0.072 m (no load): the settled shape w_os of Eq. (3.10)."""
    ref = float(settlement_deflection(chapter3_bridge(settlement={1: 0.072}), [9.0])[0])
    return _compare(EX_3_1, w_mid_m, ref, 0.005, "m",
                    mistakes=[(-0.036, "this is the straight line between the supports; the deck is continuous over "
                                       "the centre support, so its slope there is zero")])


EX_3_2 = Exercise("3.2", (
    "the settled deck has a dip over the centre support; think of what a car does when it drives through a dip.",
    "compare thesis.chapter3_crossing('Center').F_rear_most with thesis.chapter3_crossing('No').F_rear_most "
    "(negative is compression).",
))


def check_3_2(prediction) -> Verdict:
    """Does a centre-support settlement make the most compressive rear tire force larger or smaller
    in magnitude than with no settlement (30 m/s, smooth road)?  Answer "larger" or "smaller"
    (trimmed, any case)."""
    if prediction is None:
        return _unanswered()
    word = as_word(prediction, ("larger", "smaller"), "prediction")
    c, n = chapter3_crossing("Center").F_rear_most, chapter3_crossing("No").F_rear_most
    truth = "larger" if abs(c) > abs(n) else "smaller"
    if word == truth:
        return _right(EX_3_2, f"most compressive rear force {c / 1e4:.3f}e4 N with the centre settled, "
                              f"{n / 1e4:.3f}e4 N without")
    return _not_yet(EX_3_2, f"it is not {word}.")


EX_3_3 = Exercise("3.3", (
    "Eq. (3.22): the profile is a sum of harmonics whose amplitudes go with sqrt(G_d(n0)); the same seed gives the "
    "same phases.",
    "ISO 8608: Class A has G_d(n0) = 16e-6 m^3, Class C 256e-6 m^3.",
))


def check_3_3(ratio) -> Verdict:
    """RMS of a Class C road profile over the RMS of a Class A profile with the same seed (36 m)."""
    a, c = RoadProfile("A", 36.0, seed=7), RoadProfile("C", 36.0, seed=7)
    x = np.linspace(0.0, 36.0, 3601)
    ref = float(np.sqrt(np.mean(c(x) ** 2)) / np.sqrt(np.mean(a(x) ** 2)))
    return _compare(EX_3_3, ratio, ref, 0.01, "",
                    mistakes=[(16.0, "16 is the ratio of the spectral densities G_d; the amplitudes go with its square root")])


EX_3_4 = Exercise("3.4", (
    "at rest on a level road the car is in equilibrium: the two tyre forces carry the weight of the body and the wheels.",
    "take moments about the front axle: the body's weight m_c g acts s1 behind it, and the rear wheel's weight m_r g "
    "sits on the rear tyre.",
    "Eq. (2.19): F_r = (m_r + m_c s1 / (s1 + s2)) g; thesis.half_car() has the values.",
))


def check_3_4(force_n) -> Verdict:
    """Static force (N, magnitude) of the rear tyre of the thesis half car on a level road (Eq. 2.19)."""
    car = half_car()
    front, rear = (float(f) for f in car.static_axle_loads)
    return _compare(EX_3_4, force_n, rear, 0.005, "N",
                    mistakes=[(front, "this is the front tyre's force; the centre of gravity is nearer the rear axle"),
                              (rear / G, "this is a mass in kg; multiply by g for the force")])


# ---------------------------------------------------------------- Chapter 4

EX_4_1 = Exercise("4.1", (
    "Eq. (4.17) gives the effective rigidity as a factor on the gross rigidity EI_g.",
    "the force at 60 % is N = 0.6 x 8.0e6 N, and f'c = 4.14e7 Pa; use them as the thesis forms Eq. (4.17).",
    "(EI)_e / EI_g = 1 + 1.75 N / f'c.",
))


def check_4_1(ratio) -> Verdict:
    """EI_e / EI_g of the Chapter 4 bridge at 60 % prestress, Eq. (4.17)."""
    ref = chapter4_bridge(60.0).EI / EI_G_CH4
    return _compare(EX_4_1, ratio, ref, 0.002, "",
                    mistakes=[(chapter4_bridge(100.0).EI / EI_G_CH4, "this is the value at 100 % prestress"),
                              (ref - 1.0, "this is the increase alone; the ratio includes the 1")])


EX_4_2 = Exercise("4.2", (
    "the quarter car of Table 4.2 is a single mass m_v on a spring k_v (thesis.table_4_2_quarter_car(3) has both).",
    "omega = sqrt(k_v / m_v) is an angular frequency, in rad/s.",
))


def check_4_2(f_hz) -> Verdict:
    """Natural frequency (Hz) of the Table 4.2 quarter car of case 3."""
    return _compare(EX_4_2, f_hz, table_4_2_quarter_car(3).frequency_hz, 0.002, "Hz")


EX_4_3 = Exercise("4.3", (
    "D compares the spectra at 60 % and 100 % prestress: the larger D, the better the car sees the loss.",
    "qc.detectability(10.0) has shape (n_cases, n_classes); take the column of class 'A' and find its largest entry.",
))


def check_4_3(case, qc) -> Verdict:
    """The Table 4.2 case with the largest detectability D (60 % vs 100 %) at 10 m/s on a Class A road,
    from the quarter-car Monte Carlo `qc` (:class:`~bvi_lib.studies.thesis.studies.QuarterCarSpectra`)."""
    if case is None:
        return _unanswered()
    k = as_number(case, "case")
    D = qc.detectability(10.0)[:, list(qc.classes).index("A")]
    cases = [int(c) for c in qc.cases]
    best = cases[int(np.argmax(D))]
    if k != int(k) or int(k) not in cases:
        return _not_yet(EX_4_3, f"{case!r} is not one of the cases {cases}.")
    if int(k) == best:
        q = table_4_2_quarter_car(best)
        return _right(EX_4_3, f"case {best} (m_v {q.mv:g} kg, f_v {q.frequency_hz:.2f} Hz), D = {D.max():.2f}")
    return _not_yet(EX_4_3, f"case {int(k)} has D = {D[cases.index(int(k))]:.2f}; another case has a larger D.")
