"""The chapter crossings: one Chapter 2 crossing (Section 2.4.3) and one Chapter 3 crossing
(Section 3.4) with their summaries (impact factors, histories, spectra).

Units SI; displacement upward positive; tire forces on the bridge upward positive (negative
under load); impact factors in percent.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...infra.checks import check_choice
from ...model.modal import modal_analysis
from ...solve.metrics import amplitude_spectrum, rms
from ...solve.precompute import Precomputation
from ...solve.simulate import simulate
from .params import (CH2_DT, CH3_POINT_A, CH3_POINT_B, CH3_SETTLEMENT, RITZ_FUNCTIONS, SETTLEMENT_SUPPORT, chapter3_bridge,
                     half_car)


def chapter2_crossing(bridge, speed: float, vehicles=None, histories: bool = False, x_mid: float = 9.0,
                      dt: float = CH2_DT, n_modes: int = 10, method: str = "ritz",
                      n_functions: int | None = None, initial: str = "modal") -> "Chapter2Crossing":
    """One crossing with the settings of Section 2.4.3 and its summary.

    Parameters
    ----------
    bridge : Bridge
        E.g. :func:`~bvi_lib.studies.thesis.params.table_2_1_bridge`.
    speed : float
        m/s.
    vehicles : vehicle or list of vehicles, optional
        Default: the thesis half car (:func:`~bvi_lib.studies.thesis.params.half_car`).
    histories : bool
        Also return the time histories (every 20th step).
    x_mid : float
        Where the impact factor is taken (m), the middle of the first span.
    dt, n_modes, method, initial
        As in :func:`bvi_lib.simulate` and :func:`bvi_lib.modal_analysis`.
    n_functions : int, optional
        Ritz basis size (default the thesis's, ``RITZ_FUNCTIONS["Table 2.2"]``);
        leave None with ``method="fe"``.

    Returns
    -------
    Chapter2Crossing
    """
    if method == "ritz" and n_functions is None:
        n_functions = RITZ_FUNCTIONS["Table 2.2"]
    modes = modal_analysis(bridge, n_modes, method, n_functions=n_functions)
    res = simulate(bridge, vehicles or half_car(), speed, dt=dt, modes=modes, initial=initial)
    out = {"a_max": float(np.abs(res.vehicle_acceleration).max()), "IF": float(res.impact_factor(x_mid))}
    if histories:
        s = slice(None, None, 20)
        out.update(t=res.time[s], w=res.bridge_displacement(x_mid)[s], w_abs=res.bridge_displacement(x_mid, absolute=True)[s],
                   a=res.vehicle_acceleration[s], x_front=res.positions[s, 0],
                   w_front_abs=res.displacement_under_wheels(absolute=True)[s, 0])
    return Chapter2Crossing(**out)


@dataclass(frozen=True)
class Chapter2Crossing:
    """Summary of one Chapter 2 crossing (:func:`chapter2_crossing`).

    Attributes
    ----------
    a_max : float
        Largest body acceleration magnitude of the first vehicle (m/s^2), Figs. 2.10-2.14.
    IF : float
        Impact factor (%) at ``x_mid``, Eq. (2.21).
    t, w, w_abs, a, x_front, w_front_abs : ndarray, shape (n_steps / 20,) or None
        With ``histories=True``: time (s); bridge displacement at ``x_mid``
        from static equilibrium and absolute, i.e. with the initial
        deflection (m, up +); body acceleration (m/s^2); front-axle position
        (m); absolute bridge displacement under the front wheel (m).
    """

    a_max: float
    IF: float
    t: np.ndarray | None = None
    w: np.ndarray | None = None
    w_abs: np.ndarray | None = None
    a: np.ndarray | None = None
    x_front: np.ndarray | None = None
    w_front_abs: np.ndarray | None = None


def chapter3_crossing(settlement_case: str = "No", speed: float = 30.0, road=None, dt: float = 1e-4,
                      continuous: bool = True, settlement: float = CH3_SETTLEMENT, x_if=None,
                      histories: bool = False, tables_cache: dict | None = None, car=None) -> "Chapter3Crossing":
    """One Chapter 3 crossing and its summary.

    Parameters
    ----------
    settlement_case : {"No", "Left", "Center"}
        Settlement case (Fig. 3.7): none, left support, centre support.
    road : None or RoadProfile or class letter
    continuous : bool
        False: two simply supported spans (Section 3.4.3.4).
    x_if : array_like, optional
        Where to compute the impact factor distribution (default every metre
        from 1 to 35 m except the centre support).
    histories : bool
        Also return the time histories (every 10th step).

    Returns
    -------
    Chapter3Crossing
    """
    check_choice("settlement_case", settlement_case, tuple(SETTLEMENT_SUPPORT))
    sup = SETTLEMENT_SUPPORT[settlement_case]
    bridge = chapter3_bridge(settlement=None if sup is None else {sup: settlement}, continuous=continuous)
    cache = {} if tables_cache is None else tables_cache
    key = repr(bridge)
    if key not in cache:
        cache[key] = Precomputation(modal_analysis(bridge, 10, "ritz", n_functions=RITZ_FUNCTIONS["Table 3.1"]))
    res = simulate(bridge, car or half_car(), speed, dt=dt, modes=cache[key], road=road)
    x_if = np.setdiff1d(np.arange(1.0, 36.0), [18.0]) if x_if is None else np.asarray(x_if, dtype=float)
    IF = res.impact_factor(np.concatenate([[CH3_POINT_A, CH3_POINT_B], x_if]))
    a, F = res.vehicle_acceleration, res.contact_forces
    out = dict(IF_A=float(IF[0]), IF_B=float(IF[1]), IF_x=IF[2:], x_if=x_if, speed=float(speed), length=bridge.length,
               a_min=float(a.min()), a_max=float(a.max()), a_rms=rms(a),
               F_front_least=float(F[:, 0].max()), F_front_most=float(F[:, 0].min()),
               F_rear_least=float(F[:, 1].max()), F_rear_most=float(F[:, 1].min()))
    if histories:
        s = slice(None, None, 10)
        out.update(t=res.time[s], x_front=res.positions[s, 0], wA=res.bridge_displacement(CH3_POINT_A)[s],
                   wB=res.bridge_displacement(CH3_POINT_B)[s], a=a[s], F_front=F[s, 0], F_rear=F[s, 1])
    return Chapter3Crossing(**out)


@dataclass(frozen=True)
class Chapter3Crossing:
    """Summary of one Chapter 3 crossing (:func:`chapter3_crossing`).

    Attributes
    ----------
    IF_A, IF_B : float
        Impact factors (%) at points A (9 m) and B (27 m), Eq. (3.25).
    IF_x, x_if : ndarray, shape (n_x,)
        Impact factor distribution (%) and its positions (m).
    speed, length : float
        Vehicle speed (m/s) and bridge length (m).
    a_min, a_max, a_rms : float
        Body acceleration extremes and RMS (m/s^2), Eq. (3.24).
    F_front_least, F_front_most, F_rear_least, F_rear_most : float
        Tire forces on the bridge (N, negative under load): the least and the
        most compressive values -- what Table 3.2 prints as "min" and "max".
    t, x_front, wA, wB, a, F_front, F_rear : ndarray, shape (n_steps / 10,) or None
        With ``histories=True``: time (s), front-axle position (m), bridge
        displacement at A and B (m, up +), body acceleration (m/s^2), tire
        forces (N), every 10th step.
    """

    IF_A: float
    IF_B: float
    IF_x: np.ndarray
    x_if: np.ndarray
    speed: float
    length: float
    a_min: float
    a_max: float
    a_rms: float
    F_front_least: float
    F_front_most: float
    F_rear_least: float
    F_rear_most: float
    t: np.ndarray | None = None
    x_front: np.ndarray | None = None
    wA: np.ndarray | None = None
    wB: np.ndarray | None = None
    a: np.ndarray | None = None
    F_front: np.ndarray | None = None
    F_rear: np.ndarray | None = None

    def table_3_2_row(self) -> tuple:
        """The 7 cells of a Table 3.2 row in its order and units: acceleration min,
        max, RMS (m/s^2), front and rear tire force "min" and "max" (1e4 N)."""
        return (self.a_min, self.a_max, self.a_rms, self.F_front_least * 1e-4, self.F_front_most * 1e-4,
                self.F_rear_least * 1e-4, self.F_rear_most * 1e-4)

    def spectrum(self, quantity: str) -> tuple:
        """Amplitude spectrum of a stored history while the front axle is on the bridge.

        Parameters
        ----------
        quantity : {"wA", "wB", "a", "F_front", "F_rear"}

        Returns
        -------
        f, A : ndarray, shape (n_f,)
            Frequencies (Hz, line spacing about v / L) and amplitudes (unit of
            the quantity), :func:`bvi_lib.solve.metrics.amplitude_spectrum`.
        """
        check_choice("quantity", quantity, ("wA", "wB", "a", "F_front", "F_rear"))
        if self.t is None:
            raise ValueError("this crossing has no histories; run chapter3_crossing(..., histories=True)")
        on = self.t <= self.length / self.speed + 1e-9
        return amplitude_spectrum(getattr(self, quantity)[on], self.t[1] - self.t[0])
