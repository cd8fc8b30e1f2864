"""Admissible functions for the Rayleigh-Ritz modal analysis (thesis
Eq. 2.13, "free vibrating beam eigenfunctions and polynomials" after
Zhou [14]).

On one segment (an independent beam of length ``L_s`` with its end supports
at ``xi = 0, 1`` and interior supports at ``xi_k``, ``xi = (x - x0)/L_s``)
the j-th function is the j-th eigenfunction of the freely vibrating beam on
its *end* supports only -- ``sin(j pi xi)`` -- corrected by polynomials that
restore zero displacement at the interior supports::

    phi_j(xi) = sin(j pi xi) - sum_k sin(j pi xi_k) l_k(xi)

    l_k(xi) = xi (1 - xi) prod_{i != k} (xi - xi_i)
              / [xi_k (1 - xi_k) prod_{i != k} (xi_k - xi_i)]

so ``l_k`` vanishes at both ends and at the other interior supports and is
1 at ``xi_k``.  For two equal spans ``l = 4 xi (1 - xi)``.  On a single span
the functions are the exact simply supported modes.

Evidence that this is the thesis's basis: with 16 functions it gives the
"present study" two-span column of Table 2.2 to the printed digits (9.53,
30.90, 64.57, 110.64, 169.29 Hz), with 12 functions the "proposed method"
column of Table 3.1 to within 0.03 % (9.533, 30.958, 64.812, 111.391,
171.404 vs 9.533, 30.960, 64.820, 111.413, 171.451 Hz); see
tests/test_modal.py and data/README.md.

Why the thesis's even modes sit above the exact ones
----------------------------------------------------
Every ``phi_j`` is smooth over the whole continuous beam, while an exact mode
of a continuous beam has a jump in its third derivative (the shear force) at
each interior support, where the support reaction acts.  On two equal spans
the antisymmetric modes (1, 3, 5, ...) do not load the interior support:
they are ``sin(2 j pi xi)``, members of the basis, and come out exact.  The
symmetric modes (2, 4, 6, ...) do load it; Rayleigh-Ritz approximates them
from above (upper bounds) and, the kink being unrepresentable, converges
only algebraically with the number of functions.
"""
from __future__ import annotations

import numpy as np


def support_polynomials(xi_interior: np.ndarray):
    """The polynomials ``l_k`` of the module docstring, as numpy Polynomials."""
    xi_interior = np.asarray(xi_interior, dtype=float)
    polys = []
    for k, xk in enumerate(xi_interior):
        others = np.delete(xi_interior, k)
        num = np.polynomial.Polynomial.fromroots(np.concatenate([[0.0, 1.0], others]))
        polys.append(num / num(xk))
    return polys


def admissible_functions(n: int, xi_supports: np.ndarray, xi: np.ndarray, length: float):
    """Admissible functions and their x-derivatives on one segment.

    Parameters
    ----------
    n : int
        Number of functions (thesis ``m`` in Eq. 2.16).
    xi_supports : ndarray
        Support positions on [0, 1] (ends included).
    xi : ndarray, shape (n_x,)
        Evaluation points on [0, 1].
    length : float
        Segment length in m (to turn xi-derivatives into x-derivatives).

    Returns
    -------
    phi, dphi, ddphi : ndarray, shape (n, n_x)
        ``phi_j``, ``d phi_j / dx`` (1/m), ``d^2 phi_j / dx^2`` (1/m^2).
    """
    n = int(n)
    if n < 1:
        raise ValueError(f"number of admissible functions must be >= 1, got {n!r}")
    xi = np.asarray(xi, dtype=float)
    xi_sup = np.sort(np.asarray(xi_supports, dtype=float))
    interior = xi_sup[(xi_sup > 1e-12) & (xi_sup < 1 - 1e-12)]
    k = np.pi * np.arange(1, n + 1)[:, None]
    s, c = np.sin(k * xi), np.cos(k * xi)
    phi, dphi, ddphi = s, k * c, -k**2 * s
    for xk, lk in zip(interior, support_polynomials(interior)):
        amp = np.sin(k * xk)                                  # (n, 1)
        phi = phi - amp * lk(xi)
        dphi = dphi - amp * lk.deriv(1)(xi)
        ddphi = ddphi - amp * lk.deriv(2)(xi)
    return phi, dphi / length, ddphi / length**2
