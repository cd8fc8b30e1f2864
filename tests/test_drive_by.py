"""Studies around the drive-by estimator (bvi_lib.studies.drive_by: studies, panel, figures,
thesis.peaks): shapes and bookkeeping on small runs, and physics checks against independent
formulas (P/P_cr from Euler's load, the sign of the frequency change under each hypothesis, the
undamped quarter car's spectral peak at sqrt(k/m)/2 pi)."""
import warnings

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from bvi_lib import drive_by, identify, thesis  # noqa: E402
from bvi_lib.studies.drive_by import figures as drive_by_figures, panel as drive_by_panel  # noqa: E402
from bvi_lib.studies.thesis import peaks  # noqa: E402

SMALL_TABLE = np.arange(0.0, 141.0, 35.0)


def test_hypothesis_frequencies_signs_and_euler_load():
    t = drive_by.hypothesis_frequencies([0, 100])
    assert t.loc[0, "effective: f1 [Hz]"] == t.loc[0, "geometric: f1 [Hz]"]          # same bridge at 0 %
    assert t.loc[100, "effective: f1 [Hz]"] > t.loc[0, "effective: f1 [Hz]"]          # EI_e stiffens
    assert t.loc[100, "geometric: f1 [Hz]"] < t.loc[0, "geometric: f1 [Hz]"]          # compression softens
    assert t.loc[100, "P/P_cr"] == pytest.approx(8.0e6 / (np.pi**2 * 5.6e9 / 30.0**2), abs=5e-5)   # shown to 4 decimals


def test_old_frequency_table_name_is_the_same_function():
    """Issue 23: the drive-by ``frequency_table`` (renamed, it clashed with thesis.frequency_table) stays
    importable under its old name, for notebook 04's stored source, as the very same function."""
    assert drive_by.frequency_table is drive_by.hypothesis_frequencies
    assert "hypothesis_frequencies" in drive_by.__all__


@pytest.mark.slow
def test_calibration_bookkeeping_and_cache(tmp_path):
    model = drive_by.base_model("effective")
    lik = identify.synthetic_likelihood(model, SMALL_TABLE, n_sims=16, seed=3, cache_dir=tmp_path)
    cal = drive_by.calibrate(model, lik, n_truths=6, n_passes=(1, 3), seed=4, progress=False)
    assert cal.truths.shape == (6,) and cal.means.shape == (6, 2) and list(cal.n_passes) == [1, 3]
    assert np.all(cal.lows <= cal.means) and np.all(cal.means <= cal.highs)
    assert np.all((0 <= cal.truths) & (cal.truths <= 140))
    assert cal.rank_histogram(5).sum() == 6 and 0.0 <= cal.coverage(3) <= 1.0
    assert np.median(cal.width(3)) < np.median(cal.width(1))                           # more passes, narrower
    again = drive_by.Calibration.from_arrays(cal.to_arrays())
    assert np.array_equal(again.quantiles, cal.quantiles) and again.prob == cal.prob


@pytest.mark.slow
def test_budget_table_small(tmp_path):
    df = drive_by.budget(tmp_path, hypotheses=("effective",), factors={"passes": (1, 3, 10, 30),
                                                                        "road class": ("A",)},
                         n_truths=4, n_sims=16, table_step=35.0)
    assert list(df.columns) == ["median width [%]", "+- [%]", "coverage"]
    assert [v for _, f, v in df.index if f == "passes"] == ["1", "3", "10", "30"]
    w = df.xs(("effective", "passes"), level=("hypothesis", "factor"))["median width [%]"]
    assert w["30"] < w["1"]
    assert df.loc[("effective", "passes", "10"), "+- [%]"] == pytest.approx(df.loc[("effective", "passes", "10"),
                                                                                   "median width [%]"] / 2)
    with pytest.raises(ValueError, match="unknown budget factor"):
        drive_by.budget(tmp_path, factors={"colour": ("red",)}, n_truths=2, n_sims=8)


@pytest.mark.slow
def test_information_has_one_value_per_feature():
    model = drive_by.base_model("geometric")
    lik = identify.synthetic_likelihood(model, SMALL_TABLE, n_sims=16, seed=3)
    f, s = drive_by.information(lik, model)
    assert f.shape == s.shape == (lik.coef.shape[1],) and f[0] == 0.0 and np.all(s >= 0)


def test_yang_and_approach_demos():
    assert drive_by.yang_demo()["max_error"] < 1e-3
    demo = drive_by.approach_demo(approach=30.0, seeds=range(3))
    assert np.all(demo["v_entry_rest"] == 0.0) and np.std(demo["v_entry_steady"]) > 0


def test_undamped_quarter_car_peaks_at_its_own_frequency():
    """Independent check of the Table 4.3 study: f_v = sqrt(k/m) / 2 pi within one bin (v/L)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        df = peaks.peak_causes(cases=(7,), speeds=(10.0,), variants=("as Table 4.2", "displacement"), seeds=range(2),
                               dt=2e-4, progress=False)
    row = df.loc[(7, 10.0)]
    assert abs(row["as Table 4.2"] - thesis.table_4_2_quarter_car(7).frequency_hz) <= 10.0 / 60.0 + 1e-9
    assert row["thesis [Hz]"] == 11.17 and row["thesis / as Table 4.2"] == pytest.approx(11.17 / row["as Table 4.2"], abs=1e-3)
    assert peaks.thesis_peak(5, 30.0, 100.0) == 5.50
    with pytest.raises(KeyError, match="no cell"):
        peaks.thesis_peak(9, 10.0, 100.0)


@pytest.mark.slow
def test_identification_panel_draws_four_normalised_posteriors(tmp_path):
    panel = drive_by_panel.identification_panel(tmp_path, n_sims=16)
    data = panel.data(passes=3)
    assert set(data) == {(d, e) for d in drive_by.HYPOTHESES for e in drive_by.HYPOTHESES}
    for post in data.values():
        assert np.trapezoid(post.density, post.levels) == pytest.approx(1.0)
    fig = panel.figure(passes=3)
    assert len(fig.axes) == 2


@pytest.mark.slow
def test_figures_draw_from_results():
    model = drive_by.base_model("effective")
    lik = identify.synthetic_likelihood(model, SMALL_TABLE, n_sims=16, seed=3)
    cal = drive_by.calibrate(model, lik, n_truths=4, n_passes=(1, 3), seed=4, progress=False)
    import matplotlib.pyplot as plt
    f, s = drive_by.information(lik, model)
    figs = [drive_by_figures.fig_calibration({"effective": cal, "geometric": cal}),
            drive_by_figures.fig_model_error({("effective", "effective"): cal}),
            drive_by_figures.fig_information({("effective", "with camber"): (f, s)})]
    for fig in figs:
        for ax in fig.axes:
            assert ax.get_xlabel() and ax.get_ylabel(), "every axis labelled"
            assert ax.lines or ax.patches or ax.collections, "every axis draws data"
    # the information figure draws exactly the computed line ratios
    ydata = figs[2].axes[0].lines[0].get_ydata()
    np.testing.assert_allclose(ydata, s)
    plt.close("all")


def test_small_summaries():
    cal = drive_by.Calibration(np.array([10.0, 20.0]), np.array([1, 3]), np.array([[12.0, 11.0], [18.0, 21.0]]),
                               np.array([[0.0, 5.0], [10.0, 15.0]]), np.array([[30.0, 15.0], [30.0, 25.0]]),
                               np.array([[0.5, 0.5], [0.5, 0.5]]))
    assert cal.bias(1) == pytest.approx(0.0) and cal.bias(3) == pytest.approx(1.0)
    assert cal.coverage(1) == 1.0 and cal.coverage(3) == 1.0 and list(cal.width(3)) == [10.0, 10.0]
    assert drive_by.information_share([0.0, 1.0, 2.0], [3.0, 4.0, 0.0], below=0.5) == pytest.approx(9 / 25)
    model = drive_by.base_model("effective")
    recs = model.passes(50.0, 2, 7)
    assert len(recs) == 2 and recs[0].shape == (model.n_record,) and not np.array_equal(recs[0], recs[1])
    assert np.array_equal(model.passes(50.0, 2, 7)[1], recs[1])                 # seeded
    lik = identify.SyntheticLikelihood.fit(SMALL_TABLE, np.random.default_rng(0).standard_normal((5, 40, 2)))
    post = identify.posterior(np.zeros((3, 2)), lik, np.arange(0.0, 141.0))
    assert post.width(0.9) == pytest.approx(post.interval(0.9)[1] - post.interval(0.9)[0])


def test_hypothesis_frequencies_labels_whole_percents_as_integers():
    """Notebook 04 shows the table indexed 0, 50, 100 (not 0.0, 50.0): the validated levels are floats, but
    whole percents keep integer labels, and at level 0 both hypotheses give the same frequencies (no
    prestress: EI_e = EI_g, Eq. 4.17)."""
    from bvi_lib import drive_by
    frame = drive_by.hypothesis_frequencies([0, 50.0, 100])
    assert list(frame.index) == [0, 50, 100] and isinstance(frame.index[0], (int, np.integer))
    assert list(drive_by.hypothesis_frequencies([12.5]).index) == [12.5]
    row = frame.loc[0]
    assert row["effective: f1 [Hz]"] == row["geometric: f1 [Hz]"] and row["P/P_cr"] == 0.0
