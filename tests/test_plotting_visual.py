"""Every figure of ``swimrs.plotting``, looked at as a reader would (tests/figure_checks.py):
titled and labelled panels with data, nothing outside the figure, titles in words, colour bars
for mapped colours, no blank panel in the rendered image. And what each figure promises: the
resolution of a map, the contour of the rank map, four panels of a plan, a target in a plan's
animation, a smooth animation within its size budget."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from figure_checks import (  # noqa: E402
    blank_panels,
    check_artists,
    check_figure,
    panels,
    word_problems,
)

import swimrs  # noqa: E402
from swimrs import design, gaits, paper, plotting  # noqa: E402

T = 2 * np.pi
CF = paper.ClosedFormModel()


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def fluid_run():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.2), mass=1.0)
    g = gaits.Circle((0, 1), 1.0, T, 3)
    return sw, sw.simulate(g, T, impulse=(0.2, 0.1, 0.05), t_eval=np.linspace(0, T, 9))


@pytest.fixture(scope="module")
def plan():
    return design.plan(CF, (0.01, -0.005, 0.01), impulse=(0.2, 0.1, 0.05), order=2, optimize=False)


# -- the checks themselves can fail ------------------------------------------------------------


def test_the_checks_find_what_the_issue_found():
    assert word_problems("depth 1, ranks {6: 3721}")
    assert word_problems("curvature -0.000e+00") and word_problems("x = -0")
    assert word_problems("cost euclidean_energy 44.6")
    assert not word_problems(r"$F_{12}$, net rotation $\Delta\theta$ = -0.79, 1e-05")
    fig, (a, b) = plt.subplots(1, 2)
    a.plot([0, 1], [0, 1])
    a.set_title("a line")
    b.set_title("nothing")
    assert blank_panels(fig) == ["nothing"]
    with pytest.raises(AssertionError, match="without data"):
        check_artists(fig)
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_title("an inset outside")
    ax.inset_axes([1.42, 0.05, 0.9, 0.9]).plot([0, 1], [1, 0])
    with pytest.raises(AssertionError, match="outside the figure"):
        check_artists(fig)
    fig, ax = plt.subplots()
    ax.scatter([0, 1, 2], [0, 1, 2], c=[0.0, 1.0, 2.0])
    ax.set_title("colours")
    with pytest.raises(AssertionError, match="colour bar"):
        check_artists(fig)


# -- motion ------------------------------------------------------------------------------------


def test_path_of_one_small_stroke_has_its_magnified_panel_inside_the_figure():
    tr = CF.simulate(gaits.Circle((0, 1), 0.5, T, 3), T)
    fig = plotting.plot_path(tr, CF.shape)
    check_figure(fig)
    main, magnified = panels(fig)
    assert "magnified" in magnified.get_title()
    assert magnified.collections[0].get_array().size == len(tr.t) - 1
    labels = [t.get_text() for t in main.get_legend().get_texts()]
    assert "start" in labels and any("heading" in lb for lb in labels)
    assert "radius 0.5" in main.get_title() and "zero initial impulse" in main.get_title()


def test_path_of_a_pure_rotation_says_so_instead_of_magnifying_rounding():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.1))
    tr = sw.simulate(gaits.Circle((1, 2), 1.0, T, 3), T)
    assert 0 < np.ptp(tr.pose[:, :2]) < 1e-12  # rounding, not motion
    fig = plotting.plot_path(tr, sw.shape)
    check_figure(fig)
    (ax,) = panels(fig)
    assert "no net translation" in ax.get_title() and not ax.child_axes


def test_path_of_several_periods_draws_a_few_outlines_and_numbers_the_periods():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.1))
    tr = sw.simulate(gaits.Circle((0, 1), 1.0, T, 3), 3 * T)
    fig = plotting.plot_path(tr, sw.shape, outlines=10)
    check_figure(fig)
    main, magnified = panels(fig)
    # path, 4 outlines with their heading ticks (start of each period), start and end
    assert len(main.lines) == 2 * 4 + 2
    assert [t.get_text() for t in magnified.texts] == ["1", "2", "3"]
    assert any("each period" in t.get_text() for t in main.get_legend().get_texts())


def test_path_takes_the_shape_from_the_model_or_says_what_it_needs():
    tr = CF.simulate(gaits.Circle((0, 1), 1.0, T, 3), T, impulse=(0.5, 0, 0))
    tr.model = CF  # what simulate records
    fig = plotting.plot_path(tr)
    check_figure(fig)
    assert "the closed-form model" in fig.axes[0].get_title()
    tr.model = None
    with pytest.raises(swimrs.InputError, match="shape="):
        plotting.plot_path(tr)


def test_path_in_a_given_axes_keeps_its_inset_inside():
    tr = CF.simulate(gaits.Circle((0, 1), 0.5, T, 3), T)
    tr.model = CF  # the longest title: model, stroke and impulse
    fig, ax = plt.subplots(figsize=(5, 4), constrained_layout=True)
    plotting.plot_path(tr, CF.shape, ax=ax)
    check_figure(fig)
    assert len(ax.child_axes) == 1


def test_stroke_figure():
    tr = CF.simulate(gaits.Circle((0, 1), 1.0, T, 3), 2 * T)
    fig = plotting.plot_stroke(tr, (0, 1))
    check_figure(fig)
    assert "circular stroke of radius 1" in fig.axes[0].get_title()


def test_invariants_show_every_component_and_name_the_run():
    tr = CF.simulate(gaits.Circle((0, 1), 1.0, T, 3), T, impulse=(0.5, 0, 0))
    tr.model = CF
    fig = plotting.plot_invariants(tr)
    check_figure(fig)
    a1 = fig.axes[0]
    # p2 and p3 start together at 0: they differ in style, so both stay visible
    styles = {(ln.get_linestyle(), ln.get_marker()) for ln in a1.lines}
    assert len(styles) == 3
    assert "initial impulse $p(0)$ = (0.5, 0, 0)" in a1.get_title()


def test_invariant_drift_by_model_names_the_stroke():
    g = gaits.Circle((0, 1), 1.0, T, 3)
    runs = {
        "closed form": CF.simulate(g, T, impulse=(0.3, -0.1, 0.05)),
        "printed": paper.ClosedFormModel(printed=True).simulate(g, T, impulse=(0.3, -0.1, 0.05)),
    }
    fig = plotting.plot_invariant_drift(runs)
    check_figure(fig)
    assert "circular stroke" in fig.axes[0].get_title()
    assert len({ln.get_linestyle() for ln in fig.axes[0].lines[:2]}) == 2
    with pytest.raises(swimrs.InputError, match="at least one"):
        plotting.plot_invariant_drift({})


# -- maps --------------------------------------------------------------------------------------


def test_curvature_map_titles_have_no_negative_zero():
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1))
    g = gaits.Circle((0, 1), 0.5, T, 3)
    fig = plotting.plot_curvature_map(sw, (0.0, 0.0, 0.0), (0, 1), extent=0.8, n=9, gait=g)
    check_figure(fig)
    assert "the full model" in fig._suptitle.get_text()


def test_connection_field_greys_vanishing_rows():
    sw = swimrs.Swimmer(swimrs.ConformalShape(2))
    fig = plotting.plot_connection_field(sw, np.zeros(4), (0, 1), extent=0.2, n=7)
    check_figure(fig)
    assert sum("vanishes" in t.get_text() for a in panels(fig) for t in a.texts) == 2


def test_gait_family():
    net = np.array([[1e-3, 0, 1e-4], [4e-3, 0, 4e-4], [1.6e-2, 0, 1.6e-3]])
    check_figure(plotting.plot_gait_family([1, 2, 4], net))


def test_rank_map_draws_the_singular_circle_and_says_the_rank_in_words():
    fig = plotting.plot_rank_map(
        [CF], (0.0, 0.0, 0.3, 0.5, 0.0, 0.0), extent=5.0, n=25, labels=["closed form, p = 0"]
    )
    check_figure(fig)
    ax = panels(fig)[0]
    assert "full rank 6 at all 625 points" in ax.get_title()
    # the white contour: the zero set of the bracket determinant, a closed curve on the
    # circle s2^2 + s3^2 = M / (2 pi eps^2 rho) of the closed form
    from matplotlib.contour import ContourSet

    (contour,) = [c for c in ax.collections if isinstance(c, ContourSet)]
    pts = np.vstack([p.vertices for p in contour.get_paths()])
    radius = np.sqrt(1.0 / (2 * np.pi * 0.1**2))
    np.testing.assert_allclose(np.hypot(pts[:, 0], pts[:, 1]), radius, rtol=0.02)
    angles = np.sort(np.arctan2(pts[:, 1], pts[:, 0]))
    assert np.diff(angles).max() < 0.3  # unbroken, through the axes too


def test_gait_optimum_maps_the_requested_grid():
    opt = design.optimize_gait(CF, "x", order=1, margin=0.3, maxiter=20)
    fig = plotting.plot_gait_optimum(CF, opt, n=21)
    check_figure(fig)
    ax = panels(fig)[0]
    from matplotlib.collections import QuadMesh

    (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    values = np.ma.masked_invalid(np.asarray(mesh.get_array(), dtype=float))
    assert values.shape == (21, 21) and values.count() > 0.5 * values.size
    # the colour ends on the smooth edge of the shapes mapped, not on the grid's staircase
    assert mesh.get_clip_path() is not None
    assert "the closed-form model" in ax.get_title() and "efficiency" in ax.get_title()
    assert "constant on this slice" in ax.get_title()  # the closed form's F_12 is


def test_plan_is_a_readable_two_by_two_with_the_target_inside(plan):
    fig = plotting.plot_plan(plan, CF.shape)
    check_figure(fig)
    ps = panels(fig)
    assert len(ps) == 4
    w, h = fig.get_size_inches()
    assert 0.6 < h / w < 1.2  # not a strip
    zoom = ps[1]
    (x0, x1), (y0, y1) = zoom.get_xlim(), zoom.get_ylim()
    for x, y in (plan.target[:2], plan.drift[:2]):
        assert x0 < x < x1 and y0 < y < y1
    for arrow in [t for t in zoom.texts if t.arrow_patch is not None]:
        tip = arrow.xy
        assert x0 < tip[0] < x1 and y0 < tip[1] < y1
    assert "energy" in ps[3].get_title() and "_" not in ps[3].get_title()


# -- the fluid ---------------------------------------------------------------------------------


def test_flow_figure(fluid_run):
    sw, tr = fluid_run
    fig = plotting.plot_flow(sw, tr, tr.t[3], n=30)
    check_figure(fig)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("$d_1$", "$d_2$")


def test_forces_figure(fluid_run):
    sw, tr = fluid_run
    check_figure(plotting.plot_forces(sw, tr))


# -- animations --------------------------------------------------------------------------------

#: The size budget of the default animation (60 frames at 20 per second, no fluid).
BUDGET = 1_000_000


def _frames(path):
    from PIL import Image

    with Image.open(path) as im:
        n, duration = im.n_frames, im.info["duration"]
        grey = []
        for k in (0, n // 2, n - 1):
            im.seek(k)
            grey.append(np.asarray(im.convert("L"), dtype=float) / 255)
    return n, duration, grey


@pytest.mark.slow
def test_default_animation_is_smooth_and_within_its_budget(tmp_path):
    tr = CF.simulate(
        gaits.Circle((0, 1), 1.0, T, 3), T, impulse=(0.3, 0, 0), t_eval=np.linspace(0, T, 121)
    )
    out = plotting.animate(tr, CF.shape, tmp_path / "swim.gif")
    n, duration, grey = _frames(out)
    assert n == 60 and duration <= 50  # 20 frames a second or more
    assert out.stat().st_size < BUDGET
    assert all(g.std() > MIN_FRAME_STD for g in grey)


MIN_FRAME_STD = 0.02


def test_plan_animation_draws_the_target(tmp_path, plan):
    anim = plotting.animation(plan.trajectory, CF.shape, frames=3, target=plan.target)
    ax = anim._fig.axes[0]
    marks = [ln for ln in ax.lines if ln.get_label() == "target"]
    assert len(marks) == 1
    x, y = marks[0].get_xdata()[0], marks[0].get_ydata()[0]
    assert (x, y) == pytest.approx(tuple(plan.target[:2]))
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 < x < x1 and y0 < y < y1
    assert "<script" in anim.to_jshtml()
    check_figure(anim._fig)  # its last frame
    out = plotting.animate(plan.trajectory, CF.shape, tmp_path / "p.gif", frames=4, fps=25)
    n, duration, _ = _frames(out)
    assert n == 4 and duration == 40
    with pytest.raises(swimrs.InputError, match="target"):
        plotting.animation(plan.trajectory, CF.shape, frames=2, target=(1.0, 2.0))


# -- the demo ----------------------------------------------------------------------------------


@pytest.mark.slow
def test_the_demo_figures_pass_the_checks(tmp_path, monkeypatch):
    from swimrs.cli import demo_job, output

    checked = []
    save = output.savefig

    def checking(fig, path):
        check_figure(fig)
        checked.append(path.name)
        save(fig, path)

    monkeypatch.setattr(output, "savefig", checking)
    out = tmp_path / "demo"
    assert demo_job.demo(str(out), quiet=True) == 0
    assert sorted(checked) == sorted(p.name for p in out.glob("*.png")) and len(checked) >= 15
    gifs = sorted(out.glob("*.gif"))
    assert [g.name for g in gifs] == ["plan_full.gif", "swim_pressure.gif"]
    for gif in gifs:
        n, duration, grey = _frames(gif)
        assert n >= 30 and duration <= 50 and gif.stat().st_size < BUDGET
        assert all(g.std() > MIN_FRAME_STD for g in grey)


# -- notebooks ---------------------------------------------------------------------------------


def test_under_jupyters_inline_backend_a_figure_is_shown_once(monkeypatch):
    tr = CF.simulate(gaits.Circle((0, 1), 1.0, T, 3), T)
    fig = plotting.plot_stroke(tr)
    assert fig.number in plt.get_fignums()  # a script's plt.show() shows it
    monkeypatch.setattr(
        matplotlib, "get_backend", lambda: "module://matplotlib_inline.backend_inline"
    )
    for fig in (
        plotting.plot_stroke(tr),
        plotting.plot_invariants(tr),
        plotting.plot_path(tr, CF.shape),
    ):
        # not left for the inline backend to show at the end of the cell: IPython shows the
        # returned figure, once
        assert fig not in [plt.figure(n) for n in plt.get_fignums()]
        png = io.BytesIO()
        fig.canvas.print_figure(png, format="png")  # what IPython's display does
        assert png.getvalue()[:8] == b"\x89PNG\r\n\x1a\n" and len(png.getvalue()) > 10_000
