"""swimrs.spatial.swimmer: Kirchhoff's equations on SE(3): the invariants, the Munk moment's
instability at the linearised rate, free motions in closed form."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import spatial
from swimrs.spatial.trajectory import rotation_matrices


def test_energy_and_casimirs_are_kept_to_1e_12_over_100_time_units():
    sw = spatial.Swimmer(spatial.SphericalShape([(2, 1), (3, 0)], 0.15), mass=3.0)
    tr = sw.simulate([1.0, 0.8], 100.0, impulse=[0.8, -0.3, 0.5, 0.2, 0.7, -0.4])
    assert np.max(np.abs(tr.mass_matrix[:3, 3:])) > 1e-3  # coupled translation and rotation
    d = tr.invariant_drift()
    assert d["energy"] < 1e-12 and d["P.P"] < 1e-12 and d["P.Pi"] < 1e-12, d
    assert d["|q|"] < 1e-12
    assert d["spatial impulse"] < 1e-9, d  # not quadratic: as accurate as the pose
    # the body tumbles: the orientation covers a wide range
    assert np.ptp(tr.quaternion[:, 0]) > 0.5


def test_the_munk_moment_destabilises_a_prolate_spheroid_at_the_linear_rate():
    """Translating along its axis with P = (p, 0, 0) is an equilibrium; with m1 < m2 (added
    mass along < across the axis) the perturbation grows as cosh(sigma t),
    sigma^2 = p^2 (1/m1 - 1/m2) / J2, J2 the transverse rotational mass."""
    ratio = 3.0
    sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=2.0)
    s = [ratio, 1.0, 1.0]
    m = sw.mass_matrix(s)
    p, delta = 1.0, 1e-9
    sigma = p * np.sqrt((1 / m[0, 0] - 1 / m[1, 1]) / m[4, 4])
    t_end = np.log(1e-4 / delta) / sigma
    t = np.linspace(0, t_end, 21)
    tr = sw.simulate(s, t_end, impulse=[p, delta, 0, 0, 0, 0], t_eval=t, rtol=1e-13, atol=1e-20)
    lin = delta * np.cosh(sigma * t)
    assert np.max(np.abs(tr.impulse[:, 1] - lin) / lin) < 1e-5
    # an oblate one (m1 > m2) is stable: the perturbation stays of its size
    tr = sw.simulate([0.5, 1, 1], t_end, impulse=[p, 1e-6, 0, 0, 0, 0])
    assert np.max(np.abs(tr.impulse[:, 1])) < 1e-5


def test_a_free_ball_moves_uniformly_and_a_symmetric_top_precesses():
    sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=1.5, fluid_density=0.7)
    tr = sw.simulate([1, 1, 1], 3.0, impulse=[1.0, 2.0, -1.0, 0, 0, 0])
    m = 1.5 + 0.7 * 2 * np.pi / 3
    assert np.allclose(tr.position, np.outer(tr.t, [1.0, 2.0, -1.0]) / m, atol=1e-12)
    # a spheroid spinning about a tilted axis: Omega_3 constant, the transverse part precesses
    # at (J3 - J1) Omega_3 / J1 in the body frame
    s = [1.0, 1.0, 1.6]
    sw = spatial.Swimmer(spatial.EllipsoidShape(), mass=1.0)
    j = np.diag(sw.mass_matrix(s))[3:]
    w0 = np.array([0.3, 0.0, 1.0])
    tr = sw.simulate(s, 5.0, impulse=np.concatenate([np.zeros(3), j * w0]))
    om = tr.velocity[:, 3:]
    rate = (j[2] - j[0]) * w0[2] / j[0]
    assert np.allclose(om[:, 2], w0[2], atol=1e-13)
    want = 0.3 * np.stack([np.cos(rate * tr.t), np.sin(rate * tr.t)], 1)
    assert np.allclose(om[:, :2], want, atol=1e-11)


def test_the_pose_and_output_times_are_respected():
    q = np.array([np.cos(0.3), np.sin(0.3), 0.0, 0.0])
    sw = spatial.Swimmer(spatial.EllipsoidShape(), fluid_density=0.0)
    tr = sw.simulate(
        [1, 1, 1], 2.0, impulse=[1, 0, 0, 0, 0, 0], pose=(q, [0, 1, 2]), t_eval=[0.5, 2.0]
    )
    assert tr.t.tolist() == [0.5, 2.0]
    assert np.allclose(tr.position[-1], [2.0, 1.0, 2.0], atol=1e-13)
    assert np.allclose(tr.rotation[0], rotation_matrices(q), atol=1e-15)


def test_bad_input_raises_clear_errors():
    sw = spatial.Swimmer(spatial.EllipsoidShape())
    with pytest.raises(swimrs.InputError, match="impulse must have 6"):
        sw.simulate([1, 1, 1], 1.0, impulse=[1, 0, 0])
    with pytest.raises(swimrs.InputError, match="t_eval"):
        sw.simulate([1, 1, 1], 1.0, impulse=np.zeros(6), t_eval=[0.5, 0.2])
    with pytest.raises(swimrs.InputError, match="quaternion"):
        sw.simulate([1, 1, 1], 1.0, impulse=np.zeros(6), pose=([0, 0, 0, 0], [0, 0, 0]))
    with pytest.raises(swimrs.InputError, match="impulse must be finite"):
        sw.simulate([1, 1, 1], 1.0, impulse=[np.nan, 0, 0, 0, 0, 0])
    with pytest.raises(swimrs.IntegrationError, match="max_steps"):
        sw.simulate([2, 1, 0.5], 100.0, impulse=[1, 1, 1, 1, 1, 1], max_steps=2)
    with pytest.raises(swimrs.InputError, match="shape must be"):
        spatial.Swimmer("sphere")  # type: ignore[arg-type]


@pytest.mark.parametrize("angle", [1e-9, 0.3, np.pi / 2, 3.0, np.pi - 1e-7, np.pi - 1e-12])
def test_the_net_rotation_is_exact_at_every_angle_up_to_a_half_turn(angle):
    # A unit sphere in vacuum (I = 2/5 about every axis) spun about a tilted axis turns
    # uniformly: the net rotation vector is the axis times omega t, from tiny to a half turn.
    sw = spatial.Swimmer(spatial.EllipsoidShape(), fluid_density=0.0)
    axis = np.array([1.0, -2.0, 2.0]) / 3.0
    tr = sw.simulate([1, 1, 1], 1.0, impulse=np.r_[np.zeros(3), 0.4 * angle * axis])
    got = tr.net_motion()[3:]
    # atan2 keeps the angle to rounding at every angle (arccos of the trace loses half the
    # digits near 0 and pi), and the symmetric part gives the axis near a half turn.
    assert np.abs(got - angle * axis).max() < 1e-11 * max(angle, 1e-3), (got, angle * axis)
