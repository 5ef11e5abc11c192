"""The figures, checked through their artist trees (what a new user saw):
readable drift axes, one period of a stroke with its sense, labelled colour bars, math-text axis
labels (the figures' visual checks are in test_plotting_visual.py)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import swimrs  # noqa: E402
from swimrs import design, gaits, paper, plotting  # noqa: E402

T = 2 * np.pi


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _colorbar_labels(fig):
    return [a.get_ylabel() for a in fig.axes if a.get_label() == "<colorbar>"]


def test_invariant_drift_is_readable_on_its_log_axis():
    cf = paper.ClosedFormModel()
    tr = cf.simulate(gaits.Circle((0, 1), 1.0, T, 3), 2 * T, impulse=(0.3, -0.1, 0.05))
    fig = plotting.plot_invariants(tr)
    a2 = fig.axes[1]
    lo, hi = a2.get_ylim()
    assert 1e-18 < lo < hi < 1e-6  # not clamped at 1e-300; the 1e-12 drift is on the scale
    drift = [ln for ln in a2.lines if "impulse" in ln.get_label()]
    assert len(drift) == 2
    for ln in drift:
        y = ln.get_ydata()
        assert np.all(y >= lo) and np.all(np.diff(y) >= 0)  # largest drift so far: no comb
    assert a2.get_ylabel().startswith("largest drift") and fig.axes[0].get_ylabel()


def test_printed_fields_drift_beside_the_derived_ones():
    g = gaits.Circle((0, 1), 1.0, T, 3)
    runs = {
        "closed form": paper.ClosedFormModel().simulate(g, T, impulse=(0.3, -0.1, 0.05)),
        "printed": paper.ClosedFormModel(printed=True).simulate(g, T, impulse=(0.3, -0.1, 0.05)),
    }
    fig = plotting.plot_invariant_drift(runs)
    lines = {ln.get_label(): ln.get_ydata() for ln in fig.axes[0].lines}
    assert lines["closed form"].max() < 1e-9 < 1e-3 < lines["printed"].max()
    assert "rounding level" in lines


def test_stroke_figure_shows_one_period_with_its_sense():
    cf = paper.ClosedFormModel()
    tr = cf.simulate(gaits.Circle((0, 1), 1.0, T, 3), 2 * T)
    fig = plotting.plot_stroke(tr, (0, 1))
    ax = fig.axes[0]
    points = ax.collections[0].get_offsets()
    assert len(points) == np.count_nonzero(tr.t <= T * (1 + 1e-12)) < len(tr.t)
    colour = ax.collections[0].get_array()
    assert colour.min() == 0 and colour.max() == pytest.approx(1)
    assert len(ax.texts) >= 4  # the arrows (annotations)
    assert _colorbar_labels(fig) == ["$t / T$ (first period)"]


def test_curvature_map_labels_its_colour_bars_and_greys_vanishing_components():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    g = gaits.Circle((0, 1), 0.5, T, 3)
    fig = plotting.plot_curvature_map(sw, (0.0, 0.0, 0.0), (0, 1), extent=0.8, n=11, gait=g)
    labels = _colorbar_labels(fig)
    # on this slice only the x component is non-zero: one labelled colour bar
    assert labels == ["$F_{12}$, $x$ component"]
    panels = [a for a in fig.axes if a.get_label() != "<colorbar>"]
    assert len(panels) == 3
    assert all("integrated" in a.get_title() and "curvature" in a.get_title() for a in panels)
    assert any("vanishes" in t.get_text() for t in panels[1].texts)


def test_rank_map_axes_are_math_text():
    fig = plotting.plot_rank_map(
        [paper.ClosedFormModel()], (0.0, 0.0, 0.3, 0.5, 0.0, 0.0), extent=1.0, n=5
    )
    ax = fig.axes[0]
    assert ax.get_xlabel() == "$s_{2}$" and ax.get_ylabel() == "$s_{3}$"


def test_design_figures():
    cf = paper.ClosedFormModel()
    opt = design.optimize_gait(cf, order=1, margin=0.3, maxiter=30)
    fig = plotting.plot_gait_optimum(cf, opt)
    ax = fig.axes[0]
    # the closed form's curvature is constant on the slice: one flat colour, its value in words
    bars = _colorbar_labels(fig)
    assert "efficiency" in ax.get_title()
    assert "constant on this slice" in ax.get_title() if not bars else bars[0].startswith("$w")
    assert len(ax.texts) >= 4 and ax.get_xlabel().startswith("$s_")
    p = design.plan(cf, (0.01, 0.0, 0.005), impulse=(0.2, 0.1, 0.05), order=2, optimize=False)
    fig = plotting.plot_plan(p, cf.shape)
    panels = [a for a in fig.axes if a.get_label() != "<colorbar>"]
    assert len(panels) == 4 and all(a.get_title() for a in panels)
    labels = [ln.get_label() for ln in panels[1].lines]
    assert any("target" in lb for lb in labels) and any("drift" in lb for lb in labels)


def test_animation_has_the_requested_frames(tmp_path):
    from PIL import Image

    cf = paper.ClosedFormModel()
    tr = cf.simulate(gaits.Circle((0, 1), 1.0, T, 3), T, impulse=(0.3, 0, 0))
    out = tr.animate(tmp_path / "swim.gif", cf.shape, frames=12, fps=10)
    with Image.open(out) as im:
        assert im.n_frames == 12 and im.size[0] > 200
        first = np.asarray(im.convert("L"), dtype=float)
        im.seek(11)
        last = np.asarray(im.convert("L"), dtype=float)
    assert np.abs(first - last).mean() > 0.1  # the body moved (and the title changed)
    assert [p.name for p in tmp_path.iterdir()] == ["swim.gif"]  # no partial file left
    for kwargs, match in (
        ({"frames": 0}, "frames"),
        ({"fps": 1000}, "fps"),
    ):
        with pytest.raises(swimrs.InputError, match=match):
            tr.animate(tmp_path / "x.gif", cf.shape, **kwargs)
    with pytest.raises(swimrs.InputError, match=r"\.gif or \.mp4"):
        tr.animate(tmp_path / "x.png", cf.shape)
    with pytest.raises(swimrs.InputError, match="cannot write"):
        tr.animate(tmp_path / "missing" / "x.gif", cf.shape, frames=2)


def test_cli_animate(tmp_path, capsys):
    from PIL import Image

    from swimrs import cli

    cfg = tmp_path / "a.toml"
    cfg.write_text(
        '[swimmer]\nfamily = "conformal"\nm = 1\n[gait]\ntype = "circle"\nradius = 0.2\n'
        "[animation]\nframes = 5\n"
    )
    assert cli.main(["animate", str(cfg), "--out", str(tmp_path / "s.gif")]) == 0
    with Image.open(tmp_path / "s.gif") as im:
        assert im.n_frames == 5
    assert cli.main(["animate", str(cfg), "--out", str(tmp_path / "s.png")]) == 2
    assert "must end in .gif or .mp4" in capsys.readouterr().err


# -- the fluid -----------------------------------------------------------------------------


def _fluid_run():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.2), mass=1.0)
    g = gaits.Circle((0, 1), 1.0, T, 3)
    tr = sw.simulate(g, T, impulse=(0.2, 0.1, 0.05), t_eval=np.linspace(0, T, 9))
    return sw, tr


def test_flow_figure_shows_pressure_streamlines_and_the_body():
    from matplotlib.collections import LineCollection, QuadMesh

    sw, tr = _fluid_run()
    fig = plotting.plot_flow(sw, tr, tr.t[3], n=40)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "$d_1$" and ax.get_ylabel() == "$d_2$"
    assert _colorbar_labels(fig) == [r"$p - p_\infty$"]
    mesh = [c for c in ax.collections if isinstance(c, QuadMesh)][0]
    vals = np.asarray(mesh.get_array())
    assert np.all(np.isfinite(vals)) and vals.max() > 0 > vals.min()
    streams = [c for c in ax.collections if isinstance(c, LineCollection)]
    assert streams and len(streams[0].get_segments()) > 50
    assert ax.patches  # the body, filled
    assert "$F$" in ax.get_title()


def test_forces_figure_puts_pressure_beside_the_momentum_rate():
    sw, tr = _fluid_run()
    fig = plotting.plot_forces(sw, tr)
    a1, a2 = fig.axes
    assert len([ln for ln in a1.lines if "pressure" in ln.get_label()]) == 3
    assert a2.get_yscale() == "log" and a2.get_xlabel() == "$t$"
    (diff,) = a2.lines
    assert np.all(diff.get_ydata() < 1e-10)


def test_fluid_animation_has_the_requested_frames(tmp_path):
    from PIL import Image

    sw, tr = _fluid_run()
    out = tr.animate(tmp_path / "f.gif", frames=4, fps=5, fluid="speed", model=sw)
    with Image.open(out) as im:
        assert im.n_frames == 4
    tr.model = None  # a trajectory that does not say which model simulated it
    with pytest.raises(swimrs.InputError, match="model="):
        tr.animate(tmp_path / "g.gif", sw.shape, frames=2, fluid="pressure")
    with pytest.raises(swimrs.InputError, match="fluid"):
        tr.animate(tmp_path / "g.gif", sw.shape, frames=2, fluid="vorticity", model=sw)


def test_cli_animates_the_fluid(tmp_path):
    from PIL import Image

    from swimrs import cli

    cfg = tmp_path / "a.toml"
    cfg.write_text(
        '[swimmer]\nfamily = "conformal"\nm = 1\n[gait]\ntype = "circle"\nradius = 0.2\n'
        '[animation]\nframes = 3\nfluid = "streamlines"\n'
    )
    assert cli.main(["animate", str(cfg), "--out", str(tmp_path / "s.gif")]) == 0
    with Image.open(tmp_path / "s.gif") as im:
        assert im.n_frames == 3
