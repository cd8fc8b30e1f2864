"""Bridge response to a prescribed point force at a fixed position
(thesis Section 3.4.2, Fig. 3.6: a 90 kN sinusoidal load at mid first span).

Modal superposition with mass-normalised modes: every mode is an
independent oscillator ``q'' + 2 zeta w q' + w^2 q = W_i(x0) F(t)``,
integrated by the same Newmark update as the vehicle problems (gamma = 1/2,
beta = 1/4; :func:`bvi_lib.solve.newmark.integrate_linear`).  Displacements relative to the static equilibrium, upward
positive; F upward positive (N).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.modal import ModalBasis
from .newmark import integrate_linear, newmark_constants


def point_load_response(modes: ModalBasis, x0: float, force, t) -> "ModalResponse":
    """Modal Newmark response to ``F(t)`` applied at ``x0``.

    Parameters
    ----------
    modes : ModalBasis
    x0 : float
        Load position (m).
    force : callable or array_like, shape (n_t,)
        F(t) in N (upward positive), or its samples at `t`.
    t : array_like, shape (n_t,)
        Uniform time grid starting at 0 (s).

    Returns
    -------
    ModalResponse
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2 or t[0] != 0.0:
        raise ValueError("t must be a uniform 1-D grid starting at 0")
    dt = t[1] - t[0]
    if dt <= 0 or not np.allclose(np.diff(t), dt, rtol=1e-9, atol=0):
        raise ValueError("t must be uniform and increasing")
    F = np.asarray(force(t) if callable(force) else force, dtype=float)
    if F.shape != t.shape or not np.all(np.isfinite(F)):
        raise ValueError("force must give finite values on t")
    W0 = modes.shapes([x0])[:, 0]
    w, zeta = modes.omega, modes.bridge.zeta
    c, k = 2 * zeta * w, w**2
    a0, a1 = newmark_constants(dt)[:2]
    keff = k + a0 + a1 * c
    fq = W0[None, :] * F[:, None]                     # modal loads, (n_t, n_modes)
    q, qd, qdd = integrate_linear(lambda r: r / keff, lambda y: y, lambda y: c * y, fq, dt,
                                  np.zeros(w.size), np.zeros(w.size), fq[0])
    return ModalResponse(modes, t, q, qd, qdd)


@dataclass(frozen=True)
class ModalResponse:
    """A bridge response in modal coordinates and the fields it makes.

    Attributes
    ----------
    modes : ModalBasis
    t : ndarray, shape (n_t,)
        Time (s).
    q, qd, qdd : ndarray, shape (n_t, n_modes)
        Modal coordinates and their rates (relative to static equilibrium).
    """

    modes: ModalBasis
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    def _field(self, coords, x):
        scalar = np.ndim(x) == 0
        W = self.modes.shapes(np.atleast_1d(x))                  # (n_modes, n_x)
        return coords @ W[:, 0] if scalar else coords @ W

    def displacement(self, x) -> np.ndarray:
        """w(x, t) (m, up +): shape (n_t,) for scalar x, (n_t, n_x) otherwise."""
        return self._field(self.q, x)

    def velocity(self, x) -> np.ndarray:
        """Velocity at x (m/s), shapes as :meth:`displacement`."""
        return self._field(self.qd, x)

    def acceleration(self, x) -> np.ndarray:
        """Acceleration at x (m/s^2), shapes as :meth:`displacement`."""
        return self._field(self.qdd, x)
