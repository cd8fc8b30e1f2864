"""Live panel of the drive-by notebook: true prestress level, number of passes,
speed and road class; the posterior under both hypotheses, for data made
under each (:class:`bvi_lib.panels.Panel`).

Left: passes simulated on the thesis's bridge (effective rigidity); right: on
the gross-rigidity bridge.  In each, the estimator of the same hypothesis
(solid) and of the other one (dashed): the right one is calibrated, the
wrong one can be confidently wrong.  A move simulates the passes (one per
pass and hypothesis, seeded by the controls) and evaluates four posteriors;
the likelihood tables come from :func:`bvi_lib.identify.synthetic_likelihood`
(cached on disk and in memory: build them once with :func:`warm`).
"""
from __future__ import annotations

import numpy as np

from .studies import HYPOTHESES, LEVELS, base_model
from .figures import HYP_STYLE
from ..identify import posterior, synthetic_likelihood
from ..panels import Control, Panel, View, steady_ylim

SPEEDS = (10.0, 20.0, 30.0)
CLASSES = ("A", "B", "C")
PASSES = (1, 3, 10, 30)


def warm(cache_dir, n_sims: int = 100) -> int:
    """Build (or load) the likelihood tables of every speed and class the panel offers; returns their number."""
    n = 0
    for h in HYPOTHESES:
        for v in SPEEDS:
            for c in CLASSES:
                synthetic_likelihood(base_model(h, speed=v, road_class=c), n_sims=n_sims, seed=10, cache_dir=cache_dir)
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


def identification_panel(cache_dir=None, n_sims: int = 100) -> Panel:
    """The panel (module docstring)."""
    def compute(level, passes, speed, road_class):
        out = {}
        n = int(passes)
        for d in HYPOTHESES:
            model = base_model(d, speed=float(speed), road_class=road_class)
            tables = model.tables(float(level))
            root = np.random.SeedSequence([int(level), n, int(speed), ord(road_class), HYPOTHESES.index(d)])
            Y = np.array([model.features(model.record(tables, s)) for s in root.spawn(n)])
            for est in HYPOTHESES:
                lik = synthetic_likelihood(base_model(est, speed=float(speed), road_class=road_class), n_sims=n_sims,
                                           seed=10, cache_dir=cache_dir)
                out[(d, est)] = posterior(Y, lik, LEVELS)
        return out

    return Panel(compute, _PosteriorView(), [
        Control.slider("level", "true level %", 70, 0, 140, 10,
                       help="the prestress level of the simulated bridge, in % of the practical prestress (8.0e6 N)"),
        Control.choice("passes", "passes", 10, list(PASSES), help="number of passes of the car the estimate uses"),
        Control.choice("speed", "speed m/s", 10.0, list(SPEEDS), help="speed of every pass"),
        Control.choice("road_class", "road", "A", list(CLASSES),
                       help="ISO 8608 roughness class of the roads the passes ride (A the smoothest)"),
    ], name="drive_by")
