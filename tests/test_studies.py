"""The chapter studies' typed results (bvi_lib.studies.thesis.studies), the tables built
from them (comparison_frame, table_4_3_cells) and the figures drawn from them."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import bvi_lib as bvi  # noqa: E402
from bvi_lib import reference, thesis  # noqa: E402
from bvi_lib.studies.thesis import figures  # noqa: E402


def test_chapter2_crossing_matches_a_direct_simulation():
    """The summary is what simulate() gives for the same settings (independent call)."""
    b = thesis.table_2_1_bridge(2)
    r = thesis.chapter2_crossing(b, 20.0, dt=5e-4, histories=True)
    res = bvi.simulate(b, thesis.half_car(), 20.0, dt=5e-4, initial="modal",
                       modes=bvi.modal_analysis(b, 10, "ritz", n_functions=thesis.RITZ_FUNCTIONS["Table 2.2"]))
    assert r.a_max == pytest.approx(np.abs(res.vehicle_acceleration).max(), rel=1e-12)
    assert r.IF == pytest.approx(float(res.impact_factor(9.0)), rel=1e-12)
    np.testing.assert_allclose(r.w, res.bridge_displacement(9.0)[::20], rtol=0, atol=1e-15)
    assert r.t.shape == r.a.shape == r.x_front.shape == r.w_front_abs.shape
    assert thesis.chapter2_crossing(b, 20.0, dt=5e-4).t is None


@pytest.mark.filterwarnings("ignore:dt = .* is coarse")
def test_chapter3_crossing_spectrum_covers_the_time_on_the_bridge():
    """Line spacing 1/T with T = L/v (to one sample), and the mean line is the mean displacement."""
    r = thesis.chapter3_crossing("Left", 30.0, dt=1e-3, histories=True, x_if=[])
    f, A = r.spectrum("wA")
    on = r.t <= 36.0 / 30.0 + 1e-9
    assert f[1] == pytest.approx(1.0 / (on.sum() * (r.t[1] - r.t[0])), rel=1e-9)
    assert A[0] == pytest.approx(abs(r.wA[on].mean()), rel=1e-9)
    with pytest.raises(ValueError, match="quantity"):
        r.spectrum("w")
    with pytest.raises(ValueError, match="histories"):
        thesis.chapter3_crossing("No", 30.0, dt=1e-3, x_if=[]).spectrum("wA")


def test_roughness_monte_carlo_spread_on_known_samples():
    """Median and percentiles of samples 0..100 are 50, 5, 95; the settlement effect of IF + 3 is +3."""
    seeds = np.arange(101)
    base = np.broadcast_to(seeds.astype(float), (2, 3, 1, 101)).copy()
    IF_A = base.copy()
    IF_A[:, 1] += 3.0                                                  # "Left" = "No" + 3 points on every road
    mc = thesis.RoughnessMonteCarlo(IF_A, base.copy(), seeds, np.array(["A", "B"]), np.array(["No", "Left", "Center"]),
                                    np.array([30.0]))
    s = mc.spread()
    assert s.loc[(30.0, "A", "No", "B")].tolist() == pytest.approx([50.0, 5.0, 95.0])
    assert s.loc[(30.0, "A", "Left", "A")].tolist() == pytest.approx([53.0, 8.0, 98.0])
    e = mc.spread(relative_to="No")
    assert e.loc[(30.0, "A", "Left", "A")].tolist() == pytest.approx([3.0, 3.0, 3.0])
    assert "No" not in e.index.get_level_values("settlement case")
    with pytest.raises(ValueError, match="relative_to"):
        mc.spread(relative_to="Right")


def test_comparison_frame_wide_and_long():
    rows = [{"col": "a", "mode": 1, "f_hz": 2.0, "reproduced": 2.02, "within": True},
            {"col": "a", "mode": 2, "f_hz": 4.0, "reproduced": 3.96, "within": True},
            {"col": "b", "mode": 1, "f_hz": 2.0, "reproduced": 2.0, "within": True},
            {"col": "b", "mode": 2, "f_hz": 4.0, "reproduced": 5.0, "within": False}]
    w = thesis.comparison_frame(rows, by=["col"])
    assert list(w.index) == [1, 2] and list(w.columns.get_level_values(0).unique()) == ["a", "b"]
    assert w.loc[1, ("a", "error %")] == pytest.approx(1.0) and w.loc[2, ("b", "error %")] == pytest.approx(25.0)
    long = thesis.comparison_frame(rows, by=["col"], wide=False)
    assert list(long.columns) == ["col", "mode", "thesis", "reproduced", "error %", "within"] and len(long) == 4
    with pytest.raises(ValueError, match="lack the keys"):
        thesis.comparison_frame(rows, by=["beam"])


def _synthetic_quarter_car_spectra(peak_line=3, n_seeds=20):
    """Spectra with one peak per road on line `peak_line`, amplitude 1 + seed/100 (median known)."""
    cases, speeds, classes, levels = np.arange(1, 9), np.array([10.0, 30.0]), np.array(["A", "B", "C"]), np.array([60, 80, 100])
    freqs, spectra = [], []
    for v in speeds:
        f = np.arange(40) * v / 60.0
        S = np.full((8, 3, 3, n_seeds, f.size), 0.01)
        S[..., peak_line] = 1.0 + np.arange(n_seeds) / 100.0
        freqs.append(f)
        spectra.append(S)
    smooth = tuple(np.zeros((8, 3, f.size)) for f in freqs)
    # the thesis's labels of the same lines: k / (N dt), N = L/v / 1e-4 + 1 samples
    labels = tuple(np.arange(40) / ((60.0 / v / 1e-4 + 1) * 1e-4) for v in speeds)
    return thesis.QuarterCarSpectra(np.arange(n_seeds), cases, speeds, classes, levels, tuple(freqs), tuple(spectra), smooth,
                                    labels, tuple(spectra))


def test_table_4_3_cells_on_synthetic_spectra():
    """Every road peaks on line 3: f_mode = 3 v / L, share 1; median amplitude of 1.00..1.19 is 1.095."""
    qc = _synthetic_quarter_car_spectra()
    cells = thesis.table_4_3_cells(qc)
    assert len(cells) == len(bvi.read_table("table_4_3_spectral_peaks"))
    for c in cells:
        assert c["f_mode"] == pytest.approx(3 * c["speed_m_s"] / 60.0) and c["share"] == 1.0
        assert c["df"] == pytest.approx(c["speed_m_s"] / 60.0) and c["n"] == 20
        assert c["amp_median"] == pytest.approx(1.095) and c["amp_p5"] < c["amp_median"] < c["amp_p95"]
        assert c["f_thesis_axis"] == pytest.approx(3 / (60.0 / c["speed_m_s"] + 1e-4))
        assert c["f_true"] == pytest.approx(c["f_thesis_axis"] * (60.0 / c["speed_m_s"] / 1e-4 + 1)
                                            / (65536 if c["speed_m_s"] == 10 else 32768))
        assert c["bin_reproduced"] == 3 and c["within"] == (abs(c["bin_thesis"] - 3) <= 1)
        # the rule in Hz (the report's tolerance) is the same as the rule on bin indices
        assert c["within"] == (abs(c["f_thesis_axis"] - c["f_hz"]) <= c["tolerance"] * c["f_hz"])
    frame = thesis.table_4_3_frame(cells)
    assert len(frame) == len(cells) and frame.index.names == ["case", "speed [m/s]", "class", "P [%]"]
    # by hand: the peak is bin 3 (label 3/6.0001 Hz at 10 m/s, 3/2.0001 Hz at 30 m/s); the thesis's bin is round(f T)
    assert frame.loc[(2, 10, "A", 60), "f in bin"]          # thesis 0.50 Hz: bin 3
    assert frame.loc[(1, 10, "A", 60), "f in bin"]          # thesis 0.33 Hz: bin 2, one bin (0.17 Hz > 1/6 Hz: rounding)
    assert frame.loc[(1, 30, "A", 60), "f in bin"]          # thesis 1.00 Hz: bin 2
    assert not frame.loc[(3, 10, "A", 60), "f in bin"]      # thesis 1.17 Hz: bin 7
    assert frame.loc[(3, 10, "A", 60), "bin offset"] == -4
    # amplitudes: the synthetic 5-95 % band is [1.0095, 1.1805] m/s^2
    assert frame.loc[(6, 10, "B", 60), "amp in band"]       # thesis 1.09: inside
    assert frame.loc[(4, 30, "A", 100), "amp in band"]      # thesis 1.01: just above the lower edge 1.0095
    assert not frame.loc[(1, 10, "A", 60), "amp in band"]   # thesis 0.06


def _labelled(fig):
    """Every axes with a title or a y label carries x and y labels (units in brackets)."""
    for ax in fig.axes:
        assert ax.get_xlabel() and ax.get_ylabel(), ax.get_title()
        assert "[" in ax.get_xlabel() or ax.get_xlabel() in ("road class", "road") or "case" in ax.get_xlabel()
    return True


@pytest.mark.filterwarnings("ignore:dt = .* is coarse")
@pytest.mark.slow
def test_chapter2_figures_from_a_small_sweep():
    b = lambda n: thesis.table_2_1_bridge(n)                              # noqa: E731
    run = lambda n, v, h=False: thesis.chapter2_crossing(b(n), v, dt=2e-3, n_modes=4, histories=h)   # noqa: E731
    spans = bvi.sweep(lambda n_spans, speed: run(n_spans, speed, speed == 20.0), {"n_spans": [1, 2, 3], "speed": [10.0, 20.0]},
                      progress=False)
    fig = figures.fig_2_10(spans, 20.0)
    assert _labelled(fig) and fig.axes[2].lines[0].get_ydata().tolist() == [spans.result(n_spans=1, speed=v).IF for v in (10.0, 20.0)]
    plt.close(fig)
    lengths = bvi.sweep(lambda spans, level, speed: thesis.chapter2_crossing(thesis.table_2_3_bridge(spans, prestress_pct=level), speed,
                                                                          dt=2e-3, n_modes=4),
                        {"spans": ["11+11", "30+30"], "level": [0, 100], "speed": [20.0]}, progress=False)
    fig = figures.fig_2_13(lengths)
    assert _labelled(fig) and len(fig.axes[0].lines) == 1
    for ax, sp in zip(fig.axes, ("11+11", "30+30")):                 # each panel its span length, levels in order
        assert ax.lines[0].get_ydata().tolist() == [lengths.result(spans=sp, level=lv, speed=20.0).a_max for lv in (0, 100)]
    plt.close(fig)


def test_quarter_car_case_figure_shows_bands_and_one_road():
    qc = _synthetic_quarter_car_spectra()
    fig = figures.quarter_car_spectra_case(qc, 5, thesis.table_4_2_quarter_car(5), seed_index=2)
    assert len(fig.axes) == 6 and fig.axes[-1].get_xlabel() == "frequency [Hz]"
    assert all("[m/s$^2$]" in ax.get_ylabel() for ax in fig.axes)
    assert fig.axes[0].lines[0].get_ydata()[3] == pytest.approx(1.02)      # the chosen road's peak
    plt.close(fig)


# ---------------------------------------------------------------- every thesis figure, from cheap results
# Coarse steps and few modes: these tests check that each figure draws what it is given, labelled with
# units (the notebooks draw the same functions from the thesis-grade results under nbval).
from types import SimpleNamespace  # noqa: E402


@pytest.fixture(scope="module")
def cheap():
    import warnings
    warnings.filterwarnings("ignore", message="dt = .* is coarse")
    c2 = lambda b, v, h=False, veh=None: thesis.chapter2_crossing(b, v, vehicles=veh, dt=2e-3, n_modes=4, histories=h)   # noqa: E731
    s = SimpleNamespace()
    s.force = bvi.sweep(lambda level, speed: c2(thesis.table_2_1_bridge(2, prestress_pct=level), speed, True),
                        {"level": [0, 100], "speed": [10.0, 20.0]}, progress=False)
    s.series = bvi.sweep(lambda kind, level: c2(thesis.table_2_1_bridge(2, **{f"{'prestress' if kind == 'force' else 'eccentricity'}_pct": level}), 20.0),
                         {"kind": ["force", "eccentricity"], "level": [0, 100]}, progress=False)
    s.combo = {n: c2(thesis.table_2_1_bridge(2, prestress_pct=p, eccentricity_pct=e), 20.0, True)
               for n, (p, e) in {"(2.0P, 0.5e)": (200, 50), "(1.0P, 1.0e)": (100, 100)}.items()}
    s.convoys = {n: c2(thesis.table_2_1_bridge(2), 20.0, True, [thesis.half_car()] * n) for n in (1, 2)}
    c3 = lambda m, v, road=None, **kw: thesis.chapter3_crossing(m, v, road=road, dt=2e-3, histories=True, **kw)   # noqa: E731
    s.rough = bvi.sweep(lambda road_class, settlement_case, v: c3(settlement_case, v, None if road_class == "S" else
                                                                  bvi.RoadProfile(road_class, 36.0, seed=1), x_if=[]),
                        {"road_class": ["S", "A", "C"], "settlement_case": ["No", "Left"], "v": [30.0, 40.0]}, progress=False)
    s.speed = bvi.sweep(lambda settlement_case, v: c3(settlement_case, v, x_if=[]),
                        {"settlement_case": ["No", "Left"], "v": [20.0, 30.0]}, progress=False)
    s.base = {m: c3(m, 30.0) for m in ("No", "Left", "Center")}
    b4 = thesis.chapter4_bridge(100)
    s.runs4 = {(lv, c): bvi.simulate(thesis.chapter4_bridge(lv), thesis.half_car(), 20.0, dt=2e-3, n_modes=4,
                                     road=None if c == "S" else bvi.RoadProfile(c, 60.0, seed=1))
               for lv in (0, 100) for c in "SA"}
    s.qrun = {(case, c): bvi.simulate(b4, thesis.table_4_2_quarter_car(case), 30.0, dt=2e-3, n_modes=4,
                                      road=None if c == "S" else bvi.RoadProfile(c, 60.0, seed=1)) for case in (1, 3) for c in "SA"}
    return s


def _check(fig, n_axes=None):
    assert n_axes is None or len(fig.axes) == n_axes
    for ax in fig.axes:
        assert ax.get_ylabel() or ax.get_title(), "an axes without label or title"
        assert ax.lines or ax.collections, f"nothing drawn in {ax.get_title()!r}"
    labelled = [ax for ax in fig.axes if ax.get_xlabel()]
    assert labelled and all("[" in ax.get_xlabel() or "road" in ax.get_xlabel() or "case" in ax.get_xlabel() for ax in labelled)
    plt.close(fig)


@pytest.mark.slow
def test_chapter2_figures(cheap):
    x = np.linspace(0, 36, 50)
    _check(figures.fig_2_4(x, np.sin(x), np.sin(x), 10), 1)
    _check(figures.fig_2_11(cheap.force, 20.0, [0, 100]), 4)
    _check(figures.fig_2_12(x, {n: np.sin(x) for n in cheap.combo}, cheap.combo, cheap.series, 20.0), 4)
    t24 = [{"n_vehicles": n, "speed_m_s": 20, "vehicle": k, "reproduced": 0.1, "max_acc_m_s2": 0.11}
           for n in (1, 2) for k in range(1, n + 1)]
    _check(figures.fig_2_14(cheap.convoys, t24, [20], 20.0), 2)
    b = bvi.Bridge(spans=[30.0], EI=2.5e11, m=3.6e4)
    veh = bvi.RigidBar(Mv=5.4e5, Iv=1.38e7, kv=4.135e7, cv=0.0, d=17.5)
    res = bvi.simulate(b, veh, 27.78, dt=2e-3, n_modes=3)
    ref = reference.ode_reference(b, veh, 27.78, res.time[::5], n_modes=3)
    _check(figures.fig_2_6_2_8_2_9({"a": (res, ref, 30.0, 27.78), "b": (res, ref, 30.0, 27.78)}), 3)


@pytest.mark.slow
def test_chapter3_figures(cheap):
    x, t = np.linspace(0, 36, 50), np.linspace(0, 1, 20)
    _check(figures.fig_3_5(x, -np.sin(x), -np.sin(x)), 1)
    _check(figures.fig_3_6(t, SimpleNamespace(w=np.sin(t), a=np.cos(t)), {10: (np.sin(t), np.cos(t))}, 0.0), 2)
    _check(figures.fig_3_7(x, {"Left": -x / 36, "Center": -x / 36}), 2)
    _check(figures.fig_3_8(cheap.base, 30.0), 4)
    _check(figures.impact_factor_distribution(cheap.base, "Fig. 3.9"), 1)
    r = cheap.runs4[(100, "S")]
    _check(figures.fig_3_10({1e-3: r, 2e-3: r}, 9.0), 4)
    _check(figures.fig_3_11(cheap.speed), 4)
    _check(figures.road_profiles(x, {"A": bvi.RoadProfile("A", 36.0, seed=1)}, "Fig. 3.12"), 1)
    _check(figures.fig_3_13(cheap.rough, 1), 4)
    f = np.linspace(0, 12, 13)
    _check(figures.fig_3_14({30.0: ((f, f), (f, f)), 40.0: ((f, f), (f, f))}), 2)
    _check(figures.displacement_spectra(cheap.rough, [("No", "S"), ("Left", "S")], 15, "smooth road"), 4)
    _check(figures.fig_3_17(cheap.rough, ((30.0, "A"), (40.0, "C"))), 4)
    IF = np.random.default_rng(0).normal(10.0, 3.0, (2, 2, 2, 8))
    mc = thesis.RoughnessMonteCarlo(IF, IF, np.arange(8), np.array(["A", "C"]), np.array(["No", "Left"]), np.array([30.0, 40.0]))
    _check(figures.fig_3_13_monte_carlo(mc, cheap.rough, 1), 4)


def test_chapter4_figures(cheap):
    x = np.linspace(0, 60, 50)
    curves = {(c, m): np.sin(x) for c in ("self-weight", "prestress", "total") for m in ("proposed", "beam theory")}
    _check(figures.fig_4_4(x, curves), 1)
    x_if = np.array([15.0, 45.0])
    _check(figures.fig_4_5_4_6(x_if, {True: (x_if, x_if / 2), False: (x_if, x_if / 2)}), 2)
    runs = {lv: cheap.runs4[(lv, "S")] for lv in (0, 100)}
    _check(figures.fig_4_7_4_10(runs, x_if, {lv: r.impact_factor(x_if) for lv, r in runs.items()}, 20.0), 4)
    IFs = {k: r.impact_factor(x_if) for k, r in cheap.runs4.items()}
    _check(figures.fig_4_11_4_13(x_if, IFs, classes="SA"), 3)
    _check(figures.fig_4_14_4_15(cheap.runs4, (0, 100), classes="SA"), 4)
    _check(figures.by_case(cheap.qrun, (1, 3), lambda r: r.vehicle_acceleration, "acceleration [m/s$^2$]", "4.25"), 2)
    _check(figures.fig_4_26_4_27(x, {100: np.sin(x)}, {"A": bvi.RoadProfile("A", 60.0, seed=1)}, 1), 2)
    D = np.full((2, 8, 3), 2.5)
    _check(figures.detectability_figure(D, list(range(1, 9)), [thesis.table_4_2_quarter_car(c) for c in range(1, 9)],
                                        [10.0, 30.0], ["A", "B", "C"], 30), 2)


def test_thesis_axis_figure_and_true_axis_table_on_synthetic_spectra():
    """The figure draws the padded spectrum at label / (NFFT/N) and at the label; the true-axis
    table divides Table 4.3's printed peaks by NFFT/N (65536/60001 at 10 m/s, 32768/20001 at 30 m/s)."""
    from bvi_lib.studies.thesis import peaks
    qc = _synthetic_quarter_car_spectra()
    assert qc.thesis_axis_factor(10.0) == pytest.approx(65536 / 60001)
    assert qc.thesis_axis_factor(30.0) == pytest.approx(32768 / 20001)
    fig = figures.thesis_axis_figure(qc, 7, thesis.table_4_2_quarter_car(7), peaks.thesis_peak, "A", 100, 0)
    ax = fig.axes[1]
    true_line, label_line = ax.lines[1], ax.lines[2]
    np.testing.assert_allclose(true_line.get_xdata() * 32768 / 20001, label_line.get_xdata())
    assert _labelled(fig)
    plt.close(fig)
    ta = peaks.true_axis_table(qc)
    row = ta.loc[(7, 30.0)]
    assert row["thesis, true axis [Hz]"] == pytest.approx(row["thesis [Hz]"] * 20001 / 32768, abs=0.005)
    assert row["true / f_v"] == pytest.approx(1.0, abs=0.05)          # 16.5 Hz printed -> 10.07 Hz = f_v


def test_peak_causes_thesis_axis_variant_reads_the_padded_fft():
    """The undamped case 7 car (f_v = 10.07 Hz) at 30 m/s resonates at f_v; on the thesis's axis
    that bin is labelled round(f_v x NFFT dt) / (N dt) = 33 / 2.0001 = 16.50 Hz (closed form)."""
    from bvi_lib.studies.thesis import peaks
    df = peaks.peak_causes(cases=(7,), speeds=(30.0,), variants=("as Table 4.2", "thesis axis"), seeds=range(2),
                           progress=False)
    fv = thesis.table_4_2_quarter_car(7).frequency_hz
    assert df.loc[(7, 30.0), "as Table 4.2"] == pytest.approx(10.0)
    assert df.loc[(7, 30.0), "thesis axis"] == pytest.approx(round(fv * 32768e-4) / 2.0001, abs=0.01)
    assert "thesis axis" not in peaks.DEFAULT_VARIANTS               # notebook 04's table keeps its columns


def test_nlgeom_fit_is_labelled_and_reproduces_the_column():
    """Table 3.1, Nlgeom on: with the fitted factor every cell is within 0.1 %; the plain membrane
    tension (factor 1) misses (0.18 % at 0.2 %, mode 1); every Nlgeom-on row says FIT."""
    assert np.abs(thesis.nlgeom_errors(thesis.THESIS_NLGEOM_FACTOR)).max() < 1e-3
    assert np.abs(thesis.nlgeom_errors(1.0)).max() > 1e-3
    rows = [r for r in thesis.frequency_table("Table 3.1") if r["nlgeom"] == "on"]
    assert len(rows) == 20 and all(r["within"] and r["note"].startswith("FIT") for r in rows)
