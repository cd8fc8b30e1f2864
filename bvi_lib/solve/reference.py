"""Independent reference solutions for verifying the Newmark solver.

- :func:`fryba_moving_force`: the analytical series for a constant force
  crossing a simply supported beam (Fryba, *Vibration of Solids and
  Structures under Moving Loads*, 1972, Ch. 1), damped or not: every mode is a
  forced oscillator ``x'' + 2 zeta w x' + w^2 x = F0 sin(Omega t)`` solved in
  closed form from rest.
- :func:`ode_reference`: the same vehicle-bridge equations as
  :func:`bvi_lib.simulate` for simply supported single spans, written
  independently as a first-order ODE with the exact sine modes and
  integrated by scipy's adaptive DOP853 (no Newmark, no precomputed tables).
- :func:`newmark_sdof_free`: the exact discrete response of Newmark's average
  acceleration rule for an undamped oscillator (period elongation only).
- :func:`yang_contact_point`: Yang, Lin and Yau (2004)'s closed form of the
  bridge deflection under a light moving vehicle (first mode, undamped), whose
  lines are the driving frequency ``v/L`` and the shifted bridge frequencies
  ``f_b -+ v/(2L)``.

Units SI, displacements upward positive, forces on the bridge upward positive.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from scipy.integrate import solve_ivp

from ..model import fe
from .newmark import integrate_linear, newmark_constants


def _ss_modes(bridge, n_modes):
    if bridge.n_spans != 1:
        raise ValueError("the reference solutions are for a single simply supported span")
    L = bridge.length
    j = np.arange(1, n_modes + 1)
    omega = (j * np.pi / L) ** 2 * np.sqrt(bridge.EI / bridge.m)
    if bridge.P:
        omega = omega * np.sqrt(1 - bridge.P * L**2 / (j**2 * np.pi**2 * bridge.EI))
    amp = np.sqrt(2.0 / (bridge.m * L))
    return j, omega, amp, L


def fryba_moving_force(bridge, P: float, speed: float, x: float, t, n_modes: int = 10) -> np.ndarray:
    """Deflection at x (m, up +) of a simply supported beam under a downward
    force P (N) entering at t = 0 with constant speed, for ``0 <= t <= L/v``.

    Parameters
    ----------
    bridge : Bridge (single span; EI, m, zeta, P used)
    P : float
    speed : float
    x : float
    t : array_like, shape (n_t,)

    Returns
    -------
    ndarray, shape (n_t,)
    """
    t = np.asarray(t, dtype=float)
    j, omega, amp, L = _ss_modes(bridge, n_modes)
    if np.any(t > L / speed + 1e-12):
        raise ValueError("the series holds while the force is on the beam, t <= L/v")
    zeta = bridge.zeta
    out = np.zeros_like(t)
    for jj, w in zip(j, omega):
        Om = jj * np.pi * speed / L
        F0 = -P * amp
        den = np.hypot(w * w - Om * Om, 2 * zeta * w * Om)
        if den < 1e-9 * w * w:                       # undamped resonance (critical speed)
            out += amp * np.sin(jj * np.pi * x / L) * F0 / (2 * w * w) * (np.sin(w * t) - w * t * np.cos(w * t))
            continue
        X = F0 / den
        th = np.arctan2(2 * zeta * w * Om, w * w - Om * Om)
        wd = w * np.sqrt(1 - zeta**2)
        A = X * np.sin(th)
        B = (zeta * w * A - X * Om * np.cos(th)) / wd
        xj = X * np.sin(Om * t - th) + np.exp(-zeta * w * t) * (A * np.cos(wd * t) + B * np.sin(wd * t))
        out += amp * np.sin(jj * np.pi * x / L) * xj
    return out


def ode_reference(bridge, vehicle, speed: float, t_eval, n_modes: int = 10, rtol: float = 1e-10):
    """Vehicle on a simply supported span, integrated as an ODE (DOP853).

    The vehicle (any of :mod:`bvi_lib.model.vehicles`) enters at t = 0 in static
    equilibrium on a flat approach; smooth road, no initial deflection.

    Returns
    -------
    ReferenceRun
    """
    sys_ = vehicle.system()
    j, omega, amp, L = _ss_modes(bridge, n_modes)
    zeta = bridge.zeta
    nb, nv = n_modes, sys_.n_dof
    Minv = np.linalg.inv(sys_.M) if nv else np.zeros((0, 0))

    def modes_at(xk):
        on = (xk >= 0) & (xk <= L)
        W = np.where(on[:, None], amp * np.sin(np.outer(xk, j) * np.pi / L), 0.0)
        dW = np.where(on[:, None], amp * (j * np.pi / L) * np.cos(np.outer(xk, j) * np.pi / L), 0.0)
        return W, dW

    def forces(t, y):
        q, qd = y[:nb], y[nb:2 * nb]
        Z, Zd = y[2 * nb:2 * nb + nv], y[2 * nb + nv:]
        W, dW = modes_at(speed * t - sys_.offsets)
        u = W @ q
        ud = W @ qd + speed * dW @ q
        F = sys_.kc * (sys_.a @ Z - u) + sys_.cc * (sys_.a @ Zd - ud) - sys_.Ws
        return F, W

    def rhs(t, y):
        q, qd = y[:nb], y[nb:2 * nb]
        Z, Zd = y[2 * nb:2 * nb + nv], y[2 * nb + nv:]
        F, W = forces(t, y)
        qdd = -2 * zeta * omega * qd - omega**2 * q + W.T @ F
        Fv = -(sys_.a.T @ (F + sys_.Ws))             # contact springs act on the vehicle
        Kint = sys_.K - (sys_.a.T * sys_.kc) @ sys_.a
        Cint = sys_.C - (sys_.a.T * sys_.cc) @ sys_.a
        Zdd = Minv @ (Fv - Kint @ Z - Cint @ Zd) if nv else np.zeros(0)
        return np.concatenate([qd, qdd, Zd, Zdd])

    t_eval = np.asarray(t_eval, dtype=float)
    y0 = np.zeros(2 * nb + 2 * nv)
    sol = solve_ivp(rhs, (t_eval[0], t_eval[-1]), y0, method="DOP853", t_eval=t_eval,
                    rtol=rtol, atol=1e-14, max_step=(L / speed) / 400)
    if not sol.success:
        raise RuntimeError(f"reference integration failed: {sol.message}")
    Y = sol.y.T
    F = np.array([forces(tt, yy)[0] for tt, yy in zip(sol.t, Y)])
    Zdd = np.array([rhs(tt, yy)[2 * nb + nv:] for tt, yy in zip(sol.t, Y)]) if nv else np.zeros((sol.t.size, 0))
    q = Y[:, :nb]
    mid = q @ (amp * np.sin(j * np.pi / 2))
    return ReferenceRun(sol.t, q, Y[:, 2 * nb:2 * nb + nv], Zdd, mid, F)


@dataclass(frozen=True)
class ReferenceRun:
    """A vehicle crossing integrated independently (:func:`ode_reference`).

    Attributes
    ----------
    t : ndarray, shape (n_t,)
    q : ndarray, shape (n_t, n_modes)
        Modal coordinates of the exact simply supported modes.
    Z, Zdd : ndarray, shape (n_t, n_dof)
        Vehicle DOFs and their accelerations (body first).
    midspan : ndarray, shape (n_t,)
        Midspan deflection (m, up +).
    F : ndarray, shape (n_t, n_axles)
        Contact forces on the bridge (N, up +).
    """

    t: np.ndarray
    q: np.ndarray
    Z: np.ndarray
    Zdd: np.ndarray
    midspan: np.ndarray
    F: np.ndarray


@dataclass(frozen=True)
class PointHistory:
    """Displacement and acceleration histories at one point (:func:`fe_direct_time_history`).

    Attributes
    ----------
    t, w, a : ndarray, shape (n_t,)
        Time (s), displacement (m, up +), acceleration (m/s^2).
    """

    t: np.ndarray
    w: np.ndarray
    a: np.ndarray


def yang_contact_point(bridge, P: float, speed: float, t, derivative: int = 0) -> np.ndarray:
    """Deflection at the contact point of a light vehicle (weight `P`, N) on a simply
    supported, undamped span, first mode only (Yang, Lin and Yau 2004, Eq. 12 form)::

        u_c(t) = w(v t, t) = q_st / (2 (1 - S^2)) [1 - cos(2 w_d t)
                 - S cos((w_b - w_d) t) + S cos((w_b + w_d) t)],

    ``q_st = -2 P L^3 / (pi^4 EI)`` (up positive), ``w_d = pi v / L``,
    ``w_b = (pi / L)^2 sqrt(EI / m)``, ``S = w_d / w_b``.  The vehicle's own
    inertia is neglected (its mass small against the bridge's).

    Parameters
    ----------
    bridge : Bridge
        One span, no prestress.
    P : float
        Vehicle weight (N), > 0 downwards.
    speed : float
    t : array_like
        Times (s), 0 when the vehicle enters.
    derivative : {0, 2}
        The deflection (m) or its second time derivative (m/s^2).
    """
    j, omega, amp, L = _ss_modes(bridge, 1)
    wb = float(omega[0])
    wd = np.pi * speed / L
    S = wd / wb
    c = -2 * P * L**3 / (np.pi**4 * bridge.EI) / (2 * (1 - S**2))
    t = np.asarray(t, dtype=float)
    if derivative == 0:
        return c * (1 - np.cos(2 * wd * t) - S * np.cos((wb - wd) * t) + S * np.cos((wb + wd) * t))
    if derivative == 2:
        return c * (4 * wd**2 * np.cos(2 * wd * t) + S * (wb - wd) ** 2 * np.cos((wb - wd) * t)
                    - S * (wb + wd) ** 2 * np.cos((wb + wd) * t))
    raise ValueError(f"derivative must be 0 or 2, got {derivative!r}")


def newmark_sdof_free(omega: float, dt: float, n_steps: int, x0: float = 1.0) -> np.ndarray:
    """Exact discrete Newmark (beta = 1/4, gamma = 1/2) free response of an
    undamped oscillator released from x0 at rest: ``x_n = x0 cos(n Omega dt)``
    with ``tan(Omega dt / 2) = omega dt / 2`` (no amplitude error)."""
    Om = 2.0 * np.arctan(omega * dt / 2.0) / dt
    return x0 * np.cos(Om * dt * np.arange(n_steps))


def fe_direct_time_history(bridge, x0: float, force, t, x_out: float, n_el_per_span: int = 40) -> PointHistory:
    """Direct Newmark integration of the full finite-element model (no modal
    truncation) under a point force F(t) at ``x0`` -- the independent
    replacement for the thesis's Abaqus run of Fig. 3.6.

    Damping: the modal ratio ``bridge.zeta`` on *every* FE mode, i.e.
    ``C = M Phi diag(2 zeta w) Phi^T M``.  ``x0`` and ``x_out`` must be mesh
    nodes (multiples of span / n_el_per_span).  Returns the :class:`PointHistory` at x_out.
    """
    if len(bridge.segments) != 1:
        raise ValueError("continuous bridges only")
    mesh = fe.mesh_segment(bridge, bridge.segments[0], n_el_per_span)
    K = (mesh.K - bridge.P * mesh.KG1).toarray()
    M = mesh.M.toarray()
    w2, Phi = sla.eigh(K, M)
    MPhi = M @ Phi
    C = MPhi @ np.diag(2 * bridge.zeta * np.sqrt(w2)) @ MPhi.T

    def dof(x):
        i = np.flatnonzero(np.isclose(mesh.nodes, x, atol=1e-9))
        if i.size != 1:
            raise ValueError(f"x = {x} is not a mesh node")
        j = np.flatnonzero(mesh.free == 2 * i[0])
        return j[0]

    i_in, i_out = dof(x0), dof(x_out)
    t = np.asarray(t, dtype=float)
    dt = t[1] - t[0]
    F = np.asarray(force(t) if callable(force) else force, dtype=float)
    a0, a1 = newmark_constants(dt)[:2]
    lu = sla.lu_factor(K + a0 * M + a1 * C)
    n = K.shape[0]
    f = np.zeros((t.size, n))
    f[:, i_in] = F
    u, _, acc = integrate_linear(lambda r: sla.lu_solve(lu, r), lambda y: M @ y, lambda y: C @ y, f, dt,
                                 np.zeros(n), np.zeros(n), np.linalg.solve(M, f[0]))
    w_out, a_out = u[:, i_out], acc[:, i_out]
    return PointHistory(t, w_out, a_out)
