"""Effective flexural rigidity of a prestressed concrete member (thesis
Eq. 4.17, after Saiidi et al. [23]).

``(EI)_e = (1 + 1.75 N / f'c) EI_g`` with ``N`` the axial (prestress) force,
compression positive, and ``f'c`` the 28-day compressive strength.

Units: what the thesis evaluated
--------------------------------
``N / f'c`` is a force over a stress -- an area, not a pure number.  Table 4.1
is reproduced only when the ratio is formed from the raw SI numbers, ``N`` in
newtons and ``f'c`` in pascals: for the Chapter 4 bridge ``N = 8.0e6 N``,
``f'c = 4.14e7 Pa`` gives ``N/f'c = 0.1932`` and ``EI_e / EI_g = 1.338``,
which with ``P = N`` gives the 100 % column of Table 4.1 (mode 1:
3.276 Hz).  That is the same as reading Eq. (4.17) as ``N / (A f'c)``, the
mean prestress over the concrete strength, with ``A = 1 m^2``.  The thesis
never gives the cross-section area of that bridge.  :func:`effective_rigidity`
therefore takes the area explicitly, defaulting to 1 m^2 so that the thesis
is reproduced; pass the real area for a dimensionally consistent estimate.
"""
from __future__ import annotations

from ..infra.checks import check_number


def effective_rigidity(EI_g: float, N: float, fc: float, area: float = 1.0) -> float:
    """Effective flexural rigidity ``(EI)_e`` of Eq. (4.17), N m^2.

    Parameters
    ----------
    EI_g : float
        Gross rigidity of the member without prestress (N m^2), > 0.
    N : float
        Axial prestress force (N), compression positive, >= 0.
    fc : float
        28-day concrete compressive strength ``f'c`` (Pa), > 0.
    area : float
        Cross-section area (m^2) that makes ``N/(area fc)`` dimensionless.
        Default 1.0 reproduces the thesis's evaluation (module docstring).

    Returns
    -------
    float
    """
    EI_g, fc, area = (check_number(n, v) for n, v in (("EI_g [N m^2]", EI_g), ("fc [Pa]", fc), ("area [m^2]", area)))
    N = check_number("N [N] (axial prestress force, compression positive)", N, positive=False)
    if fc < 1e6:
        raise ValueError(f"fc [Pa] must be a concrete strength in Pa (>= 1e6, typically 2e7-1e8), got {fc!r}")
    return float((1.0 + 1.75 * N / (area * fc)) * EI_g)
