"""Piecewise cubic Hermite tables over the spans of a bridge, evaluated compiled.

:mod:`bvi_lib.solve.precompute` tabulates the mode shapes and the road (initial
deflection + roughness) on fine grids, span by span, and every run
evaluates them at the axle positions of every step.  :class:`HermiteTable`
holds such a table; :func:`hermite_fill` evaluates it (numba), with the
interval choice and the floating-point operations of scipy's
``CubicHermiteSpline`` / ``PPoly`` in the same order, so the values are the
same bits as scipy's (tests/test_simulate.py).  Against scipy's evaluation
span by span with masks, this took the axle tables of 40 modes at
dt = 1e-5 3.4x faster, and importing bvi_lib no longer loads
scipy.interpolate.

A module of its own because numba's disk cache of a compiled function is
invalidated by any edit of its source file: the tables' code changes far
less often than :mod:`bvi_lib.solve.precompute`.

Units: those of the tabulated quantity (m for displacements, upward positive).
"""
from __future__ import annotations

import numpy as np
from numba import njit


def hermite_coefficients(x, y, dydx):
    """Coefficients of the cubic Hermite interpolant through values `y` and slopes `dydx` at the
    nodes `x`, highest power first: shape (4, n_x - 1) + y.shape[1:].  The arithmetic of
    ``scipy.interpolate.CubicHermiteSpline`` (its ``c``), operation for operation, so the same
    bits (tests/test_simulate.py), without importing scipy.interpolate (a fifth of ``import bvi_lib``)."""
    x, y, dydx = (np.asarray(a, dtype=float) for a in (x, y, dydx))
    dxr = np.diff(x).reshape((x.size - 1,) + (1,) * (y.ndim - 1))
    slope = np.diff(y, axis=0) / dxr
    t = (dydx[:-1] + dydx[1:] - 2 * slope) / dxr
    return np.stack((t / dxr, (slope - dydx[:-1]) / dxr - t, dydx[:-1], y[:-1]))


class HermiteTable:
    """Piecewise cubic Hermite interpolation over the spans of a bridge, evaluated compiled.

    Parameters
    ----------
    edges : ndarray, shape (n_spans + 1,)
        The supports (m).
    nodes : list of (g, y, dydx)
        Per span: its nodes from its left to its right support, shape (n_g,), and the values
        and slopes there, shape (n_g, n_out), or (n_g,) (then the table returns 1-D arrays).

    Calling it with positions x, shape (n_x,), returns the values and slopes, each of
    shape (n_x, n_out) (or (n_x,)).  A point belongs to the span
    ``searchsorted(edges, x, "right") - 1`` (clipped to the spans: the inner support to
    the span on its right) and is evaluated by :func:`hermite_fill`, which takes the
    interval and performs the operations of scipy's ``PPoly`` evaluation in its order:
    the same bits as ``CubicHermiteSpline(g, y, dydx)(x)`` and its derivative on that
    span (tests/test_simulate.py), without the per-span masks and copies.
    """

    def __init__(self, edges, nodes):
        self.edges = np.asarray(edges, dtype=float)
        self.nodes = nodes
        self.scalar = np.ndim(nodes[0][1]) == 1
        coef = [hermite_coefficients(*span) for span in nodes]
        knots = np.concatenate([np.asarray(span[0], dtype=float) for span in nodes])
        first = np.cumsum([0] + [len(span[0]) for span in nodes])
        coef = np.concatenate([c.reshape(4, c.shape[1], -1) for c in coef], axis=1)
        self._packed = (self.edges, knots, first, np.ascontiguousarray(coef))

    @property
    def n_out(self) -> int:
        return self._packed[3].shape[2]

    def __call__(self, x):
        """Values and slopes at x (n_x,): each (n_x, n_out), or (n_x,) for scalar values."""
        x = np.ascontiguousarray(x, dtype=float).reshape(-1, 1)
        W = np.zeros((x.shape[0], 1, self.n_out))
        dW = np.zeros_like(W)
        hermite_fill(x, np.ones(x.shape, dtype=bool), *self._packed, W, dW)
        if self.scalar:
            return W[:, 0, 0], dW[:, 0, 0]
        return W[:, 0], dW[:, 0]

    def fill(self, x, on, W, dW) -> None:
        """``W[n, k], dW[n, k] = self(x[n, k])`` where ``on[n, k]``, in place (the axle tables).

        Parameters
        ----------
        x : ndarray, shape (n_steps, n_axles)
        on : ndarray of bool, shape (n_steps, n_axles)
        W, dW : ndarray, shape (n_steps, n_axles, n_out), C-contiguous
            Left unchanged where ``on`` is False.
        """
        hermite_fill(np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(on, dtype=bool), *self._packed, W, dW)


@njit(cache=True)
def hermite_fill(x, on, edges, knots, first, coef, W, dW):
    """Cubic Hermite tables of several spans at the axle positions (:class:`HermiteTable`).

    Span ``s`` has the nodes ``knots[first[s]:first[s + 1]]`` and the polynomial
    coefficients ``coef[:, first[s] - s + i, :]`` on its interval ``i`` (scipy's
    ``PPoly.c`` of every span, concatenated), highest power first.  The span of a
    point is ``searchsorted(edges, x, "right") - 1`` clipped to the spans, its
    interval ``i`` the one with ``g[i] <= x < g[i + 1]`` (the last one at the right
    end, extrapolated beyond), and with ``t = x - g[i]`` the value and slope are
    summed as scipy's ``evaluate_poly1`` does: ``c3 + c2 t + c1 t^2 + c0 t^3`` and
    ``c2 + 2 c1 t + 3 c0 t^2`` with the powers built by repeated products.
    """
    ns, na = x.shape
    n_span = edges.size - 1
    nm = coef.shape[2]
    for k in range(na):
        s = 0
        i = 0
        for n in range(ns):
            if not on[n, k]:
                continue
            xv = x[n, k]
            if xv != xv:                                   # NaN in, NaN out (as scipy)
                for j in range(nm):
                    W[n, k, j] = np.nan
                    dW[n, k, j] = np.nan
                continue
            cnt = 0
            for e in range(edges.size):
                if edges[e] <= xv:
                    cnt += 1
            sp = min(max(cnt - 1, 0), n_span - 1)
            if sp != s:
                s = sp
                i = 0
            g0 = first[s]
            m = first[s + 1] - g0
            if not (knots[g0 + i] <= xv < knots[g0 + i + 1]):
                if i + 2 < m - 1 and knots[g0 + i + 1] <= xv < knots[g0 + i + 2]:
                    i += 1                                 # the next interval: an axle moving on
                elif xv >= knots[g0 + m - 1]:
                    i = m - 2                              # the right end (and beyond: extrapolated)
                elif xv < knots[g0]:
                    i = 0                                  # beyond the left end: extrapolated
                else:                                      # elsewhere: bisection
                    lo, hi = 0, m - 1
                    while hi - lo > 1:
                        mid = (lo + hi) // 2
                        if xv < knots[g0 + mid]:
                            hi = mid
                        else:
                            lo = mid
                    i = lo
            t = xv - knots[g0 + i]
            ci = g0 - s + i
            t2 = t * t
            t3 = t2 * t
            for j in range(nm):
                W[n, k, j] = ((coef[3, ci, j] + coef[2, ci, j] * t) + coef[1, ci, j] * t2) + coef[0, ci, j] * t3
                dW[n, k, j] = (coef[2, ci, j] + coef[1, ci, j] * t * 2.0) + coef[0, ci, j] * t2 * 3.0
