"""Exercise checks (bvi_lib.exercises): the worked answer is 'right', a wrong one 'not yet' with a
hint, no answer a hint only; the references come from an independent route where one exists
(closed forms below are derived by hand, the checks use the FE modes / beam theory / the solver)."""
import numpy as np
import pytest

from bvi_lib import exercises as ex
from bvi_lib import thesis


def _closed_form_f1():
    b = thesis.table_2_1_bridge(1)
    P_cr = np.pi ** 2 * b.EI / b.length ** 2
    return np.pi / (2 * b.length ** 2) * np.sqrt(b.EI / b.m) * np.sqrt(1 - b.P / P_cr)


@pytest.mark.parametrize("check, right, wrong", [
    (ex.check_2_1, _closed_form_f1(), 6.0965),                  # closed form with P vs FE modes; wrong: P forgotten (1.6 % off)
    (ex.check_3_1, -11 / 16 * 0.072, -0.036),                   # cubic settled shape by hand vs beam theory
    (ex.check_3_3, 4.0, 2.0),                                   # sqrt(256 / 16)
    (ex.check_4_1, 1 + 1.75 * 0.6 * 8.0e6 / 4.14e7, 1.338),     # Eq. (4.17) by hand (1.338 is the 100 % value)
    (ex.check_4_2, np.sqrt(thesis.table_4_2_quarter_car(3).kv / thesis.table_4_2_quarter_car(3).mv) / (2 * np.pi), 3.0),
])
@pytest.mark.slow
def test_closed_form_checks(check, right, wrong):
    assert check(right).ok and repr(check(right)).startswith("right")
    v = check(wrong)
    assert not v.ok and "Hint" in repr(v) and "off" in repr(v)
    assert not check(None).ok and repr(check(None)).startswith("no answer yet. Hint")


@pytest.mark.slow
def test_simulated_checks():
    assert ex.check_2_3(1.0).ok and not ex.check_2_3(0.5).ok          # equal Mo: equal response (within 2 %)
    assert ex.check_3_2("larger").ok and not ex.check_3_2("smaller").ok
    with pytest.raises(ValueError, match="larger"):
        ex.check_3_2("bigger")


@pytest.mark.slow
def test_speed_check_knows_the_grid():
    assert ex.check_2_2(40.0).ok
    assert not ex.check_2_2(25.0).ok and "a larger one exists" in repr(ex.check_2_2(25.0))
    assert "not on the grid" in repr(ex.check_2_2(12.5))


def test_answers_must_be_numbers():
    with pytest.raises(TypeError, match="number"):
        ex.check_2_1("six")
    with pytest.raises(ValueError, match="finite"):
        ex.check_2_1(float("nan"))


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
