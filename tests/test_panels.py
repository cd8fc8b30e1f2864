"""Live panels (bvi_lib.infra.panels, bvi_lib.studies.thesis.panels): every chapter panel draws at its
default and at the extremes of every control; the widget path redraws on a control change,
shows (and does not raise) a redraw error, and builds no Output widget (the nbclient stall)."""
import numpy as np
import pytest

import bvi_lib as bvi
from bvi_lib import thesis
from bvi_lib.infra.panels import Control, Panel, View, live_default, steady_ylim

CHAPTER_PANELS = {"chapter 2": thesis.panels.chapter2_panel, "chapter 3": thesis.panels.chapter3_panel,
                  "chapter 4": thesis.panels.chapter4_panel}


def _check_figure(fig):
    axes = fig.get_axes()
    assert axes, "no axes drawn"
    for ax in axes:
        assert ax.get_xlabel() and ax.get_ylabel(), "unlabelled axis"
        assert "[" in ax.get_xlabel() and "[" in ax.get_ylabel(), "axis label without a unit"
        lines = [ln for ln in ax.get_lines() if len(ln.get_ydata())]   # empty: the 'previous' placeholder
        assert lines, "empty axes"
        for ln in lines:
            y = np.asarray(ln.get_ydata(), dtype=float)
            # NaN marks "off the bridge" (a gap in the curve); inf or all-NaN would be garbage
            assert not np.any(np.isinf(y)) and np.any(np.isfinite(y)), "non-finite data drawn"


@pytest.mark.parametrize("name", sorted(CHAPTER_PANELS))
@pytest.mark.slow
def test_chapter_panel_draws_at_default_and_every_extreme(name):
    panel = CHAPTER_PANELS[name]()
    cases = panel.cases()
    assert {} in cases                                             # the default state
    for c in panel.controls:                                       # every end of every control
        ends = c.options if c.kind == "choice" else (c.lo, c.hi)
        assert all(v == c.default or {c.name: v} in cases for v in ends)
    for case in cases:
        _check_figure(panel.figure(**case))


class _ToyView(View):
    figsize = (3, 2)

    def setup(self, fig):
        self.ax = fig.subplots()
        self.prev = self.ax.plot([], [], color="0.6")[0]
        self.cur = self.ax.plot([], [], "k-")[0]
        self.ax.set(xlabel="x [m]", ylabel="y [m]")

    def update(self, data, values, previous):
        self.cur.set_data([0, 1], [0, data])
        if previous is not None:
            self.prev.set_data([0, 1], [0, previous[0]])
        steady_ylim(self.ax, [0, data])


def _toy(fail_above=None, calls=None, fail_at=None):
    def compute(a, kind):
        if calls is not None:
            calls.append((a, kind))
        if (fail_above is not None and a > fail_above) or a == fail_at:
            raise RuntimeError(f"a = {a} too large")
        return 3.0 if kind == "q" else a                # kind q ignores a ...
    return Panel(compute, _ToyView(), [Control.slider("a", "a [m]", 1.0, 0.0, 2.0, 0.5),
                                       Control.choice("kind", "kind", "p", ["p", "q"])],
                 inactive=lambda v: {"a"} if v["kind"] == "q" else set())     # ... so a is inactive there


def test_widget_redraws_on_change_and_has_no_output_widget():
    import ipywidgets as w

    panel = _toy()
    box = panel.widget()
    first = panel.image.value
    assert bytes(first).startswith(b"\x89PNG")
    panel.widgets["a"].value = 2.0
    assert panel.image.value != first and panel.error == ""
    assert panel.values == {"a": 2.0, "kind": "p"}

    def walk(widget):
        yield widget
        for child in getattr(widget, "children", ()):
            yield from walk(child)
    assert not any(isinstance(x, w.Output) for x in walk(box))


def test_redraw_error_is_shown_not_raised_and_panel_recovers(capsys):
    panel = _toy(fail_at=1.5)                          # fails inside the range, not at an end
    panel.widget()
    good = panel.image.value
    panel.widgets["a"].value = 1.5                    # raises inside compute
    assert "too large" in panel.error and "redraw failed" in panel.status.value
    assert panel.image.value == good                  # the last good figure stays
    assert "too large" in capsys.readouterr().err      # and it is logged
    panel.widgets["a"].value = 0.5
    assert panel.error == "" and "redraw failed" not in panel.status.value and "redrawn in" in panel.status.value


def test_build_time_error_raises():
    """The default state is drawn at top level: an error there fails the notebook cell."""
    panel = _toy(fail_above=0.0)
    with pytest.raises(RuntimeError, match="too large"):
        panel.widget()
    with pytest.raises(RuntimeError, match="too large"):
        panel.show(live=False)


def test_states_are_remembered_and_the_previous_state_is_drawn_faintly():
    """The build computes the default and every control's ends (remembered); the previous
    state is drawn in the faint line."""
    calls = []
    panel = _toy(calls=calls)
    panel.widget()
    assert sorted(calls) == sorted([(1.0, "p"), (0.0, "p"), (2.0, "p"), (1.0, "q")])
    n = len(calls)
    panel.widgets["a"].value = 2.0
    panel.widgets["a"].value = 1.0                    # both remembered: nothing computed again
    panel.widgets["a"].value = 1.5                    # a new state: computed once
    assert calls[n:] == [(1.5, "p")]
    assert list(panel.view.prev.get_ydata()) == [0, 1.0] and list(panel.view.cur.get_ydata()) == [0, 1.5]
    assert "redrawn in" in panel.status.value


def test_inactive_controls_are_left_out_of_the_memory_key():
    calls = []
    panel = _toy(calls=calls)
    panel.widget()
    panel.widgets["kind"].value = "q"
    n = len(calls)
    panel.widgets["a"].value = 0.5                    # no effect with kind q: the remembered state is shown
    panel.widgets["a"].value = 2.0
    assert calls[n:] == [] and list(panel.view.cur.get_ydata()) == [0, 3.0]


def _pixels(png):
    import io

    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def test_blitted_image_equals_a_full_redraw():
    """After moves, the blitted PNG (static bitmap + redrawn lines) matches a full draw of the same figure."""
    from bvi_lib.infra.panels import encode_png
    panel = _toy()
    panel.render()
    panel.render(a=1.5)
    lim = panel.live_figure.axes[0].get_ylim()
    blit = panel.render(a=1.0)                         # inside the limits: drawn by blitting, not a full redraw
    assert panel.live_figure.axes[0].get_ylim() == lim
    for a in panel.dynamic_artists():
        a.set_animated(False)
    panel.live_figure.canvas.draw()
    full = encode_png(panel.live_figure.canvas)
    diff = np.abs(_pixels(blit) - _pixels(full)).max(axis=2) > 24
    assert diff.mean() < 0.002, f"{diff.sum()} pixels differ"
    assert (np.abs(_pixels(blit) - _pixels(panel.render(a=2.0))).max(axis=2) > 24).sum() > 20   # a move changes pixels


def test_new_limits_keep_the_layout_unless_the_tick_labels_need_more_room():
    """A move that changes the y limits redraws the static part; the layout engine runs again only when
    the new tick labels are longer (tick_room), so the axes keep their place for same-width labels and
    make room for wider ones; the labels stay inside the figure, and the image equals a full draw of that
    state on the kept layout within the tolerance of test_blitted_image_equals_a_full_redraw."""
    from bvi_lib.infra.panels import encode_png, tick_room

    def compute(a):
        return a

    panel = Panel(compute, _ToyView(), [Control.slider("a", "a [m]", 1.0, 0.0, 5e5, 0.5)], prefetch=False)
    panel.render(a=1.0)
    ax = panel.live_figure.axes[0]
    box, room = ax.get_position().bounds, tick_room(panel.live_figure)
    panel.render(a=2.0)                                  # refitted limits (0-1 -> 0-2), labels no longer
    assert ax.get_ylim()[1] > 1.5 and all(n <= o for n, o in zip(tick_room(panel.live_figure), room))
    assert ax.get_position().bounds == box               # no new layout
    panel.render(a=300000.0)                             # labels of six digits: a new layout makes room
    assert max(tick_room(panel.live_figure)) > max(room)
    assert ax.get_position().x0 > box[0]                 # the axes moved right for the wider labels
    blit = panel.render(a=320000.0)                      # new limits, labels no longer: layout kept
    fig = panel.live_figure
    inside = fig.bbox.padded(1.0)
    tight = ax.get_tightbbox(fig.canvas.get_renderer())
    assert inside.x0 <= tight.x0 and tight.x1 <= inside.x1 and inside.y0 <= tight.y0 and tight.y1 <= inside.y1
    for artist in panel.dynamic_artists():
        artist.set_animated(False)
    fig.canvas.draw()                                    # a full draw with that layout
    full = encode_png(panel.live_figure.canvas)
    diff = np.abs(_pixels(blit) - _pixels(full)).max(axis=2) > 24
    assert diff.mean() < 0.002, f"{diff.sum()} pixels differ"


def test_figure_does_not_freeze_the_live_panel():
    """A static figure() made while the panel is on screen leaves the live view's artists alone."""
    panel = _toy()
    panel.widget()
    panel.figure(a=0.0)
    before = panel.image.value
    panel.widgets["a"].value = 2.0
    assert list(panel.view.cur.get_ydata()) == [0, 2.0] and panel.view.cur.figure is panel.live_figure
    assert panel.image.value != before


def test_steady_limits_keep_still_for_small_changes_and_refit_for_large_ones():
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    steady_ylim(ax, [0.0, 1.0])
    lim = ax.get_ylim()
    steady_ylim(ax, [0.0, 0.9])                        # fits and fills > 40 %: unchanged
    assert ax.get_ylim() == lim
    steady_ylim(ax, [0.0, 1.5])                        # leaves the limits: refitted
    assert ax.get_ylim()[1] >= 1.5
    steady_ylim(ax, [0.0, 0.1])                        # would fill < 40 %: refitted, not squashed
    assert ax.get_ylim()[1] < 0.2
    plt.close(fig)


@pytest.mark.slow
def test_live_chapter_panels_open_with_the_default_filling_the_axes():
    """The live view (not only the static figure) shows the default state at a readable scale."""
    for make in CHAPTER_PANELS.values():
        panel = make()
        panel.widget()
        for ax in panel.live_figure.axes:
            ys = [np.asarray(ln.get_ydata(), float) for ln in ax.get_lines() if len(ln.get_ydata())]
            ys = np.concatenate([y[np.isfinite(y)] for y in ys])
            lo, hi = ax.get_ylim()
            assert (ys.max() - ys.min()) >= 0.5 * (hi - lo), (make.__name__, ax.get_ylabel(), (lo, hi), (ys.min(), ys.max()))


def test_build_time_error_at_an_end_of_a_control_raises():
    """A state at the end of a control that cannot be computed fails the build (top level), loudly."""
    with pytest.raises(RuntimeError, match="too large"):
        _toy(fail_above=1.5).widget()


def test_controls_without_effect_are_disabled():
    panel = _toy()
    panel.widget()
    panel.widgets["kind"].value = "q"
    assert panel.widgets["a"].disabled
    panel.widgets["kind"].value = "p"
    assert not panel.widgets["a"].disabled


@pytest.mark.parametrize("name, chapter_dt", [("chapter 2", thesis.CH2_DT), ("chapter 3", 1e-4), ("chapter 4", 1e-4)])
@pytest.mark.slow
def test_panel_time_step_is_accurate_against_the_chapter_step(name, chapter_dt):
    """The panels integrate at PANEL_DT = 2e-4 s; at the chapter's own step the plotted
    curves differ by less than 1 % of their peak (checked, not assumed)."""
    coarse, fine = CHAPTER_PANELS[name](), CHAPTER_PANELS[name](dt=chapter_dt)
    fc, ff = coarse.figure(), fine.figure()
    for ax_c, ax_f in zip(fc.axes, ff.axes):
        for lc, lf in zip(ax_c.get_lines(), ax_f.get_lines()):
            xc, yc = np.asarray(lc.get_xdata(), float), np.asarray(lc.get_ydata(), float)
            xf, yf = np.asarray(lf.get_xdata(), float), np.asarray(lf.get_ydata(), float)
            if yc.size < 2 or yf.size < 2:
                continue
            ok = np.isfinite(yf)
            yi = np.interp(xc, xf[ok], yf[ok])
            m = np.isfinite(yc) & (xc >= xf[ok].min()) & (xc <= xf[ok].max())
            if name == "chapter 4":                   # spectra: compare on the plotted band
                m &= xc <= ax_c.get_xlim()[1]
            assert np.abs(yc[m] - yi[m]).max() <= 0.01 * np.abs(yi[m]).max(), (name, ax_c.get_ylabel(), lc.get_label())


@pytest.mark.slow
def test_chapter3_panel_live_moves_every_control():
    """The widget callback path of a chapter panel at every control extreme."""
    panel = thesis.panels.chapter3_panel()
    panel.widget()
    for c in panel.controls:
        if c.name == "seed":                      # the seed only matters on a rough road
            panel.widgets["road_class"].value = "A"
        for v in c.extremes():
            before = panel.image.value
            panel.widgets[c.name].value = v
            assert panel.error == "", panel.error
            if v != c.default:
                assert panel.image.value != before, f"{c.name} = {v} did not redraw"
        panel.widgets[c.name].value = c.default
        panel.widgets["road_class"].value = "S"


def test_unknown_control_and_bad_specs():
    panel = _toy()
    with pytest.raises(TypeError, match="unknown panel control"):
        panel.figure(b=1)
    with pytest.raises(ValueError, match="default"):
        Control.slider("a", "a", 5.0, 0.0, 2.0, 0.5)
    with pytest.raises(ValueError, match="lo < hi"):
        Control.slider("a", "a", 1.0, 2.0, 0.0, 0.5)
    with pytest.raises(ValueError, match="not in"):
        Control.choice("k", "k", "z", ["p", "q"])
    with pytest.raises(ValueError, match="lo > 0"):
        Control.log("m", "m", 1.0, 0.0, 10.0)
    with pytest.raises(ValueError, match="unique"):
        Panel(lambda a: None, _ToyView(), [Control.slider("a", "a", 1.0, 0.0, 2.0, 0.5)] * 2)


def test_live_default_follows_environment(monkeypatch):
    monkeypatch.setenv("BVI_PANELS", "static")
    assert not live_default()
    monkeypatch.setenv("BVI_PANELS", "live")
    assert live_default()
    monkeypatch.setenv("BVI_PANELS", "sometimes")
    with pytest.raises(ValueError, match="BVI_PANELS"):
        live_default()


def test_chapter4_panel_offers_a_users_roads():
    """A user's roads join the road choices (seed then inactive); the drawn spectrum is the one
    simulate gives on that road, and differs from the smooth road's."""
    x = np.arange(0.0, 60.5, 0.05)
    record = bvi.MeasuredRoad(x, 2e-3 * np.sin(2 * np.pi * x / 2.0))
    joints = bvi.joints_at_supports(thesis.chapter4_bridge(100.0), 0.0, step=0.0, gap=0.05)
    panel = thesis.panels.chapter4_panel(levels=(100,), roads={"record": record, "joints": joints})
    road = next(c for c in panel.controls if c.name == "road_class")
    assert road.options[-2:] == ("record", "joints")
    assert panel.inactive({"road_class": "record"}) == {"seed"} and panel.inactive({"road_class": "B"}) == set()
    state = dict(level=100, v=10.0, mass=1000.0, freq=2.0, seed=1)
    rec, smooth = panel.compute(road_class="record", **state), panel.compute(road_class="S", **state)
    b = thesis.chapter4_bridge(100)
    direct = bvi.simulate(b, bvi.QuarterCar(mv=1000.0, kv=1000.0 * (2 * np.pi * 2.0) ** 2), 10.0, dt=thesis.panels.PANEL_DT,
                          n_modes=10, road=record, modes=bvi.Precomputation(bvi.modal_analysis(b, 10, "ritz",
                          n_functions=thesis.RITZ_FUNCTIONS["Table 4.1"])))
    f, A = bvi.amplitude_spectrum(direct.vehicle_acceleration, direct.dt)
    np.testing.assert_allclose(rec[100][1], A, rtol=1e-9, atol=1e-12 * A.max())
    assert np.abs(rec[100][1] - smooth[100][1]).max() > 0.1 * A.max()
    _check_figure(panel.figure(road_class="joints"))
    with pytest.raises(ValueError, match="ISO letters"):
        thesis.panels.chapter4_panel(roads={"A": record})
    with pytest.raises(ValueError, match="needs 0 \\+ 60 \\+ 0 = 60 m"):
        thesis.panels.chapter4_panel(roads={"short": bvi.MeasuredRoad(x[:100], x[:100] * 0)})


@pytest.mark.parametrize("name", sorted(CHAPTER_PANELS))
def test_every_control_is_explained(name):
    """Every control of every chapter panel (and the drive-by panel) says in words what it sets; the
    explanation is the widget's tooltip and a row of the panel's table of controls."""
    from bvi_lib.studies.drive_by.panel import identification_panel
    for panel in (CHAPTER_PANELS[name](), identification_panel()):
        table = panel.controls_table()
        for c in panel.controls:
            assert len(c.help) > 10, c.label
            assert f"| {c.label} | {c.help} |" in table
            assert c.widget().tooltip == c.help


def test_controls_are_wide_and_the_status_line_holds_its_height():
    """Sliders get CONTROL_WIDTH (not ipywidgets' narrow default); the status line shows a text and a
    minimum height from the start, so the figure does not jump at the first move."""
    from bvi_lib import panels
    panel = Panel(lambda a, kind: a, _ToyView(), [Control.slider("a", "a", 1.0, 0.0, 2.0, 0.5, help="the toy's a"),
                                                 Control.choice("kind", "kind", "x", ["x", "y"], help="the toy's kind")])
    box = panel.widget()
    assert all(wid.layout.width == panels.CONTROL_WIDTH for wid in panel.widgets.values())
    status = box.children[1]
    assert status.value == panels.STATUS_IDLE and status.layout.min_height
    panel.widgets["a"].value = 1.5
    assert "redrawn in" in status.value and status.layout.min_height


@pytest.mark.slow
def test_no_previous_state_over_another_number_of_spans():
    """After a change of the number of spans the previous state's x/L belongs to another bridge: not drawn.
    After a change of the prestress (same bridge length) it is drawn."""
    panel = thesis.panels.chapter2_panel()
    panel.render()
    panel.render(**{**panel.defaults, "prestress": 50})
    assert all(len(ln.get_xdata()) for ln in panel.view.prev)
    panel.render(**{**panel.defaults, "prestress": 50, "n_spans": 3})
    assert all(len(ln.get_xdata()) == 0 for ln in panel.view.prev)
    labels = [t.get_text() for t in panel.live_figure.legends[0].get_texts()]
    assert not any(t.startswith("previous") for t in labels)


@pytest.mark.slow
def test_chapter4_spectra_are_drawn_as_bins_with_their_resolution():
    """A crossing of L = 60 m at v = 10 m/s resolves v/L = 0.17 Hz: the title says so, the lines are steps."""
    panel = thesis.panels.chapter4_panel()
    fig = panel.figure()
    ax = fig.axes[0]
    assert "v/L = 0.1" in ax.get_title()           # 0.16-0.17 Hz: the record is a little longer than L/v
    assert all(ln.get_drawstyle() == "steps-mid" for ln in ax.get_lines() if len(ln.get_xdata()))
