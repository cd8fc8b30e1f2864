"""The chapter notebooks' live panels (:class:`bvi_lib.infra.panels.Panel`).

- :func:`chapter2_panel`: prestress force and eccentricity, speed, spans
  (Section 2.4.3): vehicle acceleration and absolute bridge displacement
  under the front wheel, against the unprestressed bridge.
- :func:`chapter3_panel`: settlement case and magnitude, speed, roughness
  class and seed (Section 3.4.3): acceleration, front tire force and the
  impact factor along the bridge, against no settlement.
- :func:`chapter4_panel`: prestress level, speed, quarter-car mass and
  frequency, road (Section 4.4.4): acceleration spectra at the chapter's
  prestress levels, one colour per level, the chosen one bold.

Each move runs one crossing (Chapter 4: one per new level); the reference
curves (no prestress, no settlement, the fixed levels) are remembered per
state.  The panels integrate with ``dt = PANEL_DT`` = 2e-4 s, 4x coarser
than Chapter 2's 5e-5 s (Chapter 2's single 18 m span, whose tenth mode is
at 610 Hz, steps at 1/(10 f_10) = 1.6e-4 s: never fewer than 10 steps per
period of the highest mode, where the solver's coarse-step warning starts);
the plotted responses differ from the chapter's own step by less than 1 % of
their peak (tests/test_panels.py).  x axes run over the front-axle position divided by
the bridge length, so they do not move with the speed.  The previous state is drawn
faintly only where it compares: not after a change of the number of spans (its x/L
belongs to another length).  Legends sit below the axes, off the data.  The
Chapter 4 spectra are drawn as their frequency bins (markers at the bin centres,
steps between): one crossing of length L at speed v resolves Δf = v/L only.

Units SI, displacement upward positive, tire forces on the bridge upward
positive (negative under load), as everywhere in :mod:`bvi_lib`.
"""
from __future__ import annotations

import numpy as np

from ...infra.checks import check_instance
from ...solve.metrics import amplitude_spectrum
from ...infra.panels import Control, Panel, View, steady_ylim
from ...solve.precompute import PrecomputationCache
from ...model.road import ISO_CLASSES, Road, RoadProfile, check_length
from ...solve.simulate import simulate
from ...model.vehicles import QuarterCar
from . import params as thesis
from .studies import chapter3_crossing

#: Time step of the panels (s); see the module docstring for the accuracy check.
PANEL_DT = 2e-4
#: Points per plotted curve at most (decimation of the histories).
MAX_POINTS = 1500
GHOST = {"color": "0.55", "lw": 1.0, "alpha": 0.55}
ROAD_HELP = ("road surface: S = smooth (no roughness), A, B, C = ISO 8608 roughness classes, A the smoothest "
             "(a user's roads by their names)")
SEED_HELP = "seed of the random ISO road: each seed is another road of the same class (no effect on S)"



def _road(road_class: str, length: float, seed: int, roads=None):
    """None for "S" (smooth), a user road by its name in `roads`, else the ISO class's RoadProfile."""
    if roads and road_class in roads:
        return roads[road_class]
    return None if road_class == "S" else RoadProfile(road_class, length, seed=int(seed))


def _user_roads(roads, length: float) -> dict:
    """`roads` ({name: Road}) checked: names that are no ISO letter, roads that cover the bridge."""
    roads = dict(roads or {})
    for name, road in roads.items():
        if not isinstance(name, str) or name in ("S", *ISO_CLASSES):
            raise ValueError(f"roads: names must be strings other than 'S' and the ISO letters, got {name!r}")
        check_instance(f"roads[{name!r}]", road, Road, "(a bvi_lib Road: RoadProfile, FunctionRoad, MeasuredRoad, ...)")
        check_length(road, 0.0, length, 0.0)
    return roads


def _iso_seeded(values) -> bool:
    return values["road_class"] in ISO_CLASSES


def _road_label(values, smooth="smooth road") -> str:
    if values["road_class"] == "S":
        return smooth
    if not _iso_seeded(values):
        return f"road {values['road_class']}"
    return f"road {values['road_class']} (seed {values['seed']})"


def _thin(*arrays):
    """Every k-th sample so that a curve has at most MAX_POINTS points."""
    k = max(1, int(np.ceil(arrays[0].size / MAX_POINTS)))
    return tuple(a[::k] for a in arrays)


def _memo(fn, size: int = 256):
    """Remember a computation by its arguments (the oldest forgotten beyond `size`)."""
    store = {}

    def wrapped(*key):
        if key not in store:
            if len(store) >= size:
                store.pop(next(iter(store)))
            store[key] = fn(*key)
        return store[key]
    return wrapped


def _seed_inactive(values) -> set:
    return set() if _iso_seeded(values) else {"seed"}


# ---------------------------------------------------------------- Chapter 2

def _ch2_label(values) -> str:
    p = "P 0 %" if values["prestress"] == 0 else f"P {values['prestress']:.0f} %, e {values['eccentricity']:.0f} %"
    return f"{p}, {values['speed']:g} m/s, {int(values['n_spans'])} span(s)"


def _legend_below(fig, ax, ncol=3):
    """One figure legend of `ax`'s curves below the axes (redrawn per move), off the data."""
    for old in list(fig.legends):
        old.remove()
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=ncol, fontsize=8, frameon=False)


class _Chapter2View(View):
    figsize = (11.0, 3.9)

    def setup(self, fig):
        self.axes = fig.subplots(1, 2)
        a1, a2 = self.axes
        self.ref = [ax.plot([], [], color="0.25", lw=1.0, ls=":", label="no prestress (P 0 %)")[0] for ax in self.axes]
        self.prev = [ax.plot([], [], label="_previous", **GHOST)[0] for ax in self.axes]   # in the legend once there is one
        self.cur = [ax.plot([], [], "C0-", lw=1.6)[0] for ax in self.axes]
        a1.set(xlabel="front axle position / L [-]", ylabel="body acceleration [m/s$^2$]")
        a2.set(xlabel="front axle position / L [-]", ylabel="absolute w under front wheel [mm]")
        for ax in self.axes:
            ax.grid(True)

    def update(self, data, values, previous):
        if previous is not None and int(previous[1]["n_spans"]) != int(values["n_spans"]):
            previous = None                    # x/L of another bridge length: no comparison to draw
        for k, (ref_y, y) in enumerate((("ref_a", "a"), ("ref_w", "w"))):
            self.ref[k].set_data(data["ref_xi"], data[ref_y])
            self.cur[k].set_data(data["xi"], data[y])
            self.cur[k].set_label(_ch2_label(values))
            if previous is not None:
                self.prev[k].set_data(previous[0]["xi"], previous[0][y])
                self.prev[k].set_label("previous: " + _ch2_label(previous[1]))
            else:
                self.prev[k].set_data([], [])
                self.prev[k].set_label("_previous")
            steady_ylim(self.axes[k], data[y], data[ref_y], *(() if previous is None else (previous[0][y],)))
            self.axes[k].set_xlim(0.0, data["xi_end"])                # fixed per number of spans
        _legend_below(self.axes[0].figure, self.axes[0])
        self.axes[0].set_title(f"vehicle at {values['speed']:g} m/s", fontsize=10)
        self.axes[1].set_title(f"{int(values['n_spans'])} span(s) of 18 m", fontsize=10)


def chapter2_panel(dt: float = PANEL_DT, n_modes: int = 10, method: str = "ritz",
                   n_functions: int | None = None, zeta: float = thesis.CH2_ZETA,
                   initial: str = "modal", car=None, controls=None) -> Panel:
    """Chapter 2 panel: Table 2.1 bridge, thesis half car (Figs. 2.10-2.14).

    `controls` (names, optional) keeps only some controls (e.g. ``("prestress",
    "speed")`` for the small panel of notebook 00); the others stay at their
    defaults.
    """
    car = car or thesis.half_car()
    if method == "ritz" and n_functions is None:
        n_functions = thesis.RITZ_FUNCTIONS["Table 2.2"]          # the thesis's basis (None for fe)
    modes_of = PrecomputationCache(n_modes, method, n_functions)

    def run(bridge, speed):
        pre = modes_of(bridge)
        step = min(dt, 0.1 / pre.modes.frequencies_hz.max())   # >= 10 steps per period of the highest mode
        r = simulate(bridge, car, float(speed), dt=step, modes=pre, initial=initial)
        x, a, w = _thin(r.positions[:, 0], r.vehicle_acceleration, r.displacement_under_wheels()[:, 0])
        on = np.isfinite(w)                       # NaN once the front wheel has left the bridge
        w[on] += r.initial_shape(x[on])           # absolute: w_0 added at the plotted points only
        return x / bridge.length, a, 1e3 * w

    reference = _memo(lambda speed, n_spans: run(thesis.table_2_1_bridge(n_spans, prestress_pct=0, zeta=zeta), speed))

    def compute(prestress, eccentricity, speed, n_spans):
        b = thesis.table_2_1_bridge(int(n_spans), prestress_pct=prestress, eccentricity_pct=eccentricity, zeta=zeta)
        xi, a, w = run(b, speed)
        rxi, ra, rw = reference(float(speed), int(n_spans))
        xi_end = 1.0 + (car.s1 + car.s2) / b.length               # the rear axle leaves the bridge
        return {"xi": xi, "a": a, "w": w, "ref_xi": rxi, "ref_a": ra, "ref_w": rw, "xi_end": xi_end}

    every = [
        Control.slider("prestress", "prestress %", 100, 0, 140, 10,
                       help="prestress force P in % of the practical prestress of Table 2.1 (P = 3113 kN), "
                            "at the eccentricity set below"),
        Control.slider("eccentricity", "eccentr. %", 100, 0, 200, 10,
                       help="eccentricity e of the tendon in % of the practical one (e = Mo / P = 0.340 m); "
                            "the end moment is Mo = P e"),
        Control.slider("speed", "speed m/s", 20.0, 5.0, 40.0, 5.0, help="speed of the half car"),
        Control.slider("n_spans", "spans", 2, 1, 3, 1, help="number of continuous 18 m spans"),
    ]
    names = [c.name for c in every] if controls is None else list(controls)
    unknown = set(names) - {c.name for c in every}
    if unknown:
        raise ValueError(f"controls must be among {[c.name for c in every]}, got unknown {sorted(unknown)}")
    fixed = {c.name: c.default for c in every if c.name not in names}
    shown = [c for c in every if c.name in names]
    return Panel(compute, _Chapter2View(), shown, fixed=fixed,
                 inactive=lambda v: {"eccentricity"} if v["prestress"] == 0 else set(),
                 name="chapter2" if controls is None else "chapter2-small")


# ---------------------------------------------------------------- Chapter 3

def _ch3_label(values) -> str:
    road = "" if values["road_class"] == "S" else (f", road {values['road_class']} #{int(values['seed'])}"
                                                   if _iso_seeded(values) else f", road {values['road_class']}")
    return f"{values['settlement_case']} {1e3 * values['magnitude']:.0f} mm, {values['v']:g} m/s{road}"


class _Chapter3View(View):
    figsize = (12.5, 3.8)

    def __init__(self, wheelbase: float):
        self.wheelbase = float(wheelbase)

    def setup(self, fig):
        self.axes = fig.subplots(1, 3)
        self.ref = [ax.plot([], [], color="0.25", lw=1.0, ls=":", label="no settlement")[0] for ax in self.axes]
        self.prev = [ax.plot([], [], label="_previous", **GHOST)[0] for ax in self.axes]
        self.cur = [ax.plot([], [], "C3-", lw=1.6)[0] for ax in self.axes]
        for ln in (self.ref[2], self.prev[2], self.cur[2]):
            ln.set(marker="o", ms=3, mfc="none")
        self.axes[0].set(xlabel="front axle position / L [-]", ylabel="body acceleration [m/s$^2$]")
        self.axes[1].set(xlabel="front axle position / L [-]", ylabel="front tire force [1e4 N]", title="front tire")
        self.axes[2].set(xlabel="x [m]", ylabel="impact factor [%]", title="impact factor along the bridge", xlim=(0, 36))
        for ax in self.axes[:2]:
            ax.set_xlim(0.0, 1.0 + self.wheelbase / 36.0)                 # until the rear axle leaves
        for ax in self.axes:
            ax.grid(True)

    @staticmethod
    def _curves(r):
        xi = r.x_front / r.length
        return [(xi, r.a), (xi, r.F_front / 1e4), (r.x_if, r.IF_x)]

    def update(self, data, values, previous):
        r, r0 = data
        for k, ((x, y), (x0, y0)) in enumerate(zip(self._curves(r), self._curves(r0))):
            self.ref[k].set_data(x0, y0)
            self.cur[k].set_data(x, y)
            self.cur[k].set_label(_ch3_label(values))
            if previous is not None:
                px, py = self._curves(previous[0][0])[k]
                self.prev[k].set_data(px, py)
                self.prev[k].set_label("previous: " + _ch3_label(previous[1]))
            steady_ylim(self.axes[k], y, y0, *(() if previous is None else (py,)))
        _legend_below(self.axes[0].figure, self.axes[0])
        road = _road_label(values)
        self.axes[0].set_title(f"{values['v']:g} m/s, {road}", fontsize=10)


def chapter3_panel(dt: float = PANEL_DT, car=None, roads=None) -> Panel:
    """Chapter 3 panel: Section 3.4.2 bridge, settlement and roughness (Figs. 3.7-3.18).

    `roads` ({name: Road}, optional) adds a user's roads (a measured record, a profile with
    joints, ...) to the road choices, on the 36 m bridge (road coordinate = x)."""
    roads = _user_roads(roads, 36.0)
    tables = {}                                   # modal bases, see thesis.chapter3_crossing

    def crossing(case, v, road, magnitude=thesis.CH3_SETTLEMENT):
        return chapter3_crossing(case, float(v), road=road, dt=dt, settlement=max(magnitude, 1e-9),
                                 histories=True, tables_cache=tables, car=car)

    reference = _memo(lambda v, road_class, seed: crossing("No", v, _road(road_class, 36.0, seed, roads)))

    def compute(settlement_case, magnitude, v, road_class, seed):
        seed = int(seed) if road_class in ISO_CLASSES else 0
        r = crossing(settlement_case, v, _road(road_class, 36.0, seed, roads), magnitude)
        return r, reference(float(v), road_class, seed)

    return Panel(compute, _Chapter3View((car or thesis.half_car()).s1 + (car or thesis.half_car()).s2), [
        Control.choice("settlement_case", "settled", "Left", ["Left", "Center"],
                       help="which support settles: Left = the left end support, Center = the centre support"),
        Control.slider("magnitude", "settl. m", 0.072, 0.0, 0.072, 0.006, fmt=".3f",
                       help="settlement of that support, metres downward (0.072 m = 0.2 % of the 36 m length)"),
        Control.slider("v", "speed m/s", 30.0, 10.0, 40.0, 5.0, help="speed of the half car"),
        Control.choice("road_class", "road", "S", ["S", "A", "B", "C", *roads], help=ROAD_HELP),
        Control.slider("seed", "seed", 1, 0, 99, 1, help=SEED_HELP),
    ], inactive=_seed_inactive, name="chapter3")


# ---------------------------------------------------------------- Chapter 4

class _Chapter4View(View):
    figsize = (9.0, 3.6)

    def __init__(self, levels):
        self.levels = tuple(int(lv) for lv in levels)

    def setup(self, fig):
        self.ax = fig.subplots()
        bins = {"drawstyle": "steps-mid", "marker": "o", "ms": 3.5}           # bins, not joined points
        self.fixed = {lv: self.ax.plot([], [], color=f"C{i}", lw=1.2, label=f"P - {lv}%", **bins)[0]
                      for i, lv in enumerate(self.levels)}
        self.prev = self.ax.plot([], [], ls="--", label="_previous", **bins, **GHOST)[0]
        self.chosen = self.ax.plot([], [], "k-", lw=2.4, **bins)[0]
        self.ax.set(xlabel="frequency [Hz]", ylabel="amplitude [m/s$^2$]")
        self.ax.grid(True)

    def update(self, data, values, previous):
        level = int(values["level"])
        for lv, ln in self.fixed.items():
            ln.set_data(*data[lv])
            ln.set_linewidth(2.6 if lv == level else 1.2)
        if level in self.fixed:
            self.chosen.set_data([], [])
            self.chosen.set_label("_chosen")
        else:
            self.chosen.set_data(*data[level])
            self.chosen.set_label(f"P - {level}% (chosen)")
        if previous is not None:
            self.prev.set_data(*previous[0][int(previous[1]["level"])])
            self.prev.set_label(f"previous: P - {int(previous[1]['level'])}%, {previous[1]['v']:g} m/s")
        fmax = max(3 * float(values["freq"]), 4.0)
        self.ax.set_xlim(0, fmax)
        shown = [A[f <= fmax] for f, A in data.values()]
        if previous is not None:
            pf, pA = previous[0][int(previous[1]["level"])]
            shown.append(pA[pf <= fmax])
        steady_ylim(self.ax, *shown)
        road = _road_label(values)
        f = data[level][0]
        df = float(f[1] - f[0]) if f.size > 1 else float("nan")
        self.ax.set_title(f"quarter car {values['mass']:.0f} kg, {values['freq']:.2f} Hz at {values['v']:g} m/s, {road}; "
                          f"bins of \u0394f = v/L = {df:.2f} Hz", fontsize=10)
        self.ax.legend(fontsize=8, loc="upper right")


def chapter4_panel(dt: float = PANEL_DT, n_modes: int = 10, levels=thesis.CH4_LEVELS, roads=None) -> Panel:
    """Chapter 4 panel: Section 4.4.2 bridge, quarter car, spectra vs prestress (Figs. 4.17-4.24).

    `roads` ({name: Road}, optional) adds a user's roads to the road choices, on the 60 m bridge."""
    roads = _user_roads(roads, 60.0)
    modes_of = PrecomputationCache(n_modes, "ritz", thesis.RITZ_FUNCTIONS["Table 4.1"])

    @_memo
    def spectrum(level, v, mass, freq, road_class, seed):
        qv = QuarterCar(mv=mass, kv=mass * (2 * np.pi * freq) ** 2)
        b = thesis.chapter4_bridge(level)
        r = simulate(b, qv, v, dt=dt, modes=modes_of(b), road=_road(road_class, 60.0, seed, roads))
        return amplitude_spectrum(r.vehicle_acceleration, r.dt)

    def compute(level, v, mass, freq, road_class, seed):
        seed = int(seed) if road_class in ISO_CLASSES else 0
        wanted = sorted(set(int(lv) for lv in levels) | {int(level)})
        return {lv: spectrum(lv, float(v), float(mass), float(freq), road_class, seed) for lv in wanted}

    return Panel(compute, _Chapter4View(levels), [
        Control.slider("level", "prestress %", 100, 0, 140, 10,
                       help="prestress level: the force in % of the practical prestress of the Section 4.4.2 "
                            "bridge (8.0e6 N); it also sets the effective rigidity of Eq. (4.17)"),
        Control.slider("v", "speed m/s", 10.0, 5.0, 40.0, 5.0, help="speed of the quarter car"),
        Control.log("mass", "m_v kg", 1000.0, 100.0, 10000.0, 0.25, fmt=".0f",
                    help="m_v: mass of the quarter car (Table 4.2), in kg"),
        Control.log("freq", "f_v Hz", 0.32, 0.1, 10 ** 1.1, 0.05, fmt=".2f",
                    help="f_v: natural frequency of the quarter car, sqrt(k_v / m_v) / (2 pi), in Hz "
                         "(its spring k_v follows from m_v and f_v)"),
        Control.choice("road_class", "road", "A", ["S", "A", "B", "C", *roads], help=ROAD_HELP),
        Control.slider("seed", "seed", 1, 0, 99, 1, help=SEED_HELP),
    ], inactive=_seed_inactive, name="chapter4")
