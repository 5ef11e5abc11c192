"""swimrs.spatial.swimmer along strokes: the connection's symmetries, the scallop theorem,
the impulse's conservation, and small loops against the curvature by finite differences."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import gaits, spatial

AXIAL = spatial.SphericalShape([(2, 0), (3, 0)], eps=0.1)
# no symmetry (Y_21 ~ xz, Y_2-1 ~ yz, Y_3-2 ~ xyz)
GENERIC = spatial.SphericalShape([(2, 1), (2, -1), (3, -2)], eps=0.15)
S0 = np.array([0.3, -0.2, 0.4])
TWO_PI = 2 * np.pi


def loop(centre, radius, harmonic_axes=(0, 1)):
    n = len(centre)
    cos = np.zeros((1, n))
    sin = np.zeros((1, n))
    cos[0, harmonic_axes[0]] = radius
    sin[0, harmonic_axes[1]] = radius
    return gaits.Fourier(TWO_PI, mean=np.asarray(centre) - cos[0], cos=cos, sin=sin)


def test_the_sphere_has_no_coupling_and_a_mirror_symmetric_body_no_connection():
    sw = spatial.Swimmer(AXIAL)
    _, n = sw.mass_matrices([0.0, 0.0])
    assert np.abs(n).max() < 1e-14
    sym = spatial.Swimmer(spatial.SphericalShape([(2, 0), (4, 0), (2, 2)], 0.1))
    assert np.abs(sym.connection([0.5, -0.3, 0.4])).max() < 1e-14
    tr = sym.simulate(loop([0.2, 0.1, 0.3], 0.5), TWO_PI, t_eval=[0, TWO_PI])
    assert np.abs(tr.net_motion()).max() < 1e-13


def test_an_axisymmetric_swimmer_moves_along_its_axis_and_a_reciprocal_stroke_nowhere():
    sw = spatial.Swimmer(AXIAL)
    tr = sw.simulate(loop([0.3, 0.2], 0.5), TWO_PI, t_eval=[0, TWO_PI])
    net = tr.net_motion()
    assert abs(net[2]) > 1e-3 and np.abs(np.delete(net, 2)).max() < 1e-13
    assert tr.report["estimate"] < 1e-11
    # scallop theorem: back and forth along a line of shape space
    there = gaits.Fourier(TWO_PI, mean=[0.3, 0.2], cos=[[0.5, 0.3]], sin=[[0.0, 0.0]])
    tr = sw.simulate(there, TWO_PI, t_eval=[0, TWO_PI])
    assert np.abs(tr.net_motion()).max() < 1e-12
    # and the loop backwards moves back
    back = sw.simulate(loop([0.3, 0.2], 0.5).reversed(), TWO_PI, t_eval=[0, TWO_PI])
    assert abs(back.net_motion()[2] + net[2]) < 1e-12


def test_the_spatial_impulse_is_conserved_along_a_stroke():
    sw = spatial.Swimmer(GENERIC, mass=2.0)
    tr = sw.simulate(loop(S0, 0.4), 2 * TWO_PI, impulse=[0.3, -0.2, 0.1, 0.05, 0.1, -0.2])
    d = tr.invariant_drift()
    assert "energy" not in d  # not an invariant of a deforming body
    assert d["P.P"] < 1e-12 and d["P.Pi"] < 1e-12 and d["|q|"] < 1e-12, d
    assert d["spatial impulse"] < 1e-9, d
    # the body-frame impulse moves (the body turns), the spatial one does not
    assert np.ptp(tr.impulse[:, 0]) > 1e-3


def _bracket(x, y):
    """The se(3) bracket of body velocities (V, Omega): (W1 x V2 - W2 x V1, W1 x W2)."""
    return np.concatenate([np.cross(x[3:], y[:3]) - np.cross(y[3:], x[:3]), np.cross(x[3:], y[3:])])


def test_small_loops_obey_the_curvature_law_with_a_third_order_remainder():
    """log g of a small counterclockwise loop of radius r about s0 is -F pi r^2 + O(r^3),
    F = d_1 A_2 - d_2 A_1 - [A_1, A_2], with the derivatives by fourth-order central
    differences of the connection (an independent route to the same geometry)."""
    sw = spatial.Swimmer(GENERIC)
    s0 = S0
    h = 1e-3

    def d(i):
        e = np.zeros(3)
        e[i] = h
        a = [sw.connection(s0 + k * e) for k in (-2, -1, 1, 2)]
        return (a[0] - 8 * a[1] + 8 * a[2] - a[3]) / (12 * h)

    a0 = sw.connection(s0)
    f = d(0)[:, 1] - d(1)[:, 0] - _bracket(a0[:, 0], a0[:, 1])
    assert np.abs(f[3:]).max() > 1e-4  # the loop turns the body
    bracket = _bracket(a0[:, 0], a0[:, 1])
    assert np.abs(bracket).max() > 1e-5  # a non-abelian case
    radii = np.array([0.01, 0.02, 0.04])
    net = []
    for r in radii:
        tr = sw.simulate(loop(s0, r), TWO_PI, t_eval=[0, TWO_PI], rtol=1e-13)
        net.append(tr.net_motion())
    rem = [np.abs(n + f * np.pi * r * r).max() for n, r in zip(net, radii, strict=True)]
    slope = np.polyfit(np.log(radii), np.log(rem), 1)[0]
    assert slope > 2.8, (slope, rem)
    assert rem[0] < 1e-2 * np.abs(f).max() * np.pi * radii[0] ** 2
    # the r^2 coefficient by Richardson from r and 2r meets F with its bracket term, not
    # the abelian d_1 A_2 - d_2 A_1
    k = (2 * net[0] / radii[0] ** 2 - net[1] / radii[1] ** 2) / np.pi
    assert np.abs(k + f).max() < 0.1 * np.abs(bracket).max(), (k + f, bracket)
    assert np.abs(k + f + bracket).max() > 0.5 * np.abs(bracket).max()


def test_a_stroke_needs_a_periodic_gait_of_the_familys_size():
    sw = spatial.Swimmer(AXIAL)
    with pytest.raises(swimrs.InputError, match="3 shape parameters; the family has 2"):
        sw.simulate(loop([0.1, 0.2, 0.3], 0.1), 1.0)
    steps = gaits.Samples([0, 1], [[0, 0], [0.1, 0.1]])
    with pytest.raises(swimrs.InputError, match="periodic"):
        sw.simulate(steps, 1.0)


def test_the_coupling_matches_an_independent_numpy_solve():
    """benches/spatial_baseline.Cached: SciPy's harmonics, its own moments, centre derivative
    and shape data; the same M_r and N to 1e-12."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
    import spatial_baseline as sb

    sw = spatial.Swimmer(GENERIC, mass=1.7)
    m, n = sw.mass_matrices(S0)
    ref = sb.Cached(GENERIC.modes, GENERIC.eps, sw.solver_info(S0)["n"], mass=1.7)
    m2, n2 = ref.locked(S0)
    assert np.abs(m - m2).max() < 1e-12 * np.abs(m).max()
    assert np.abs(n - n2).max() < 1e-12 * np.abs(m).max()
    assert np.abs(n).max() > 1e-3


def test_the_dynamic_phase_of_an_axial_impulse_is_the_mean_locked_compliance():
    """Axisymmetric, with the impulse P = (0, 0, p): V_z = -A_z s' + p (M_r^-1)_zz, rotation
    none, so the dynamic phase is p int_0^T (M_r^-1)_zz(s(t)) dt (periodic trapezoid rule,
    spectrally accurate) and the geometric phase is the holonomy."""
    sw = spatial.Swimmer(AXIAL, mass=1.3)
    stroke = loop([0.3, 0.2], 0.5)
    p = 0.02
    ph = sw.phases(stroke, [0, 0, p, 0, 0, 0])
    assert np.allclose(ph["geometric"], sw.holonomy(stroke), atol=1e-14)
    t = np.linspace(0, TWO_PI, 24, endpoint=False)
    inv = [np.linalg.inv(sw.mass_matrices(s)[0])[2, 2] for s in stroke(t)[0]]
    want = p * TWO_PI * np.mean(inv)
    assert abs(ph["dynamic"][2] - want) < 1e-10 * want, (ph["dynamic"][2], want)
    assert np.abs(np.delete(ph["dynamic"], 2)).max() < 1e-13
    assert abs(ph["total"][2] - ph["geometric"][2] - ph["dynamic"][2]) < 1e-13


def test_net_motion_reads_a_half_turn():
    sw = spatial.Swimmer(spatial.EllipsoidShape(), fluid_density=0.0)
    # I_x = 0.4 for the unit ball of unit mass: Omega_x = pi per unit time
    tr = sw.simulate([1, 1, 1], 1.0, impulse=[0, 0, 0, 0.4 * np.pi, 0, 0], t_eval=[0, 1.0])
    assert np.allclose(np.abs(tr.net_motion()), [0, 0, 0, np.pi, 0, 0], atol=1e-7)
