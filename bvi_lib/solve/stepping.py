"""The time stepping of a run: :func:`initial_state` and :func:`run_kernel` (thesis Sections 2.3.4,
3.3.4, 4.3.5; Fig. 2.3).

The vehicles start in static equilibrium on the road, the bridge at rest
(relative to its static equilibrium without vehicles); the compiled kernels of
:mod:`bvi_lib.solve.newmark` then step the coupled equations, and a run that
diverges or does not converge raises :class:`ConvergenceError` naming the time
and the step.

Units: SI; displacements upward positive; contact forces on the bridge upward
positive.
"""
from __future__ import annotations

import numpy as np

from . import newmark, precompute
from .convoy import Convoy


class ConvergenceError(RuntimeError):
    """The iterative scheme did not converge, or the run diverged."""



def initial_state(convoy: Convoy, n_modes: int, phi0, u00, du00):
    """Bridge at rest, vehicles in static equilibrium on the approach: X0, X0', X0''
    each of shape (n_modes + n_dof,)."""
    nb, nv = n_modes, convoy.n_dof
    A, kc, cc = convoy.A, convoy.kc, convoy.cc
    X0 = np.zeros(nb + nv)
    Xd0 = np.zeros_like(X0)
    Xdd0 = np.zeros_like(X0)
    with np.errstate(over="ignore", invalid="ignore"):
        if nv:
            X0[nb:] = np.linalg.solve(convoy.K, A.T @ (kc * u00))
            Xdd0[nb:] = np.linalg.solve(convoy.M, A.T @ (kc * u00 + cc * du00) - convoy.K @ X0[nb:])
        F0 = kc * (A @ X0[nb:] - u00) - cc * du00 - convoy.Ws
        Xdd0[:nb] = phi0.T @ F0
    if not (np.all(np.isfinite(X0)) and np.all(np.isfinite(Xdd0))):
        raise ConvergenceError("the simulation diverged at t = 0 (non-finite initial state: "
                               "check the road profile and the vehicle parameters)")
    return X0, Xd0, Xdd0


def run_kernel(scheme, modes, convoy: Convoy, phi, dphi, u0, du0, speed, dt, X0, Xd0, Xdd0, tol, max_iter, t,
               rows=None):
    """Time stepping (:mod:`bvi_lib.solve.newmark`); the histories q, qd, qdd, Z, Zd, Zdd, F
    and the iterations per step, or ConvergenceError saying where and why.

    With ``phi = dphi = None`` (coupled scheme only) ``rows(lo, hi)`` gives the mode
    values and slopes of the steps ``lo:hi``, and the kernel runs on blocks of
    :data:`~bvi_lib.solve.precompute.AXLE_BLOCK_STEPS` steps, each starting from the last
    state of the one before: bit for bit the run on the whole table (the kernel's
    first step of a block only records the state it is given), without that table.
    """
    ns, na = u0.shape
    nb = modes.n_modes
    nv = convoy.n_dof
    out = dict(q=np.zeros((ns, nb)), qd=np.zeros((ns, nb)), qdd=np.zeros((ns, nb)),
               Z=np.zeros((ns, nv)), Zd=np.zeros((ns, nv)), Zdd=np.zeros((ns, nv)), F=np.zeros((ns, na)))
    iters = np.ones(ns, dtype=np.int64)
    bridge = (modes.omega**2, 2 * modes.bridge.zeta * modes.omega)
    vehicle = (convoy.M, convoy.C, convoy.K, convoy.A, convoy.kc, convoy.cc, convoy.Ws)
    k = newmark.newmark_constants(dt)
    hist = (out["q"], out["qd"], out["qdd"], out["Z"], out["Zd"], out["Zdd"], out["F"])
    if scheme == "coupled":
        blocks = convoy.blocks()
        if phi is not None:
            status, step = newmark.run_convoy(bridge, vehicle, blocks, (phi, dphi, u0, du0), speed, k,
                                              (X0, Xd0, Xdd0), hist)
        else:
            lo, state = 0, (X0, Xd0, Xdd0)
            while True:
                hi = min(lo + precompute.AXLE_BLOCK_STEPS, ns)
                p, dp = rows(lo, hi)
                status, step = newmark.run_convoy(bridge, vehicle, blocks, (p, dp, u0[lo:hi], du0[lo:hi]), speed,
                                                  k, state, tuple(h[lo:hi] for h in hist))
                step += lo
                if status != newmark.OK or hi == ns:
                    break
                state = tuple(np.concatenate((out[b][hi - 1], out[v][hi - 1]))
                              for b, v in (("q", "Z"), ("qd", "Zd"), ("qdd", "Zdd")))
                lo = hi - 1
    else:
        status, step = newmark.run_iterative(bridge, vehicle, (phi, dphi, u0, du0), speed, k, (X0, Xd0, Xdd0),
                                             (float(tol), 1e-9, int(max_iter)), hist, iters)
    hint = "; the coupled scheme solves the same equations without iterating: use scheme='coupled'"
    if status == newmark.DIVERGED:
        raise ConvergenceError(f"the simulation diverged at t = {t[step]:.6g} s (step {step})"
                               + (" (the vehicle-bridge iteration)" + hint if scheme == "iterative" else ""))
    if status == newmark.NOT_CONVERGED:
        raise ConvergenceError(
            f"the iterative scheme did not converge to tol = {tol:g} within {max_iter} iterations "
            f"at t = {t[step]:.6g} s (step {step}): contact forces, bridge state and equilibrium must all "
            f"settle; reduce dt or raise max_iter, or (stiff tires, a vehicle heavy against the bridge)" + hint)
    return out, iters
