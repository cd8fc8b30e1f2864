"""Modal analysis of the prestressed bridge (thesis Eqs. 2.12-2.16, 3.13-3.17,
4.12-4.16).

Two methods ship, and both return a :class:`ModalBasis`:

``method="ritz"``
    The thesis's Rayleigh-Ritz method with Zhou's admissible functions
    (:mod:`bvi_lib.model.admissible`).  ``K_ij = int EI phi_i'' phi_j'' - P phi_i' phi_j'``
    and ``M_ij = int m phi_i phi_j`` (Eq. 2.16), integrated by Gauss-Legendre
    quadrature span by span; ``(K - omega^2 M) A = 0`` (Eq. 2.15).
``method="fe"``
    Hermite-cubic finite elements with the same geometric stiffness
    (:mod:`bvi_lib.model.fe`), converged: the accurate reference.

Mode shapes are mass-normalised, ``int m W_i W_j dx = delta_ij``, so that
``M_b = I`` and ``K_b - K_G = diag(omega_i^2)`` in Eq. (2.8).  Each mode is
signed so that its first lobe from the left is upward.  Signs: see
:mod:`bvi_lib.model.bridge` (w upward positive, P compression positive).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from . import fe
from .admissible import admissible_functions
from .bridge import Bridge
from ..infra.blas import one_thread
from ..infra.checks import check_choice, check_instance, check_int, check_positions
from ..infra.plotting import plot_modes

#: Default number of Zhou admissible functions per segment.  Chosen so that
#: the "present study" columns of Table 2.2 are reproduced; see
#: data/README.md and tests/test_modal.py for the evidence.
DEFAULT_RITZ_FUNCTIONS = 16


@dataclass
class _SegmentModes:
    """Modes living on one segment; ``evaluate`` gives them at x (global)."""

    x0: float
    x1: float
    omega2: np.ndarray
    evaluate: object = field(repr=False)      # callable(x, derivatives) -> list of (n, n_x)
    quadrature: tuple = field(repr=False)     # (x_q, w_q) exact for these shapes


class ModalBasis:
    """Mass-normalised modes of a bridge.

    Attributes
    ----------
    bridge : Bridge
    method : str
    omega : ndarray, shape (n_modes,)
        Circular natural frequencies (rad/s), ascending.
    n_functions : int or None
        Admissible functions per segment (``method="ritz"``; None for fe).
    n_elements : int or None
        Finite elements per span (``method="fe"``; None for ritz).
    """

    def __init__(self, bridge, method, segments, n_modes, n_functions=None, n_elements=None):
        pairs = [(w2, s, k) for s, seg in enumerate(segments) for k, w2 in enumerate(seg.omega2)]
        pairs.sort(key=lambda t: t[0])
        if len(pairs) < n_modes:
            raise ValueError(
                f"n_modes = {n_modes} exceeds the {len(pairs)} modes this basis can give; "
                + ("raise n_functions" if method == "ritz" else "raise n_elements")
            )
        pairs = pairs[:n_modes]
        omega2 = np.array([p[0] for p in pairs])
        if np.any(omega2 <= 0):
            raise ValueError("non-positive eigenvalue: the bridge is unstable (P beyond buckling?)")
        self.bridge = bridge
        self.method = method
        self.n_functions = n_functions
        self.n_elements = n_elements
        self.omega = np.sqrt(omega2)
        self._segments = segments
        # for each segment: which global mode numbers, which local columns
        self._map = []
        for s in range(len(segments)):
            glob = [i for i, p in enumerate(pairs) if p[1] == s]
            loc = [pairs[i][2] for i in glob]
            self._map.append((np.array(glob, dtype=int), np.array(loc, dtype=int)))

    # ------------------------------------------------------------------
    @property
    def n_modes(self) -> int:
        return self.omega.size

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies in Hz, shape (n_modes,)."""
        return self.omega / (2 * np.pi)

    def plot_modes(self, n: int = 4, x=None, axes=None, **line_kw):
        """Draw the first `n` mode shapes, one per axes; returns the axes
        (pass them back to overlay another basis).  See :func:`bvi_lib.infra.plotting.plot_modes`."""
        return plot_modes(self, n, x, axes, **line_kw)

    def shapes(self, x, derivative: int = 0) -> np.ndarray:
        """Mode shapes ``W_i(x)`` or their x-derivatives.

        Parameters
        ----------
        x : array_like, shape (n_x,)
            Positions in m, ``0 <= x <= L`` (within ``1e-9 L`` of the ends: evaluated at the end).
            At an internal hinge (``continuous=False``) x belongs to the span on its right: the
            segments are half-open, ``[x0, x1)``, the last one closed.
        derivative : {0, 1, 2} or tuple of them
            0: ``W_i`` (m/sqrt(kg)), 1: ``W_i'``, 2: ``W_i''``; a tuple returns
            a list of arrays (one evaluation of the basis).

        Returns
        -------
        ndarray, shape (n_modes, n_x)  (or a list of them)
        """
        L = self.bridge.length
        lo, hi = -1e-9 * L, L * (1 + 1e-9)       # the ends' round-off allowance
        x = check_positions("x", x, lo, hi)
        ders = derivative if isinstance(derivative, tuple) else (derivative,)
        for d in ders:
            check_choice("derivative", d, (0, 1, 2))
        out = [np.zeros((self.n_modes, x.size)) for _ in ders]
        nseg = len(self._segments)
        for s, seg in enumerate(self._segments):
            glob, loc = self._map[s]
            if glob.size == 0:
                continue
            start = lo if s == 0 else seg.x0 - 1e-12
            inside = (x >= start) & ((x < seg.x1) | ((s == nseg - 1) & (x <= hi)))
            if np.any(inside):
                vals = seg.evaluate(np.clip(x[inside], seg.x0, seg.x1), ders)
                cols = np.nonzero(inside)[0]
                for o, v in zip(out, vals):
                    o[np.ix_(glob, cols)] = v[loc]
        return out if isinstance(derivative, tuple) else out[0]

    # --- generalised loads (right-hand sides of Eq. 2.8 / 3.8 / 4.8) ----
    def point_load(self, x, F) -> np.ndarray:
        """``(W_V)_i = sum_k F_k W_i(x_k)`` (Eq. 2.7), F upward positive (N)."""
        return self.shapes(x) @ np.asarray(F, dtype=float)

    def uniform_load(self, q: float) -> np.ndarray:
        """``int q W_i dx`` for a uniform load q (N/m, upward positive).

        With ``q = -m g`` this is ``W_gL`` of Eq. (3.7)/(4.7).
        """
        out = np.zeros(self.n_modes)
        for s, seg in enumerate(self._segments):
            glob, loc = self._map[s]
            if glob.size:
                xq, wq = seg.quadrature
                out[glob] = q * (seg.evaluate(xq, (0,))[0][loc] @ wq)
        return out

    def end_moment_load(self, Mo: float) -> np.ndarray:
        """``(W_Mo)_i = Mo [W_i'(0) - W_i'(L)]`` (Eq. 2.7), per segment ends."""
        out = np.zeros(self.n_modes)
        for s, seg in enumerate(self._segments):
            glob, loc = self._map[s]
            if glob.size:
                d = seg.evaluate(np.array([seg.x0, seg.x1]), (1,))[0][loc]
                out[glob] = Mo * (d[:, 0] - d[:, 1])
        return out

    def __repr__(self):
        f = ", ".join(f"{v:.3f}" for v in self.frequencies_hz[:5])
        return f"ModalBasis(method={self.method!r}, n_modes={self.n_modes}, f=[{f}, ...] Hz)"


# ----------------------------------------------------------------------
def _gauss_on_spans(supports: np.ndarray, n: int):
    g, w = np.polynomial.legendre.leggauss(n)
    xs, ws = [], []
    for a, b in zip(supports[:-1], supports[1:]):
        xs.append(0.5 * (b - a) * g + 0.5 * (a + b))
        ws.append(0.5 * (b - a) * w)
    return np.concatenate(xs), np.concatenate(ws)


def _sign_fix(values: np.ndarray) -> np.ndarray:
    """+1/-1 per row making the first lobe (from the left) upward.

    The first sample reaching half the row's peak magnitude decides; unlike
    "the largest sample", this is robust for modes with equal peaks.
    """
    mag = np.abs(values)
    idx = np.argmax(mag >= 0.5 * mag.max(axis=1, keepdims=True), axis=1)
    return np.sign(values[np.arange(values.shape[0]), idx])


def _ritz_segment(bridge, seg, n_modes, n_functions) -> _SegmentModes:
    Ls = seg.length
    xi_sup = (seg.supports - seg.x0) / Ls
    xq, wq = _gauss_on_spans(seg.supports, 2 * n_functions + 40)
    phi, dphi, ddphi = admissible_functions(n_functions, xi_sup, (xq - seg.x0) / Ls, Ls)
    K = bridge.EI * (ddphi * wq) @ ddphi.T - bridge.P * (dphi * wq) @ dphi.T
    M = bridge.m * (phi * wq) @ phi.T
    k = min(n_modes, n_functions)
    try:
        w2, A = sla.eigh(K, M, subset_by_index=[0, k - 1])
    except np.linalg.LinAlgError as exc:
        raise ValueError(
            f"Ritz mass matrix is numerically singular with n_functions = {n_functions}; "
            "use fewer functions"
        ) from exc
    grid = np.linspace(0.0, 1.0, 401)
    A = A * _sign_fix(A.T @ admissible_functions(n_functions, xi_sup, grid, Ls)[0])

    def evaluate(x, ders, A=A):
        funcs = admissible_functions(n_functions, xi_sup, (x - seg.x0) / Ls, Ls)
        return [A.T @ funcs[d] for d in ders]

    return _SegmentModes(seg.x0, seg.x1, w2, evaluate, (xq, wq))


#: The largest FE mesh, elements per span (the bound of ``n_elements``).
MAX_ELEMENTS_PER_SPAN = 5000


def fe_modes_per_segment(bridge, n_elements: int) -> list:
    """How many modes the FE basis of each segment of `bridge` can give with `n_elements` per span.

    A segment of ``s`` spans meshed with ``n_e`` elements per span has ``2 (s n_e + 1)`` DOFs, of which
    the ``s + 1`` support deflections are fixed; the sparse eigensolver (ARPACK) finds at most
    ``free - 2`` of them (``k < n`` and the shift-invert margin of :func:`_fe_segment`):
    ``s (2 n_e - 1) - 1`` modes.  One span with one element gives none.
    """
    return [(seg.supports.size - 1) * (2 * n_elements - 1) - 1 for seg in bridge.segments]


def fe_elements_needed(bridge, n_modes: int) -> int:
    """The fewest elements per span for which every segment of `bridge` gives a mode and all of them
    together at least `n_modes` (:func:`fe_modes_per_segment`)."""
    for ne in range(1, MAX_ELEMENTS_PER_SPAN + 1):
        caps = fe_modes_per_segment(bridge, ne)
        if min(caps) >= 1 and sum(min(n_modes, c) for c in caps) >= n_modes:
            return ne
    raise ValueError(f"n_modes = {n_modes} needs more than {MAX_ELEMENTS_PER_SPAN} elements per span")


def _check_fe_mesh(bridge, n_modes, ne) -> None:
    """ValueError naming n_elements and its valid range when the mesh is too coarse for `n_modes`."""
    caps = fe_modes_per_segment(bridge, ne)
    total = sum(min(n_modes, c) for c in caps)
    if min(caps) < 1 or total < n_modes:
        need = fe_elements_needed(bridge, n_modes)
        why = ("leaves a segment of this bridge without a mode" if min(caps) < 1
               else f"gives {total} of the n_modes = {n_modes} modes on this bridge")
        raise ValueError(f"n_elements (per span) = {ne} {why}: n_elements must be in "
                         f"[{need}, {MAX_ELEMENTS_PER_SPAN}] for n_modes = {n_modes}")


def _fe_segment(bridge, seg, n_modes, n_el) -> _SegmentModes:
    mesh = fe.mesh_segment(bridge, seg, n_el)
    K = (mesh.K - bridge.P * mesh.KG1).tocsc()
    k = min(n_modes, mesh.free.size - 2)
    # shift-invert about 0: the k lowest modes of the sparse pencil
    w2, V = spla.eigsh(K, k=k, M=mesh.M, sigma=0.0, which="LM")
    order = np.argsort(w2)
    w2, V = w2[order], V[:, order]
    V = V / np.sqrt(np.einsum("ij,ij->j", V, mesh.M @ V))     # mass-normalise
    dofs = mesh.expand(V)                       # (2 n_nodes, k)
    dofs = dofs * _sign_fix(dofs[0::2].T)
    nodes = mesh.nodes
    g, w = np.polynomial.legendre.leggauss(3)   # exact for cubics
    a, b = nodes[:-1, None], nodes[1:, None]
    xq = (0.5 * (b - a) * g + 0.5 * (a + b)).ravel()
    wq = (0.5 * (b - a) * w).ravel()

    def evaluate(x, ders, dofs=dofs):
        return [fe.interpolate(nodes, dofs, x, d) for d in ders]

    return _SegmentModes(seg.x0, seg.x1, w2, evaluate, (xq, wq))


#: Modal bases computed in this process, keyed by ``repr(bridge)`` (a frozen value object: equal
#: parameters, equal repr, equal modes) and the basis settings; the last :data:`MODAL_MEMO`.
_BASES: dict = {}
MODAL_MEMO = 32


def clear_memory() -> None:
    """Forget the modal bases kept by :func:`modal_analysis` (the next call recomputes)."""
    _BASES.clear()


def modal_analysis(bridge, n_modes: int = 10, method: str = "ritz",
                   n_functions: int | None = None, n_elements: int | None = None) -> ModalBasis:
    """Natural frequencies and mass-normalised mode shapes of `bridge`.

    Parameters
    ----------
    bridge : Bridge
    n_modes : int
        Number of modes kept (the thesis uses 10).
    method : {"ritz", "fe"}
        Rayleigh-Ritz with Zhou's functions (the thesis's method) or the
        converged finite-element reference.
    n_functions : int, optional
        ``method="ritz"`` only: admissible functions per segment (default
        ``DEFAULT_RITZ_FUNCTIONS``, at least ``n_modes``).
    n_elements : int, optional
        ``method="fe"`` only: elements per span (default
        ``fe.DEFAULT_ELEMENTS_PER_SPAN``).  Giving the other method's basis
        size is refused (it would be ignored otherwise).

    Returns
    -------
    ModalBasis
        The same object for a bridge of equal parameters and equal settings, while it is
        among the last :data:`MODAL_MEMO` computed (a basis is never changed after it is
        made; its ``omega`` is read-only): the FE analysis costs 14-30 ms per call.
    """
    check_instance("bridge", bridge, Bridge, "(bvi_lib.Bridge)")
    n_modes = check_int("n_modes", n_modes, 1, 400)
    check_choice("method", method, ("ritz", "fe"))
    key = (repr(bridge), n_modes, method, n_functions, n_elements)
    basis = _BASES.get(key)
    if basis is None:
        basis = _modal_analysis(bridge, n_modes, method, n_functions, n_elements)
        basis.omega.flags.writeable = False
        if len(_BASES) >= MODAL_MEMO:
            _BASES.pop(next(iter(_BASES)))
        _BASES[key] = basis
    return basis


@one_thread                                      # small dense problems: see bvi_lib.infra.blas
def _modal_analysis(bridge, n_modes, method, n_functions, n_elements) -> ModalBasis:
    if method == "ritz":
        if n_elements is not None:
            raise ValueError(f"n_elements = {n_elements!r} sizes the 'fe' basis; for method='ritz' give n_functions")
        nf = DEFAULT_RITZ_FUNCTIONS if n_functions is None else check_int("n_functions", n_functions, 1, 400)
        segs = [_ritz_segment(bridge, s, n_modes, nf) for s in bridge.segments]
        return ModalBasis(bridge, method, segs, n_modes, n_functions=nf)
    if n_functions is not None:
        raise ValueError(f"n_functions = {n_functions!r} counts Ritz admissible functions; "
                         "for method='fe' give n_elements (per span)")
    ne = fe.DEFAULT_ELEMENTS_PER_SPAN if n_elements is None else check_int("n_elements (per span)", n_elements, 1, MAX_ELEMENTS_PER_SPAN)
    _check_fe_mesh(bridge, n_modes, ne)
    segs = [_fe_segment(bridge, s, n_modes, ne) for s in bridge.segments]
    return ModalBasis(bridge, method, segs, n_modes, n_elements=ne)
