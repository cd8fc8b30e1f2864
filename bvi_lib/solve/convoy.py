"""The vehicles of a run on one set of DOFs and axles: :class:`Convoy` (thesis Sections 2.3.4, 3.3.4).

A convoy keeps ``gap`` metres between the rear axle of a vehicle and the front
axle of the next, first vehicle in front; its block-diagonal matrices are the
vehicle part of the coupled equations (:mod:`bvi_lib.solve.newmark`).

Units: SI (m, kg, N/m, N s/m); displacements upward positive; the static axle
loads ``Ws`` are the weights the tires carry (N, > 0; the contact force on the
bridge is ``-Ws`` at rest, upward positive).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Convoy:
    """The vehicles of a run assembled on one set of DOFs and axles.

    Attributes
    ----------
    offsets : ndarray, shape (n_axles,)
        Distance of each axle behind the convoy's front axle (m).
    owner : ndarray of int, shape (n_axles,)
        Vehicle index of each axle.
    dof_offsets : ndarray of int, shape (n_vehicles,)
        First DOF of each vehicle.
    M, C, K : ndarray, shape (n_dof, n_dof)
        Block-diagonal vehicle matrices (contact springs and dashpots included).
    A : ndarray, shape (n_axles, n_dof)
        Contact attachment vectors.
    kc, cc, Ws : ndarray, shape (n_axles,)
        Contact stiffness, damping and static axle loads (zero with ``weight=False``).
    """

    offsets: np.ndarray
    owner: np.ndarray
    dof_offsets: np.ndarray
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    A: np.ndarray
    kc: np.ndarray
    cc: np.ndarray
    Ws: np.ndarray

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    def blocks(self) -> tuple:
        """The vehicles as independent blocks, the ``blocks`` argument of
        :func:`bvi_lib.solve.newmark.run_convoy`: ``(dof_lo, dof_hi)`` the DOF range of the vehicle
        of each DOF, shape (n_dof,), ``(adof_lo, adof_hi)`` that of each axle and
        ``(axle_lo, axle_hi)`` the axles of each axle's vehicle, shape (n_axles,) (int64).
        Computed once per convoy (a drive-by likelihood table runs one convoy 100 times per level);
        the kernels only read them."""
        return self.block_ranges

    @functools.cached_property
    def block_ranges(self) -> tuple:
        """:meth:`blocks`, kept with the convoy (a frozen dataclass: its arrays never change)."""
        nv, na = self.n_dof, self.offsets.size
        ends = np.append(self.dof_offsets, nv).astype(np.int64)
        dof_lo, dof_hi = np.zeros(nv, dtype=np.int64), np.zeros(nv, dtype=np.int64)
        for i in range(self.dof_offsets.size):
            dof_lo[ends[i]:ends[i + 1]], dof_hi[ends[i]:ends[i + 1]] = ends[i], ends[i + 1]
        owner = np.asarray(self.owner, dtype=np.int64)
        first = np.searchsorted(owner, owner, side="left").astype(np.int64)
        last = np.searchsorted(owner, owner, side="right").astype(np.int64)
        return dof_lo, dof_hi, ends[owner], ends[owner + 1], first, last

    @classmethod
    def of(cls, systems, gap: float, weight: bool = True) -> "Convoy":
        """Vehicles in order, `gap` metres from a rear axle to the next front axle."""
        offsets, owner, front = [], [], 0.0
        for i, s in enumerate(systems):
            offsets.extend(front + s.offsets)
            owner.extend([i] * s.n_axles)
            front += s.length + gap
        offsets, owner = np.asarray(offsets), np.asarray(owner)
        nv = sum(s.n_dof for s in systems)
        dof_off = np.cumsum([0] + [s.n_dof for s in systems])[:-1]
        M, C, K = (np.zeros((nv, nv)) for _ in range(3))
        A = np.zeros((offsets.size, nv))
        kc, cc, Ws = (np.concatenate([getattr(s, f) for s in systems]) for f in ("kc", "cc", "Ws"))
        if not weight:
            Ws = np.zeros_like(Ws)
        k = 0
        for s, o in zip(systems, dof_off):
            sl = slice(o, o + s.n_dof)
            M[sl, sl], C[sl, sl], K[sl, sl] = s.M, s.C, s.K
            A[k:k + s.n_axles, sl] = s.a
            k += s.n_axles
        return cls(offsets, owner, dof_off, M, C, K, A, kc, cc, Ws)


def vehicle_frequencies_hz(systems) -> np.ndarray:
    """Natural frequencies (Hz) of the vehicles on a rigid road (contact springs included)."""
    out = []
    for sys_ in systems:
        if sys_.n_dof:
            w2 = np.linalg.eigvals(np.linalg.solve(sys_.M, sys_.K)).real
            out.extend(np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi))
    return np.asarray(out)

