"""Static deflections against closed forms of beam theory (Timoshenko & Gere,
Theory of Elastic Stability, beam-columns; three-moment equation)."""
import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib.model.statics import beam_column_deflection
from conftest import EI_T21, M_T21, MO_T21, P_T21

L = 18.0


def ss(**kw):
    return bvi.Bridge(spans=[L], EI=EI_T21, m=M_T21, **kw)


def test_simply_supported_self_weight():
    """w(L/2) = -5 q L^4 / (384 EI)."""
    w = bvi.gravity_deflection(ss(), [L / 2])[0]
    assert w == pytest.approx(-5 * M_T21 * bvi.G * L**4 / (384 * EI_T21), rel=1e-12)


def test_beam_column_end_moments():
    """Simply supported beam-column with end moments Mo and compression P:
    w(L/2) = (Mo/P) (sec(kL/2) - 1), k^2 = P/EI (upward for Mo > 0)."""
    b = ss(prestress=bvi.Prestress(P=P_T21, Mo=MO_T21))
    k = np.sqrt(P_T21 / EI_T21)
    assert bvi.prestress_camber(b, [L / 2])[0] == pytest.approx(MO_T21 / P_T21 * (1 / np.cos(k * L / 2) - 1), rel=1e-10)


def test_beam_column_central_point_load():
    """w(L/2) = F L^3/(48 EI) * 3 (tan u - u)/u^3, u = kL/2 (F upward)."""
    b = ss(prestress=bvi.Prestress(P=P_T21))
    F = -1e5
    u = np.sqrt(P_T21 / EI_T21) * L / 2
    exact = F * L**3 / (48 * EI_T21) * 3 * (np.tan(u) - u) / u**3
    assert bvi.static_deflection(b, [L / 2], [L / 2], [F])[0] == pytest.approx(exact, rel=1e-10)


def test_point_load_off_centre_no_axial_force():
    """w(x) = F b x (L^2 - b^2 - x^2)/(6 EI L), x <= a, b = L - a."""
    a, F = 5.0, -3e4
    bb = L - a
    x = np.linspace(0, a, 6)
    exact = F * bb * x * (L**2 - bb**2 - x**2) / (6 * EI_T21 * L)
    np.testing.assert_allclose(bvi.static_deflection(ss(), x, [a], [F]), exact, rtol=1e-10, atol=1e-15)


def test_tension_stiffens():
    """A tension reduces the deflection: central load, P = -T,
    w = F L^3/(48EI) * 3 (u - tanh u)/u^3."""
    T, F = 5e6, -1e5
    b = ss(prestress=bvi.Prestress(P=-T))
    u = np.sqrt(T / EI_T21) * L / 2
    exact = F * L**3 / (48 * EI_T21) * 3 * (u - np.tanh(u)) / u**3
    assert bvi.static_deflection(b, [L / 2], [L / 2], [F])[0] == pytest.approx(exact, rel=1e-9)


@pytest.mark.parametrize("support, y", [(1, (0.0, -0.072, 0.0)), (0, (-0.072, 0.0, 0.0))])
def test_settlement_three_moment_equation(support, y):
    """Two equal spans, support displacements y0, y1, y2 (upward):
    M1 = 3 EI (y0 - 2 y1 + y2) / (2 L^2) (Clapeyron)."""
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21, settlement={support: 0.072})
    M1 = EI_T21 * beam_column_deflection(b, np.array([L]), derivative=2)[0]
    assert M1 == pytest.approx(3 * EI_T21 * (y[0] - 2 * y[1] + y[2]) / (2 * L**2), rel=1e-10)
    np.testing.assert_allclose(bvi.settlement_deflection(b, b.supports), y, atol=1e-14)


def test_centre_settlement_shape():
    """Centre settlement delta: each span is a propped cantilever,
    w = -delta (3 xi - xi^3)/2 on the left span."""
    d = 0.072
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21, settlement={1: d})
    xi = np.linspace(0, 1, 11)
    np.testing.assert_allclose(bvi.settlement_deflection(b, xi * L), -d * (3 * xi - xi**3) / 2, atol=1e-14)


def test_two_span_self_weight_reaction():
    """Two equal spans under q (downward): upward centre reaction 5 q L / 4, the jump
    EI[w'''] at the support equals it, and M1 = -q L^2 / 8."""
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21)
    q = M_T21 * bvi.G
    M1 = EI_T21 * beam_column_deflection(b, np.array([L]), q=-q, derivative=2)[0]
    assert M1 == pytest.approx(-q * L**2 / 8, rel=1e-10)
    V = EI_T21 * (beam_column_deflection(b, np.array([L + 1e-9]), q=-q, derivative=3)[0] - beam_column_deflection(b, np.array([L - 1e-9]), q=-q, derivative=3)[0])
    assert V == pytest.approx(5 * q * L / 4, rel=1e-6)


@pytest.mark.slow
def test_exact_solution_satisfies_the_beam_column_equation():
    """EI w'''' + P w'' = q, checked by finite differences of w'' inside spans."""
    b = bvi.Bridge(spans=[L, L, 12.0], EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=P_T21, Mo=MO_T21),
                   settlement={2: 0.03})
    q = -M_T21 * bvi.G
    x = np.array([3.0, 9.0, 25.0, 40.0])
    h = 1e-3
    w2 = lambda x: beam_column_deflection(b, x, q=q, Mo=b.Mo, derivative=2)
    w4 = (w2(x + h) - 2 * w2(x) + w2(x - h)) / h**2
    np.testing.assert_allclose(EI_T21 * w4 + P_T21 * w2(x), q, rtol=1e-4)
    # end conditions: EI w'' = -Mo at both ends
    np.testing.assert_allclose(EI_T21 * w2(np.array([0.0, 48.0])), -MO_T21, rtol=1e-10)


@pytest.mark.parametrize("method", ["ritz", "fe"])
@pytest.mark.slow
def test_modal_initial_deflection_close_to_the_exact_solution(method):
    """Fig. 2.4 / 3.5 / 4.4: the truncated modal camber and self-weight
    deflection converge to the exact ones: with the thesis's 10 modes within
    3 % of the peak (the end moments load the higher modes), with 40 modes
    within 0.2 %."""
    b = bvi.Bridge(spans=[30.0, 30.0], EI=bvi.effective_rigidity(5.6e9, 8e6, 4.14e7), m=1920.0,
                   prestress=bvi.Prestress(P=8e6, Mo=8.8e6), gravity=True)
    x = np.linspace(0, 60, 241)
    for n_modes, tol in ((10, 0.03), (40, 0.002)):
        modes = bvi.modal_analysis(b, n_modes, method, n_functions=60 if method == "ritz" else None)
        for fn in (bvi.prestress_camber, bvi.gravity_deflection):
            exact, modal = fn(b, x), fn(b, x, modes)
            assert np.max(np.abs(modal - exact)) < tol * np.max(np.abs(exact))


@pytest.mark.slow
def test_initial_deflection_is_the_sum():
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=P_T21, Mo=MO_T21),
                   settlement={0: 0.02}, gravity=True)
    x = np.linspace(0, 36, 37)
    parts = bvi.prestress_camber(b, x) + bvi.gravity_deflection(b, x) + bvi.settlement_deflection(b.with_(prestress=bvi.Prestress(P=P_T21)), x)
    np.testing.assert_allclose(bvi.initial_deflection(b, x), parts, atol=1e-13)


def test_static_deflection_modal_vs_the_exact_solution():
    """D_s of Eq. (2.21) with 10 modes against the exact solution (within 2 %)."""
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=P_T21, Mo=MO_T21))
    modes = bvi.modal_analysis(b, 10, "fe")
    exact = bvi.static_deflection(b, [9.0], [9.0, 13.0], [-5e4, -6e4])[0]
    modal = bvi.static_deflection(b, [9.0], [9.0, 13.0], [-5e4, -6e4], modes)[0]
    assert modal == pytest.approx(exact, rel=0.02)


def test_membrane_tension_of_centre_settlement():
    """T = EA/(2 L_tot) * 2 * int_0^L w'^2 = EA * 6 delta^2 / (5 L * 2L) for the
    propped-cantilever spans (w' = -(3 delta/2L)(1 - xi^2))."""
    d, EA = 0.072, 32e9 * 0.76
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21, settlement={1: d})
    assert bvi.settlement_membrane_tension(b, EA) == pytest.approx(EA * 12 * d**2 / (5 * L) / (2 * 2 * L), rel=1e-6)


def test_bad_positions():
    with pytest.raises(ValueError, match="on the bridge"):
        bvi.initial_deflection(ss(), [-1.0])
    with pytest.raises(ValueError, match="same length"):
        bvi.static_deflection(ss(), [1.0], [1.0, 2.0], [1.0])


# --- large axial tension: the bounded exponential basis ----------------------

EI_T, M_T = 3.2448e9, 2052.0          # the regression bridge below (two 18 m spans)


def _graded_nodes(x0, x1, k, c, n_min):
    """FE nodes on [x0, x1] resolving boundary layers ``exp(-k s)`` at both ends.

    The element size at distance ``s`` from the nearer end is
    ``min((x1 - x0)/n_min, (c/k) exp(k s / 4))``: the Hermite-cubic error of a
    layer, ``~ (k h_e)^4 exp(-k s)``, is then about ``c^4`` everywhere.
    """
    half, s = 0.5 * (x1 - x0), [0.0]
    while True:
        h = min((x1 - x0) / n_min, c / k * np.exp(k * s[-1] / 4))
        if s[-1] + 1.5 * h >= half:
            break
        s.append(s[-1] + h)
    s = np.array(s)
    return np.concatenate([x0 + s, [x0 + half], x1 - s[::-1]])


def _fe_static(bridge, q=0.0, Mo=0.0, settle=False, c=0.05, n_min=200):
    """Independent reference: Hermite-cubic FE statics of a continuous bridge.

    Structure stiffness ``K - K_G`` of :func:`bvi_lib.model.fe.element_matrices`,
    consistent load of a uniform `q`, end moments ``EI w'' = -Mo`` as the
    natural-boundary loads ``+Mo`` / ``-Mo`` on the end rotations, ``w``
    prescribed at the supports.  Returns the nodes and the nodal ``w``.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import spsolve
    from bvi_lib.model.fe import element_matrices

    sup = bridge.supports
    k = np.sqrt(abs(bridge.P) / bridge.EI)
    nodes = np.unique(np.concatenate([_graded_nodes(a, b, k, c, n_min) for a, b in zip(sup[:-1], sup[1:])]))
    n_dof = 2 * nodes.size
    rows, cols, vals, f = [], [], [], np.zeros(n_dof)
    for e, l in enumerate(np.diff(nodes)):
        K, KG, _ = element_matrices(l, bridge.EI, bridge.m, bridge.P)
        dof = 2 * e + np.arange(4)
        rows.append(np.repeat(dof, 4)); cols.append(np.tile(dof, 4)); vals.append((K - KG).ravel())
        f[dof] += q * l * np.array([0.5, l / 12, 0.5, -l / 12])
    A = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_dof, n_dof)).tocsr()
    f[1] += Mo
    f[-1] -= Mo
    fixed = 2 * np.searchsorted(nodes, sup)
    u = np.zeros(n_dof)
    if settle:
        u[fixed] = [bridge.support_displacement(i) for i in range(sup.size)]
    free = np.setdiff1d(np.arange(n_dof), fixed)
    u[free] = spsolve(A[free][:, free].tocsc(), f[free] - A[free][:, fixed] @ u[fixed])
    return nodes, u[0::2]


FE_CASES = {"self-weight": dict(q=-M_T * bvi.G), "camber": dict(Mo=3e6), "settlement": dict(settle=True)}


@pytest.mark.parametrize("case", FE_CASES)
@pytest.mark.parametrize("PL2_EI", [-1e0, -1e2, -1e4, -1e6, 1e0])
def test_exact_against_fe_statics(PL2_EI, case):
    """Exact solution against an independent method, Hermite-cubic FE statics
    (graded mesh, every node compared, spans 18 m + 12 m, P L^2/EI from
    -1e6 (tension) to +1 (compression), L = 18 m).

    The mesh resolves the boundary layers (width 1/k, L/1000 at the largest
    tension).  Its error, measured by halving c and the outer element size
    (a clean h^4 sequence, x14-16 per halving under tension), is at most
    8e-9 of max|w| at this mesh (camber at |P| L^2/EI >= 1e4; below 3e-9
    otherwise, at |P| L^2/EI = 1 the round-off of the FE solve): tolerance
    3e-8."""
    b = bvi.Bridge(spans=[18.0, 12.0], EI=EI_T, m=M_T, prestress=bvi.Prestress(P=PL2_EI * EI_T / 18.0**2),
                   settlement={1: 0.03})
    kw = FE_CASES[case]
    nodes, w_fe = _fe_static(b, **kw)
    w = beam_column_deflection(b, nodes, settle=kw.get("settle", False), q=kw.get("q", 0.0), Mo=kw.get("Mo", 0.0))
    assert np.max(np.abs(w - w_fe)) < 3e-8 * np.max(np.abs(w))


@pytest.mark.parametrize("PL2_EI", [1e6, 1e8])
def test_taut_string_limit(PL2_EI):
    """As the tension T grows, each of two equal continuous spans under a
    uniform load q (upward) tends to the string w_s = q s (L - s) / (2 T),
    s the distance from the nearer end support.

    Boundary-layer analysis (outer solution plus layers exp(-k r); w = 0,
    w'' = 0 at the end, w = 0, w' = 0 over the pier by symmetry) gives,
    away from the layers and up to exp(-k L/4),
    w = w_s - q/(T k^2) + b s,  b = -(q L/(2T) - q/(T k)) / (k L - 1),
    i.e. w/w_s - 1 = -1/(k d) + O((kL)^-2), d = L - s the distance to the
    pier: a relative correction O(1/(kL)), 2/(kL) at midspan.  Checked:
    |w/w_s - 1| < 1.05/(k d) (measured coefficient 1.0002 to 1.007), and the
    outer solution within 1e-12 (measured 9e-16)."""
    L = 18.0
    T = PL2_EI * EI_T / L**2
    b = bvi.Bridge(spans=[L, L], EI=EI_T, m=M_T, prestress=bvi.Prestress(P=-T))
    k = np.sqrt(PL2_EI) / L
    q = -M_T * bvi.G
    xi = np.array([0.25, 0.5, 0.75])
    x = np.concatenate([xi * L, L + xi * L])
    s = np.minimum(x, 2 * L - x)
    w_s = q * s * (L - s) / (2 * T)
    w = bvi.gravity_deflection(b, x)
    assert np.all(np.abs(w / w_s - 1) < 1.05 / (k * (L - s)))
    slope = -(q * L / (2 * T) - q / (T * k)) / (k * L - 1)
    np.testing.assert_allclose(w, w_s - q / (T * k**2) + slope * s, rtol=1e-12)


@pytest.mark.parametrize("P", [-3e10, -1e12])
def test_large_tension_regression(P):
    """Two 18 m spans, EI = 3.2448e9, m = 2052, self-weight, P = -3e10 (the
    series/cosh basis gave 138 m or a singular matrix) and P = -1e12 (it gave
    1e113 m): w, w', w'', w''' finite everywhere, the initial deflection
    against Hermite-cubic FE (see test_exact_against_fe_statics) within 3e-8,
    and w0(9 m) = -2.6129e-5 m for P = -3e10 (FE: same to 1e-9), close to the
    string value -2.718e-5 m times 1 - 2/(kL) = 0.963."""
    b = bvi.Bridge(spans=[18.0, 18.0], EI=EI_T, m=M_T, prestress=bvi.Prestress(P=P), gravity=True)
    x = np.linspace(0.0, 36.0, 3601)
    for v in beam_column_deflection(b, x, q=-M_T * bvi.G, derivative=(0, 1, 2, 3)):
        assert np.all(np.isfinite(v))
    nodes, w_fe = _fe_static(b, q=-M_T * bvi.G)
    w = bvi.initial_deflection(b, nodes)
    assert np.max(np.abs(w - w_fe)) < 3e-8 * np.max(np.abs(w))
    w9 = bvi.initial_deflection(b, [9.0])[0]
    assert w9 == pytest.approx(np.interp(9.0, nodes, w_fe), rel=3e-8)
    if P == -3e10:
        assert w9 == pytest.approx(-2.6129e-5, rel=1e-4)


def test_end_moments_under_large_tension():
    """Simply supported tie-beam with end moments Mo under a tension T
    (P = -1e12, boundary layer 1/k = L/316): closed form
    w = (Mo/T) (1 - cosh(k (x - L/2)) / cosh(k L/2)), written with decaying
    exponentials; EI w'' = -Mo at both ends."""
    L, T, Mo = 18.0, 1e12, 3e6
    b = bvi.Bridge(spans=[L], EI=EI_T, m=M_T, prestress=bvi.Prestress(P=-T, Mo=Mo))
    k = np.sqrt(T / EI_T)
    x = np.array([0.0, 0.01, 0.05, 0.2, 9.0, 17.9, 18.0])
    exact = Mo / T * (1 - (np.exp(-k * x) + np.exp(-k * (L - x))) / (1 + np.exp(-k * L)))
    np.testing.assert_allclose(bvi.prestress_camber(b, x), exact, rtol=1e-12, atol=1e-15 * Mo / T)
    np.testing.assert_allclose(EI_T * beam_column_deflection(b, np.array([0.0, L]), Mo=Mo, derivative=2), -Mo, rtol=1e-12)


SWITCH_CASES = {
    "self-weight": (dict(q=-M_T * bvi.G), 18.0),
    "camber": (dict(Mo=3e6), 18.0),
    "settlement": (dict(settle=True), 18.0),
    # intervals of 5, 13 and 18 m: switch the 13 m one (mixed bases in a segment)
    "point loads": (dict(loads=[(5.0, -1e5), (20.0, -2e5)]), 13.0),
}


@pytest.mark.parametrize("case", SWITCH_CASES)
def test_continuity_across_basis_switch(case):
    """Tensions just below and just above the switch to the bounded basis
    (k h = KH_BOUNDED on the interval of length h, P changed by 2e-12
    relative) give the same w, w', w'', w''' within 1e-10 of each one's
    maximum: both bases are exact, they differ only by round-off."""
    from bvi_lib import statics

    kw, h = SWITCH_CASES[case]
    x = np.linspace(0.0, 36.0, 721)
    out = []
    for f in (1 - 1e-12, 1 + 1e-12):
        T = EI_T * (statics.KH_BOUNDED / h) ** 2 * f
        b = bvi.Bridge(spans=[18.0, 18.0], EI=EI_T, m=M_T, prestress=bvi.Prestress(P=-T), settlement={1: 0.03})
        assert statics.is_bounded(-T / EI_T, h) == (f > 1)
        out.append(beam_column_deflection(b, x, derivative=(0, 1, 2, 3), **{"settle": False, **kw}))
    for below, above in zip(*out):
        assert np.max(np.abs(above - below)) < 1e-10 * np.max(np.abs(below))


def test_membrane_tension_converges_and_checks_its_inputs():
    """Mutation testing (issue 21.6): the trapezoid rule on n_points samples converges to the closed
    form of test_membrane_tension_of_centre_settlement as O(h^2): at the smallest allowed 101 points
    it is off by about 1e-8, at the default 20001 points (200^2 times finer) within 1e-11, so
    n_points is used and its default is honoured (numpy's default 50 points would be off by 4e-8).  Bad EA,
    n_points and bridge are refused with messages naming the parameter, its range and the type."""
    d, EA = 0.072, 32e9 * 0.76
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21, settlement={1: d})
    exact = EA * 12 * d**2 / (5 * L) / (2 * 2 * L)
    assert bvi.settlement_membrane_tension(b, EA) == pytest.approx(exact, rel=1e-11)
    coarse = bvi.settlement_membrane_tension(b, EA, n_points=101)
    assert 3e-9 < abs(coarse / exact - 1) < 3e-8
    with pytest.raises(ValueError, match=r"^n_points must be an integer in \[101, 1e\+07\], got 100$"):
        bvi.settlement_membrane_tension(b, EA, n_points=100)
    with pytest.raises(ValueError, match=r"^n_points must be an integer in \[101, 1e\+07\], got 10000001$"):
        bvi.settlement_membrane_tension(b, EA, n_points=10**7 + 1)
    with pytest.raises(ValueError, match=r"^EA \[N\] must be a finite number > 0, got -1.0$"):
        bvi.settlement_membrane_tension(b, -1.0)
    with pytest.raises(TypeError, match=r"^bridge must be a Bridge \(bvi_lib.Bridge\), got str"):
        bvi.settlement_membrane_tension("18+18", EA)
