"""Modal analysis: both methods, mass normalisation, signs, agreement."""
import numpy as np
import pytest

import bvi_lib as bvi
from conftest import EI_T21, M_T21


@pytest.mark.parametrize("method", ["ritz", "fe"])
@pytest.mark.parametrize("spans, continuous", [([18.0], True), ([18.0, 18.0], True),
                                               ([11.0, 18.0, 30.0], True), ([18.0, 25.0], False)])
def test_mass_normalised_and_orthogonal(method, spans, continuous):
    """int m W_i W_j dx = delta_ij and int EI W_i'' W_j'' - P W_i' W_j' = omega_i^2 delta_ij
    (Gauss quadrature span by span, independent of the solver's own)."""
    b = bvi.Bridge(spans=spans, EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=1e6), continuous=continuous)
    modes = bvi.modal_analysis(b, 8, method)
    g, w = np.polynomial.legendre.leggauss(4)      # exact on each FE element
    edges = np.concatenate([np.linspace(a, c, 321)[:-1] for a, c in zip(b.supports[:-1], b.supports[1:])] + [[b.length]])
    a, c = edges[:-1, None], edges[1:, None]
    x, wq = (0.5 * (c - a) * g + 0.5 * (a + c)).ravel(), (0.5 * (c - a) * w).ravel()
    W, W1, W2 = (modes.shapes(x, d) for d in (0, 1, 2))
    np.testing.assert_allclose(b.m * (W * wq) @ W.T, np.eye(8), atol=1e-7)
    K = b.EI * (W2 * wq) @ W2.T - b.P * (W1 * wq) @ W1.T
    np.testing.assert_allclose(K / modes.omega[:, None] ** 2, np.eye(8), atol=1e-7)


def test_hinged_spans_are_independent_simply_supported_beams():
    """continuous=False: the modes are those of each span alone (closed form)."""
    b = bvi.Bridge(spans=[18.0, 25.0], EI=EI_T21, m=M_T21, continuous=False)
    n = np.arange(1, 8)
    exact = np.sort(np.concatenate([(n * np.pi / L) ** 2 for L in (18.0, 25.0)]))[:8]
    exact = exact * np.sqrt(EI_T21 / M_T21) / (2 * np.pi)
    for method in ("ritz", "fe"):
        np.testing.assert_allclose(bvi.modal_analysis(b, 8, method).frequencies_hz, exact, rtol=1e-6)


def test_ritz_and_fe_shapes_agree(table21_two_span):
    """Independent methods: same shapes (after sign fixing) where Ritz is converged."""
    r = bvi.modal_analysis(table21_two_span, 4, "ritz", n_functions=60)
    f = bvi.modal_analysis(table21_two_span, 4, "fe")
    x = np.linspace(0, 36, 181)
    Wr, Wf = r.shapes(x), f.shapes(x)
    scale = np.abs(Wf).max(axis=1, keepdims=True)
    np.testing.assert_allclose(Wr / scale, Wf / scale, atol=5e-3)
    np.testing.assert_allclose(r.frequencies_hz, f.frequencies_hz, rtol=2e-3)


def test_ritz_converges_from_above(table21_two_span):
    """Rayleigh-Ritz upper bounds: more functions never raise a frequency and
    every Ritz frequency lies above the converged FE one."""
    ref = bvi.modal_analysis(table21_two_span, 10, "fe").frequencies_hz
    prev = None
    for nf in (12, 16, 24, 40):
        f = bvi.modal_analysis(table21_two_span, 10, "ritz", n_functions=nf).frequencies_hz
        assert np.all(f >= ref * (1 - 2e-6))   # FE itself is within 1e-6
        if prev is not None:
            assert np.all(f <= prev * (1 + 1e-9))    # round-off of a 40-function pencil
        prev = f


def test_mode_sign_convention(table21_two_span):
    modes = bvi.modal_analysis(table21_two_span, 6, "fe")
    W = modes.shapes(np.linspace(0, 36, 721))
    first = np.argmax(np.abs(W) >= 0.5 * np.abs(W).max(axis=1, keepdims=True), axis=1)
    assert np.all(W[np.arange(6), first] > 0)


def test_bad_arguments(table21_two_span):
    with pytest.raises(ValueError, match="method"):
        bvi.modal_analysis(table21_two_span, 10, "abaqus")
    with pytest.raises(ValueError, match="n_modes"):
        bvi.modal_analysis(table21_two_span, 0)
    with pytest.raises(ValueError, match="exceeds"):
        bvi.modal_analysis(table21_two_span, 10, "ritz", n_functions=6)
    modes = bvi.modal_analysis(table21_two_span, 3)
    with pytest.raises(ValueError, match="on the bridge"):
        modes.shapes([40.0])


def test_basis_size_is_named_by_method(table21_two_span):
    """ritz records its admissible functions, fe its elements per span; a finer FE mesh
    changes nothing visible at 4 modes (the default is converged), the keyword is honoured."""
    from bvi_lib import fe
    r = bvi.modal_analysis(table21_two_span, 4, "ritz", n_functions=20)
    f = bvi.modal_analysis(table21_two_span, 4, "fe")
    f2 = bvi.modal_analysis(table21_two_span, 4, "fe", n_elements=2 * fe.DEFAULT_ELEMENTS_PER_SPAN)
    assert (r.n_functions, r.n_elements) == (20, None)
    assert (f.n_functions, f.n_elements) == (None, fe.DEFAULT_ELEMENTS_PER_SPAN) and f2.n_elements == 2 * fe.DEFAULT_ELEMENTS_PER_SPAN
    np.testing.assert_allclose(f2.frequencies_hz, f.frequencies_hz, rtol=1e-6)


def test_modal_analysis_memo_is_keyed_on_every_parameter():
    """modal_analysis keeps its last bases by repr(bridge) and the basis settings: an equal bridge
    (built anew) gets the same object, with read-only frequencies; a bridge differing in any parameter
    that changes the modes, or other settings, gets its own, whose frequencies follow the closed form
    omega ~ sqrt(EI / m) of a beam without axial force (4x EI: 2x omega)."""
    from bvi_lib import modal
    make = lambda **kw: bvi.Bridge(**dict(dict(spans=[20.0], EI=1e9, m=1000.0), **kw))  # noqa: E731
    modal.clear_memory()
    a = bvi.modal_analysis(make(), 4, "fe")
    assert bvi.modal_analysis(make(), 4, "fe") is a and not a.omega.flags.writeable
    stiffer = bvi.modal_analysis(make(EI=4e9), 4, "fe")
    np.testing.assert_allclose(stiffer.omega, 2 * a.omega, rtol=1e-9)
    heavier = bvi.modal_analysis(make(m=4000.0), 4, "fe")
    np.testing.assert_allclose(heavier.omega, a.omega / 2, rtol=1e-9)
    pressed = bvi.modal_analysis(make(prestress=bvi.Prestress(P=1e6)), 4, "fe")
    assert np.all(pressed.omega < a.omega)
    assert bvi.modal_analysis(make(), 3, "fe") is not a and bvi.modal_analysis(make(), 4, "ritz") is not a
    assert bvi.modal_analysis(make(), 4, "fe", n_elements=20) is not a
    modal.clear_memory()
    assert bvi.modal_analysis(make(), 4, "fe") is not a


def _sine_modes(spans, n_modes, EI, m):
    """Closed form of hinged (simply supported) spans: mode i of span s is
    ``W = sqrt(2 / (m L_s)) sin(i pi (x - x_s) / L_s)`` (mass-normalised, first lobe upward) with
    ``omega = (i pi / L_s)^2 sqrt(EI / m)``; all spans' modes in ascending frequency."""
    x0 = np.concatenate([[0.0], np.cumsum(spans)])
    modes = sorted(((i * np.pi / L) ** 2 * np.sqrt(EI / m), s, i) for s, L in enumerate(spans) for i in range(1, 9))
    return [(w, x0[s], spans[s], i) for w, s, i in modes[:n_modes]]


@pytest.mark.parametrize("method", ["ritz", "fe"])
@pytest.mark.parametrize("spans", [[18.0], [18.0, 11.0], [6.0, 20.0]])
def test_generalised_loads_match_the_sine_modes(method, spans):
    """Mutation testing (ModalBasis.uniform_load / end_moment_load / shapes, fast; the statics tests
    that use them are slow): on hinged spans the loads have closed forms -- ``int q W_i dx =
    q sqrt(2/(m L)) 2 L / (i pi)`` for odd i, 0 for even i; ``Mo [W_i'(x_s) - W_i'(x_s + L)] =
    Mo sqrt(2/(m L)) (i pi / L) (1 - cos i pi)`` on mode i's own span, and nothing from the other span.
    On 6 + 20 m the second span starts before its own half length (x0 / L = 0.3): its Ritz functions
    must be placed relative to x0, or a phantom support appears inside it."""
    b = bvi.Bridge(spans=spans, EI=EI_T21, m=M_T21, continuous=False)
    modes = bvi.modal_analysis(b, 6, method)
    exact = _sine_modes(spans, 6, EI_T21, M_T21)
    np.testing.assert_allclose(modes.omega, [e[0] for e in exact], rtol=1e-6)
    q, Mo = -9.81 * M_T21, 2.5e6
    amp = np.array([np.sqrt(2 / (M_T21 * L)) for _, _, L, _ in exact])
    odd = np.array([1.0 - np.cos(i * np.pi) for *_, i in exact])                       # 2 or 0
    np.testing.assert_allclose(modes.uniform_load(q), q * amp * odd * [L / (i * np.pi) for *_, L, i in exact],
                               rtol=1e-6, atol=1e-9 * abs(q) * amp.max() * max(spans))
    np.testing.assert_allclose(modes.end_moment_load(Mo), Mo * amp * odd * [i * np.pi / L for *_, L, i in exact],
                               rtol=1e-5, atol=1e-7 * abs(Mo) * amp.max())
    x = np.array([e[1] + 0.3 * e[2] for e in exact])                                   # inside each mode's span
    W = modes.shapes(x)
    for j, (_, xs, L, i) in enumerate(exact):
        other = np.array([(e[1] != xs) for e in exact])                                # points on the other span
        np.testing.assert_allclose(W[j, ~other], np.sqrt(2 / (M_T21 * L)) * np.sin(i * np.pi * (x[~other] - xs) / L),
                                   rtol=1e-6, atol=1e-9)
        np.testing.assert_array_equal(W[j, other], 0.0)
    np.testing.assert_allclose(modes.point_load(x[:2], [3.0, -2.0]), W[:, :2] @ [3.0, -2.0], rtol=1e-14)


def test_repr_states_method_size_and_the_first_five_frequencies():
    """repr: method, number of modes and the first five frequencies to 1 mHz; here the closed form
    of one simply supported 20 m span with sqrt(EI/m) = 1000 m^2/s: f_i = (i pi / 20)^2 1000 / (2 pi)."""
    modes = bvi.modal_analysis(bvi.Bridge(spans=[20.0], EI=4e9, m=4000.0), 6, "fe")
    f = [(i * np.pi / 20.0) ** 2 * 1000.0 / (2 * np.pi) for i in range(1, 6)]
    assert repr(modes) == f"ModalBasis(method='fe', n_modes=6, f=[{', '.join(f'{v:.3f}' for v in f)}, ...] Hz)"


def test_plot_modes_defaults_to_four_modes_and_passes_the_line_style_on():
    """ModalBasis.plot_modes: the first 4 modes by default (one axes each), and the line keywords
    reach every drawn line (the basis's shapes, as in tests/test_plotting.py)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    modes = bvi.modal_analysis(bvi.Bridge(spans=[18.0, 18.0], EI=EI_T21, m=M_T21), 6, "fe")
    axes = modes.plot_modes(label="fe", ls="--", color="C3")
    assert len(axes) == 4
    for i, ax in enumerate(axes):
        (line,) = ax.lines
        assert (line.get_label(), line.get_linestyle(), line.get_color()) == ("fe", "--", "C3")
        np.testing.assert_array_equal(line.get_ydata(), modes.shapes(line.get_xdata())[i])
    plt.close("all")


@pytest.mark.parametrize("method", ["ritz", "fe"])
@pytest.mark.parametrize("spans", [[18.0, 18.0], [11.0, 18.0, 30.0], [30.0, 6.0, 12.0]])
def test_modes_follow_the_sign_convention_on_uneven_spans(spans, method):
    """The module's convention for both methods (test_mode_sign_convention checks fe on two equal
    spans): the first sample of each mode reaching half its peak magnitude, from the left, is
    upward -- here on a fine grid of the whole bridge, independent of the samples the basis decides
    on (deciding on the slopes W' instead gives the same sign on equal spans, not on these)."""
    b = bvi.Bridge(spans=spans, EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=1e6))
    modes = bvi.modal_analysis(b, 10, method)
    W = modes.shapes(np.linspace(0, b.length, 4001))
    first = np.argmax(np.abs(W) >= 0.5 * np.abs(W).max(axis=1, keepdims=True), axis=1)
    assert np.all(W[np.arange(10), first] > 0)


def test_coarse_fe_modes_follow_the_sign_convention():
    """Five elements on one span: the sign is decided on the nodal deflections (rows 0, 2, 4, ... of the
    DOFs), and the first lobe of each of the 3 lowest modes is upward on a fine grid of the interpolated
    shape; W_2 is the closed form sin(2 pi x / L) up to 1 %.  Deciding on every third DOF instead (a mix of
    deflections and rotations) flips W_2 here.  (With three elements W_3's nodes lie on its zero crossings,
    so its sign is decided on round-off: see the mutation report.)"""
    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    modes = bvi.modal_analysis(b, 3, "fe", n_elements=5)
    x = np.linspace(0, 18.0, 1801)
    W = modes.shapes(x)
    first = np.argmax(np.abs(W) >= 0.5 * np.abs(W).max(axis=1, keepdims=True), axis=1)
    assert np.all(W[np.arange(3), first] > 0)
    exact = np.sqrt(2 / (M_T21 * 18.0)) * np.sin(2 * np.pi * x / 18.0)
    assert np.abs(W[1] - exact).max() < 1e-2 * np.abs(exact).max()


@pytest.mark.parametrize("method", ["ritz", "fe"])
def test_modes_of_very_unequal_spans_are_each_normalised_and_signed(method):
    """A 2 m span continuous with a 30 m span: the 16th mode lives in the short span, and with 16 Ritz
    functions the peaks of the other 15 are about 0.36 of its peak.  Each mode on its own must still be
    mass-normalised, int m W_i^2 dx = 1 (trapezoidal rule on a fine grid, independent of the solver's
    quadrature), with its first lobe upward: a sign decided against the peak of the whole basis, not of
    each mode, would zero those modes."""
    b = bvi.Bridge(spans=[2.0, 30.0], EI=EI_T21, m=M_T21)
    modes = bvi.modal_analysis(b, 16, method)
    x = np.linspace(0, b.length, 64001)
    W = modes.shapes(x)
    np.testing.assert_allclose(b.m * np.trapezoid(W**2, x, axis=1), 1.0, rtol=1e-4)
    first = np.argmax(np.abs(W) >= 0.5 * np.abs(W).max(axis=1, keepdims=True), axis=1)
    assert np.all(W[np.arange(16), first] > 0)


def test_ritz_basis_too_small_for_n_modes_names_n_functions():
    """One span, 3 admissible functions: 3 modes at most; a 4th or 5th is refused with the remedy."""
    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    assert bvi.modal_analysis(b, 3, "ritz", n_functions=3).n_modes == 3
    with pytest.raises(ValueError, match=r"^n_modes = 5 exceeds the 3 modes this basis can give; raise n_functions$"):
        bvi.modal_analysis(b, 5, "ritz", n_functions=3)


def test_a_non_positive_eigenvalue_is_refused_and_a_very_soft_bridge_is_not():
    """The guard of ModalBasis (unreachable through Bridge, which refuses P >= P_cr first): segments whose
    lowest omega^2 is 0 or negative are refused by name.  A legal but very soft bridge, omega_1^2 = 1e-4
    (rad/s)^2 = (pi / L)^4 EI / m for L = 100 m, EI = 1e6 N m^2, m = 1e4 kg/m, is analysed: the guard is
    omega^2 <= 0, not a threshold on the frequency."""
    from types import SimpleNamespace

    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    for w2 in (0.0, -1.0):
        seg = SimpleNamespace(omega2=np.array([w2, 4.0]))
        with pytest.raises(ValueError, match=r"^non-positive eigenvalue: the bridge is unstable \(P beyond buckling\?\)$"):
            bvi.ModalBasis(b, "fe", [seg], 1)
    soft = bvi.Bridge(spans=[100.0], EI=1e6, m=1e4)
    for method in ("ritz", "fe"):
        np.testing.assert_allclose(bvi.modal_analysis(soft, 2, method).omega,
                                   (np.arange(1, 3) * np.pi / 100.0) ** 2 * np.sqrt(1e6 / 1e4), rtol=1e-6)


def test_singular_ritz_mass_matrix_is_reported_by_name(monkeypatch):
    """When the generalised eigensolver finds the Ritz mass matrix singular (LinAlgError; too many
    admissible functions), modal_analysis says so with n_functions and the remedy."""
    from bvi_lib.model import modal

    def singular(*args, **kwargs):
        raise np.linalg.LinAlgError("the leading minor of order 20 is not positive")

    monkeypatch.setattr(modal.sla, "eigh", singular)
    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    with pytest.raises(ValueError, match=r"^Ritz mass matrix is numerically singular with n_functions = 20; "
                                         r"use fewer functions$"):
        bvi.modal_analysis(b, 4, "ritz", n_functions=20)


def test_fe_basis_size_limits_the_modes_and_sets_the_mesh():
    """A coarse FE basis (3 elements on one 18 m span: 8 DOFs, 2 fixed, 6 free) gives 4 modes and says
    so for a 5th; its frequencies lie above the closed form f_i = (i pi / L)^2 sqrt(EI/m) / 2 pi (the
    FE method converges from above) -- by 0.08 % and 1.2 % -- while the default mesh is within 1e-6."""
    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    exact = (np.arange(1, 3) * np.pi / 18.0) ** 2 * np.sqrt(EI_T21 / M_T21) / (2 * np.pi)
    coarse = bvi.modal_analysis(b, 4, "fe", n_elements=3)
    assert coarse.n_modes == 4 and coarse.n_elements == 3
    err = coarse.frequencies_hz[:2] / exact - 1
    assert np.all(err > 5e-4) and np.all(err < 2e-2), err
    np.testing.assert_allclose(bvi.modal_analysis(b, 2, "fe").frequencies_hz, exact, rtol=1e-6)
    with pytest.raises(ValueError, match=r"^n_elements \(per span\) = 3 gives 4 of the n_modes = 5 modes on this "
                       r"bridge: n_elements must be in \[4, 5000\] for n_modes = 5$"):
        bvi.modal_analysis(b, 5, "fe", n_elements=3)


def test_a_mesh_too_coarse_for_any_mode_names_n_elements_and_its_range():
    """One Hermite element on one span has 4 DOFs, of which the 2 support deflections are fixed: 2 free,
    and ARPACK's eigsh finds at most free - 2 = 0 of them (scipy said only "k must be greater than 0").
    The count of modes per segment, s (2 n_e - 1) - 1 for s spans, is checked against the DOFs of the
    assembled mesh itself (fe.mesh_segment: free - 2); the smallest mesh the message names works, one
    element fewer is refused."""
    from bvi_lib.model import fe, modal

    one = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    with pytest.raises(ValueError, match=r"^n_elements \(per span\) = 1 leaves a segment of this bridge without a "
                       r"mode: n_elements must be in \[2, 5000\] for n_modes = 1$"):
        bvi.modal_analysis(one, 1, "fe", n_elements=1)
    with pytest.raises(ValueError, match=r"n_elements must be in \[6, 5000\] for n_modes = 10$"):
        bvi.modal_analysis(one, 10, "fe", n_elements=5)
    for b in (one, bvi.Bridge(spans=[20.0, 30.0], EI=EI_T21, m=M_T21, continuous=True),
              bvi.Bridge(spans=[20.0, 30.0, 20.0], EI=EI_T21, m=M_T21, continuous=False)):
        for ne in (1, 2, 5):
            assert modal.fe_modes_per_segment(b, ne) == [fe.mesh_segment(b, s, ne).free.size - 2 for s in b.segments]
        for n in (1, 4, 10):
            need = modal.fe_elements_needed(b, n)
            assert bvi.modal_analysis(b, n, "fe", n_elements=need).n_modes == n
            if need > 1:
                with pytest.raises(ValueError, match=rf"^n_elements \(per span\) = {need - 1} .*"
                                   rf"n_elements must be in \[{need}, 5000\] for n_modes = {n}$"):
                    bvi.modal_analysis(b, n, "fe", n_elements=need - 1)


def test_ritz_basis_size_bounds():
    """n_functions is 1..400: one Zhou function (a sine on a single span) gives the exact first mode,
    f_1 = (pi / L)^2 sqrt(EI/m) / 2 pi; 401 is refused by name with the range."""
    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    f1 = (np.pi / 18.0) ** 2 * np.sqrt(EI_T21 / M_T21) / (2 * np.pi)
    np.testing.assert_allclose(bvi.modal_analysis(b, 1, "ritz", n_functions=1).frequencies_hz, [f1], rtol=1e-9)
    with pytest.raises(ValueError, match=r"^n_functions must be an integer in \[1, 400\], got 401$"):
        bvi.modal_analysis(b, 4, "ritz", n_functions=401)


def test_modal_analysis_defaults_and_argument_errors_read_exactly():
    """The thesis keeps 10 modes (the default); every refused argument is named with its valid range or
    type, word for word; the basis frequencies are read-only (a shared, memoised object)."""
    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    assert bvi.modal_analysis(b).n_modes == 10
    cases = [
        (lambda: bvi.modal_analysis("x"), TypeError, r"^bridge must be a Bridge \(bvi_lib\.Bridge\), got str 'x'$"),
        (lambda: bvi.modal_analysis(b, 401), ValueError, r"^n_modes must be an integer in \[1, 400\], got 401$"),
        (lambda: bvi.modal_analysis(b, 4, "x"), ValueError, r"^method must be one of 'ritz', 'fe'; got 'x'$"),
        (lambda: bvi.modal_analysis(b, 4, "fe", n_elements=5001), ValueError,
         r"^n_elements \(per span\) must be an integer in \[1, 5000\], got 5001$"),
        (lambda: bvi.modal_analysis(b, 4, "fe", n_functions=3), ValueError,
         r"^n_functions = 3 counts Ritz admissible functions; for method='fe' give n_elements \(per span\)$"),
    ]
    for call, exc, match in cases:
        with pytest.raises(exc, match=match):
            call()
    with pytest.raises(ValueError, match="read-only"):
        bvi.modal_analysis(b, 2).omega[0] = 1.0


def _simple_span_mode(x, x0, l, n, m, derivative, last):
    """Closed form of mode n of a simply supported span [x0, x0 + l] (mass m per m), mass-normalised and
    signed first lobe up: ``sqrt(2 / (m l)) sin(n pi (x - x0) / l)`` (or its slope), zero off the span
    (the span owns [x0, x0 + l), the last span also its right end)."""
    a, k = np.sqrt(2.0 / (m * l)), n * np.pi / l
    own = (x >= x0) & ((x < x0 + l) | last)
    value = a * np.sin(k * (x - x0)) if derivative == 0 else a * k * np.cos(k * (x - x0))
    return np.where(own, value, 0.0)


def test_shapes_of_hinged_spans_match_the_sine_modes_at_the_ends_and_the_hinge():
    """Two simply supported spans, 20 m + 30 m hinged (continuous=False): the modes are the sine modes of
    each span (closed form, omega_n = (n pi / l)^2 sqrt(EI / m); the Ritz functions reproduce them to
    ~1e-14).  Checked where the segment bookkeeping decides: both ends, their round-off allowance
    (1e-9 L outside, evaluated exactly as at the end), and the hinge, which belongs to the span on its
    right.  A tuple of derivatives gives one array per entry; with one mode only the 30 m span has a
    mode, and the modeless first span must not hide it."""
    m, EI, L = 2e3, 3e9, 50.0
    b = bvi.Bridge(spans=[20.0, 30.0], EI=EI, m=m, zeta=0.02, continuous=False)
    basis = bvi.modal_analysis(b, 3)
    exact = _sine_modes([20.0, 30.0], 3, EI, m)               # (omega, x0, l, n) in omega order
    np.testing.assert_allclose(basis.omega, [e[0] for e in exact], rtol=1e-10)
    spans = [(x0, l, n, x0 + l == L) for _, x0, l, n in exact]
    lo, hi = -1e-9 * L, L * (1 + 1e-9)
    x = np.array([lo, -1e-12, 0.0, 7.3, 20.0, 31.1, L, hi])
    W, dW = basis.shapes(x, (0, 1))
    for d, got in ((0, W), (1, dW)):
        ref = np.array([_simple_span_mode(np.clip(x, 0.0, L), x0, l, n, m, d, last) for x0, l, n, last in spans])
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * np.abs(ref).max())
        np.testing.assert_array_equal(basis.shapes(x, d), got)
    np.testing.assert_array_equal(dW[:, 0], dW[:, 2])      # the allowance is evaluated at the end itself
    np.testing.assert_array_equal(dW[:, -1], dW[:, -2])
    assert dW[1, 4] == 0.0 and dW[0, 4] > 0.0              # the hinge: the 30 m span's slope, not the 20 m one's
    one = bvi.modal_analysis(b, 1)
    np.testing.assert_allclose(one.shapes([35.0])[:, 0], [np.sqrt(2.0 / (m * 30.0))], rtol=1e-12)


def test_shapes_refuse_positions_beyond_the_allowance_by_name():
    """x within [-1e-9 L, L (1 + 1e-9)] is accepted; just beyond either end is refused, naming x."""
    b = bvi.Bridge(spans=[20.0], EI=3e9, m=2e3)
    basis = bvi.modal_analysis(b, 2)
    basis.shapes([-1e-9 * 20.0, 20.0 * (1 + 1e-9)])
    for bad in (-2e-9 * 20.0, 20.0 * (1 + 2e-9), -10.0):
        with pytest.raises(ValueError, match=r"^x "):
            basis.shapes([bad])
    with pytest.raises(ValueError, match=r"^derivative "):
        basis.shapes([1.0], 3)


def test_the_modal_memo_keeps_the_last_MODAL_MEMO_bases():
    """modal_analysis returns the same (read-only) basis for a repeated call while it is among the last
    MODAL_MEMO computed, and computes it again once MODAL_MEMO others came after it."""
    from bvi_lib.model import modal
    modal.clear_memory()
    bridges = [bvi.Bridge(spans=[20.0 + 0.5 * i], EI=3e9, m=2e3) for i in range(modal.MODAL_MEMO + 1)]
    first = bvi.modal_analysis(bridges[0], 2)
    for b in bridges[1:modal.MODAL_MEMO]:
        bvi.modal_analysis(b, 2)
    assert bvi.modal_analysis(bridges[0], 2) is first          # MODAL_MEMO held: still kept
    bvi.modal_analysis(bridges[modal.MODAL_MEMO], 2)          # one more: the oldest (bridges[0]) goes
    again = bvi.modal_analysis(bridges[0], 2)
    assert again is not first
    np.testing.assert_array_equal(again.omega, first.omega)
    modal.clear_memory()


def test_a_mesh_with_too_few_modes_says_how_many_it_gives():
    """Two continuous spans, one element each: one segment of 2 (2 - 1) - 1 = 1 mode (fe_modes_per_segment),
    so n_modes = 2 is refused with the count, not as a segment without a mode; two elements give 5."""
    from bvi_lib.model import modal
    b = bvi.Bridge(spans=[20.0, 20.0], EI=3e9, m=2e3)
    with pytest.raises(ValueError, match=r"^n_elements \(per span\) = 1 gives 1 of the n_modes = 2 modes on this "
                       r"bridge: n_elements must be in \[2, 5000\] for n_modes = 2$"):
        bvi.modal_analysis(b, 2, "fe", n_elements=1)
    assert modal.fe_modes_per_segment(b, 2) == [5]


def test_fe_elements_needed_reaches_the_largest_mesh_and_refuses_beyond_it():
    """One span gives 2 n_e - 2 modes: n_modes = 2 (5000) - 2 needs exactly the largest mesh, 5000
    elements; one mode more cannot be had, and the message says so."""
    from bvi_lib.model import modal
    one = bvi.Bridge(spans=[20.0], EI=3e9, m=2e3)
    big = modal.MAX_ELEMENTS_PER_SPAN
    assert modal.fe_elements_needed(one, 2 * big - 2) == big
    assert modal.fe_elements_needed(one, 2 * big - 4) == big - 1
    with pytest.raises(ValueError, match=rf"^n_modes = {2 * big - 1} needs more than {big} elements per span$"):
        modal.fe_elements_needed(one, 2 * big - 1)


def test_a_basis_with_too_few_modes_names_the_setting_of_its_method():
    """ModalBasis itself (public) refuses n_modes above the modes its segments give and names the remedy of
    its method: n_functions for ritz, n_elements for fe (modal_analysis refuses a too coarse fe mesh
    earlier, with the range: test_a_mesh_too_coarse_for_any_mode_names_n_elements_and_its_range)."""
    from types import SimpleNamespace

    b = bvi.Bridge(spans=[18.0], EI=EI_T21, m=M_T21)
    seg = SimpleNamespace(omega2=np.array([4.0]))
    for method, remedy in (("ritz", "n_functions"), ("fe", "n_elements")):
        with pytest.raises(ValueError, match=rf"^n_modes = 2 exceeds the 1 modes this basis can give; raise {remedy}$"):
            bvi.ModalBasis(b, method, [seg], 2)
