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
    (lambda: bvi.QuarterCar(mv=0.0, kv=1e5), r"^mv \[kg\] must be"),
    (lambda: bvi.QuarterCar(mv=1e3, kv=-1.0), r"^kv \[N/m\] must be"),
    (lambda: bvi.QuarterCar(mv=1e3, kv=1e5, cv=-1.0), r"^cv must be"),
    (lambda: bvi.MovingForce(P=0.0), r"^P \[N\] \(downward force\) must be"),
    (lambda: bvi.RigidBar(Mv=1.0, Iv=1.0, kv=1.0, cv=0.0, d=0.0), r"^d must be"),
    (lambda: bvi.RigidBar(Mv=1.0, Iv=1.0, kv=1.0, cv=-1.0, d=1.0), r"^cv must be"),
    (lambda: thesis.half_car(s1=-1.0), r"^s1 must be"),
])
def test_non_positive_parameters_rejected(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_not_a_vehicle():
    from bvi_lib.model.vehicles import as_systems
    with pytest.raises(TypeError, match="not a vehicle"):
        as_systems([object()])


def test_thesis_half_car_geometry_is_the_table_3_2_fit():
    """s1, s2 (never printed) are the best of a grid fit to Table 3.2: the chosen
    geometry must beat its neighbours (wheelbase +-0.4 m, ratio 0.62/0.70)."""
    from bvi_lib import thesis
    from bvi_lib.studies.thesis import THESIS_S1, THESIS_S2
    wb, ratio = THESIS_S1 + THESIS_S2, THESIS_S1 / (THESIS_S1 + THESIS_S2)
    rows = thesis.fit_half_car_geometry([wb - 0.4, wb, wb + 0.4], [0.62, ratio, 0.70])
    best = rows[0]
    assert best[2] == pytest.approx(wb) and best[3] == pytest.approx(ratio)
    assert best[0] < 0.025 and best[1] < 0.07


def test_parameters_are_stored_as_the_validated_floats():
    """Mutation testing: the checked value (a Python float) must replace the argument, so a numpy
    scalar or 0-d array never travels into the solver's arrays as another type."""
    vehicles = [bvi.MovingForce(P=np.array(5e4)), bvi.QuarterCar(mv=np.int64(1000), kv=np.float32(4e5), cv=np.array(10)),
                bvi.RigidBar(Mv=np.int64(5), Iv=np.array(2.0), kv=np.int64(7), cv=np.int64(1), d=np.float32(2.0))]
    for v in vehicles:
        for name, value in vars(v).items():
            assert type(value) is float, (type(v).__name__, name, type(value))


def test_rigid_bar_system_is_the_two_axle_bar_of_ref_21():
    """Every field of the rigid bar's system against the bar written out: axles at 0 and d behind
    the front, contact points z -/+ (d/2) theta (pitch nose-down positive), each carrying half the
    weight, C = cv sum a a^T, body heave is DOF 0."""
    Mv, Iv, kv, cv, d = 5.4e5, 1.38e7, 4.135e7, 2.0e5, 17.5
    s = bvi.RigidBar(Mv=Mv, Iv=Iv, kv=kv, cv=cv, d=d).system()
    a = np.array([[1.0, -d / 2], [1.0, d / 2]])
    np.testing.assert_array_equal(s.a, a)
    np.testing.assert_array_equal(s.offsets, [0.0, d])
    np.testing.assert_array_equal(s.kc, [kv, kv])
    np.testing.assert_array_equal(s.cc, [cv, cv])
    np.testing.assert_allclose(s.Ws, [Mv * bvi.G / 2] * 2, rtol=1e-15)
    np.testing.assert_allclose(s.C, cv * np.array([[2.0, 0.0], [0.0, d**2 / 2]]), rtol=1e-15)
    np.testing.assert_allclose(s.K, kv * np.array([[2.0, 0.0], [0.0, d**2 / 2]]), rtol=1e-15)
    np.testing.assert_array_equal(s.M, np.diag([Mv, Iv]))
    assert s.body == 0 and s.dof_names == ("z", "theta") and s.n_axles == 2 and s.length == d


def test_as_systems_takes_one_vehicle_or_a_list():
    from bvi_lib.model.vehicles import as_systems

    q = bvi.QuarterCar(mv=1e3, kv=4e5)
    one = as_systems(q)
    assert len(one) == 1 and one[0].dof_names == ("z",)
    assert len(as_systems([q, bvi.MovingForce(P=1e4)])) == 2
    with pytest.raises(ValueError, match="^vehicles: at least one vehicle is needed$"):
        as_systems([])


def test_quarter_car_and_moving_force_systems_written_out():
    """Mutation testing (issue 21.6): the matrices the solver gets, written out by hand.  A quarter
    car m z'' + c (z' - u') + k (z - u) = 0 is M = [[m]], C = [[c]], K = [[k]], one axle attached
    to z with a = [[1]] at offset 0, contact k and c, static load m g, body DOF 0; a moving force
    has no DOF (0 x 0 matrices, a of shape (1, 0)), one axle at offset 0 carrying P."""
    from bvi_lib.model.bridge import G

    s = bvi.QuarterCar(1000.0, 4e5, 1e3).system()
    for got, want in ((s.M, [[1000.0]]), (s.C, [[1e3]]), (s.K, [[4e5]]), (s.a, [[1.0]]), (s.offsets, [0.0]),
                      (s.kc, [4e5]), (s.cc, [1e3]), (s.Ws, [1000.0 * G])):
        got = np.asarray(got)
        assert got.shape == np.shape(want) and np.allclose(got, want, rtol=1e-15, atol=0)
    assert s.body == 0 and s.dof_names == ("z",) and s.n_dof == 1 and s.n_axles == 1
    f = bvi.MovingForce(1e4).system()
    assert f.M.shape == f.C.shape == f.K.shape == (0, 0) and f.a.shape == (1, 0)
    for got in (f.offsets, f.kc, f.cc):
        assert got.shape == (1,) and np.all(got == 0.0)
    assert f.Ws.shape == (1,) and f.Ws[0] == 1e4
    assert f.body is None and f.dof_names == () and f.n_dof == 0 and f.n_axles == 1


def test_half_car_system_written_out_from_its_equations_of_motion():
    """Mutation testing (issue 21.6): the half car (body bounce z_c + pitch theta_c nose-down positive,
    front/rear axle masses z_f, z_r; thesis Ch. 2, Fig. 2.2) for asymmetric parameters, every matrix
    entry written out by hand from the energies (flat rigid road at 0):
        V = ks1 (z_c - s1 th - z_f)^2/2 + ks2 (z_c + s2 th - z_r)^2/2 + kt1 z_f^2/2 + kt2 z_r^2/2,
        D = the same with cs*, ct* and velocities,  T = (mc z_c'^2 + Ic th'^2 + mf z_f'^2 + mr z_r'^2)/2.
    With mc, Ic, mf, mr = 31, 37, 41, 43; ks1, ks2, kt1, kt2 = 5, 7, 11, 13; cs1, cs2, ct1, ct2 =
    17, 19, 23, 29; s1, s2 = 2, 3: K_zz = 5+7, K_zth = -2*5+3*7, K_thth = 4*5+9*7, K_th,zf = 2*5,
    K_th,zr = -3*7, K_zfzf = 5+11, K_zrzr = 7+13 (C alike).  The quadratic forms q^T K q = 2 V(q),
    q^T C q = 2 D(q) are also checked for random q (they fix a symmetric matrix completely).  The
    tires touch the road at z_f (offset 0) and z_r (offset s1+s2 = 5), static loads
    (mf + mc s2/5) g, (mr + mc s1/5) g (Eq. 2.19), body DOF 0, DOFs named (z_c, theta_c, z_f, z_r)."""
    from bvi_lib.model.bridge import G

    p = dict(mc=31.0, Ic=37.0, mf=41.0, mr=43.0, ks1=5.0, ks2=7.0, kt1=11.0, kt2=13.0,
             cs1=17.0, cs2=19.0, ct1=23.0, ct2=29.0, s1=2.0, s2=3.0)
    s = bvi.HalfCar(**p).system()
    K = np.array([[12.0, 11.0, -5.0, -7.0],
                  [11.0, 83.0, 10.0, -21.0],
                  [-5.0, 10.0, 16.0, 0.0],
                  [-7.0, -21.0, 0.0, 20.0]])
    C = np.array([[36.0, 23.0, -17.0, -19.0],
                  [23.0, 239.0, 34.0, -57.0],
                  [-17.0, 34.0, 40.0, 0.0],
                  [-19.0, -57.0, 0.0, 48.0]])
    np.testing.assert_array_equal(s.K, K)
    np.testing.assert_array_equal(s.C, C)
    np.testing.assert_array_equal(s.M, np.diag([31.0, 37.0, 41.0, 43.0]))

    def energy(q, k1, k2, t1, t2):
        zc, th, zf, zr = q
        return 0.5 * (k1 * (zc - 2 * th - zf) ** 2 + k2 * (zc + 3 * th - zr) ** 2 + t1 * zf**2 + t2 * zr**2)

    for q in np.random.default_rng(21).normal(size=(5, 4)):
        assert q @ s.K @ q == pytest.approx(2 * energy(q, 5, 7, 11, 13), rel=1e-12)
        assert q @ s.C @ q == pytest.approx(2 * energy(q, 17, 19, 23, 29), rel=1e-12)
    np.testing.assert_array_equal(s.a, [[0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_array_equal(s.offsets, [0.0, 5.0])
    np.testing.assert_array_equal(s.kc, [11.0, 13.0])
    np.testing.assert_array_equal(s.cc, [23.0, 29.0])
    np.testing.assert_allclose(s.Ws, [(41 + 31 * 3 / 5) * G, (43 + 31 * 2 / 5) * G], rtol=1e-15)
    assert s.body == 0 and s.dof_names == ("z_c", "theta_c", "z_f", "z_r")
    assert s.n_dof == 4 and s.n_axles == 2 and s.length == 5.0
