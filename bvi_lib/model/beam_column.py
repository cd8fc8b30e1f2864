"""The exact static deflection of the beam-column (:func:`beam_column_deflection`), used by the
exact solutions of :mod:`bvi_lib.model.statics`.

The *exact* solutions solve, on every interval between nodes (supports and
point loads), the beam-column equation with the axial force ``P``
(compression positive)::

    EI w'''' + P w'' = q          (q upward positive, N/m)

in closed form.  With ``lambda = P/EI`` the homogeneous solutions are
``1, t, c2(t), c3(t)`` where ``c2 = (1 - cos kt)/k^2``, ``c3 = (t - sin(kt)/k)/k^2``
(``k^2 = lambda``; hyperbolic for a tension) and the particular solution of a
uniform ``q`` is ``(q/EI) c4(t)``, ``c4 = (t^2/2 - c2)/lambda``.  These are
evaluated by their power series (stable as P -> 0), so that the coefficients
of an interval are the values ``w, w', w'', w'''`` at its left end.

Under a large tension (``k h > 1`` on an interval of length ``h``, with
``k^2 = -lambda``) ``cosh(kt)`` grows like ``e^{kh}`` and that basis loses all
accuracy (it overflows for ``k h > 710``).  Such intervals use instead the
bounded basis ``1, t, exp(-k t)/k^2, exp(-k (h - t))/k^2``, boundary layers
decaying from either end, with the particular solution
``-(q/EI) t^2 / (2 k^2)`` (the taut-string parabola); see ``KH_BOUNDED``.

Boundary and interface conditions: ``w`` prescribed at supports (settlement,
downward positive in :class:`~bvi_lib.model.bridge.Bridge`), ``EI w'' = -Mo`` at the
ends of every segment (the prestress end moment, hogging), continuity of
``w, w', w''`` at interior supports of a continuous segment (the shear jumps
by the unknown reaction), continuity of ``w, w', w''`` and a jump
``EI [w'''] = F`` at a point load ``F`` (upward positive).

Units: m, N; ``w`` upward positive.
"""
from __future__ import annotations

import numpy as np

from ..infra.checks import check_instance, check_positions
from .bridge import Bridge

_N_SERIES = 14
_Z_SERIES = 0.5

#: Tension intervals with ``k h`` above this (``k = sqrt(-P/EI)``, ``h`` the
#: interval length) use the bounded exponential basis of
#: :func:`_bounded_rows`, the others the power-series basis of
#: :func:`_series_rows`.  The series basis carries the growing mode
#: ``cosh(k t)``: the decaying part of the solution is what is left of a
#: cancellation, so round-off grows like ``eps e^{k h}``.  The exponential
#: basis builds the polynomial (``t^2 .. t^4``) part of a short interval's
#: solution from exponentials and a ``1/k^2``-sized parabola, a cancellation
#: growing like ``eps (k h)^-4``.  The two losses cross near ``k h = 1``.
#: Measured against a 40-digit solution of two 18 m spans (self-weight and
#: end moments, ``w`` and ``w''``): series basis 9e-15 at ``k h = 0.5``,
#: 5e-14 at 1, 7e-14 at 5, 3e-12 at 10, 6e-8 at 20, useless at 40; bounded
#: basis 2e-10 at 0.1, 7e-13 at 0.5, 5e-14 at 1, 2e-15 at 5, 1e-15 beyond.
KH_BOUNDED = 1.0


def _series(lam: float, t: np.ndarray):
    """``C0, S1, c2, c3, c4`` of the module docstring at ``t`` (shape of t).

    ``c_n(t) = sum_j (-lam)^j t^(n+2j) / (n+2j)!`` with ``C0 = c_0``,
    ``S1 = c_1``.  The power series (14 terms, truncation < 1e-30) is used
    where ``|lam| t^2 < 0.5``; elsewhere the closed forms, whose cancellation
    then costs at most a factor 24 of round-off.
    """
    t = np.asarray(t, dtype=float)
    z = lam * t * t
    small = np.abs(z) < _Z_SERIES
    out = [np.empty_like(t) for _ in range(5)]
    if np.any(small):
        ts, zs = t[small], z[small]
        for n in range(5):
            term = ts**n / np.prod(np.arange(1, n + 1, dtype=float))
            total = term.copy()
            for j in range(1, _N_SERIES):
                term = term * (-zs) / ((n + 2 * j - 1) * (n + 2 * j))
                total += term
            out[n][small] = total
    if not np.all(small):
        big = ~small
        tb = t[big]
        if lam > 0:
            k = np.sqrt(lam)
            C0, S1 = np.cos(k * tb), np.sin(k * tb) / k
        else:
            k = np.sqrt(-lam)
            C0, S1 = np.cosh(k * tb), np.sinh(k * tb) / k
        c2 = (1.0 - C0) / lam
        c3 = (tb - S1) / lam
        c4 = (0.5 * tb * tb - c2) / lam
        for arr, val in zip(out, (C0, S1, c2, c3, c4)):
            arr[big] = val
    return out


def is_bounded(lam: float, h: np.ndarray) -> np.ndarray:
    """Which intervals of length `h` (m, any shape) use the bounded (tension) basis.

    Parameters
    ----------
    lam : float
        ``lambda = P / EI`` (1/m^2, P > 0 compression); only tension (``lam < 0``) switches.
    h : array_like
        Interval lengths (m).

    Returns
    -------
    numpy.ndarray of bool, shape of `h`
        ``sqrt(-lam) h > KH_BOUNDED`` (all False for ``lam >= 0``).
    """
    h = np.asarray(h, dtype=float)
    if lam >= 0:
        return np.zeros(h.shape, dtype=bool)
    return np.sqrt(-lam) * h > KH_BOUNDED


def _series_rows(lam: float, qEI: float, t: np.ndarray):
    """Rows of the series basis ``1, t, c2(t), c3(t)`` at local `t`.

    The coefficients are ``w, w', w'', w'''`` at the left end of the
    interval; the particular solution is ``qEI * c4(t)``.  Shapes as in
    :func:`_interval_rows`.
    """
    C0, S1, c2, c3, c4 = _series(lam, t)
    one, zero = np.ones_like(t), np.zeros_like(t)
    B = np.array([
        np.stack([one, t, c2, c3], axis=-1),
        np.stack([zero, one, S1, c2], axis=-1),
        np.stack([zero, zero, C0, S1], axis=-1),
        np.stack([zero, zero, -lam * S1, C0], axis=-1),
    ])
    p = qEI * np.array([c4, c3, c2, S1])
    return B, p


def _bounded_rows(k: float, qEI: float, t: np.ndarray, h: np.ndarray):
    """Rows of the bounded tension basis at local `t` of intervals of length `h`.

    The basis ``1, t, exp(-k t)/k^2, exp(-k (h - t))/k^2`` (``k^2 = -P/EI``)
    decays away from each end of the interval, so no term exceeds its value
    at the end it belongs to: the last two coefficients are the parts of
    ``w''`` at the left and right ends carried by the boundary layers.  The
    particular solution of a uniform load is ``w_p = -qEI t^2 / (2 k^2)``
    (``EI w_p'''' - T w_p'' = q``, ``T = -P``).  Shapes as in
    :func:`_interval_rows`.
    """
    e1, e2 = np.exp(-k * t), np.exp(-k * (h - t))
    one, zero = np.ones_like(t), np.zeros_like(t)
    B = np.array([
        np.stack([one, t, e1 / k**2, e2 / k**2], axis=-1),
        np.stack([zero, one, -e1 / k, e2 / k], axis=-1),
        np.stack([zero, zero, e1, e2], axis=-1),
        np.stack([zero, zero, -k * e1, k * e2], axis=-1),
    ])
    p = -qEI / k**2 * np.array([0.5 * t * t, t, one, zero])
    return B, p


def _interval_rows(lam: float, qEI: float, t: np.ndarray, h):
    """Rows giving ``(w, w', w'', w''')`` at local ``t`` from the 4 coefficients.

    Parameters
    ----------
    lam, qEI : float
        ``P/EI`` (1/m^2) and ``q/EI`` (1/m^3).
    t : array_like, shape (n_t,)
        Local coordinate from the left end of the interval (m).
    h : float or array_like, shape (n_t,)
        Length of the interval each `t` lies in (m); it selects the basis
        (see ``KH_BOUNDED``).

    Returns
    -------
    B : ndarray, shape (4, n_t, 4)
        ``B[d] @ a`` is the d-th derivative at each t.
    p : ndarray, shape (4, n_t)
        Particular-solution part of each derivative.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    h = np.broadcast_to(np.asarray(h, dtype=float), t.shape)
    bounded = is_bounded(lam, h)
    if not np.any(bounded):
        return _series_rows(lam, qEI, t)
    B, p = np.empty((4, t.size, 4)), np.empty((4, t.size))
    B[:, bounded], p[:, bounded] = _bounded_rows(np.sqrt(-lam), qEI, t[bounded], h[bounded])
    if not np.all(bounded):
        B[:, ~bounded], p[:, ~bounded] = _series_rows(lam, qEI, t[~bounded])
    return B, p


def _segment_nodes(bridge, seg, loads, settle):
    """Nodes of a segment (supports and point loads) and their data.

    Returns
    -------
    nodes : ndarray, shape (n_nodes,)
        Ascending global x (m).
    is_sup : ndarray of bool, shape (n_nodes,)
    force : ndarray, shape (n_nodes,)
        Point load at each non-support node (N, upward positive).
    delta : ndarray, shape (n_nodes,)
        Prescribed w at the supports (m, upward positive; zero if not `settle`).
    """
    sup = seg.supports
    lx = [x for x, _ in loads if seg.x0 < x < seg.x1 and not np.any(np.isclose(x, sup, atol=1e-9))]
    nodes = np.unique(np.concatenate([sup, np.asarray(lx, dtype=float)]))
    is_sup = np.isin(nodes, sup)
    force = np.zeros(nodes.size)
    for x, F in loads:
        hit = np.isclose(nodes, x, atol=1e-9) & ~is_sup
        force[hit] += F
    delta = np.zeros(nodes.size)
    for x_s, sid in zip(sup, seg.support_ids):
        if settle:
            delta[np.isclose(nodes, x_s, atol=1e-9)] = bridge.support_displacement(sid)
    return nodes, is_sup, force, delta


class _SegmentSolution:
    """Exact static solution on one segment; callable for w and derivatives.

    The 4 coefficients of each interval multiply the basis chosen by
    :func:`_interval_rows`.  When a bounded (tension) basis is in use, the
    condition rows on the d-th derivative are divided by ``k^d`` before the
    solve, so that the boundary-layer entries of every row are of the same
    size ``1/k^2`` (instead of ranging from ``1/k^2`` for ``w`` to ``k`` for
    ``w'''``) and the partial pivoting of ``np.linalg.solve`` compares like
    with like.  (Column scaling would not change the pivoting.)
    """

    def __init__(self, bridge, seg, q, loads, Mo, settle=True):
        EI, lam, qEI = bridge.EI, bridge.P / bridge.EI, q / bridge.EI
        nodes, is_sup, force, delta = _segment_nodes(bridge, seg, loads, settle)
        n = nodes.size - 1
        h = np.diff(nodes)
        A = np.zeros((4 * n, 4 * n))
        rhs = np.zeros(4 * n)
        order = np.zeros(4 * n, dtype=int)    # derivative each condition row is on
        r = 0

        def end(i, t):
            return _interval_rows(lam, qEI, np.array([t]), h[i])

        def row(d, value, *blocks):
            nonlocal r
            for cols, vals in blocks:
                A[r, cols] = vals
            rhs[r], order[r] = value, d
            r += 1

        # left end of the segment: w = delta, EI w'' = -Mo
        B, p = end(0, 0.0)
        S = slice(0, 4)
        row(0, delta[0] - p[0, 0], (S, B[0, 0]))
        row(2, -Mo / EI - p[2, 0], (S, B[2, 0]))
        for i in range(n - 1):
            Bl, pl = end(i, h[i])
            Br, pr = end(i + 1, 0.0)
            L, R = slice(4 * i, 4 * i + 4), slice(4 * i + 4, 4 * i + 8)
            j = i + 1
            if is_sup[j]:
                row(0, delta[j] - pl[0, 0], (L, Bl[0, 0]))
                row(0, delta[j] - pr[0, 0], (R, Br[0, 0]))
            else:
                row(0, pr[0, 0] - pl[0, 0], (L, Bl[0, 0]), (R, -Br[0, 0]))
                row(3, force[j] / EI + pl[3, 0] - pr[3, 0], (L, -Bl[3, 0]), (R, Br[3, 0]))
            for d in (1, 2):
                row(d, pr[d, 0] - pl[d, 0], (L, Bl[d, 0]), (R, -Br[d, 0]))
        B, p = end(n - 1, h[-1])
        S = slice(4 * (n - 1), 4 * n)
        row(0, delta[-1] - p[0, 0], (S, B[0, 0]))
        row(2, -Mo / EI - p[2, 0], (S, B[2, 0]))
        if np.any(is_bounded(lam, h)):
            scale = np.sqrt(-lam) ** -order.astype(float)
            A, rhs = A * scale[:, None], rhs * scale
        self.coef = np.linalg.solve(A, rhs).reshape(n, 4)
        self.nodes, self.h, self.lam, self.qEI = nodes, h, lam, qEI

    def __call__(self, x, derivative=0):
        """w or its derivative(s) at x; `derivative` an int or a tuple of ints."""
        x = np.asarray(x, dtype=float)
        i = np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, self.nodes.size - 2)
        t = x - self.nodes[i]
        B, p = _interval_rows(self.lam, self.qEI, t, self.h[i])
        c = self.coef[i]
        if isinstance(derivative, tuple):
            return [np.einsum("nk,nk->n", B[d], c) + p[d] for d in derivative]
        return np.einsum("nk,nk->n", B[derivative], c) + p[derivative]


def beam_column_deflection(bridge, x, q=0.0, loads=(), Mo=0.0, settle=True, derivative=0):
    """Exact static deflection of the beam-column (module docstring), m, upward positive.

    Parameters
    ----------
    bridge : Bridge
        Geometry, ``EI``, axial force ``P`` and settlements.
    x : array_like, shape (n_x,)
        Positions (m), ``0 <= x <= L``.
    q : float
        Uniform load (N/m, upward positive; self-weight is ``-m g``).
    loads : sequence of (position [m], force [N, upward +])
        Point loads.
    Mo : float
        End moment of every segment (N m, positive for upward camber).
    settle : bool
        Impose the bridge's support settlements.
    derivative : int or tuple of int
        0 to 3: w and its first three x-derivatives; a tuple returns a list.

    Returns
    -------
    ndarray, shape (n_x,), or a list of them
    """
    check_instance("bridge", bridge, Bridge, "(bvi_lib.Bridge)")
    x = check_positions("x", x, 0.0, bridge.length)
    ders = derivative if isinstance(derivative, tuple) else (derivative,)
    out = [np.zeros(x.size) for _ in ders]
    segs = bridge.segments
    for s, seg in enumerate(segs):
        last = s == len(segs) - 1
        inside = (x >= seg.x0) & ((x < seg.x1) | (last & (x <= seg.x1)))
        if np.any(inside):
            vals = _SegmentSolution(bridge, seg, q, list(loads), Mo, settle)(x[inside], ders)
            for o, v in zip(out, vals):
                o[inside] = v
    return out if isinstance(derivative, tuple) else out[0]
