"""Vehicle models: matrices of Eq. (2.18), static loads, rigid modes, validation."""
import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import thesis


def test_half_car_matrices_are_eq_2_18():
    c = thesis.half_car()
    s = c.system()
    s1, s2 = c.s1, c.s2
    K = np.array([
        [c.ks1 + c.ks2, s2 * c.ks2 - s1 * c.ks1, -c.ks1, -c.ks2],
        [s2 * c.ks2 - s1 * c.ks1, s1**2 * c.ks1 + s2**2 * c.ks2, s1 * c.ks1, -s2 * c.ks2],
        [-c.ks1, s1 * c.ks1, c.ks1 + c.kt1, 0],
        [-c.ks2, -s2 * c.ks2, 0, c.ks2 + c.kt2]])
    C = np.array([
        [c.cs1 + c.cs2, s2 * c.cs2 - s1 * c.cs1, -c.cs1, -c.cs2],
        [s2 * c.cs2 - s1 * c.cs1, s1**2 * c.cs1 + s2**2 * c.cs2, s1 * c.cs1, -s2 * c.cs2],
        [-c.cs1, s1 * c.cs1, c.cs1 + c.ct1, 0],
        [-c.cs2, -s2 * c.cs2, 0, c.cs2 + c.ct2]])
    np.testing.assert_allclose(s.K, K)
    np.testing.assert_allclose(s.C, C)
    np.testing.assert_allclose(s.M, np.diag([8500, 4.5e4, 300, 500]))
    assert np.all(np.linalg.eigvalsh(s.K) > 0)


def test_half_car_rigid_translation_and_static_loads():
    """K_v (1, 0, 1, 1) = (0, 0, kt1, kt2): lifting the road lifts the car
    unstrained; the static axle loads add up to the weight (Eq. 2.19)."""
    c = thesis.half_car()
    np.testing.assert_allclose(c.system().K @ [1, 0, 1, 1], [0, 0, c.kt1, c.kt2], atol=1e-6)
    assert c.static_axle_loads.sum() == pytest.approx((c.mc + c.mf + c.mr) * bvi.G)


def test_quarter_car_and_rigid_bar_frequencies():
    q = bvi.QuarterCar(mv=76800.0, kv=3.1e7)
    assert q.frequency_hz == pytest.approx(np.sqrt(3.1e7 / 76800) / (2 * np.pi))
    b = bvi.RigidBar(Mv=5.4e5, Iv=1.38e7, kv=4.135e7, cv=0.0, d=17.5).system()
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(b.M, b.K)).real)
    expected = np.sort([2 * 4.135e7 / 5.4e5, 2 * 4.135e7 * 8.75**2 / 1.38e7])
    np.testing.assert_allclose(w2, expected, rtol=1e-12)


@pytest.mark.parametrize("make, match", [
    (lambda: bvi.QuarterCar(mv=0.0, kv=1e5), "mv"),
    (lambda: bvi.QuarterCar(mv=1e3, kv=-1.0), "kv"),
    (lambda: bvi.QuarterCar(mv=1e3, kv=1e5, cv=-1.0), "cv"),
    (lambda: bvi.MovingForce(P=0.0), "P"),
    (lambda: bvi.RigidBar(Mv=1.0, Iv=1.0, kv=1.0, cv=0.0, d=0.0), "d"),
    (lambda: thesis.half_car(s1=-1.0), "s1"),
])
def test_non_positive_parameters_rejected(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_not_a_vehicle():
    from bvi_lib.vehicles import as_systems
    with pytest.raises(TypeError, match="not a vehicle"):
        as_systems([object()])


def test_thesis_half_car_geometry_is_the_table_3_2_fit():
    """s1, s2 (never printed) are the best of a grid fit to Table 3.2: the chosen
    geometry must beat its neighbours (wheelbase +-0.4 m, ratio 0.62/0.70)."""
    from bvi_lib import thesis
    from bvi_lib.thesis import THESIS_S1, THESIS_S2
    wb, ratio = THESIS_S1 + THESIS_S2, THESIS_S1 / (THESIS_S1 + THESIS_S2)
    rows = thesis.fit_half_car_geometry([wb - 0.4, wb, wb + 0.4], [0.62, ratio, 0.70])
    best = rows[0]
    assert best[2] == pytest.approx(wb) and best[3] == pytest.approx(ratio)
    assert best[0] < 0.025 and best[1] < 0.07
