"""Contact-point response of a quarter car, recovered from its body response
(Yang, Li and Chang 2018 idea: the wheel-road contact acceleration carries the
bridge frequencies without the vehicle's own resonance).

For a body of mass ``m`` on a spring ``k`` and dashpot ``c`` whose lower end
follows the road at the contact point ``u_c``::

    m z'' + c (z' - u_c') + k (z - u_c) = 0

so in the frequency domain (``omega = 2 pi f``) the contact acceleration is
the body acceleration times the inverse transmissibility

    U_c''(omega) = Z''(omega) (k - m omega^2 + i omega c) / (k + i omega c),

which vanishes at the undamped vehicle frequency ``sqrt(k/m)`` for ``c = 0``:
dividing out the vehicle removes its peak.  In the time domain, with
``g = z''``: ``k y + c y' = m g'' + c g' + k g`` for ``y = u_c''``.

Units: s, m/s^2; vertical displacement upward positive.  Only
:class:`~bvi_lib.model.vehicles.QuarterCar` (one body DOF, one contact) is handled.
"""
from __future__ import annotations

import numpy as np

from ..infra.checks import check_array, check_instance, check_number
from ..model.vehicles import QuarterCar


def contact_transfer(f, vehicle: QuarterCar) -> np.ndarray:
    """``U_c''/Z''`` at frequencies `f` (Hz), shape of `f`, complex (module docstring)."""
    check_instance("vehicle", vehicle, QuarterCar, "(the contact-point relation is written for a quarter car)")
    f = check_array("f [Hz]", f, ndim=None)
    if np.any(f < 0):
        raise ValueError(f"f [Hz] must be >= 0, got values down to {f.min():g}")
    w = 2 * np.pi * f
    m, k, c = vehicle.mv, vehicle.kv, vehicle.cv
    return (k - m * w**2 + 1j * w * c) / (k + 1j * w * c)


def contact_acceleration(a_body, dt: float, vehicle: QuarterCar) -> np.ndarray:
    """Contact-point acceleration ``u_c''`` from the body acceleration, in the time domain.

    Parameters
    ----------
    a_body : array_like, shape (n,)
        Body acceleration (m/s^2) sampled every `dt`.
    dt : float
        Sampling interval (s).
    vehicle : QuarterCar

    Returns
    -------
    ndarray, shape (n,)
        ``u_c''`` (m/s^2).  Derivatives by second-order central differences
        (one-sided at the ends), so noise above the band of interest is
        amplified by ``m (2/dt)^2 / k``: low-pass a measured signal first.
        With ``c > 0`` the first-order relation is integrated exactly per step
        from ``y_0 = g_0``; its start transient decays as ``exp(-k t / c)``.
    """
    check_instance("vehicle", vehicle, QuarterCar, "(the contact-point relation is written for a quarter car)")
    dt = check_number("dt [s]", dt)
    g = check_array("a_body [m/s^2]", a_body, ndim=None)
    if g.ndim != 1 or g.size < 3:
        raise ValueError(f"a_body must be a 1-D record of at least 3 samples, got shape {g.shape}")
    m, k, c = vehicle.mv, vehicle.kv, vehicle.cv
    g1 = np.gradient(g, dt, edge_order=2)
    g2 = np.gradient(g1, dt, edge_order=2)
    rhs = m * g2 + c * g1 + k * g
    if c == 0.0:
        return rhs / k
    # c y' + k y = rhs: exact step for rhs linear over each interval
    lam = k / c
    e = np.exp(-lam * dt)
    y = np.empty_like(g)
    y[0] = g[0]
    b0 = (1 - e) / (lam * dt) - e             # weights of rhs[n] and rhs[n+1] (first-order hold)
    b1 = 1 - (1 - e) / (lam * dt)
    for n in range(g.size - 1):
        y[n + 1] = e * y[n] + (b0 * rhs[n] + b1 * rhs[n + 1]) / k
    return y
