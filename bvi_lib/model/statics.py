"""Static deflections of the bridge: exact beam theory and the thesis's
truncated modal solutions.

Initial deflection (the shape the vehicle meets before it arrives)
------------------------------------------------------------------
- prestress camber, Eq. (2.10): ``(K_b - K_G) Q0 = W_Mo``, ``w0 = W Q0``;
- self-weight, Eq. (3.11) / (4.10): ``(K_b - K_G) Q0 = W_gL``;
- support settlement ``w_os``, Eq. (3.10): from the beam equation;
- their sum, Eq. (4.10).

The *exact* solutions are closed-form solutions of the beam-column equation with the axial
force ``P`` (compression positive), ``EI w'''' + P w'' = q``, on every interval between
supports and point loads: :func:`~bvi_lib.model.beam_column.beam_column_deflection` (its module
docstring gives the bases, the large-tension case and the boundary conditions).

Modal (truncated) solutions use mass-normalised modes, for which
``K_b - K_G = diag(omega_i^2)``; the settlement part is always exact, as in
the thesis (Eq. 3.10).  Units: m, N; ``w`` upward positive.
"""
from __future__ import annotations

import numpy as np

from ..infra.checks import check_array, check_instance, check_int, check_number, check_positions
# the exact beam-column solution; its public names stay importable from here
from .beam_column import KH_BOUNDED, beam_column_deflection, is_bounded  # noqa: F401
from .bridge import Bridge, G
from .modal import ModalBasis


def _check_x(bridge, x):
    check_instance("bridge", bridge, Bridge, "(bvi_lib.Bridge)")
    return check_positions("x", x, 0.0, bridge.length)


def _modal(modes, x, rhs):
    """``w = W diag(1/omega^2) rhs`` for mass-normalised modes."""
    return (rhs / modes.omega**2) @ modes.shapes(x)


def _check_modes(bridge, modes):
    check_instance("modes", modes, ModalBasis, "(from bvi_lib.modal_analysis)")
    if modes.bridge != bridge:
        raise ValueError("modes were computed for a different bridge")


def prestress_camber(bridge, x, modes=None) -> np.ndarray:
    """Camber ``w_{o,P}`` from the prestress end moments (Eq. 2.10), m, upward positive.

    Parameters
    ----------
    bridge : Bridge
    x : array_like, shape (n_x,)
    modes : ModalBasis, optional
        If given, the thesis's truncated modal solution with these modes;
        otherwise the exact beam-theory solution.

    Returns
    -------
    ndarray, shape (n_x,)
    """
    x = _check_x(bridge, x)
    if modes is None:
        return beam_column_deflection(bridge, x, Mo=bridge.Mo, settle=False)
    _check_modes(bridge, modes)
    return _modal(modes, x, modes.end_moment_load(bridge.Mo))


def gravity_deflection(bridge, x, modes=None) -> np.ndarray:
    """Self-weight deflection ``w_{o,g}`` (Eq. 3.11 / 4.10), m, upward positive.

    Computed whether or not ``bridge.gravity`` is set (see
    :func:`initial_deflection` for the switch).  Shape (n_x,).
    """
    x = _check_x(bridge, x)
    q = -bridge.m * G
    if modes is None:
        return beam_column_deflection(bridge, x, q=q, settle=False)
    _check_modes(bridge, modes)
    return _modal(modes, x, modes.uniform_load(q))


def settlement_deflection(bridge, x) -> np.ndarray:
    """Deflection ``w_{o,s}`` from support settlement (Eq. 3.10), exact, m.

    With a prestress ``P`` the beam-column equation is used, so the P-delta
    effect of the settled shape is included.  Shape (n_x,).
    """
    x = _check_x(bridge, x)
    return beam_column_deflection(bridge, x)


def initial_deflection(bridge, x, modes=None) -> np.ndarray:
    """Total initial deflection ``w_o`` (Eq. 4.10 with Eq. 3.10), m, upward positive.

    Sum of the prestress camber, the self-weight deflection (if
    ``bridge.gravity``) and the settlement deflection.  Exact by default;
    with `modes`, camber and self-weight are the thesis's truncated modal
    solutions (the settlement part stays exact, as in Eq. 3.10).

    Returns
    -------
    ndarray, shape (n_x,)
    """
    x = _check_x(bridge, x)
    q = -bridge.m * G if bridge.gravity else 0.0
    if modes is None:
        return beam_column_deflection(bridge, x, q=q, Mo=bridge.Mo)
    _check_modes(bridge, modes)
    rhs = modes.end_moment_load(bridge.Mo) + modes.uniform_load(q)
    return _modal(modes, x, rhs) + settlement_deflection(bridge, x)


def static_deflection(bridge, x, load_positions, loads, modes=None) -> np.ndarray:
    """Deflection under point loads alone, measured from the initial shape.

    This is ``D_s`` of the impact factor (Eq. 2.21): Eq. (2.8) with zero
    velocities and accelerations.  Loads off the bridge are ignored.

    Parameters
    ----------
    bridge : Bridge
    x : array_like, shape (n_x,)
        Where the deflection is wanted (m).
    load_positions : array_like, shape (n_loads,)
        Load positions (m from the left support).
    loads : array_like, shape (n_loads,)
        Forces in N, **upward positive** (a wheel weighing 30 kN is -3e4).
    modes : ModalBasis, optional
        Truncated modal solution with these modes (the thesis's way);
        exact beam theory otherwise.

    Returns
    -------
    ndarray, shape (n_x,)
    """
    x = _check_x(bridge, x)
    pos = check_array("load_positions", load_positions)
    F = check_array("loads", loads)
    if pos.shape != F.shape:
        raise ValueError(f"load_positions and loads must have the same length, got {pos.size} and {F.size}")
    on = (pos >= 0) & (pos <= bridge.length)
    pos, F = pos[on], F[on]
    if modes is None:
        return beam_column_deflection(bridge, x, loads=list(zip(pos, F)), settle=False)
    _check_modes(bridge, modes)
    return _modal(modes, x, modes.point_load(pos, F) if pos.size else np.zeros(modes.n_modes))


def settlement_membrane_tension(bridge, EA: float, n_points: int = 20001) -> float:
    """Axial tension from the stretching of the settled shape (N, positive).

    With both end supports restrained axially, the settled deflection
    ``w_os`` lengthens the beam by ``(1/2) int w_os'^2 dx``; the mean axial
    strain gives ``T = EA / (2 L) int w_os'^2 dx``.  This is the leading
    geometrically nonlinear effect of a settlement (what Abaqus's "Nlgeom on"
    adds in Table 3.1).  Pass ``Prestress(P=-T)`` to see its stiffening.

    Parameters
    ----------
    bridge : Bridge
        With its settlement (prestress ignored for the shape).
    EA : float
        Axial rigidity (N), > 0.
    """
    check_instance("bridge", bridge, Bridge, "(bvi_lib.Bridge)")
    EA = check_number("EA [N]", EA)
    n_points = check_int("n_points", n_points, 101, 10**7)
    x = np.linspace(0.0, bridge.length, n_points)
    b = bridge.with_(prestress=None)
    slope = beam_column_deflection(b, x, derivative=1)
    return float(EA / (2.0 * bridge.length) * np.trapezoid(slope**2, x))
