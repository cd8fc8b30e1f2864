"""Exercise checks (bvi_lib.present.exercises): the worked answer is 'right', a wrong one 'not yet' with the mistake
named where it is a common one (sign, unit, factor of 2) and one hint at a time; no answer shows no hint.
The right and wrong values come from closed forms derived by hand here (the checks use the FE modes /
beam theory / the solver), never from the checks themselves."""
import numpy as np
import pytest

from bvi_lib import exercises as ex
from bvi_lib import thesis


@pytest.fixture(autouse=True)
def _fresh_hints():
    ex.reset()
    yield
    ex.reset()


def _closed_form_f1():
    """Eq. (2.x) by hand: f1 = pi / (2 L^2) sqrt(EI / m) sqrt(1 - P / P_cr), P_cr = pi^2 EI / L^2."""
    b = thesis.table_2_1_bridge(1)
    P_cr = np.pi ** 2 * b.EI / b.length ** 2
    return np.pi / (2 * b.length ** 2) * np.sqrt(b.EI / b.m) * np.sqrt(1 - b.P / P_cr)


#: Settled shape by hand: w(xi) = -D (3/2 xi - 1/2 xi^3), at mid span -11/16 D (D = 0.072 m).
W_MID = -11 / 16 * 0.072


def _rear_tyre_force():
    """Moments about the front axle of the thesis half car (mc = 8500 kg, mr = 500 kg, s1 = 3.2 m, s2 = 1.6 m)."""
    mc, mr, s1, s2, g = 8500.0, 500.0, 3.2, 1.6, 9.81
    return (mc * s1 / (s1 + s2) + mr) * g


def _quarter_car_omega():
    q = thesis.table_4_2_quarter_car(3)
    return np.sqrt(q.kv / q.mv)          # rad/s


@pytest.mark.parametrize("check, right, wrong", [
    (ex.check_2_1, _closed_form_f1(), 6.3),                     # closed form with P vs FE modes
    (ex.check_3_1, W_MID, -0.06),                               # cubic settled shape by hand vs beam theory
    (ex.check_3_3, 4.0, 3.0),                                   # sqrt(256 / 16)
    (ex.check_3_4, _rear_tyre_force(), 50e3),                   # moment balance vs Eq. (2.19) in HalfCar
    (ex.check_4_1, 1 + 1.75 * 0.6 * 8.0e6 / 4.14e7, 1.25),      # Eq. (4.17) by hand
    (ex.check_4_2, _quarter_car_omega() / (2 * np.pi), 3.0),
])
@pytest.mark.slow
def test_closed_form_checks(check, right, wrong):
    v = check(right)
    assert v.ok and v.status == "right" and str(v).startswith("✔ right")
    v = check(wrong)
    assert not v.ok and v.status == "not yet" and "Hint 1 of" in str(v)
    assert ("too high" in str(v)) or ("too low" in str(v))
    v = check(None)
    assert not v.ok and v.status == "no answer yet" and "Hint" not in str(v)


@pytest.mark.parametrize("check, answer, word", [
    (ex.check_3_1, -W_MID, "sign"),                              # up positive: +49.5 mm is a sign error
    (ex.check_3_4, -_rear_tyre_force(), "sign"),
    (ex.check_3_1, 1e3 * W_MID, "millimetres"),                  # mm for m
    (ex.check_3_4, _rear_tyre_force() / 1e3, "kN"),              # kN for N
    (ex.check_4_2, _quarter_car_omega(), "rad/s"),               # omega for f
    (ex.check_2_1, 2 * np.pi * _closed_form_f1(), "rad/s"),
    (ex.check_3_3, 8.0, "twice"),                                # factor of 2
    (ex.check_3_3, 2.0, "half"),
    (ex.check_3_1, 0.5 * W_MID, "half"),
    (ex.check_3_1, -1e3 * W_MID, "millimetres; the answer is asked in metres, and the sign is wrong"),
])
def test_common_mistakes_are_named(check, answer, word):
    v = check(answer)
    assert not v.ok and word in str(v), str(v)
    assert "%" not in str(v).split("Hint")[0]          # named, not a percentage


def test_hints_come_one_step_at_a_time():
    """First wrong attempt: hint 1 only; second: hint 2; past the last the last stays; a right answer restarts."""
    n = len(ex.EX_3_1.hints)
    first = str(ex.check_3_1(-0.06))
    assert f"Hint 1 of {n}" in first and ex.EX_3_1.hints[1] not in first
    assert f"Hint 2 of {n}" in str(ex.check_3_1(-0.06))
    for _ in range(n):
        last = str(ex.check_3_1(-0.06))
    assert f"Hint {n} of {n}" in last and "solutions.ipynb" in last
    assert ex.check_3_1(W_MID).ok
    assert f"Hint 1 of {n}" in str(ex.check_3_1(-0.06))
    assert "Hint" not in str(ex.check_3_1(None))        # no answer: no hint, and no attempt counted
    assert f"Hint 2 of {n}" in str(ex.check_3_1(-0.06))


def test_the_hints_do_not_state_the_result():
    """2.3's hints name no ratio and not 'Mo controls'; 3.3's no '4'; 3.1's no 11/16."""
    assert not any("control" in h or "same" in h or "1.0" in h for h in ex.EX_2_3.hints)
    assert not any("= 4" in h or "sqrt(16)" in h for h in ex.EX_3_3.hints)
    assert not any("11" in h or "0.0495" in h for h in ex.EX_3_1.hints)


def test_right_and_not_yet_differ_in_word_and_colour():
    right, wrong, none = ex.check_4_2(_quarter_car_omega() / (2 * np.pi)), ex.check_4_2(3.0), ex.check_4_2(None)
    colours = {v.status: ex.STATUS_STYLE[v.status][0] for v in (right, wrong, none)}
    assert len(set(colours.values())) == 3
    for v in (right, wrong, none):
        assert colours[v.status] in v._repr_html_() and v.status in v._repr_html_()
    assert "right" not in str(wrong) and "not yet" not in str(right)


def test_answers_are_normalised():
    f = _quarter_car_omega() / (2 * np.pi)
    for a in (np.float64(f), np.float32(f), np.array([f]), np.array(f), [f], f" {f:.6f} "):
        assert ex.check_4_2(a).ok, repr(a)
    with pytest.raises(TypeError, match="number"):
        ex.check_2_1("six")
    with pytest.raises(TypeError, match="one number"):
        ex.check_4_2(np.array([1.0, 2.0]))
    with pytest.raises(TypeError, match="number"):
        ex.check_4_2(True)
    with pytest.raises(ValueError, match="finite"):
        ex.check_2_1(float("nan"))


@pytest.mark.slow
def test_simulated_checks():
    assert ex.check_2_3(1.0).ok and not ex.check_2_3(0.5).ok          # equal Mo: equal response (within 2 %)
    assert "force P alone" in str(ex.check_2_3(1.5))
    right = ex.check_3_2("Larger ")                                    # trimmed, any case: no traceback
    assert right.ok and "e4 N" in str(right)
    assert ex.check_3_2(np.str_("LARGER")).ok and ex.check_3_2(np.array(["larger"])).ok
    wrong = ex.check_3_2("smaller")
    assert not wrong.ok and "e4 N" not in str(wrong)                   # a wrong answer does not print the forces
    with pytest.raises(ValueError, match="larger"):
        ex.check_3_2("bigger")


@pytest.mark.slow
def test_speed_check_knows_the_grid():
    assert ex.check_2_2(40.0).ok
    assert not ex.check_2_2(25.0).ok and "another speed" in str(ex.check_2_2(25.0))
    assert "not on the grid" in str(ex.check_2_2(12.5))
    assert "km/h" in str(ex.check_2_2(3.6 * 25.0))                     # 90 km/h is 25 m/s


def test_best_probe_check_on_designed_spectra():
    """Spectra whose 60 %-to-100 % shift is largest for case 6 (same road scatter for all): case 6 is right."""
    rng = np.random.default_rng(3)
    shift = np.array([1, 2, 3, 4, 5, 9, 2, 1], float)
    noise = rng.normal(0, 1, (1, 1, 1, 12, 6))
    freqs, spectra = [], []
    for v in (10.0, 30.0):
        S = 10 + noise + shift[:, None, None, None, None] * np.array([0, 1, 2])[None, None, :, None, None] * np.ones((8, 3, 3, 12, 6))
        freqs.append(np.arange(6) * v / 60)
        spectra.append(S)
    qc = thesis.QuarterCarSpectra(np.arange(12), np.arange(1, 9), np.array([10.0, 30.0]), np.array(["A", "B", "C"]),
                                  np.array([60, 80, 100]), tuple(freqs), tuple(spectra), tuple(np.zeros((8, 3, 6)) for _ in range(2)))
    assert ex.check_4_3(6, qc).ok and not ex.check_4_3(5, qc).ok and not ex.check_4_3(None, qc).ok
    assert ex.check_4_3(np.int64(6), qc).ok and "not one of the cases" in str(ex.check_4_3(9, qc))
