"""Demonstrations of notebook 04 beside the estimator: the contact-point acceleration of Yang, Lin
and Yau (2004) recovered from a light car's body response (:func:`yang_demo`), and the random
entry state of a damped car that rides the road before the bridge (:func:`approach_demo`).

Convention: SI units (m, s, m/s^2), upward positive displacement.
"""
from __future__ import annotations

import warnings

import numpy as np

from ...analysis.contact import contact_acceleration
from ...infra.checks import check_ints, check_real
from ...model.bridge import G, Bridge
from ...model.modal import modal_analysis
from ...model.road import RoadProfile, ShiftedProfile
from ...model.vehicles import QuarterCar
from ...solve.metrics import amplitude_spectrum
from ...solve.precompute import Precomputation
from ...solve.simulate import simulate
from ..thesis.params import chapter4_bridge


def yang_demo(span: float = 25.0, EI: float = 5.0e9, m: float = 2000.0, speed: float = 10.0, dt: float = 1e-4):
    """A 50 kg quarter car (f_v = 1.6 Hz) on an undamped simply supported span against
    :func:`bvi_lib.solve.reference.yang_contact_point`.

    Returns
    -------
    dict
        ``t``, ``simulated`` and ``closed`` contact deflections (m), ``f``,
        ``A_sim`` (spectrum of the contact acceleration recovered from the body,
        :func:`bvi_lib.analysis.contact.contact_acceleration`), ``A_closed``, ``lines``
        ({"v/L", "f_b - v/2L", "f_b + v/2L"}: Hz) and ``max_error`` (relative).
    """
    speed = check_real("speed [m/s]", speed, 0.0, lo_open=True)
    dt = check_real("dt [s]", dt, 0.0, lo_open=True)
    car = QuarterCar(mv=50.0, kv=50.0 * (2 * np.pi * 1.6) ** 2, cv=0.0)
    bridge = Bridge(spans=[span], EI=EI, m=m, zeta=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        res = simulate(bridge, car, speed, dt=dt, n_modes=1, initial="none", method="fe", n_elements=40)
    t = res.time
    sim = res.displacement_under_wheels()[:, 0]
    from ...solve.reference import yang_contact_point    # here: scipy.integrate is not needed by the panel

    closed = yang_contact_point(bridge, car.mv * G, speed, t)
    f, A_sim = amplitude_spectrum(contact_acceleration(res.vehicle_acceleration, dt, car), dt)
    _, A_closed = amplitude_spectrum(yang_contact_point(bridge, car.mv * G, speed, t, derivative=2), dt)
    fb = np.pi / (2 * span**2) * np.sqrt(EI / m)
    on = np.isfinite(sim)
    return {"t": t, "simulated": sim, "closed": closed, "f": f, "A_sim": A_sim, "A_closed": A_closed,
            "lines": {"v/L": speed / span, "f_b - v/2L": fb - speed / (2 * span), "f_b + v/2L": fb + speed / (2 * span)},
            "max_error": float(np.max(np.abs(sim[on] - closed[on])) / np.max(np.abs(closed)))}


def approach_demo(approach: float = 60.0, seeds=range(40), speed: float = 10.0, zeta: float = 0.2, dt: float = 1e-3):
    """A damped quarter car (1000 kg, 1 Hz, damping ratio `zeta`) entering the chapter-4 bridge at 100 %
    with and without an approach of the same class-A road (one realization per seed).

    Returns
    -------
    dict
        ``t`` (s, on the bridge), ``a_rest`` and ``a_steady`` (m/s^2, seed 0's records),
        ``v_entry_rest`` and ``v_entry_steady`` (body velocities at the entry over the seeds, m/s).
    """
    approach = check_real("approach [m]", approach, 0.0)
    seeds = check_ints("seeds", seeds, 0)
    speed = check_real("speed [m/s]", speed, 0.0, lo_open=True)
    zeta = check_real("zeta (the car's damping ratio)", zeta, 0.0, 1.0, hi_open=True)
    dt = check_real("dt [s]", dt, 0.0, lo_open=True)
    car = QuarterCar(mv=1000.0, kv=4.0e4, cv=2 * zeta * np.sqrt(4.0e4 * 1000.0))
    bridge = chapter4_bridge(100.0)
    tables = Precomputation(modal_analysis(bridge, 6))
    out = {"v_entry_rest": [], "v_entry_steady": []}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        for s in seeds:
            road = RoadProfile("A", approach + bridge.length, seed=s, amplitude="iso")
            steady = simulate(bridge, car, speed, dt=dt, modes=tables, road=road, approach_length=approach)
            # the same realization on the bridge, entered at rest (the bridge part of the same profile)
            rest = simulate(bridge, car, speed, dt=dt, modes=tables, road=ShiftedProfile(road, approach))
            rec = steady.bridge_record()
            out["v_entry_rest"].append(rest.Zd[0, 0])
            out["v_entry_steady"].append(steady.Zd[rec.start, 0])
            if s == seeds[0]:
                out.update(t=rest.time, a_rest=rest.vehicle_acceleration, a_steady=steady.vehicle_acceleration[rec])
    out["v_entry_rest"], out["v_entry_steady"] = np.array(out["v_entry_rest"]), np.array(out["v_entry_steady"])
    return out
