"""Hermite-cubic finite elements against closed forms."""
import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import fe
from conftest import EI_T21, M_T21


def test_hermite_interpolates_cubics_exactly():
    """Hermite shape functions reproduce any cubic and its derivatives."""
    nodes = np.array([0.0, 0.7, 2.0])
    f = lambda x: 1 - 2 * x + 0.5 * x**2 + 0.3 * x**3
    df = lambda x: -2 + x + 0.9 * x**2
    ddf = lambda x: 1 + 1.8 * x
    dofs = np.column_stack([f(nodes), df(nodes)]).ravel()[:, None]
    x = np.linspace(0, 2, 17)
    for d, g in enumerate((f, df, ddf)):
        np.testing.assert_allclose(fe.interpolate(nodes, dofs, x, d)[0], g(x), atol=1e-12)


@pytest.mark.parametrize("P", [0.0, 3.113e6, -2e6])
def test_simply_supported_frequencies_with_axial_force(P):
    """Closed form: omega_n = (n pi/L)^2 sqrt(EI/m) sqrt(1 - P L^2/(n^2 pi^2 EI))."""
    L = 18.0
    b = bvi.Bridge(spans=[L], EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=P))
    f = bvi.modal_analysis(b, 10, "fe").frequencies_hz
    n = np.arange(1, 11)
    exact = (n * np.pi / L) ** 2 * np.sqrt(EI_T21 / M_T21) * np.sqrt(1 - P * L**2 / (n**2 * np.pi**2 * EI_T21)) / (2 * np.pi)
    np.testing.assert_allclose(f, exact, rtol=2e-6)


def test_two_span_frequencies_exact():
    """Two equal continuous spans: antisymmetric modes are simply supported
    span modes (lambda L = n pi), symmetric ones clamped-pinned span modes
    (tan(lambda L) = tanh(lambda L): 3.9266, 7.0686, ...)."""
    from scipy.optimize import brentq
    L = 18.0
    b = bvi.Bridge(spans=[L, L], EI=EI_T21, m=M_T21)
    f = bvi.modal_analysis(b, 10, "fe").frequencies_hz
    cp = [brentq(lambda z: np.tan(z) - np.tanh(z), (k + 0.25) * np.pi - 0.3, (k + 0.25) * np.pi + 0.3) for k in range(1, 6)]
    lam = np.sort(np.concatenate([np.pi * np.arange(1, 6), cp])) / L
    exact = lam**2 * np.sqrt(EI_T21 / M_T21) / (2 * np.pi)
    np.testing.assert_allclose(f, exact, rtol=2e-6)


def test_fe_convergence():
    """Doubling the default mesh changes no frequency by more than 2e-6."""
    b = bvi.Bridge(spans=[18.0, 18.0, 18.0], EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=3.113e6))
    f1 = bvi.modal_analysis(b, 10, "fe").frequencies_hz
    f2 = bvi.modal_analysis(b, 10, "fe", n_elements=2 * fe.DEFAULT_ELEMENTS_PER_SPAN).frequencies_hz
    np.testing.assert_allclose(f1, f2, rtol=2e-6)


@pytest.mark.parametrize("spans, expected_factor", [([18.0], 1.0), ([18.0, 18.0], 1.0)])
def test_buckling_load(spans, expected_factor):
    """pi^2 EI / L^2 for a pinned span and for two equal continuous spans."""
    b = bvi.Bridge(spans=spans, EI=EI_T21, m=M_T21)
    assert b.buckling_load == pytest.approx(expected_factor * np.pi**2 * EI_T21 / 18.0**2, rel=1e-6)


def test_buckling_load_unequal_spans_between_bounds():
    """A continuous 10 + 20 m beam buckles above the 20 m pinned column and
    below the 20 m propped cantilever (pi^2 EI / (0.699 L)^2)."""
    b = bvi.Bridge(spans=[10.0, 20.0], EI=1e9, m=1000.0)
    lo, hi = np.pi**2 * 1e9 / 20.0**2, np.pi**2 * 1e9 / (0.6992 * 20.0) ** 2
    assert lo < b.buckling_load < hi


def test_hermite_default_is_the_shape_functions():
    """Mutation testing (issue 21.6): without `derivative`, hermite gives the shape functions
    themselves, which interpolate the nodal values: N1(0) = N3(1) = 1, N2 = N4 = 0 at both nodes, and
    at mid-element (1/2, l/8, 1/2, -l/8) (the Hermite cubics at xi = 1/2)."""
    N = fe.hermite(np.array([0.0, 0.5, 1.0]), 2.0)
    assert np.allclose(N, [[1.0, 0.5, 0.0], [0.0, 0.25, 0.0], [0.0, 0.5, 1.0], [0.0, -0.25, 0.0]], atol=1e-15)


def test_buckling_load_memo_depends_on_geometry_only_and_scales_with_EI():
    """fe.buckling_load keeps P_cr / EI per (spans, continuity, elements): the mass does not enter
    K v = P K_G1 v and K is EI times a matrix of the geometry.  Closed form (Euler, pi^2 EI / L^2 of a
    simply supported span) at the rigidity computed first and at two others answered from the memo."""
    base = dict(spans=[20.0], EI=1e9, m=1000.0)
    P = bvi.Bridge(**base).buckling_load
    np.testing.assert_allclose(P, np.pi**2 * 1e9 / 20.0**2, rtol=1e-6)
    assert bvi.Bridge(**dict(base, m=5000.0)).buckling_load == P
    for EI in (3e9, 0.37e9):
        np.testing.assert_allclose(bvi.Bridge(**dict(base, EI=EI)).buckling_load, np.pi**2 * EI / 20.0**2, rtol=1e-6)
    simple = bvi.Bridge(spans=[20.0, 30.0], EI=1e9, m=1000.0, continuous=False).buckling_load
    np.testing.assert_allclose(simple, np.pi**2 * 1e9 / 30.0**2, rtol=1e-6)          # the longer span
    assert bvi.Bridge(spans=[20.0, 30.0], EI=1e9, m=1000.0).buckling_load > 1.05 * simple  # the short span restrains
