"""Live panel of the drive-by notebook: true prestress level, number of passes,
speed and road class; the posterior under both hypotheses, for data made
under each (:class:`bvi_lib.infra.panels.Panel`).

Left: passes simulated on the thesis's bridge (effective rigidity); right: on
the gross-rigidity bridge.  In each, the estimator of the same hypothesis
(solid) and of the other one (dashed): the right one is calibrated, the
wrong one can be confidently wrong.  A move simulates the passes (one per
pass and hypothesis, seeded by the controls) and evaluates four posteriors.

The likelihood tables (:func:`bvi_lib.analysis.identify.synthetic_likelihood`, 18 of them,
~10 min of one core) are shipped as data and checked against the current code
before use (:mod:`bvi_lib.studies.drive_by.panel_tables`), so the panel opens in seconds
on a fresh clone.  A table that is not shipped or fails its check is built on
demand -- the panel says which one, how many simulated passes and how long it
took (status line and stderr) -- and cached on disk under `cache_dir`
(:func:`warm` builds them all).  The panel opens with its default state only
(``Panel(prefetch=False)``): each state costs 20-60 crossings.
"""
from __future__ import annotations

import time

import numpy as np

from .studies import HYPOTHESES, LEVELS, base_model
from .figures import HYP_STYLE
from .panel_tables import ShippedTables, table_name
from ...infra.checks import check_bool, check_int, check_path
from ...analysis.identify import posterior, synthetic_likelihood
from ...infra.panels import Control, Panel, View, steady_ylim

SPEEDS = (10.0, 20.0, 30.0)
CLASSES = ("A", "B", "C")
PASSES = (1, 3, 10, 30)
#: Simulated passes per table level and root seed of the panel's likelihood tables (the shipped ones too).
N_SIMS = 100
SEED = 10


def warm(cache_dir, n_sims: int = N_SIMS) -> int:
    """Build (or load) the likelihood tables of every speed and class the panel offers; returns their number."""
    cache_dir = check_path("cache_dir", cache_dir)
    n_sims = check_int("n_sims", n_sims, 8)
    n = 0
    for h in HYPOTHESES:
        for v in SPEEDS:
            for c in CLASSES:
                synthetic_likelihood(base_model(h, speed=v, road_class=c), n_sims=n_sims, seed=SEED, cache_dir=cache_dir)
                n += 1
    return n


class _PosteriorView(View):
    figsize = (11.0, 4.3)

    def setup(self, fig):
        self.axes = fig.subplots(1, 2, sharey=True)
        self.lines = {}
        for ax, data in zip(self.axes, HYPOTHESES):
            for est in HYPOTHESES:
                self.lines[(data, est)] = ax.plot([], [], color=HYP_STYLE[est]["color"], lw=2.2 if est == data else 1.4,
                                                  ls="-" if est == data else "--", label=f"estimator: {est}")[0]
            self.lines[(data, "truth")] = ax.axvline(0.0, color="k", lw=1.2, ls=":", label="true level")
            ax.set(xlim=(LEVELS[0], LEVELS[-1]), xlabel="prestress level [% of practical]")
            ax.grid(True, alpha=0.5)
        self.axes[0].set_ylabel("posterior density [1/%]")

    def update(self, data, values, previous):
        dens = []
        for ax, d in zip(self.axes, HYPOTHESES):
            for est in HYPOTHESES:
                post = data[(d, est)]
                lo, hi = post.interval(0.95)
                ln = self.lines[(d, est)]
                ln.set_data(post.levels, post.density)
                ln.set_label(f"estimator {est}: {post.mean:.0f} % [{lo:.0f}, {hi:.0f}]")
                dens.append(post.density)
            self.lines[(d, "truth")].set_xdata([values["level"]] * 2)
            ax.set_title(f"passes on the {d} bridge", fontsize=10)
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)   # off the data
        steady_ylim(self.axes[0], *dens, fill=0.25)
        n = int(values["passes"])
        self.axes[0].figure.suptitle(f"{n} pass{'es' if n > 1 else ''} at {values['speed']:g} m/s, class {values['road_class']} road, "
                                     f"true level {values['level']:g} %", fontsize=10)


def identification_panel(cache_dir=None, n_sims: int = N_SIMS, shipped: bool = True) -> Panel:
    """The panel (module docstring).

    Parameters
    ----------
    cache_dir : path-like, optional
        Disk cache of the tables the panel builds itself.
    n_sims : int
        Simulated passes per table level (the shipped tables have :data:`N_SIMS`; another value builds its own).
    shipped : bool
        Use the shipped tables (after their check); False builds every table.
    """
    if cache_dir is not None:
        cache_dir = check_path("cache_dir", cache_dir)
    n_sims = check_int("n_sims", n_sims, 8)
    shipped = check_bool("shipped", shipped)
    store = ShippedTables() if shipped else None
    liks = {}

    def likelihood(est, speed, road_class, level, tables):
        key = (est, float(speed), road_class)
        if key not in liks:
            model = base_model(est, speed=float(speed), road_class=road_class)
            lik = None if store is None else store.get(model, table_name(*key), n_sims, SEED, level, tables)
            if lik is None:
                t0 = time.perf_counter()
                panel.say(f"likelihood table of the {est} hypothesis at {speed:g} m/s, class {road_class}: loading it "
                          f"from the cache or simulating {n_sims * 15} passes (about {n_sims * 15 * 0.03:.0f} s "
                          f"on one idle core) ...")
                lik = synthetic_likelihood(model, n_sims=n_sims, seed=SEED, cache_dir=cache_dir)
                panel.say(f"likelihood table of the {est} hypothesis at {speed:g} m/s, class {road_class}: ready "
                          f"in {time.perf_counter() - t0:.0f} s")
            liks[key] = lik
        return liks[key]

    def compute(level, passes, speed, road_class):
        out = {}
        n = int(passes)
        models = {h: base_model(h, speed=float(speed), road_class=road_class) for h in HYPOTHESES}
        tables = {h: models[h].tables(float(level)) for h in HYPOTHESES}
        for d in HYPOTHESES:
            model = models[d]
            root = np.random.SeedSequence([int(level), n, int(speed), ord(road_class), HYPOTHESES.index(d)])
            Y = np.array([model.features(model.record(tables[d], s)) for s in root.spawn(n)])
            for est in HYPOTHESES:
                out[(d, est)] = posterior(Y, likelihood(est, speed, road_class, level, tables[est]), LEVELS)
        return out

    panel = Panel(compute, _PosteriorView(), [
        Control.slider("level", "true level %", 70, 0, 140, 10,
                       help="the prestress level of the simulated bridge, in % of the practical prestress (8.0e6 N)"),
        Control.choice("passes", "passes", 10, list(PASSES), help="number of passes of the car the estimate uses"),
        Control.choice("speed", "speed m/s", 10.0, list(SPEEDS), help="speed of every pass"),
        Control.choice("road_class", "road", "A", list(CLASSES),
                       help="ISO 8608 roughness class of the roads the passes ride (A the smoothest)"),
    ], name="drive_by", prefetch=False)
    return panel
