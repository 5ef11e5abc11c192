"""
One stroke and its net motion
=============================

A circular stroke of the Mason–Burdick swimmer in the ``(s1, s2)`` plane, with zero impulse: the
body moves only because its shape changes, and after each period it has advanced by the same
net motion (in the body frame at the start of the period).
"""

import numpy as np

import swimrs
from swimrs import gaits, plotting

# %%
# Simulate three periods
# ----------------------
# ``simulate`` integrates the reconstruction equation from rest (zero impulse). The net motion
# per period is the holonomy of the stroke; the invariant drift says how well the spatial and
# angular impulse, conserved by the equations, are kept by the integrator.

sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.1), mass=1.0, fluid_density=1.0)
gait = gaits.Circle(plane=(0, 1), radius=1.0, period=2 * np.pi, n_params=3)
traj = sw.simulate(gait, t_end=3 * 2 * np.pi, rtol=1e-10)
print("net motion per period (dx, dy, dtheta):", traj.net_motion()[0])
print("invariant drift:", traj.invariant_drift())

# %%
# The path
# --------
# The body is drawn at the start of each period, with its heading (the body's ``x`` axis).
# Beside the body the path is short, so a second panel shows it magnified, with the end of
# each period numbered: three equal steps backwards along ``d_1``.

fig = plotting.plot_path(traj, sw.shape)
