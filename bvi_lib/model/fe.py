"""Hermite-cubic finite elements for the bridge beam: the accurate reference
modal basis (``method="fe"``) and the buckling load.

Each node carries ``(w, theta = dw/dx)``; upward ``w`` positive, ``theta``
counter-clockwise positive (x to the right).  Element matrices are the
classical consistent ones (Przemieniecki 1968; Cook et al. 2002, Sec. 16.3):

- bending stiffness ``K_e = EI/l^3 [[12, 6l, -12, 6l], ...]``,
- geometric stiffness of a compressive axial force ``P`` (Eq. 2.7 ``K_G``
  discretised): ``K_Ge = P/(30 l) [[36, 3l, -36, 3l], ...]``,
- consistent mass ``M_e = m l/420 [[156, 22l, 54, -13l], ...]``.

The structure stiffness is ``K_e - K_Ge`` (compression softens).  Support
nodes have ``w`` removed; rotations stay free.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..infra.blas import one_thread

#: Elements per span of the reference basis.  Hermite cubics converge as h^4:
#: with 160 elements per span the tenth frequency of a single 18 m span is
#: within 1.1e-6 of the closed form (tests/test_fe.py).
DEFAULT_ELEMENTS_PER_SPAN = 160


def element_matrices(l: float, EI: float, m: float, P: float):
    """Consistent element matrices of a Hermite-cubic beam element.

    Returns
    -------
    K, KG, M : ndarray, shape (4, 4)
        Bending stiffness, geometric stiffness of the compressive force `P`,
        consistent mass.  DOF order ``(w1, theta1, w2, theta2)``.
    """
    K = EI / l**3 * np.array([
        [12, 6 * l, -12, 6 * l],
        [6 * l, 4 * l**2, -6 * l, 2 * l**2],
        [-12, -6 * l, 12, -6 * l],
        [6 * l, 2 * l**2, -6 * l, 4 * l**2]])
    KG = P / (30 * l) * np.array([
        [36, 3 * l, -36, 3 * l],
        [3 * l, 4 * l**2, -3 * l, -l**2],
        [-36, -3 * l, 36, -3 * l],
        [3 * l, -l**2, -3 * l, 4 * l**2]])
    M = m * l / 420 * np.array([
        [156, 22 * l, 54, -13 * l],
        [22 * l, 4 * l**2, 13 * l, -3 * l**2],
        [54, 13 * l, 156, -22 * l],
        [-13 * l, -3 * l**2, -22 * l, 4 * l**2]])
    return K, KG, M


@dataclass
class SegmentMesh:
    """Assembled matrices of one independent beam (free DOFs only).

    Attributes
    ----------
    nodes : ndarray, shape (n_nodes,)
        Global x of the nodes.
    free : ndarray of int
        Indices of the unconstrained DOFs in the full ``2 n_nodes`` vector.
    K, KG1, M : scipy.sparse.csc_matrix, shape (n_free, n_free)
        Bending stiffness, geometric stiffness per unit compressive force,
        mass.
    """

    nodes: np.ndarray
    free: np.ndarray
    K: np.ndarray
    KG1: np.ndarray
    M: np.ndarray

    def expand(self, v: np.ndarray) -> np.ndarray:
        """Full nodal DOF vectors from free-DOF vectors (columns)."""
        v = np.asarray(v)
        full = np.zeros((2 * self.nodes.size,) + v.shape[1:])
        full[self.free] = v
        return full


def mesh_segment(bridge, segment, n_el_per_span: int = DEFAULT_ELEMENTS_PER_SPAN) -> SegmentMesh:
    """Assemble the Hermite-cubic model of one segment of `bridge` (sparse)."""
    if int(n_el_per_span) < 1:
        raise ValueError(f"n_el_per_span must be >= 1, got {n_el_per_span!r}")
    sup = segment.supports
    nodes = [sup[:1]] + [np.linspace(a, b, int(n_el_per_span) + 1)[1:] for a, b in zip(sup[:-1], sup[1:])]
    nodes = np.concatenate(nodes)
    n_dof = 2 * nodes.size
    l = np.diff(nodes)
    # element matrices for every element at once: (n_el, 4, 4)
    ke, kge, me = (np.stack(mats) for mats in zip(*(element_matrices(li, bridge.EI, bridge.m, 1.0) for li in l)))
    dof = 2 * np.arange(l.size)[:, None] + np.arange(4)[None, :]          # (n_el, 4)
    rows = np.repeat(dof, 4, axis=1).ravel()
    cols = np.tile(dof, (1, 4)).ravel()
    support_nodes = np.searchsorted(nodes, sup)
    free = np.setdiff1d(np.arange(n_dof), 2 * support_nodes)

    def assemble(a):
        A = sp.coo_matrix((a.ravel(), (rows, cols)), shape=(n_dof, n_dof)).tocsr()
        return A[free][:, free].tocsc()

    return SegmentMesh(nodes, free, assemble(ke), assemble(kge), assemble(me))


def hermite(xi: np.ndarray, l: float | np.ndarray, derivative: int = 0) -> np.ndarray:
    """Hermite-cubic shape functions (or their x-derivatives) at local ``xi``.

    Parameters
    ----------
    xi : ndarray, shape (n,)
        Local coordinate in [0, 1].
    l : float or ndarray, shape (n,)
        Element length(s).
    derivative : {0, 1, 2}

    Returns
    -------
    ndarray, shape (4, n)
        Rows multiply ``(w1, theta1, w2, theta2)``.
    """
    xi = np.asarray(xi, dtype=float)
    l = np.broadcast_to(np.asarray(l, dtype=float), xi.shape)
    if derivative == 0:
        return np.array([1 - 3 * xi**2 + 2 * xi**3, l * (xi - 2 * xi**2 + xi**3),
                         3 * xi**2 - 2 * xi**3, l * (-xi**2 + xi**3)])
    if derivative == 1:
        return np.array([(-6 * xi + 6 * xi**2) / l, 1 - 4 * xi + 3 * xi**2,
                         (6 * xi - 6 * xi**2) / l, -2 * xi + 3 * xi**2])
    if derivative == 2:
        return np.array([(-6 + 12 * xi) / l**2, (-4 + 6 * xi) / l,
                         (6 - 12 * xi) / l**2, (-2 + 6 * xi) / l])
    raise ValueError(f"derivative must be 0, 1 or 2, got {derivative!r}")


def interpolate(nodes: np.ndarray, dofs: np.ndarray, x: np.ndarray, derivative: int = 0) -> np.ndarray:
    """Evaluate Hermite-interpolated fields at `x`.

    Parameters
    ----------
    nodes : ndarray, shape (n_nodes,)
    dofs : ndarray, shape (2 n_nodes, n_fields)
    x : ndarray, shape (n_x,), inside ``[nodes[0], nodes[-1]]``

    Returns
    -------
    ndarray, shape (n_fields, n_x)
    """
    x = np.asarray(x, dtype=float)
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    l = nodes[e + 1] - nodes[e]
    xi = (x - nodes[e]) / l
    N = hermite(xi, l, derivative)                       # (4, n_x)
    idx = 2 * e[None, :] + np.arange(4)[:, None]          # (4, n_x)
    return np.einsum("kn,knf->fn", N, dofs[idx])


#: Buckling loads computed in this process, keyed by what they depend on (:func:`buckling_load`).
_BUCKLING: dict = {}
BUCKLING_MEMO = 1024


def buckling_load(bridge, n_el_per_span: int = 40) -> float:
    """Smallest positive compressive force that buckles the bridge (N).

    Solves ``K v = P K_G1 v`` on every segment and returns the smallest
    ``P``.  Checked against ``pi^2 EI / L^2`` for a simply supported span in
    tests/test_fe.py.  ``K`` is ``EI`` times a matrix of the geometry and ``K_G1``
    does not hold ``EI``, so ``P_cr = EI * p_cr`` with ``p_cr`` of the spans and
    the continuity only: ``p_cr`` is kept per ``(spans, continuous,
    n_el_per_span)`` (the last :data:`BUCKLING_MEMO`), so that building a
    prestressed Bridge, which checks ``P < P_cr``, costs microseconds after the
    first of its geometry, whatever its rigidity (a drive-by cache key builds 16
    of them, and the effective-rigidity hypothesis gives each level its own EI).
    """
    key = (tuple(bridge.spans), bool(bridge.continuous), int(n_el_per_span))
    if key not in _BUCKLING:
        if len(_BUCKLING) >= BUCKLING_MEMO:
            _BUCKLING.pop(next(iter(_BUCKLING)))
        _BUCKLING[key] = _buckling_load(bridge, n_el_per_span) / float(bridge.EI)
    return float(bridge.EI) * _BUCKLING[key]


@one_thread                                          # a few hundred rows: see bvi_lib.infra.blas
def _buckling_load(bridge, n_el_per_span: int) -> float:
    P_cr = np.inf
    for seg in bridge.segments:
        mesh = mesh_segment(bridge, seg, n_el_per_span)
        mu = sla.eigh(mesh.KG1.toarray(), mesh.K.toarray(), eigvals_only=True)
        P_cr = min(P_cr, 1.0 / mu.max())
    return float(P_cr)
