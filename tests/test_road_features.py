"""Local road features (bvi_lib.model.road_features): geometry against closed forms, and an expansion
joint at each support against its impulse on a quarter car."""
import warnings

import numpy as np
import pytest
from scipy.integrate import quad

import bvi_lib as bvi
from bvi_lib import thesis


def test_joint_geometry_matches_the_rolling_circle():
    """Gap g, no step: dip R - sqrt(R^2 - g^2/4) at the centre, zero beyond the gap; a step h with
    no gap: level h beyond, climbed over sqrt(2 R h - h^2) before the edge; slopes match finite
    differences; continuous everywhere."""
    R, g = 0.4, 0.1
    j = bvi.Joint(5.0, 0.0, g, R)
    assert j(5.0)[0] == pytest.approx(-(R - np.sqrt(R**2 - g**2 / 4)), rel=1e-12)
    assert j.dip == pytest.approx(R - np.sqrt(R**2 - g**2 / 4))
    np.testing.assert_array_equal(j([4.0, 4.95, 5.05, 6.0]), 0.0)
    h = 0.01
    step = bvi.Joint(5.0, h, 0.0, R)
    reach = np.sqrt(2 * R * h - h * h)
    assert step(5.0 - reach - 1e-6)[0] == 0.0 and step(5.0 - reach + 1e-3)[0] > 0.0
    assert step(5.0 + 1e-9)[0] == pytest.approx(h) and step(50.0)[0] == pytest.approx(h)
    s = np.linspace(4.8, 5.2, 4001)
    for road in (j, step, bvi.Joint(5.0, -0.004, 0.03, R), bvi.Pothole(5.0, 0.02, 0.3, R)):
        r = road(s)
        assert np.max(np.abs(np.diff(r))) < 1e-4                                # continuous
        smooth = np.abs(np.diff(road(s, 1), 2)) < 1e-2                             # away from kinks
        fd = (road(s + 1e-7) - road(s - 1e-7)) / 2e-7
        np.testing.assert_allclose(road(s, 1)[1:-1][smooth], fd[1:-1][smooth], atol=1e-5)


def test_pothole_and_bump_closed_forms():
    """A pothole longer than the wheel's reach is ridden down to its bottom, a short one only to
    R - sqrt(R^2 - l^2/4); a raised-cosine bump has area H l/2 and its peak H at the centre."""
    R = 0.4
    deep = bvi.Pothole(3.0, 0.02, 1.0, R)
    assert deep(3.0)[0] == pytest.approx(-0.02)
    short = bvi.Pothole(3.0, 0.05, 0.1, R)
    assert short(3.0)[0] == pytest.approx(-(R - np.sqrt(R**2 - 0.05**2)))
    b = bvi.Bump(2.0, 0.03, 0.6)
    assert b(2.0)[0] == pytest.approx(0.03)
    area = quad(lambda s: b(s)[0], 1.0, 3.0, points=[1.7, 2.3])[0]
    assert area == pytest.approx(0.03 * 0.6 / 2, rel=1e-10)


def test_features_identity_sums_and_bad_input():
    j = bvi.Joint(5.0, 0.002, 0.04)
    assert j == bvi.Joint(5.0, 0.002, 0.04) and j != bvi.Joint(5.0, 0.002, 0.05)
    p = bvi.RoadProfile("A", 40.0, seed=1)
    total = p + j + bvi.Bump(10.0, 0.01, 0.5)
    assert total == bvi.Bump(10.0, 0.01, 0.5) + j + p            # order-free
    assert total.length == 40.0 and total.kinked and not p.kinked
    s = np.linspace(0, 40, 801)
    np.testing.assert_allclose(total(s), p(s) + j(s) + bvi.Bump(10.0, 0.01, 0.5)(s), rtol=1e-15)
    bridge = thesis.chapter4_bridge(100.0)
    joints = bvi.joints_at_supports(bridge, 5.0, step=[0.001, 0.0, -0.001], gap=0.03)
    assert [jj.at for jj in joints.parts] == [5.0, 35.0, 65.0]
    ends = bvi.joints_at_supports(bridge, 0.0, gap=0.03, supports=[0, 2])
    assert [jj.at for jj in ends.parts] == [0.0, 60.0]
    for bad, match in [(lambda: bvi.Joint(1.0, 0.5, 0.1, 0.4), "step"), (lambda: bvi.Joint(1.0, 0.0, 0.9, 0.4), "gap"),
                       (lambda: bvi.Joint(1.0, 0.0, 0.0), "step or a gap"), (lambda: bvi.Pothole(1.0, -0.1, 0.2), "depth"),
                       (lambda: bvi.Bump(1.0, 0.0, 0.2), "height"),
                       (lambda: bvi.joints_at_supports(bridge, step=[0.0, 0.0]), "one per joint"),
                       (lambda: bvi.joints_at_supports(bridge, supports=[0, 3]), "supports")]:
        with pytest.raises(ValueError, match=match):
            bad()


def _quarter_car_pulse_response(t, m, k, c, t0, P, M1=0.0, h=0.0):
    """Closed form of m z'' + c z' + k z = k u + c u' for u = h H(t - t0) + p(t), p a short pulse
    of area P and first moment M1 about t0: step response of the base plus
    P (k g + c g') - M1 (k g' + c g''), g the impulse response e^{-zeta w tau} sin(w_d tau)/(m w_d)."""
    w = np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    wd = w * np.sqrt(1 - zeta**2)
    tau = np.maximum(t - t0, 0.0)
    e = np.where(t >= t0, np.exp(-zeta * w * tau), 0.0)
    g = e * np.sin(wd * tau) / (m * wd)
    dg = e * (wd * np.cos(wd * tau) - zeta * w * np.sin(wd * tau)) / (m * wd)
    ddg = -(c * dg + k * g) / m
    step = h * (np.where(t >= t0, 1.0, 0.0) - e * (np.cos(wd * tau) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * tau))) + c * h * g
    return step + P * (k * g + c * dg) - M1 * (k * dg + c * ddg)


@pytest.mark.parametrize("steps, gap", [(0.0, 0.1), ([0.002, -0.003, 0.001], 0.04)])
def test_joint_at_each_support_against_its_impulse_on_a_quarter_car(steps, gap):
    """Joints over the three supports of chapter 4's two-span bridge (made 10^6 times stiffer, no
    weight, no camber: a rigid deck), a damped quarter car at 10 m/s from an 8 m approach to an 8 m
    exit.  Each joint is a base step h (closed form) plus a short pulse p = r - h H; p lasts
    about 10 ms against a 1 s vehicle period, so the response is its impulse
    P = (1/v) int p ds (for a pure gap, the closed-form area of the circular dip) with the
    first-moment correction.  Compared away from the joints (the pulse itself is not an impulse)."""
    base = thesis.chapter4_bridge(100.0)
    stiff = bvi.Bridge(spans=list(base.spans), EI=1e6 * base.EI, m=base.m, zeta=0.02, continuous=True)
    m, k = 1000.0, 4.0e4
    c = 2 * 0.1 * np.sqrt(k * m)
    v, a, e, R = 10.0, 8.0, 8.0, 0.4
    joints = bvi.joints_at_supports(stiff, a, step=steps, gap=gap, wheel_radius=R)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)                 # dt is coarse for the stiff deck's modes
        res = bvi.simulate(stiff, bvi.QuarterCar(m, k, c), v, dt=1e-4, n_modes=2, road=joints,
                           approach_length=a, exit_length=e, weight=False, initial="none")
    t = res.time
    z = np.zeros_like(t)
    for j in joints.parts:
        def p(s, j=j):
            return j(s)[0] - (j.step if s > j.at else 0.0)
        if j.step == 0.0:
            P = -(gap * R - (gap / 2 * np.sqrt(R**2 - gap**2 / 4) + R**2 * np.arcsin(gap / (2 * R)))) / v
            assert quad(p, j.at - 0.1, j.at + 0.1, points=[j.at])[0] / v == pytest.approx(P, rel=1e-9)
            M1 = 0.0
        else:
            P = quad(p, j.at - 0.5, j.at + 0.5, points=[j.at], limit=200)[0] / v
            M1 = quad(lambda s: (s - j.at) / v * p(s), j.at - 0.5, j.at + 0.5, points=[j.at], limit=200)[0] / v
        z += _quarter_car_pulse_response(t, m, k, c, j.at / v, P, M1, j.step)
    away = np.all(np.abs(v * t[:, None] - np.array([j.at for j in joints.parts])[None, :]) > 0.3, axis=1)
    impulse = z - sum(_quarter_car_pulse_response(t, m, k, c, j.at / v, 0.0, 0.0, j.step) for j in joints.parts)
    assert np.abs(impulse[away]).max() > 1e-5                          # the joints' impulses are in the response
    err = np.abs(res.Z[away, 0] - z[away]).max()
    # measured: 1.1e-8 m against an impulse response of 6.8e-5 m (gaps), 4.9e-9 against 2.2e-5 (steps
    # and gaps); with the exact one-sided slope at the kinks (before secant rates) 15-30 % of it
    assert err < 2e-3 * np.abs(impulse[away]).max()
