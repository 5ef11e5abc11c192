"""Results in a terminal and a notebook (swimrs._display and its users): the compact
rendering of values, bounded one-line reprs without array dumps, and escaped HTML summary
tables that hold the key numbers, for GaitOptimum, Plan, the scans, Swimmer and the shapes."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import _display, control, design, paper

# ---- the display helper ----------------------------------------------------------------------


def test_short_renders_numbers_and_arrays_compactly():
    assert _display.short(np.float64(np.pi)) == "3.14159"
    assert _display.short(np.int64(7)) == "7"
    assert _display.short(True) == "True"
    assert _display.short([0.01, -0.005, 0.0]) == "[0.01, -0.005, 0]"
    big = np.arange(603.0).reshape(201, 3)
    assert _display.short(big) == "(201, 3) array [0, 1, 2, ...]"
    assert _display.short(np.zeros(7)) == "(7,) array [0, 0, 0, ...]"
    assert _display.short("x" * 100, 20) == "x" * 17 + "..."


def test_repr_line_is_bounded():
    rows = [(f"k{i}", np.ones(10_000)) for i in range(50)]
    text = _display.repr_line("Thing", rows)
    assert len(text) <= _display.MAX_REPR and text.startswith("Thing(k0=(10000,) array")
    assert text.endswith("...)")


def test_summary_html_escapes_every_text():
    out = _display.summary_html("<T&>", [("a<b", "<script>x</script>")])
    assert "<script>" not in out and "&lt;script&gt;" in out
    assert "&lt;T&amp;&gt;" in out and "a&lt;b" in out
    assert out.count("<tr>") == 1


# ---- the results -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cf() -> paper.ClosedFormModel:
    return paper.ClosedFormModel()


def _check(obj, *numbers: str) -> None:
    r = repr(obj)
    assert len(r) < 300 and "\n" not in r and "array(" not in r, r
    html = obj._repr_html_()
    assert html.startswith("<table>") and html.endswith("</table>")
    for n in numbers:
        assert n in html, (n, html)


def test_gait_optimum_repr_and_html(cf):
    opt = design.optimize_gait(cf, "x", order=2, margin=0.3, maxiter=30)
    opt.history = np.ones(100_000)  # a long run: its history never shows in full
    _check(opt, f"{opt.efficiency:.6g}", f"{opt.net[0]:.6g}", "euclidean_length")
    assert repr(opt).startswith(f"GaitOptimum(efficiency={opt.efficiency:.6g}, net=[")


def test_plan_repr_and_html(cf):
    p = design.plan(cf, (0.01, -0.005, 0.01), order=1, optimize=False)
    _check(p, f"{p.error:.6g}", "[0.01, -0.005, 0.01]", f"{p.cost:.6g}")
    assert "trajectory" not in repr(p)  # the 201 samples stay out


def test_scan_result_and_summary_repr_and_html(cf):
    box = dict(low=[-1] * 6, high=[1] * 6, depth=1, impulse="zero", seed=0, progress=False)
    res = control.rank_scan(cf, 20_000, **box)
    assert isinstance(res, control.ScanResult)
    _check(res, "20000", "rank 6: 20000 (100 %)", f"{float(np.min(res.ratio)):.3g}")
    assert "histogram={6: 20000}" in repr(res)
    summ = control.rank_scan(cf, 2_000, keep="summary", **box)
    _check(summ, "2000", "rank 6: 2000")


def test_swimmer_and_shapes_html():
    shape = swimrs.RadialShape.mason_burdick(0.1)
    sw = swimrs.Swimmer(shape, mass=2.5, fluid_density=0.5, solver_tol=1e-10)
    _check(sw, "2.5", "0.5", "1e-10", "star", "RadialShape(modes=[(&#x27;cos&#x27;, 2)")
    _check(shape, "cos 2σ, cos 3σ, sin 3σ", "0.1")
    _check(swimrs.ConformalShape(3), "<td", ">6<")  # n_params 6
    square = swimrs.CurveShape.polygon([1 - 1j, 1 + 1j, -1 + 1j, -1 - 1j])
    _check(square, ">4<")  # four points, four corners, area 4
    many = swimrs.RadialShape([("cos", k) for k in range(2, 200)], 1e-4)
    assert len(repr(many)) < 120 and "198 modes" in repr(many)
    assert repr(swimrs.RadialShape.mason_burdick(0.1)) == (
        "RadialShape(modes=[('cos', 2), ('cos', 3), ('sin', 3)], eps=0.1)"
    )
