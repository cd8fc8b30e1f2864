"""Bad and suspicious input across the public API: one table.

Every row is one distinct bad or edge input.  The expected outcome is
either a ``TypeError``/``ValueError`` whose message names the parameter
(the ``name`` column, matched literally), or a ``UserWarning`` for a legal
but suspicious value (near-buckling prestress, settlement beyond the AASHTO
angular distortion, an ISO exponent far from 2, ...).  No row may pass
silently, return NaN, or fail with another exception type: pytest.raises
with the exact class, and for warnings ``simplefilter("error")`` so a
*missing* warning fails the row.

The second table, ``NEW_CASES`` (issue 21.5), covers the newer surfaces: identify, drive_by (every
module), contact, sweep, panels, the environment variables and the reproduce API and command line.
Besides errors and warnings it holds edge inputs that are legal and must give the right answer
(outcome ``OK``: the row's call returns True, its comment names the closed form), and command-line
rows (outcome ``SystemExit``: argparse's exit status 2 and a one-line message, no traceback).

Run ``python3 -m pytest tests/test_bad_input.py -q`` for the count, and
``python3 tests/test_bad_input.py`` for the count per outcome of each table.
"""
import contextlib
import importlib
import os
import warnings
from functools import lru_cache

import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import cluster, contact, identify, panels, thesis
from bvi_lib import reproduce as rp
from bvi_lib.studies.drive_by import features as dbf, figures as dbfig, panel as dbpanel, passes as dbp
from bvi_lib.studies.drive_by import posterior as dbpost, profile_figures as dbpf, profile_studies as dbs
from bvi_lib.studies.drive_by import robustness as dbr, studies as dbst, tables as dbt
from bvi_lib.infra.checks import check_seed
from bvi_lib.app.reproduce import cell_timeout, environment

EI, M = 3.2448e9, 2052.0


def B(**kw):
    args = dict(spans=[18.0, 18.0], EI=EI, m=M)
    args.update(kw)
    return bvi.Bridge(**args)


@lru_cache(maxsize=None)
def bridge():
    return B(zeta=0.02)


@lru_cache(maxsize=None)
def modes():
    return bvi.modal_analysis(bridge(), 4)


@lru_cache(maxsize=None)
def result():
    return bvi.simulate(bridge(), bvi.QuarterCar(1000.0, 4e5, 1e3), 20.0, dt=1e-3, modes=modes())


def sim(**kw):
    args = dict(bridge=bridge(), vehicles=bvi.QuarterCar(1000.0, 4e5, 1e3), speed=20.0, dt=1e-3, modes=modes())
    args.update(kw)
    return bvi.simulate(**args)


def HC(**kw):
    car = dict(mc=8500.0, Ic=4.5e4, mf=300.0, mr=500.0, ks1=1.16e5, ks2=3.73e5, kt1=7.85e5, kt2=1.57e6,
               cs1=2.5e4, cs2=3.5e4, ct1=100.0, ct2=200.0, s1=3.2, s2=1.6)
    car.update(kw)
    return bvi.HalfCar(**car)


def RB(**kw):
    a = dict(Mv=1e4, Iv=5e4, kv=1e6, cv=1e3, d=4.0)
    a.update(kw)
    return bvi.RigidBar(**a)


def road(**kw):
    a = dict(road_class="A", length=36.0, seed=1)
    a.update(kw)
    return bvi.RoadProfile(**a)


T, V, W = TypeError, ValueError, UserWarning
CASES = [
    # ---- Bridge: spans ------------------------------------------------------
    ("spans None", lambda: B(spans=None), T, "spans"),
    ("spans str", lambda: B(spans="18+18"), T, "spans"),
    ("spans empty", lambda: B(spans=[]), V, "spans"),
    ("spans negative", lambda: B(spans=[18.0, -1.0]), V, "spans[1]"),
    ("spans zero", lambda: B(spans=[0.0]), V, "spans[0]"),
    ("spans NaN", lambda: B(spans=[np.nan]), V, "spans[0]"),
    ("spans inf", lambda: B(spans=[np.inf]), V, "spans[0]"),
    ("spans element str", lambda: B(spans=["18"]), T, "spans[0]"),
    ("spans nested", lambda: B(spans=[[18.0]]), T, "spans[0]"),
    ("spans element None", lambda: B(spans=[18.0, None]), T, "spans[1]"),
    ("spans bool", lambda: B(spans=[True]), T, "spans[0]"),
    ("span 1e5 m", lambda: B(spans=[1e5]), V, "spans[0]"),
    ("21 spans", lambda: B(spans=[10.0] * 21), V, "spans"),
    ("spans dict", lambda: B(spans={0: 18.0}), T, "spans"),
    # ---- Bridge: EI, m, zeta --------------------------------------------------
    ("EI zero", lambda: B(EI=0.0), V, "EI"),
    ("EI negative", lambda: B(EI=-1.0), V, "EI"),
    ("EI NaN", lambda: B(EI=np.nan), V, "EI"),
    ("EI inf", lambda: B(EI=np.inf), V, "EI"),
    ("EI str", lambda: B(EI="3.2e9"), T, "EI"),
    ("EI None", lambda: B(EI=None), T, "EI"),
    ("EI list", lambda: B(EI=[3.2e9]), T, "EI"),
    ("EI complex", lambda: B(EI=3e9 + 1j), T, "EI"),
    ("m zero", lambda: B(m=0.0), V, "m [kg/m]"),
    ("m negative", lambda: B(m=-2052.0), V, "m [kg/m]"),
    ("m str", lambda: B(m="2052"), T, "m [kg/m]"),
    ("m None", lambda: B(m=None), T, "m [kg/m]"),
    ("zeta 1", lambda: B(zeta=1.0), V, "zeta"),
    ("zeta negative", lambda: B(zeta=-0.01), V, "zeta"),
    ("zeta NaN", lambda: B(zeta=np.nan), V, "zeta"),
    ("zeta str", lambda: B(zeta="2%"), T, "zeta"),
    ("zeta 0.5 suspicious", lambda: B(zeta=0.5), W, "zeta"),
    # ---- Bridge: flags and prestress -------------------------------------------
    ("gravity 'no'", lambda: B(gravity="no"), T, "gravity"),
    ("gravity 1", lambda: B(gravity=1), T, "gravity"),
    ("gravity None", lambda: B(gravity=None), T, "gravity"),
    ("continuous 'False'", lambda: B(continuous="False"), T, "continuous"),
    ("continuous 0", lambda: B(continuous=0), T, "continuous"),
    ("prestress str", lambda: B(prestress="3113 kN"), T, "prestress"),
    ("prestress class", lambda: B(prestress=bvi.Prestress), T, "prestress"),
    ("prestress number", lambda: B(prestress=3.113e6), T, "prestress"),
    ("P at buckling", lambda: B(prestress=bvi.Prestress(P=np.pi**2 * EI / 18.0**2 * 1.001)), V, "buckling"),
    ("P within 1e-6 of buckling", lambda: B(prestress=bvi.Prestress(P=np.pi**2 * EI / 18.0**2 * (1 - 1e-6))), W,
     "buckling"),
    ("P at 95 % of buckling", lambda: B(prestress=bvi.Prestress(P=0.95 * np.pi**2 * EI / 18.0**2)), W, "buckling"),
    # ---- Bridge: settlement ------------------------------------------------------
    ("settlement support 3 of 0..2", lambda: B(settlement={3: 0.01}), V, "settlement support number"),
    ("settlement support -1", lambda: B(settlement={-1: 0.01}), V, "settlement support number"),
    ("settlement support 0.5", lambda: B(settlement={0.5: 0.01}), T, "settlement support number"),
    ("settlement support str", lambda: B(settlement={"left": 0.01}), T, "settlement support number"),
    ("settlement NaN", lambda: B(settlement={0: np.nan}), V, "settlement of support 0"),
    ("settlement str", lambda: B(settlement={0: "7 cm"}), T, "settlement of support 0"),
    ("settlement list", lambda: B(settlement=[0.072]), T, "settlement"),
    ("settlement 1 km", lambda: B(settlement={1: 1000.0}), V, "settlement of support 1"),
    ("settlement 1 m (1/18)", lambda: B(settlement={1: 1.0}), V, "settlement of support 1"),
    ("settlement beyond AASHTO continuous", lambda: B(settlement={1: 0.1}), W, "AASHTO"),
    ("heave beyond AASHTO", lambda: B(settlement={0: -0.1}), W, "AASHTO"),
    ("settlement beyond AASHTO simple", lambda: B(settlement={1: 0.16}, continuous=False), W, "AASHTO"),
    # ---- Prestress -----------------------------------------------------------------
    ("P NaN", lambda: bvi.Prestress(P=np.nan), V, "P [N]"),
    ("P str", lambda: bvi.Prestress(P="3113e3"), T, "P [N]"),
    ("P None", lambda: bvi.Prestress(P=None), T, "P [N]"),
    ("Mo inf", lambda: bvi.Prestress(P=1e6, Mo=np.inf), V, "Mo"),
    ("Mo str", lambda: bvi.Prestress(P=1e6, Mo="1e6"), T, "Mo"),
    ("e NaN", lambda: bvi.Prestress(P=1e6, e=np.nan), V, "e [m]"),
    ("e 50 m", lambda: bvi.Prestress(P=1e6, e=50.0), V, "e [m]"),
    ("Mo and e inconsistent", lambda: bvi.Prestress(P=1e6, Mo=1e6, e=0.5), V, "Mo = P*e"),
    ("scaled P_factor negative", lambda: bvi.Prestress(P=1e6, Mo=1e5).scaled(-1.0), V, "P_factor"),
    ("scaled e_factor NaN", lambda: bvi.Prestress(P=1e6, Mo=1e5).scaled(1.0, np.nan), V, "e_factor"),
    ("scaled P_factor str", lambda: bvi.Prestress(P=1e6, Mo=1e5).scaled("half"), T, "P_factor"),
    # ---- effective rigidity ------------------------------------------------------------
    ("EI_g zero", lambda: bvi.effective_rigidity(0.0, 8e6, 4.14e7), V, "EI_g"),
    ("N negative", lambda: bvi.effective_rigidity(5.6e9, -1.0, 4.14e7), V, "N [N]"),
    ("N NaN", lambda: bvi.effective_rigidity(5.6e9, np.nan, 4.14e7), V, "N [N]"),
    ("fc in MPa", lambda: bvi.effective_rigidity(5.6e9, 8e6, 41.4), V, "fc [Pa]"),
    ("fc None", lambda: bvi.effective_rigidity(5.6e9, 8e6, None), T, "fc [Pa]"),
    ("area zero", lambda: bvi.effective_rigidity(5.6e9, 8e6, 4.14e7, area=0.0), V, "area"),
    # ---- modal analysis and shapes --------------------------------------------------
    ("modal bridge str", lambda: bvi.modal_analysis("bridge"), T, "bridge"),
    ("modal bridge class", lambda: bvi.modal_analysis(bvi.Bridge), T, "bridge"),
    ("n_modes 0", lambda: bvi.modal_analysis(bridge(), 0), V, "n_modes"),
    ("n_modes 2.5", lambda: bvi.modal_analysis(bridge(), 2.5), T, "n_modes"),
    ("n_modes str", lambda: bvi.modal_analysis(bridge(), "10"), T, "n_modes"),
    ("n_modes True", lambda: bvi.modal_analysis(bridge(), True), T, "n_modes"),
    ("n_modes 1000", lambda: bvi.modal_analysis(bridge(), 1000), V, "n_modes"),
    ("method FE uppercase", lambda: bvi.modal_analysis(bridge(), 4, "FE"), V, "method"),
    ("method None", lambda: bvi.modal_analysis(bridge(), 4, None), V, "method"),
    ("n_functions 0", lambda: bvi.modal_analysis(bridge(), 4, n_functions=0), V, "n_functions"),
    ("n_functions 2.5", lambda: bvi.modal_analysis(bridge(), 4, n_functions=2.5), T, "n_functions"),
    ("n_functions < n_modes", lambda: bvi.modal_analysis(bridge(), 10, n_functions=3), V, "n_functions"),
    ("fe elements 0", lambda: bvi.modal_analysis(bridge(), 4, "fe", n_elements=0), V, "n_elements"),
    ("fe elements 2.5", lambda: bvi.modal_analysis(bridge(), 4, "fe", n_elements=2.5), T, "n_elements"),
    ("fe given a Ritz size", lambda: bvi.modal_analysis(bridge(), 4, "fe", n_functions=16), V, "for method='fe' give n_elements"),
    ("ritz given an FE mesh", lambda: bvi.modal_analysis(bridge(), 4, "ritz", n_elements=40), V, "for method='ritz' give n_functions"),
    ("shapes x NaN", lambda: modes().shapes([np.nan]), V, "x"),
    ("shapes x outside", lambda: modes().shapes([40.0]), V, "x"),
    ("shapes x str", lambda: modes().shapes("9"), T, "x"),
    ("shapes derivative 3", lambda: modes().shapes([9.0], 3), V, "derivative"),
    ("shapes derivative str", lambda: modes().shapes([9.0], "1"), V, "derivative"),
    # ---- statics -----------------------------------------------------------------------
    ("initial_deflection x NaN", lambda: bvi.initial_deflection(bridge(), [np.nan]), V, "x"),
    ("initial_deflection x inf", lambda: bvi.initial_deflection(bridge(), [np.inf]), V, "x"),
    ("initial_deflection x outside", lambda: bvi.initial_deflection(bridge(), [-1.0]), V, "x"),
    ("initial_deflection x None", lambda: bvi.initial_deflection(bridge(), None), T, "x"),
    ("initial_deflection bridge None", lambda: bvi.initial_deflection(None, [9.0]), T, "bridge"),
    ("initial_deflection modes str", lambda: bvi.initial_deflection(bridge(), [9.0], "ritz"), T, "modes"),
    ("initial_deflection other bridge", lambda: bvi.initial_deflection(B(zeta=0.03), [9.0], modes()), V,
     "different bridge"),
    ("gravity_deflection x NaN", lambda: bvi.gravity_deflection(bridge(), [np.nan]), V, "x"),
    ("prestress_camber x outside", lambda: bvi.prestress_camber(bridge(), [37.0]), V, "x"),
    ("settlement_deflection x NaN", lambda: bvi.settlement_deflection(bridge(), [np.nan]), V, "x"),
    ("static_deflection position NaN", lambda: bvi.static_deflection(bridge(), [9.0], [np.nan], [-1e4]), V,
     "load_positions"),
    ("static_deflection load NaN", lambda: bvi.static_deflection(bridge(), [9.0], [5.0], [np.nan]), V, "loads"),
    ("static_deflection load str", lambda: bvi.static_deflection(bridge(), [9.0], [5.0], ["10 kN"]), T, "loads"),
    ("static_deflection lengths differ", lambda: bvi.static_deflection(bridge(), [9.0], [5.0, 6.0], [-1e4]), V,
     "load_positions and loads"),
    ("static_deflection x NaN", lambda: bvi.static_deflection(bridge(), [np.nan], [5.0], [-1e4]), V, "x"),
    ("membrane EA zero", lambda: bvi.settlement_membrane_tension(bridge(), 0.0), V, "EA"),
    ("membrane EA str", lambda: bvi.settlement_membrane_tension(bridge(), "2.4e10"), T, "EA"),
    ("membrane n_points 1", lambda: bvi.settlement_membrane_tension(bridge(), 2.4e10, n_points=1), V, "n_points"),
    # ---- vehicles ------------------------------------------------------------------------
    ("MovingForce P 0", lambda: bvi.MovingForce(0.0), V, "P [N]"),
    ("MovingForce P negative", lambda: bvi.MovingForce(-1e4), V, "P [N]"),
    ("MovingForce P None", lambda: bvi.MovingForce(None), T, "P [N]"),
    ("QuarterCar mv 0", lambda: bvi.QuarterCar(0.0, 1e5), V, "mv"),
    ("QuarterCar mv str", lambda: bvi.QuarterCar("1000", 1e5), T, "mv"),
    ("QuarterCar mv True", lambda: bvi.QuarterCar(True, 1e5), T, "mv"),
    ("QuarterCar kv negative", lambda: bvi.QuarterCar(1000.0, -1e5), V, "kv"),
    ("QuarterCar kv NaN", lambda: bvi.QuarterCar(1000.0, np.nan), V, "kv"),
    ("QuarterCar cv negative", lambda: bvi.QuarterCar(1000.0, 1e5, -1.0), V, "cv"),
    ("QuarterCar cv None", lambda: bvi.QuarterCar(1000.0, 1e5, None), T, "cv"),
    ("HalfCar s1 0", lambda: HC(s1=0.0), V, "s1"),
    ("HalfCar s2 negative", lambda: HC(s2=-1.6), V, "s2"),
    ("HalfCar kt1 str", lambda: HC(kt1="7.85e5"), T, "kt1"),
    ("HalfCar mc NaN", lambda: HC(mc=np.nan), V, "mc"),
    ("HalfCar ct2 negative", lambda: HC(ct2=-200.0), V, "ct2"),
    ("HalfCar Ic 0", lambda: HC(Ic=0.0), V, "Ic"),
    ("thesis.half_car s1 negative", lambda: thesis.half_car(s1=-3.2), V, "s1"),
    ("RigidBar d 0", lambda: RB(d=0.0), V, "d"),
    ("RigidBar Iv None", lambda: RB(Iv=None), T, "Iv"),
    ("RigidBar cv negative", lambda: RB(cv=-1.0), V, "cv"),
    # ---- roads ------------------------------------------------------------------------------
    ("road class Q", lambda: road(road_class="Q"), V, "road_class"),
    ("road class 5", lambda: road(road_class=5), V, "road_class"),
    ("road class None", lambda: road(road_class=None), V, "road_class"),
    ("road length 0", lambda: road(length=0.0), V, "length"),
    ("road length str", lambda: road(length="36"), T, "length"),
    ("road spacing 0", lambda: road(spacing=0.0), V, "spacing"),
    ("road spacing >= length", lambda: road(spacing=40.0), V, "spacing"),
    ("road spacing too fine (memory)", lambda: road(length=1e4, spacing=1e-3), V, "spacing"),
    ("road taper negative", lambda: road(taper=-1.0), V, "taper"),
    ("road taper > L/2", lambda: road(taper=30.0), V, "taper"),
    ("road amplitude psd", lambda: road(amplitude="psd"), V, "amplitude"),
    ("road n0 0", lambda: road(n0=0.0), V, "n0"),
    ("road waviness negative", lambda: road(waviness=-2.0), V, "waviness"),
    ("road waviness 0", lambda: road(waviness=0.0), V, "waviness"),
    ("road waviness 6", lambda: road(waviness=6.0), V, "waviness"),
    ("road waviness 1 suspicious", lambda: road(waviness=1.0), W, "waviness = 1"),
    ("road waviness str", lambda: road(waviness="2"), T, "waviness"),
    ("road seed negative", lambda: road(seed=-1), V, "seed"),
    ("road seed float", lambda: road(seed=1.5), T, "seed"),
    ("road seed str", lambda: road(seed="1"), T, "seed"),
    ("road seed bool", lambda: road(seed=True), T, "seed"),
    ("check_seed list", lambda: check_seed("seed", [1, 2]), T, "seed"),
    ("road shorter than bridge", lambda: sim(road=road(length=20.0)), W, "shorter than the bridge"),
    ("road callable NaN", lambda: sim(road=lambda x: np.full_like(x, np.nan)), V, "non-finite"),
    ("road callable wrong shape", lambda: sim(road=lambda x: np.zeros(3)), V, "one elevation per position"),
    ("road callable scalar-only", lambda: sim(road=lambda x: float(x)), V, "road callable"),
    ("road callable in mm", lambda: sim(road=lambda x: 5.0 * np.sin(x)), W, "|r|"),
    ("road int", lambda: sim(road=5), T, "road"),
    ("road class object", lambda: sim(road=bvi.RoadProfile), T, "road"),
    ("road letter Z", lambda: sim(road="Z"), V, "road_class"),
    # ---- simulate ------------------------------------------------------------------------------
    ("simulate bridge None", lambda: sim(bridge=None), T, "bridge"),
    ("simulate bridge str", lambda: sim(bridge="18+18"), T, "bridge"),
    ("speed 0", lambda: sim(speed=0.0), V, "speed"),
    ("speed negative", lambda: sim(speed=-20.0), V, "speed"),
    ("speed NaN", lambda: sim(speed=np.nan), V, "speed"),
    ("speed str", lambda: sim(speed="20"), T, "speed"),
    ("speed None", lambda: sim(speed=None), T, "speed"),
    ("speed in km/h", lambda: sim(speed=120.0), W, "km/h"),
    ("dt 0", lambda: sim(dt=0.0), V, "dt"),
    ("dt NaN", lambda: sim(dt=np.nan), V, "dt"),
    ("dt inf", lambda: sim(dt=np.inf), V, "dt"),
    ("dt str", lambda: sim(dt="1e-4"), T, "dt"),
    ("dt 1e-7 (memory)", lambda: sim(dt=1e-7, t_extra=100.0), V, "raise dt"),
    ("dt coarse for the bridge", lambda: sim(dt=5e-2), W, "coarse"),
    ("dt coarse for 1 kg wheels", lambda: sim(vehicles=HC(mf=1.0, mr=1.0), dt=2e-3), W, "vehicle"),
    ("n_modes 0 (simulate)", lambda: sim(modes=None, n_modes=0), V, "n_modes"),
    ("method x (simulate)", lambda: sim(modes=None, method="x"), V, "method"),
    ("scheme explicit", lambda: sim(scheme="explicit"), V, "scheme"),
    ("scheme None", lambda: sim(scheme=None), V, "scheme"),
    ("gap 0", lambda: sim(gap=0.0), V, "gap"),
    ("gap negative", lambda: sim(gap=-5.0), V, "gap"),
    ("t_extra negative", lambda: sim(t_extra=-1.0), V, "t_extra"),
    ("t_extra NaN", lambda: sim(t_extra=np.nan), V, "t_extra"),
    ("tol 0", lambda: sim(tol=0.0), V, "tol"),
    ("tol 1", lambda: sim(tol=1.0), V, "tol"),
    ("tol NaN", lambda: sim(tol=np.nan), V, "tol"),
    ("max_iter 0", lambda: sim(max_iter=0), V, "max_iter"),
    ("max_iter 1.5", lambda: sim(max_iter=1.5), T, "max_iter"),
    ("initial x", lambda: sim(initial="thesis"), V, "initial"),
    ("weight 'yes'", lambda: sim(weight="yes"), T, "weight"),
    ("weight 0", lambda: sim(weight=0), T, "weight"),
    ("modes str", lambda: sim(modes="ritz"), T, "modes"),
    ("modes other bridge", lambda: sim(bridge=B(zeta=0.03)), V, "different bridge"),
    ("vehicles empty", lambda: sim(vehicles=[]), V, "vehicles"),
    ("vehicles None", lambda: sim(vehicles=None), T, "vehicles[0]"),
    ("vehicles class", lambda: sim(vehicles=bvi.QuarterCar), T, "vehicles[0]"),
    ("vehicles str", lambda: sim(vehicles="half car"), T, "vehicles[0]"),
    ("vehicles second bad", lambda: sim(vehicles=[bvi.MovingForce(1e4), 5.0]), T, "vehicles[1]"),
    # ---- results ---------------------------------------------------------------------------------
    ("bridge_displacement x NaN", lambda: result().bridge_displacement(np.nan), V, "x"),
    ("bridge_displacement x outside", lambda: result().bridge_displacement(100.0), V, "x"),
    ("bridge_displacement x str", lambda: result().bridge_displacement("9"), T, "x"),
    ("bridge_velocity x negative", lambda: result().bridge_velocity(-1.0), V, "x"),
    ("bridge_acceleration x inf", lambda: result().bridge_acceleration(np.inf), V, "x"),
    ("initial_shape x NaN", lambda: result().initial_shape([np.nan]), V, "x"),
    ("acceleration_of 5", lambda: result().acceleration_of(5), V, "vehicle index"),
    ("acceleration_of -1", lambda: result().acceleration_of(-1), V, "vehicle index"),
    ("acceleration_of 0.5", lambda: result().acceleration_of(0.5), T, "vehicle index"),
    ("acceleration_of str", lambda: result().acceleration_of("0"), T, "vehicle index"),
    ("vehicle_dofs 3", lambda: result().vehicle_dofs(3), V, "vehicle index"),
    ("axles_of 2", lambda: result().axles_of(2), V, "vehicle index"),
    ("acceleration of a moving force", lambda: sim(vehicles=bvi.MovingForce(1e4)).acceleration_of(0), V, "body"),
    ("impact_factor NaN", lambda: result().impact_factor(np.nan), V, "x"),
    ("impact_factor outside", lambda: result().impact_factor(50.0), V, "x"),
    ("impact_factor at a support", lambda: result().impact_factor(18.0), V, "support"),
    ("impact_factor static x", lambda: result().impact_factor(9.0, static="fe"), V, "static"),
    ("static_displacement x NaN", lambda: result().static_displacement([np.nan]), V, "x"),
    # ---- metrics ------------------------------------------------------------------------------------
    ("spectrum dt NaN", lambda: bvi.amplitude_spectrum(np.ones(8), np.nan), V, "dt"),
    ("spectrum dt inf", lambda: bvi.amplitude_spectrum(np.ones(8), np.inf), V, "dt"),
    ("spectrum dt 0", lambda: bvi.amplitude_spectrum(np.ones(8), 0.0), V, "dt"),
    ("spectrum dt str", lambda: bvi.amplitude_spectrum(np.ones(8), "1e-3"), T, "dt"),
    ("spectrum 2-D", lambda: bvi.amplitude_spectrum(np.ones((4, 8)), 1e-3), V, "a must be 1-dimensional"),
    ("spectrum NaN samples", lambda: bvi.amplitude_spectrum([0.0, np.nan, 1.0], 1e-3), V, "a must hold finite"),
    ("spectrum one sample", lambda: bvi.amplitude_spectrum([1.0], 1e-3), V, "at least 2"),
    ("spectrum None", lambda: bvi.amplitude_spectrum(None, 1e-3), T, "a must be an array"),
    ("spectrum str", lambda: bvi.amplitude_spectrum("abc", 1e-3), T, "a must be an array"),
    ("spectral_peak shapes", lambda: bvi.spectral_peak(np.arange(5.0), np.ones(4)), V, "f and A"),
    ("spectral_peak fmax < fmin", lambda: bvi.spectral_peak(np.arange(5.0), np.ones(5), 3.0, 2.0), V, "fmax"),
    ("spectral_peak empty band", lambda: bvi.spectral_peak(np.arange(5.0), np.ones(5), 10.0, 20.0), V, "Hz"),
    ("spectral_peak NaN A", lambda: bvi.spectral_peak(np.arange(3.0), [1.0, np.nan, 2.0]), V, "A must hold"),
    ("spectral_peak fmin negative", lambda: bvi.spectral_peak(np.arange(3.0), np.ones(3), -1.0), V, "fmin"),
    ("rms empty", lambda: bvi.rms([]), V, "empty"),
    ("rms NaN", lambda: bvi.rms([1.0, np.nan]), V, "a must hold finite"),
    ("rms str", lambda: bvi.rms("1,2"), T, "a must be an array"),
    ("extremes empty", lambda: bvi.extremes([]), V, "empty"),
    # ---- report, tables, sweeps, cache ---------------------------------------------------------------
    ("compare tolerance negative", lambda: bvi.compare("Table 2.2", "f", 1.0, 1.0, -0.1, quiet=True), V, "tolerance"),
    ("compare tolerance NaN", lambda: bvi.compare("Table 2.2", "f", 1.0, 1.0, np.nan, quiet=True), V, "tolerance"),
    ("compare thesis NaN", lambda: bvi.compare("Table 2.2", "f", np.nan, 1.0, 0.1, quiet=True), V, "thesis"),
    ("compare thesis str", lambda: bvi.compare("Table 2.2", "f", "9.46", 1.0, 0.1, quiet=True), T, "thesis"),
    ("compare reproduced str", lambda: bvi.compare("Table 2.2", "f", 1.0, "x", 0.1, quiet=True), T, "reproduced"),
    ("compare source int", lambda: bvi.compare(2.2, "f", 1.0, 1.0, 0.1, quiet=True), T, "source"),
    ("compare seeds negative", lambda: bvi.compare("T", "f", 1.0, 1.0, 0.1, quiet=True, seeds=[-1]), V, "seeds"),
    ("read_table unknown", lambda: bvi.read_table("table_9_9"), V, "unknown table"),
    ("read_table path", lambda: bvi.read_table("../README"), T, "name"),
    ("read_table None", lambda: bvi.read_table(None), T, "name"),
    ("sweep func not callable", lambda: bvi.sweep(5, {"a": [1]}), T, "func"),
    ("sweep grid list", lambda: bvi.sweep(lambda a: a, [1, 2]), T, "grid"),
    ("sweep grid value scalar", lambda: bvi.sweep(lambda a: a, {"a": 3}), T, "grid['a']"),
    ("sweep grid value str", lambda: bvi.sweep(lambda a: a, {"a": "abc"}), T, "grid['a']"),
    ("sweep progress str", lambda: bvi.sweep(lambda a: a, {"a": [1]}, progress="yes"), T, "progress"),
    ("cell timeout negative", lambda: cell_timeout(-5), V, "timeout"),
    ("cell timeout str", lambda: cell_timeout("soon"), V, "timeout"),
    # ---- thesis parameter sets -----------------------------------------------------------------------
    ("table_2_1_bridge 0 spans", lambda: thesis.table_2_1_bridge(0), V, "n_spans"),
    ("table_2_1_bridge 2.5 spans", lambda: thesis.table_2_1_bridge(2.5), T, "n_spans"),
    ("table_2_1_bridge prestress_pct negative", lambda: thesis.table_2_1_bridge(2, prestress_pct=-50), V, "prestress_pct"),
    ("table_2_3_bridge eccentricity_pct NaN", lambda: thesis.table_2_3_bridge("11+11", eccentricity_pct=float("nan")), V, "eccentricity_pct"),
    ("table_2_3_bridge unknown", lambda: thesis.table_2_3_bridge("20+20"), V, "Table 2.3"),
    ("chapter4_bridge -10 %", lambda: thesis.chapter4_bridge(-10.0), V, "prestress_pct"),
    ("chapter4_bridge 500 %", lambda: thesis.chapter4_bridge(500.0), V, "prestress_pct"),
    ("chapter4_bridge effective str", lambda: thesis.chapter4_bridge(100.0, effective="yes"), T, "effective"),
    ("table_4_2 case 9", lambda: thesis.table_4_2_quarter_car(9), V, "case"),
    ("table_4_2 case str", lambda: thesis.table_4_2_quarter_car("1"), T, "case"),
    ("chapter3_crossing settlement_case", lambda: thesis.chapter3_crossing("Right"), V, "settlement_case"),
    ("frequency_table unknown", lambda: thesis.frequency_table("Table 9.9"), V, "frequency table"),
]


# ======================================================================================================
# Issue 21.5: the new surfaces (identify, drive_by, contact, sweep, panels, environment, reproduce)
# ======================================================================================================


sweep_mod = importlib.import_module("bvi_lib.infra.sweep")    # bvi_lib.sweep is also the function


@lru_cache(maxsize=None)
def car():
    return bvi.QuarterCar(1000.0, 4.0e4, 2.0e3)


def span18(level=100.0):
    """``level -> Bridge``: an 18 m simple span (cheap), the level unused."""
    return B(spans=[18.0], zeta=0.02)


def road_of(seed):
    return bvi.RoadProfile("A", 18.0, seed=seed, amplitude="iso")


def PM(**kw):
    a = dict(vehicle=car(), speed=10.0, dt=2e-3, bridge_of=span18, road_of=road_of)
    a.update(kw)
    return identify.PassModel(**a)


@lru_cache(maxsize=None)
def rec():
    """A 901-sample pass-like record (m/s^2): 18 m at 10 m/s, dt = 2 ms (L / (v dt) + 1)."""
    return np.random.default_rng(0).normal(0.0, 0.1, 901)


@lru_cache(maxsize=None)
def post():
    lv = np.linspace(0.0, 140.0, 141)
    d = np.exp(-0.5 * ((lv - 70.0) / 10.0) ** 2)
    return identify.Posterior(lv, d / np.trapezoid(d, lv), 5)


@lru_cache(maxsize=None)
def lik():
    rng = np.random.default_rng(1)
    lv = np.arange(0.0, 141.0, 20.0)
    return identify.SyntheticLikelihood.fit(lv, rng.normal(size=(lv.size, 20, 3)) + lv[:, None, None] / 100)


def PP(**kw):
    a = dict(passes=[rec()], vehicle=car(), speed=10.0, dt=2e-3, bridge_of=span18, road_of=road_of,
             levels=np.linspace(0.0, 140.0, 15))
    a.update(kw)
    return identify.prestress_posterior(**a)


env = environment          # set variables inside a block, restored after (bvi_lib.app.reproduce)


def with_env(func, **values):
    def call():
        with env(**values):
            return func()
    return call


def CTL(**kw):
    a = dict(name="s", label="s", default=5.0, lo=0.0, hi=10.0, step=1.0)
    a.update(kw)
    return panels.Control.slider(**a)


class _View(panels.View):
    def setup(self, fig):
        self.ax = fig.add_subplot()

    def update(self, data, values, previous):
        self.ax.plot([0, 1], [0, data])


def PAN(**kw):
    a = dict(compute=lambda s: float(s), view=_View(), controls=[CTL()])
    a.update(kw)
    return panels.Panel(**a)


@lru_cache(maxsize=None)
def pan():
    return PAN()


def SW(**kw):
    a = dict(func=lambda a: a, grid={"a": [1, 2]}, progress=False, serial=True)
    a.update(kw)
    return bvi.sweep(**a)


OK = "correct result"          # outcome of a row whose edge input is legal and gives the right answer
NEW_CASES = [
    # ---- identify.features -------------------------------------------------------------------------
    ("features dt 0", lambda: identify.features(rec(), 0.0), V, "dt"),
    ("features dt NaN", lambda: identify.features(rec(), np.nan), V, "dt"),
    ("features dt str", lambda: identify.features(rec(), "2e-3"), T, "dt"),
    ("features record str", lambda: identify.features("abc", 2e-3), T, "record"),
    ("features record None", lambda: identify.features(None, 2e-3), T, "record"),
    ("features record complex", lambda: identify.features(rec() + 1j, 2e-3), T, "record"),
    ("features record short", lambda: identify.features(np.ones(5), 2e-3), V, "record"),
    ("features record NaN", lambda: identify.features(np.r_[rec(), np.nan], 2e-3), V, "record"),
    ("features band reversed", lambda: identify.features(rec(), 2e-3, band=(8.0, 1.0)), V, "band"),
    ("features band str", lambda: identify.features(rec(), 2e-3, band=("0", "8")), T, "band"),
    ("features band scalar", lambda: identify.features(rec(), 2e-3, band=8.5), T, "band"),
    ("features band three", lambda: identify.features(rec(), 2e-3, band=(0.0, 4.0, 8.0)), V, "band"),
    ("features band beyond Nyquist", lambda: identify.features(rec(), 2e-3, band=(0.0, 300.0)), V, "Nyquist"),
    ("features n_bands 0", lambda: identify.features(rec(), 2e-3, n_bands=0), V, "n_bands"),
    ("features n_bands 2.5", lambda: identify.features(rec(), 2e-3, n_bands=2.5), T, "n_bands"),
    ("features response x", lambda: identify.features(rec(), 2e-3, response="wheel"), V, "response"),
    ("features contact without vehicle", lambda: identify.features(rec(), 2e-3, response="contact"), V, "vehicle"),
    ("features contact vehicle str", lambda: identify.features(rec(), 2e-3, response="contact", vehicle="car"),
     T, "vehicle"),
    # one band per spectral line k / (n dt) below 8.5 Hz: k = 0 .. floor(8.5 n dt) = 15
    ("features default bands: one per line", lambda: identify.features(rec(), 2e-3).shape == (16,), OK, ""),
    # ---- identify.PassModel --------------------------------------------------------------------------
    ("PassModel vehicle HalfCar", lambda: PM(vehicle=HC()), T, "vehicle"),
    ("PassModel vehicle class", lambda: PM(vehicle=bvi.QuarterCar), T, "vehicle"),
    ("PassModel speed 0", lambda: PM(speed=0.0), V, "speed"),
    ("PassModel speed str", lambda: PM(speed="10"), T, "speed"),
    ("PassModel dt NaN", lambda: PM(dt=np.nan), V, "dt"),
    ("PassModel noise negative", lambda: PM(noise_std=-0.1), V, "noise_std"),
    ("PassModel band str", lambda: PM(band=("a", "b")), T, "band"),
    ("PassModel band None", lambda: PM(band=None), T, "band"),
    ("PassModel n_bands 0", lambda: PM(n_bands=0), V, "n_bands"),
    ("PassModel response x", lambda: PM(response="wheel"), V, "response"),
    ("PassModel initial x", lambda: PM(initial="rest"), V, "initial"),
    ("PassModel n_modes 0", lambda: PM(n_modes=0), V, "n_modes"),
    ("PassModel approach negative", lambda: PM(approach_length=-1.0), V, "approach_length"),
    ("PassModel bridge_of not callable", lambda: PM(bridge_of=5), T, "bridge_of"),
    ("PassModel road_of not callable", lambda: PM(road_of="A"), T, "road_of"),
    ("PassModel bridge_of returns float", lambda: PM(bridge_of=lambda lv: 18.0), T, "bridge_of"),
    ("PassModel bridge_of raises", lambda: PM(bridge_of=lambda lv: B(EI=-1.0)), V, "EI"),
    ("PassModel.record short road warns", lambda: PM(road_of=lambda s: bvi.RoadProfile("A", 5.0, seed=s)).record(
        PM().tables(100.0), np.random.SeedSequence(0)), W, "shorter than the bridge"),
    ("PassModel.record seed_sequence int", lambda: PM().record(PM().tables(100.0), 3), T, "seed_sequence"),
    ("PassModel.record tables str", lambda: PM().record("tables", np.random.SeedSequence(0)), T, "tables"),
    ("PassModel.tables level NaN", lambda: PM().tables(np.nan), V, "level"),
    ("PassModel.tables level str", lambda: PM().tables("70"), T, "level"),
    ("PassModel.passes n 0", lambda: PM().passes(100.0, 0, 1), V, "n"),
    ("PassModel.passes seed str", lambda: PM().passes(100.0, 1, "x"), T, "seed"),
    ("PassModel.passes seed negative", lambda: PM().passes(100.0, 1, -1), V, "seed"),
    ("PassModel.key road_of not a road", lambda: PM(road_of=lambda s: 5.0).key([0.0]), T, "road_of"),
    ("PassModel.features record str", lambda: PM().features("abc"), T, "record"),
    # ---- identify.Posterior / posterior ----------------------------------------------------------------
    ("Posterior.cdf NaN", lambda: post().cdf(np.nan), V, "level"),
    ("Posterior.cdf str", lambda: post().cdf("50"), T, "level"),
    ("Posterior.cdf None", lambda: post().cdf(None), T, "level"),
    ("Posterior.cdf below the grid is 0", lambda: float(post().cdf(-10.0)) == 0.0, OK, ""),
    ("Posterior.cdf at the mean of a symmetric posterior is 1/2", lambda: abs(float(post().cdf(70.0)) - 0.5) < 1e-9,
     OK, ""),
    ("Posterior.interval prob 1", lambda: post().interval(1.0), V, "prob"),
    ("Posterior.interval prob 0", lambda: post().interval(0.0), V, "prob"),
    ("Posterior.interval prob NaN", lambda: post().interval(np.nan), V, "prob"),
    ("Posterior.interval prob str", lambda: post().interval("95%"), T, "prob"),
    ("Posterior.interval prob 95 (percent)", lambda: post().interval(95), V, "prob"),
    ("Posterior.width prob negative", lambda: post().width(-0.5), V, "prob"),
    ("Posterior levels decreasing", lambda: identify.Posterior(np.arange(3.0)[::-1], np.ones(3), 1), V, "levels"),
    ("Posterior density negative", lambda: identify.Posterior(np.arange(3.0), -np.ones(3), 1), V, "density"),
    ("Posterior density NaN", lambda: identify.Posterior(np.arange(3.0), np.full(3, np.nan), 1), V, "density"),
    ("Posterior shapes differ", lambda: identify.Posterior(np.arange(3.0), np.ones(4), 1), V, "density"),
    ("Posterior n_passes -1", lambda: identify.Posterior(np.arange(3.0), np.ones(3), -1), V, "n_passes"),
    ("posterior Y str", lambda: identify.posterior("abc", lik(), np.arange(0.0, 141.0)), T, "Y"),
    ("posterior Y NaN", lambda: identify.posterior(np.full((1, 3), np.nan), lik(), np.arange(0.0, 141.0)), V,
     "features"),
    ("posterior Y wrong width", lambda: identify.posterior(np.ones((1, 5)), lik(), np.arange(0.0, 141.0)), V,
     "features"),
    ("posterior likelihood None", lambda: identify.posterior(np.ones((1, 3)), None, np.arange(0.0, 141.0)), T,
     "likelihood"),
    ("posterior levels two", lambda: identify.posterior(np.ones((1, 3)), lik(), [0.0, 1.0]), V, "levels"),
    ("posterior levels str", lambda: identify.posterior(np.ones((1, 3)), lik(), ["a", "b", "c"]), T, "levels"),
    ("posterior levels negative", lambda: identify.posterior(np.ones((1, 3)), lik(), [-1.0, 0.0, 1.0]), V, "levels"),
    ("posterior levels NaN", lambda: identify.posterior(np.ones((1, 3)), lik(), [0.0, np.nan, 2.0]), V, "levels"),
    ("SyntheticLikelihood.mu levels str", lambda: lik().mu("abc"), T, "levels"),
    ("SyntheticLikelihood.log_likelihood levels NaN", lambda: lik().log_likelihood(np.ones((1, 3)), [np.nan]), V,
     "levels"),
    ("SyntheticLikelihood.fit samples 2-D", lambda: identify.SyntheticLikelihood.fit(np.arange(5.0), np.ones((5, 3))),
     V, "samples"),
    ("SyntheticLikelihood.fit levels mismatch", lambda: identify.SyntheticLikelihood.fit(
        np.arange(4.0), np.ones((5, 20, 2))), V, "table_levels"),
    # ---- identify.synthetic_likelihood / prestress_posterior --------------------------------------------
    ("synthetic_likelihood model str", lambda: identify.synthetic_likelihood("model"), T, "model"),
    ("synthetic_likelihood n_sims 0", lambda: identify.synthetic_likelihood(PM(), n_sims=0), V, "n_sims"),
    ("synthetic_likelihood n_sims 2.5", lambda: identify.synthetic_likelihood(PM(), n_sims=20.5), T, "n_sims"),
    ("synthetic_likelihood seed str", lambda: identify.synthetic_likelihood(PM(), seed="x"), T, "seed"),
    ("synthetic_likelihood seed negative", lambda: identify.synthetic_likelihood(PM(), seed=-1), V, "seed"),
    ("synthetic_likelihood table 3 levels", lambda: identify.synthetic_likelihood(PM(), [0.0, 50.0, 100.0]), V,
     "table_levels"),
    ("synthetic_likelihood table str", lambda: identify.synthetic_likelihood(PM(), ["0", "a"]), T, "table_levels"),
    ("synthetic_likelihood cache_dir 5", lambda: identify.synthetic_likelihood(PM(), cache_dir=5), T, "cache_dir"),
    ("synthetic_likelihood progress 'yes'", lambda: identify.synthetic_likelihood(PM(), progress="yes"), T,
     "progress"),
    ("prestress_posterior passes None", lambda: PP(passes=None), T, "passes"),
    ("prestress_posterior passes 5", lambda: PP(passes=5), T, "passes"),
    ("prestress_posterior passes empty", lambda: PP(passes=[]), V, "passes"),
    ("prestress_posterior passes str", lambda: PP(passes=["abc"]), T, "passes[0]"),
    ("prestress_posterior passes complex", lambda: PP(passes=[rec() + 1j]), T, "passes[0]"),
    ("prestress_posterior passes NaN", lambda: PP(passes=[np.r_[rec()[:-1], np.nan]]), V, "passes[0]"),
    ("prestress_posterior passes wrong length", lambda: PP(passes=[rec()[:50]]), V, "passes[0]"),
    ("prestress_posterior levels str", lambda: PP(levels=["0", "50", "x"]), T, "levels"),
    ("prestress_posterior levels unsorted", lambda: PP(levels=[50.0, 0.0, 100.0]), V, "levels"),
    ("prestress_posterior band str", lambda: PP(band=("0", "x")), T, "band"),
    ("prestress_posterior vehicle None", lambda: PP(vehicle=None), T, "vehicle"),
    ("prestress_posterior speed NaN", lambda: PP(speed=np.nan), V, "speed"),
    ("prestress_posterior dt str", lambda: PP(dt="x"), T, "dt"),
    ("prestress_posterior noise negative", lambda: PP(noise_std=-1.0), V, "noise_std"),
    ("prestress_posterior seed str", lambda: PP(seed="x"), T, "seed"),
    ("prestress_posterior bridge_of float", lambda: PP(bridge_of=lambda lv: 3.0), T, "bridge_of"),
    ("prestress_posterior n_sims 0", lambda: PP(n_sims=0), V, "n_sims"),
    # ---- contact --------------------------------------------------------------------------------------
    ("contact_transfer f str", lambda: contact.contact_transfer("1 Hz", car()), T, "f"),
    ("contact_transfer f NaN", lambda: contact.contact_transfer([np.nan], car()), V, "f"),
    ("contact_transfer f negative", lambda: contact.contact_transfer([-1.0], car()), V, "f"),
    ("contact_transfer vehicle HalfCar", lambda: contact.contact_transfer([1.0], HC()), T, "vehicle"),
    ("contact_transfer is 0 at the undamped car's frequency", lambda: bool(abs(contact.contact_transfer(
        [np.sqrt(4e4 / 1e3) / (2 * np.pi)], bvi.QuarterCar(1e3, 4e4, 0.0))[0]) < 1e-12), OK, ""),
    ("contact_acceleration dt 0", lambda: contact.contact_acceleration(rec(), 0.0, car()), V, "dt"),
    ("contact_acceleration a_body str", lambda: contact.contact_acceleration("abc", 1e-3, car()), T, "a_body"),
    ("contact_acceleration a_body complex", lambda: contact.contact_acceleration(rec() + 1j, 1e-3, car()), T,
     "a_body"),
    ("contact_acceleration a_body 2 samples", lambda: contact.contact_acceleration([1.0, 2.0], 1e-3, car()), V,
     "a_body"),
    ("contact_acceleration a_body NaN", lambda: contact.contact_acceleration([1.0, np.nan, 2.0], 1e-3, car()), V,
     "a_body"),
    ("contact_acceleration vehicle class", lambda: contact.contact_acceleration(rec(), 1e-3, bvi.QuarterCar), T,
     "vehicle"),
    # ---- sweep ----------------------------------------------------------------------------------------
    ("sweep seed True", lambda: SW(seed=True), T, "seed"),
    ("sweep seed str", lambda: SW(seed="x"), T, "seed"),
    ("sweep seed negative", lambda: SW(seed=-1), V, "seed"),
    ("sweep seed float", lambda: SW(seed=1.5), T, "seed"),
    ("sweep store ''", lambda: SW(store=""), V, "store"),
    ("sweep store 5", lambda: SW(store=5), T, "store"),
    ("sweep store a file", lambda: SW(store=__file__), V, "store"),
    ("sweep grid key int", lambda: SW(func=lambda **k: 1, grid={1: [1]}), T, "grid"),
    ("sweep grid key not a parameter", lambda: SW(grid={"b": [1]}), T, "func(a) cannot be called"),
    ("sweep grid empty values", lambda: SW(grid={"a": []}), W, "grid['a'] is empty"),
    ("sweep grid empty dict", lambda: SW(grid={}), T, "cannot be called with the keywords"),
    ("sweep grid seed_sequence", lambda: SW(func=lambda seed_sequence: 1, grid={"seed_sequence": [1]}), V,
     "seed_sequence"),
    ("sweep desc int", lambda: SW(desc=5), T, "desc"),
    ("sweep serial 'yes'", lambda: SW(serial="yes"), T, "serial"),
    ("sweep retries -1", lambda: SW(retries=-1), V, "retries"),
    ("sweep retries 1.5", lambda: SW(retries=1.5), T, "retries"),
    ("sweep chunk_size 0", lambda: SW(chunk_size=0), V, "chunk_size"),
    ("sweep timeout 0", lambda: SW(timeout=0.0), V, "timeout"),
    ("sweep timeout str", lambda: SW(timeout="1h"), T, "timeout"),
    ("sweep key set", lambda: SW(key={1, 2}), T, "key"),
    ("sweep client str", lambda: SW(client="cluster", serial=False), T, "client"),
    ("sweep one point", lambda: [r["result"] for r in SW(grid={"a": [7]})] == [7], OK, ""),
    ("sweep seeded twice equal", lambda: [r["result"] for r in SW(func=lambda a, seed_sequence: int(
        np.random.default_rng(seed_sequence).integers(1 << 30)), seed=4)] == [r["result"] for r in SW(
            func=lambda a, seed_sequence: int(np.random.default_rng(seed_sequence).integers(1 << 30)), seed=4)],
     OK, ""),
    ("SweepResult.result unknown", lambda: SW().result(b=1), T, "parameter"),
    ("SweepResult.result missing value", lambda: SW().result(a=5), KeyError, "no sweep row with {'a': 5}"),
    ("SweepResult.values unknown", lambda: SW().values("b"), KeyError, "not a parameter of the sweep"),
    ("BVI_SWEEP_TIMEOUT garbage", with_env(lambda: SW(), BVI_SWEEP_TIMEOUT="soon"), V, "BVI_SWEEP_TIMEOUT"),
    ("BVI_SWEEP_TIMEOUT 0", with_env(lambda: SW(), BVI_SWEEP_TIMEOUT="0"), V, "BVI_SWEEP_TIMEOUT"),
    ("chunk_size n_points str", lambda: sweep_mod.chunk_size("10", 2), T, "n_points"),
    ("chunk_size n_workers negative", lambda: sweep_mod.chunk_size(10, -1), V, "n_workers"),
    # ---- environment -------------------------------------------------------------------------------------
    ("BVI_DASK_SCHEDULER garbage", with_env(cluster.scheduler_setting, BVI_DASK_SCHEDULER="garbage"), V,
     "BVI_DASK_SCHEDULER"),
    ("BVI_DASK_SCHEDULER no port", with_env(cluster.scheduler_setting, BVI_DASK_SCHEDULER="tcp://host"), V,
     "BVI_DASK_SCHEDULER"),
    ("BVI_DASK_SCHEDULER garbage in a sweep", with_env(lambda: SW(serial=False, client="auto"),
                                                       BVI_DASK_SCHEDULER="garbage"), V, "BVI_DASK_SCHEDULER"),
    ("BVI_DASK_SCHEDULER serial", lambda: with_env(cluster.scheduler_setting, BVI_DASK_SCHEDULER=" serial ")()
     == "serial", OK, ""),
    ("BVI_DASK_TIMEOUT str", with_env(cluster.connect_timeout, BVI_DASK_TIMEOUT="soon"), V, "BVI_DASK_TIMEOUT"),
    ("BVI_DASK_TIMEOUT negative", with_env(cluster.connect_timeout, BVI_DASK_TIMEOUT="-1"), V, "BVI_DASK_TIMEOUT"),
    ("BVI_DASK_TIMEOUT nan", with_env(cluster.connect_timeout, BVI_DASK_TIMEOUT="nan"), V, "BVI_DASK_TIMEOUT"),
    ("BVI_DASK_TIMEOUT inf", with_env(cluster.connect_timeout, BVI_DASK_TIMEOUT="inf"), V, "BVI_DASK_TIMEOUT"),
    ("BVI_QUIET 0 is not quiet", lambda: with_env(cluster.quiet, BVI_QUIET="0")() is False, OK, ""),
    ("BVI_QUIET No is not quiet", lambda: with_env(cluster.quiet, BVI_QUIET="No")() is False, OK, ""),
    ("BVI_QUIET 2", with_env(cluster.quiet, BVI_QUIET="2"), V, "BVI_QUIET"),
    ("BVI_QUIET garbage", with_env(cluster.quiet, BVI_QUIET="please"), V, "BVI_QUIET"),
    ("BVI_PANELS garbage", with_env(panels.live_default, BVI_PANELS="sometimes"), V, "BVI_PANELS"),
    ("BVI_CELL_TIMEOUT garbage", with_env(cell_timeout, BVI_CELL_TIMEOUT="soon"), V, "BVI_CELL_TIMEOUT"),
    ("BVI_LOCK_TIMEOUT garbage", with_env(rp.lock_timeout, BVI_LOCK_TIMEOUT="soon"), V, "BVI_LOCK_TIMEOUT"),
    ("BVI_KERNEL_START_TIMEOUT negative", with_env(rp.start_timeout, BVI_KERNEL_START_TIMEOUT="-5"), V,
     "BVI_KERNEL_START_TIMEOUT"),
    ("BVI_KERNEL_START_TIMEOUT 0", with_env(rp.start_timeout, BVI_KERNEL_START_TIMEOUT="0"), V,
     "BVI_KERNEL_START_TIMEOUT"),
    ("BVI_NBVAL_DIR inside the repository", lambda: with_env(lambda: _root_conftest().nbval_kernel_dir(),
                                                             BVI_NBVAL_DIR=str(_root_conftest().ROOT / "output"))(), V,
     "BVI_NBVAL_DIR must lie outside the repository"),
    ("BVI_REPORT_FILE a folder", lambda: with_env(lambda: bvi.compare("T", "f", 1.0, 1.0, 0.1, quiet=True),
                                                  BVI_REPORT_FILE=_tmp())(), IsADirectoryError, "BVI_REPORT_FILE"),
    # ---- panels ---------------------------------------------------------------------------------------------
    ("Control.slider name ''", lambda: CTL(name=""), V, "name"),
    ("Control.slider name 5", lambda: CTL(name=5), T, "name"),
    ("Control.slider name not an identifier", lambda: CTL(name="a b"), V, "name"),
    ("Control.slider label None", lambda: CTL(label=None), T, "label"),
    ("Control.slider lo str", lambda: CTL(lo="0"), T, "lo"),
    ("Control.slider hi NaN", lambda: CTL(hi=np.nan), V, "hi"),
    ("Control.slider step 0", lambda: CTL(step=0.0), V, "step"),
    ("Control.slider lo > hi", lambda: CTL(lo=10.0, hi=0.0), V, "lo < hi"),
    ("Control.slider default outside", lambda: CTL(default=11.0), V, "default"),
    ("Control.slider default str", lambda: CTL(default="5"), T, "default"),
    ("Control.log lo 0", lambda: panels.Control.log("s", "s", 1.0, 0.0, 10.0), V, "lo"),
    ("Control.choice default missing", lambda: panels.Control.choice("c", "c", "z", ("a", "b")), V, "default"),
    ("Control.choice options empty", lambda: panels.Control.choice("c", "c", "a", ()), V, "options"),
    ("Control kind x", lambda: panels.Control("s", "s", 1.0, "knob"), V, "kind"),
    ("Panel compute 5", lambda: PAN(compute=5), T, "compute"),
    ("Panel view None", lambda: PAN(view=None), T, "view"),
    ("Panel view class", lambda: PAN(view=_View), T, "view"),
    ("Panel controls empty", lambda: PAN(controls=[]), V, "controls"),
    ("Panel controls str", lambda: PAN(controls="s"), T, "controls"),
    ("Panel controls duplicate", lambda: PAN(controls=[CTL(), CTL()]), V, "unique"),
    ("Panel controls element str", lambda: PAN(controls=[CTL(), "t"]), T, "controls[1]"),
    ("Panel dpi str", lambda: PAN(dpi="x"), T, "dpi"),
    ("Panel dpi 0", lambda: PAN(dpi=0), V, "dpi"),
    ("Panel memory 0", lambda: PAN(memory=0), V, "memory"),
    ("Panel memory 1.5", lambda: PAN(memory=1.5), T, "memory"),
    ("Panel name 5", lambda: PAN(name=5), T, "name"),
    ("Panel inactive not callable", lambda: PAN(inactive={"s": 1}), T, "inactive"),
    ("Panel fixed str", lambda: PAN(fixed="x"), T, "fixed"),
    ("Panel compute takes other names", lambda: PAN(compute=lambda x: x), T, "compute"),
    ("Panel.data s outside the slider", lambda: pan().data(s=100.0), V, "s"),
    ("Panel.data s str", lambda: pan().data(s="5"), T, "s"),
    ("Panel.data s NaN", lambda: pan().data(s=np.nan), V, "s"),
    ("Panel.data unknown control", lambda: pan().data(t=1.0), T, "unknown panel control"),
    ("Panel.data at the default", lambda: pan().data() == 5.0, OK, ""),
    ("Panel.png s outside", lambda: pan().png(s=-1.0), V, "s"),
    ("Panel.show live 'yes'", lambda: pan().show(live="yes"), T, "live"),
    ("Panel.show live 1", lambda: pan().show(live=1), T, "live"),
    ("steady_ylim margin negative", lambda: panels.steady_ylim(_ax(), [1.0, 2.0], margin=-1.0), V, "margin"),
    ("steady_ylim arrays str", lambda: panels.steady_ylim(_ax(), "abc"), T, "arrays"),
    # ---- reproduce API and CLI ---------------------------------------------------------------------------------
    ("reproduce only str", lambda: rp.reproduce(only="00-getting"), T, "only"),
    ("reproduce only unknown", lambda: rp.reproduce(only=["99-nothing"], out_dir=_tmp()), V, "only"),
    ("reproduce only ints", lambda: rp.reproduce(only=[0]), T, "only"),
    ("reproduce notebook_dir missing", lambda: rp.reproduce(notebook_dir="/nonexistent/nb", out_dir=_tmp()), V,
     "notebook_dir"),
    ("reproduce notebook_dir 5", lambda: rp.reproduce(notebook_dir=5), T, "notebook_dir"),
    ("reproduce out_dir 5", lambda: rp.reproduce(out_dir=5), T, "out_dir"),
    ("reproduce out_dir ''", lambda: rp.reproduce(out_dir=""), V, "out_dir"),
    ("reproduce out_dir a file", lambda: rp.reproduce(out_dir=__file__), V, "out_dir"),
    ("reproduce n_jobs 0", lambda: rp.reproduce(n_jobs=0), V, "n_jobs"),
    ("reproduce n_jobs str", lambda: rp.reproduce(n_jobs="2"), T, "n_jobs"),
    ("reproduce in_place 'yes'", lambda: rp.reproduce(in_place="yes"), T, "in_place"),
    ("reproduce parameters list", lambda: rp.reproduce(parameters=[1]), T, "parameters"),
    ("reproduce timeout negative", lambda: rp.reproduce(timeout=-5), V, "timeout"),
    ("reproduce wait_for_lock str", lambda: rp.reproduce(wait_for_lock="soon"), V, "wait_for_lock"),
    ("reproduce CLI --jobs 0", lambda: _cli("--jobs", "0"), SystemExit, "n_jobs (-j)"),
    ("reproduce CLI --only unknown", lambda: _cli("--only", "99-nothing"), SystemExit, "99-nothing"),
    ("reproduce CLI --cell-timeout x", lambda: _cli("--cell-timeout", "soon"), SystemExit, "--cell-timeout"),
    ("reproduce CLI --lock-timeout -1", lambda: _cli("--lock-timeout", "-1"), SystemExit, "--lock-timeout"),
    # ---- drive_by.features ------------------------------------------------------------------------------------
    ("as_record str", lambda: dbf.as_record("rec", "abc"), T, "rec"),
    ("as_record complex", lambda: dbf.as_record("rec", rec() + 1j), T, "rec"),
    ("as_record short", lambda: dbf.as_record("rec", np.ones(3)), V, "rec"),
    ("n_cosines n 0", lambda: dbf.n_cosines(0, 1e-3, 5.0), V, "n"),
    ("n_cosines dt 0", lambda: dbf.n_cosines(100, 0.0, 5.0), V, "dt"),
    ("n_cosines f_max beyond Nyquist", lambda: dbf.n_cosines(100, 1e-3, 1e4), V, "f_max"),
    ("cosine_basis K 0", lambda: dbf.cosine_basis(100, 0), V, "K"),
    ("cosine_basis n str", lambda: dbf.cosine_basis("100", 4), T, "n"),
    ("profile_features K too large", lambda: dbf.profile_features(rec(), 1000), V, "K"),
    ("profile_features K 2.5", lambda: dbf.profile_features(rec(), 2.5), T, "K"),
    ("profile_noise_covariance sigma negative", lambda: dbf.profile_noise_covariance(100, 4, -1.0), V, "sigma"),
    ("approach_lines dt NaN", lambda: dbf.approach_lines(rec(), np.nan), V, "dt"),
    ("band_edges reversed", lambda: dbf.band_edges(5.0, 1.0, 4), V, "f_hi"),
    ("band_edges n_bands 0", lambda: dbf.band_edges(0.0, 5.0, 0), V, "n_bands"),
    ("band_log_power shapes differ", lambda: dbf.band_log_power(np.arange(5.0), np.ones(4), [0.0, 5.0]), V, "power"),
    ("noise_std record str", lambda: dbf.noise_std("abc"), T, "record"),
    # ---- drive_by.passes / tables ------------------------------------------------------------------------------
    ("PassSetup speed 0", lambda: dbp.PassSetup(speed=0.0), V, "speed"),
    ("PassSetup speed str", lambda: dbp.PassSetup(speed="10"), T, "speed"),
    ("PassSetup road_class Z", lambda: dbp.PassSetup(road_class="Z"), V, "road_class"),
    ("PassSetup n_modes 0", lambda: dbp.PassSetup(n_modes=0), V, "n_modes"),
    ("PassSetup.n_bridge length 0", lambda: dbp.PassSetup().n_bridge(0.0), V, "length"),
    ("PassSetup.road seed str", lambda: dbp.PassSetup().road(60.0, "x"), T, "seed"),
    ("PassSetup.simulate_pass seed str", lambda: dbp.PassSetup().simulate_pass(span18(), car(), "x"), T, "seed"),
    ("PassSetup.simulate_pass bridge str", lambda: dbp.PassSetup().simulate_pass("b", car(), 0), T, "bridge"),
    ("PassSetup.simulate_pass vehicle HalfCar", lambda: dbp.PassSetup().simulate_pass(span18(), HC(), 0), T,
     "vehicle"),
    ("PassSetup.simulate_pass initial x", lambda: dbp.PassSetup().simulate_pass(span18(), car(), 0, initial="x"),
     V, "initial"),
    ("PassRecord approach str", lambda: dbp.PassRecord("abc", np.ones(20)), T, "approach"),
    ("PassRecord bridge NaN", lambda: dbp.PassRecord(np.ones(20), np.full(20, np.nan)), V, "bridge"),
    ("basis_bridges reference str", lambda: dbp.basis_bridges("b", [1]), T, "reference"),
    ("basis_bridges support 5", lambda: dbp.basis_bridges(span18(), [5]), V, "settlement support number"),
    ("basis_responses setup None", lambda: dbp.basis_responses(span18(), car(), None, [1]), T, "setup"),
    ("as_range reversed", lambda: dbt.as_range("mv", (2.0, 1.0), 0.0), V, "mv"),
    ("as_range str", lambda: dbt.as_range("mv", "wide", 0.0), T, "mv"),
    ("VehiclePrior mv negative", lambda: dbt.VehiclePrior(mv=(-1.0, 1.0)), V, "mv"),
    ("VehiclePrior nodes 0", lambda: dbt.VehiclePrior(nodes=(0, 5, 4)), V, "nodes"),
    ("VehiclePrior.covers car str", lambda: dbt.VehiclePrior().covers("car"), T, "car"),
    ("vehicle_prior 5", lambda: dbt.vehicle_prior(5), T, "vehicle"),
    ("profile_tables reference str", lambda: dbt.profile_tables("b", car(), dbp.PassSetup()), T, "reference"),
    ("profile_tables n_road 0", lambda: dbt.profile_tables(span18(), car(), dbp.PassSetup(), n_road=0), V, "n_road"),
    ("profile_tables seed str", lambda: dbt.profile_tables(span18(), car(), dbp.PassSetup(), seed="x"), T, "seed"),
    ("feature_settings length 0", lambda: dbt.feature_settings(dbt.VehiclePrior(), dbp.PassSetup(), 0.0), V,
     "length"),
    # ---- drive_by.posterior / robustness / profile_studies -------------------------------------------------------
    ("BridgePriors eccentricity reversed", lambda: dbpost.BridgePriors(eccentricity=(1.1, 0.9)), V, "eccentricity"),
    ("BridgePriors n_draws 0", lambda: dbpost.BridgePriors(n_draws=0), V, "n_draws"),
    ("SettlementPrior p_none 2", lambda: dbpost.SettlementPrior(p_none=2.0), V, "p_none"),
    ("SettlementPrior max 0", lambda: dbpost.SettlementPrior(max=0.0), V, "max"),
    ("SettlementPrior supports str", lambda: dbpost.SettlementPrior(supports="1"), T, "supports"),
    ("camber_level bridge str", lambda: dbpost.camber_level("b", span18()), T, "bridge"),
    ("drive_by_posterior tables None", lambda: dbpost.drive_by_posterior([], None, span18), T, "tables"),
    ("drive_by_posterior tables str", lambda: dbpost.drive_by_posterior([], "t", span18), T, "tables"),
    ("noise_std_of str", lambda: dbpost.noise_std_of("p"), T, "p"),
    ("Perturbation name 5", lambda: dbr.Perturbation(5), T, "name"),
    ("Perturbation mv NaN", lambda: dbr.Perturbation("x", mv=np.nan), V, "mv"),
    ("Perturbation road_class Z", lambda: dbr.Perturbation("x", road_class="Z"), V, "road_class"),
    ("Perturbation.car sign 2", lambda: dbr.Perturbation("x", mv=0.1).car(car(), 2), V, "sign"),
    ("internal_tendon_bridge pct NaN", lambda: dbs.internal_tendon_bridge(np.nan), V, "pct"),
    ("internal_tendon_bridge pct str", lambda: dbs.internal_tendon_bridge("50"), T, "pct"),
    ("base_setup unknown field", lambda: dbs.base_setup(sped=10.0), T, "sped"),
    ("make_passes n 0", lambda: dbs.make_passes(span18(), 0, 1), V, "n"),
    ("make_passes seed str", lambda: dbs.make_passes(span18(), 1, "x"), T, "seed"),
    ("make_passes bridge str", lambda: dbs.make_passes("b", 1, 1), T, "bridge"),
    ("unimodality n_passes 0", lambda: dbs.unimodality(None, n_passes=0), V, "n_passes"),
    ("unimodality truths str", lambda: dbs.unimodality(None, truths="all"), T, "truths"),
    ("fit_cases n_cases 0", lambda: dbs.fit_cases(None, None, n_cases=0), V, "n_cases"),
    ("detectability classes Z", lambda: dbs.detectability(classes=("Z",)), V, "classes"),
    ("detectability speeds negative", lambda: dbs.detectability(speeds=(-10.0,)), V, "speeds"),
    ("detectability n_truths 0", lambda: dbs.detectability(n_truths=0), V, "n_truths"),
    ("detectability magnitudes str", lambda: dbs.detectability(magnitudes_mm=("a",)), T, "magnitudes_mm"),
    ("smallest_detected rate 2", lambda: dbs.smallest_detected(None, rate=2.0), V, "rate"),
    ("smallest_detected table list", lambda: dbs.smallest_detected([1, 2]), T, "table"),
    ("hypothesis_separation n_passes 0", lambda: dbs.hypothesis_separation(None, n_passes=(0,)), V, "n_passes"),
    ("hypothesis_separation truths unknown", lambda: dbs.hypothesis_separation(None, truths=(("x", 50.0),)), V,
     "truths"),
    # ---- drive_by.studies -------------------------------------------------------------------------------------
    ("bridge_map x", lambda: dbst.bridge_map("x"), V, "hypothesis"),
    ("bridge_map None", lambda: dbst.bridge_map(None), V, "hypothesis"),
    ("road_map class Z", lambda: dbst.road_map("Z"), V, "road_class"),
    ("road_map length 0", lambda: dbst.road_map("A", 0.0), V, "length"),
    ("base_model hypothesis x", lambda: dbst.base_model("x"), V, "hypothesis"),
    ("base_model speed str", lambda: dbst.base_model(speed="10"), T, "speed"),
    ("base_model speed NaN", lambda: dbst.base_model(speed=np.nan), V, "speed"),
    ("base_model road_class Z", lambda: dbst.base_model(road_class="Z"), V, "road_class"),
    ("base_model vehicle HalfCar", lambda: dbst.base_model(vehicle=HC()), T, "vehicle"),
    ("base_model noise str", lambda: dbst.base_model(noise_std="0"), T, "noise_std"),
    ("base_model vehicle 5", lambda: dbst.base_model(vehicle=5), T, "vehicle"),
    ("calibrate data_model str", lambda: dbst.calibrate("m", lik()), T, "data_model"),
    ("calibrate likelihood None", lambda: dbst.calibrate(PM(), None), T, "likelihood"),
    ("calibrate n_truths 0", lambda: dbst.calibrate(PM(), lik(), n_truths=0), V, "n_truths"),
    ("calibrate n_truths 2.5", lambda: dbst.calibrate(PM(), lik(), n_truths=2.5), T, "n_truths"),
    ("calibrate n_passes empty", lambda: dbst.calibrate(PM(), lik(), n_passes=()), V, "n_passes"),
    ("calibrate n_passes 0", lambda: dbst.calibrate(PM(), lik(), n_passes=(0,)), V, "n_passes"),
    ("calibrate n_passes str", lambda: dbst.calibrate(PM(), lik(), n_passes=("a",)), T, "n_passes"),
    ("calibrate n_passes int", lambda: dbst.calibrate(PM(), lik(), n_passes=10), T, "n_passes"),
    ("calibrate levels str", lambda: dbst.calibrate(PM(), lik(), levels="all"), T, "levels"),
    ("calibrate prob 1", lambda: dbst.calibrate(PM(), lik(), prob=1.0), V, "prob"),
    ("calibrate seed str", lambda: dbst.calibrate(PM(), lik(), seed="x"), T, "seed"),
    ("cached_calibration cache_dir None", lambda: dbst.cached_calibration(None, "effective", "effective"), T,
     "cache_dir"),
    ("cached_calibration hypothesis x", lambda: dbst.cached_calibration(_tmp(), "x", "effective"), V, "hypothesis"),
    ("cached_calibration n_truths 0", lambda: dbst.cached_calibration(_tmp(), "effective", "effective", n_truths=0),
     V, "n_truths"),
    ("budget hypotheses x", lambda: dbst.budget(hypotheses=("x",)), V, "hypotheses[0]"),
    ("budget hypotheses str", lambda: dbst.budget(hypotheses="effective"), T, "hypotheses"),
    ("budget factor unknown", lambda: dbst.budget(factors={"colour": (1,)}), V, "factors"),
    ("budget n_truths 0", lambda: dbst.budget(n_truths=0), V, "n_truths"),
    ("budget table_step 0", lambda: dbst.budget(table_step=0.0), V, "table_step"),
    ("budget prob 95", lambda: dbst.budget(prob=95.0), V, "prob"),
    ("hypothesis_frequencies levels str", lambda: dbst.hypothesis_frequencies(levels="all"), T, "levels"),
    ("hypothesis_frequencies levels negative", lambda: dbst.hypothesis_frequencies(levels=(-10,)), V, "levels"),
    ("line_frequencies model str", lambda: dbst.line_frequencies("m"), T, "model"),
    ("information model str", lambda: dbst.information(lik(), "m"), T, "model"),
    ("information level NaN", lambda: dbst.information(lik(), PM(), np.nan), V, "level"),
    ("information likelihood None", lambda: dbst.information(None, PM()), T, "likelihood"),
    ("information_share below NaN", lambda: dbst.information_share([1.0, 2.0], [1.0, 1.0], np.nan), V, "below"),
    ("information_share below str", lambda: dbst.information_share([1.0, 2.0], [1.0, 1.0], "2"), T, "below"),
    ("information_share shapes differ", lambda: dbst.information_share([1.0, 2.0], [1.0], 1.5), V, "f and s"),
    ("information_share s zero", lambda: dbst.information_share([1.0, 2.0], [0.0, 0.0], 1.5), V, "s"),
    ("information_share f NaN", lambda: dbst.information_share([np.nan, 2.0], [1.0, 1.0], 1.5), V, "f"),
    ("information_share half", lambda: dbst.information_share([1.0, 2.0], [1.0, 1.0], 1.5) == 0.5, OK, ""),
    ("yang_demo span 0", lambda: dbst.yang_demo(span=0.0), V, "span"),
    ("yang_demo EI str", lambda: dbst.yang_demo(EI="5e9"), T, "EI"),
    ("yang_demo speed negative", lambda: dbst.yang_demo(speed=-10.0), V, "speed"),
    ("yang_demo dt NaN", lambda: dbst.yang_demo(dt=np.nan), V, "dt"),
    ("approach_demo seeds empty", lambda: dbst.approach_demo(seeds=[]), V, "seeds"),
    ("approach_demo seeds str", lambda: dbst.approach_demo(seeds="12"), T, "seeds"),
    ("approach_demo seeds negative", lambda: dbst.approach_demo(seeds=[-1]), V, "seeds"),
    ("approach_demo zeta negative", lambda: dbst.approach_demo(zeta=-1.0), V, "zeta"),
    ("approach_demo zeta 1", lambda: dbst.approach_demo(zeta=1.0), V, "zeta"),
    ("approach_demo approach negative", lambda: dbst.approach_demo(approach=-1.0), V, "approach"),
    ("approach_demo speed 0", lambda: dbst.approach_demo(speed=0.0), V, "speed"),
    ("approach_demo dt str", lambda: dbst.approach_demo(dt="1e-3"), T, "dt"),
    ("Calibration.coverage n absent", lambda: _cal().coverage(7), V, "n"),
    ("Calibration.rank_histogram bins 0", lambda: _cal().rank_histogram(0), V, "bins"),
    # ---- drive_by figures and panel ---------------------------------------------------------------------------
    ("fig_approach demo str", lambda: dbfig.fig_approach("demo"), T, "demo"),
    ("fig_approach demo missing keys", lambda: dbfig.fig_approach({"t": [0.0]}), V, "demo"),
    ("fig_budget frame list", lambda: dbfig.fig_budget([1, 2]), T, "frame"),
    ("fig_calibration cals list", lambda: dbfig.fig_calibration([1, 2]), T, "cals"),
    ("fig_calibration bins 0", lambda: dbfig.fig_calibration({}, bins=0), V, "bins"),
    ("fig_information info str", lambda: dbfig.fig_information("info"), T, "info"),
    ("fig_model_error cals list", lambda: dbfig.fig_model_error([1]), T, "cals"),
    ("fig_posteriors posts str", lambda: dbfig.fig_posteriors("p", 70.0), T, "posts"),
    ("fig_posteriors truth NaN", lambda: dbfig.fig_posteriors({}, np.nan), V, "truth"),
    ("fig_yang t str", lambda: dbfig.fig_yang("t", 1, 1, 1, 1, 1, {}), T, "t"),
    ("fig_unimodal uni list", lambda: dbpf.fig_unimodal([1]), T, "uni"),
    ("fig_example kappa_true NaN", lambda: dbpf.fig_example(None, np.nan, 50.0, {}), V, "kappa_true"),
    ("fig_robustness table list", lambda: dbpf.fig_robustness([1]), T, "table"),
    ("fig_detectability table list", lambda: dbpf.fig_detectability([1]), T, "table"),
    ("fig_hypotheses frame list", lambda: dbpf.fig_hypotheses([1]), T, "frame"),
    ("fig_pass K 0", lambda: dbpf.fig_pass({}, dbp.PassSetup(), 60.0, 0), V, "K"),
    ("identification_panel n_sims 0", lambda: dbpanel.identification_panel(n_sims=0), V, "n_sims"),
    ("identification_panel cache_dir 5", lambda: dbpanel.identification_panel(cache_dir=5), T, "cache_dir"),
    ("drive_by.panel.warm n_sims str", lambda: dbpanel.warm(_tmp(), n_sims="100"), T, "n_sims"),
    ("drive_by.panel.warm cache_dir None", lambda: dbpanel.warm(None), T, "cache_dir"),
]


_TMP = []


def _tmp():
    """A fresh temporary folder outside the repository (removed at exit)."""
    import atexit
    import shutil
    import tempfile
    d = tempfile.mkdtemp(prefix="bvi-badinput-")
    atexit.register(shutil.rmtree, d, True)
    return d


@lru_cache(maxsize=None)
def _root_conftest():
    """The repository's conftest.py (``import conftest`` finds tests/conftest.py)."""
    import importlib.util
    from pathlib import Path
    spec = importlib.util.spec_from_file_location("root_conftest", Path(__file__).resolve().parent.parent / "conftest.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _ax():
    import matplotlib.pyplot as plt
    fig = plt.figure()
    ax = fig.add_subplot()
    plt.close(fig)
    return ax


def _cli(*args):
    """``python3 -m bvi_lib reproduce ARGS`` in this process (argparse exits with status 2)."""
    import io
    from bvi_lib.__main__ import main
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            main(["reproduce", "--output", _tmp(), *args])
    except SystemExit as exc:
        assert exc.code == 2 and "Traceback" not in err.getvalue(), (exc.code, err.getvalue())
        raise SystemExit(err.getvalue().strip().splitlines()[-1]) from None


@lru_cache(maxsize=None)
def _cal():
    z = np.zeros((4, 1))
    return dbst.Calibration(np.linspace(0.0, 140.0, 4), np.array([10]), z + 70.0, z, z + 140.0, z + 0.5)


def test_table_is_large_and_distinct():
    names = [c[0] for c in CASES + NEW_CASES]
    assert len(names) == len(set(names)), "duplicate row names"
    assert len(CASES) >= 150
    assert len(NEW_CASES) >= 120


def outcome(expected) -> str:
    """The outcome class a row counts under in the closing note."""
    if expected is UserWarning:
        return "warning"
    if expected == OK:
        return "correct result"
    return "clear error"


def outcome_counts(cases) -> dict:
    counts = {"clear error": 0, "warning": 0, "correct result": 0}
    for c in cases:
        counts[outcome(c[2])] += 1
    return counts


def test_every_outcome_is_represented():
    """The new table holds all three outcomes (an all-error table would test no legal edge case)."""
    assert all(v > 0 for v in outcome_counts(NEW_CASES).values()), outcome_counts(NEW_CASES)


@pytest.mark.parametrize("call, outcome, name", [c[1:] for c in CASES + NEW_CASES],
                         ids=[c[0] for c in CASES + NEW_CASES])
def test_bad_input(call, outcome, name):
    if outcome == OK:
        with warnings.catch_warnings():
            warnings.simplefilter("error", UserWarning)      # a correct result comes without a warning
            assert call() is True
        return
    if outcome is UserWarning:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            warnings.simplefilter("error", UserWarning)     # the warning must come; other warnings ignored
            with pytest.raises(UserWarning) as info:
                call()
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with pytest.raises(outcome) as info:
                call()
    assert type(info.value) is outcome, f"{type(info.value).__name__} instead of {outcome.__name__}: {info.value}"
    assert name in str(info.value), f"message does not name {name!r}: {info.value}"


if __name__ == "__main__":
    for title, cases in (("first campaign (CASES)", CASES), ("issue 21.5 (NEW_CASES)", NEW_CASES)):
        print(f"{title}: {len(cases)} rows:", ", ".join(f"{v} {k}" for k, v in outcome_counts(cases).items()))
