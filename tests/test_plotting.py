"""bvi_lib.infra.plotting: the notebook style, atomic figure saving, legends only where labelled."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from bvi_lib import plotting  # noqa: E402


def test_notebook_style_sets_matplotlib_and_pandas():
    plotting.notebook_style()
    assert matplotlib.rcParams["axes.grid"] is True and matplotlib.rcParams["figure.dpi"] == 110
    assert pd.get_option("display.max_rows") >= 150          # Table 4.3's 144 rows shown whole


def test_save_writes_the_file_and_leaves_no_temporary(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    assert plotting.save(fig, "a.png", tmp_path / "figs") is None
    out = tmp_path / "figs" / "a.png"
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == ["a.png"]
    plt.close(fig)


def test_save_failure_keeps_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    fig, ax = plt.subplots()
    plotting.save(fig, "a.png", tmp_path)
    out = tmp_path / "a.png"
    before = out.read_bytes()

    def broken(*a, **k):
        raise RuntimeError("disk full")
    monkeypatch.setattr(fig, "savefig", broken)
    with pytest.raises(RuntimeError, match="disk full"):
        plotting.save(fig, "a.png", tmp_path)
    assert out.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["a.png"]
    plt.close(fig)


@pytest.mark.parametrize("name, exc", [("../a.png", ValueError), ("a.jpg", ValueError), ("", ValueError), (3, ValueError)])
def test_save_refuses_bad_names(tmp_path, name, exc):
    fig = plt.figure()
    with pytest.raises(exc, match="name"):
        plotting.save(fig, name, tmp_path)
    plt.close(fig)


def test_save_refuses_a_non_figure(tmp_path):
    with pytest.raises(TypeError, match="Figure"):
        plotting.save("not a figure", "a.png", tmp_path)


def test_legends_only_on_axes_with_labels():
    fig, (a1, a2) = plt.subplots(1, 2)
    a1.plot([0, 1], label="x")
    a2.plot([0, 1])
    plotting.legends([a1, a2])
    assert a1.get_legend() is not None and a2.get_legend() is None
    plt.close(fig)


def test_save_close_closes_the_figure(tmp_path):
    fig = plt.figure()
    plotting.save(fig, "b.png", tmp_path, close=True)
    assert not plt.fignum_exists(fig.number) and (tmp_path / "b.png").exists()


def test_plot_modes_draws_the_shapes_and_overlays():
    """The drawn curve is the basis's shape; a second basis goes onto the returned axes."""
    import numpy as np

    import bvi_lib as bvi
    b = bvi.Bridge(spans=[18.0, 18.0], EI=3.2448e9, m=2052.0)
    fe_, ritz = bvi.modal_analysis(b, 4, "fe"), bvi.modal_analysis(b, 4, "ritz")
    x = np.linspace(0, 36, 50)
    axes = fe_.plot_modes(3, x=x, label="fe")
    assert len(axes) == 3 and axes[0].get_xlabel() == "x [m]" and "Hz" in axes[2].get_title()   # one row: all labelled
    np.testing.assert_array_equal(axes[1].lines[0].get_ydata(), fe_.shapes(x)[1])
    assert ritz.plot_modes(3, x=x, axes=axes, ls="--") == axes and len(axes[0].lines) == 2
    with pytest.raises(ValueError, match="n must be within 1..4"):
        fe_.plot_modes(5)
    plt.close("all")


def test_result_plot_panels_and_overlay():
    import numpy as np

    import bvi_lib as bvi
    b = bvi.Bridge(spans=[20.0], EI=5e9, m=2000.0)
    res = bvi.simulate(b, bvi.QuarterCar(mv=1000.0, kv=4e4, cv=1e3), 20.0, dt=1e-3, n_modes=3)
    axes = res.plot(10.0, label="run")
    np.testing.assert_allclose(axes[0].lines[0].get_ydata(), 1e3 * res.bridge_displacement(10.0))
    assert [ax.get_ylabel() for ax in axes] == ["w(10 m, t) [mm] (up +)", "body acceleration [m/s$^2$]",
                                                "force on the bridge [kN] (up +)"]
    assert res.plot(10.0, axes=axes, absolute=True) == axes and len(axes[1].lines) == 2
    plt.close("all")


def test_save_keeps_a_constrained_layout_without_warning(tmp_path):
    import warnings
    fig = plt.figure(layout="constrained")
    fig.subplots().plot([0, 1])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plotting.save(fig, "c.png", tmp_path)
    assert fig.get_layout_engine() is not None and (tmp_path / "c.png").exists()
    plt.close(fig)


def test_save_removes_the_temporaries_of_a_killed_run(tmp_path):
    """Issue 21.4: a temporary figure left by a killed run (older than STALE_SECONDS, in either naming:
    write_atomic's ``.a.png.*.tmp`` or the former ``.a.png.*.png``) is gone after the next save; a fresh
    temporary (a writer at work) stays."""
    import os
    import time

    from bvi_lib.infra.cache import STALE_SECONDS

    old_tmp, old_png, fresh = tmp_path / ".a.png.x1.tmp", tmp_path / ".a.png.x2.png", tmp_path / ".b.png.x3.tmp"
    for f in (old_tmp, old_png, fresh):
        f.write_bytes(b"partial")
    past = time.time() - 2 * STALE_SECONDS
    for f in (old_tmp, old_png):
        os.utime(f, (past, past))
    fig, ax = plt.subplots()
    plotting.save(fig, "a.png", tmp_path)
    plt.close(fig)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".b.png.x3.tmp", "a.png"]
