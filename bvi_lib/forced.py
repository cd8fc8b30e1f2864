"""Bridge response to a prescribed point force at a fixed position
(thesis Section 3.4.2, Fig. 3.6: a 90 kN sinusoidal load at mid first span).

Modal superposition with mass-normalised modes: every mode is an
independent oscillator ``q'' + 2 zeta w q' + w^2 q = W_i(x0) F(t)``,
integrated by the same Newmark update as the vehicle problems (gamma = 1/2,
beta = 1/4; :func:`bvi_lib.newmark.integrate_linear`).  Displacements relative to the static equilibrium, upward
positive; F upward positive (N).
"""
from __future__ import annotations

import numpy as np

from .modal import ModalBasis
from .newmark import integrate_linear, newmark_constants


def point_load_response(modes: ModalBasis, x0: float, force, t) -> dict:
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
    dict with ``t``, ``q``, ``qd``, ``qdd`` (n_t, n_modes); use
    ``modes.shapes(x)`` to map to displacement / velocity / acceleration.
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
    return {"t": t, "q": q, "qd": qd, "qdd": qdd}
