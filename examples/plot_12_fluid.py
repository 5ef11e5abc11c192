"""
Streamlines and pressure around a swimmer
=========================================

The fluid the swimmer moves: the pressure of the unsteady Bernoulli equation (with the exact
``d phi / dt``) in colour, the lab-frame streamlines over it; below, the force and torque the
pressure exerts on the body, beside the rate of change of the body's own momentum — the
paper's reinterpretation of the hydrodynamic forces as kinetic terms, seen.
"""

import numpy as np

import swimrs
from swimrs import gaits, plotting

# %%
# A stroke with impulse
# ---------------------
# 25 output times over one period; the fluid is evaluated at any of them.

sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.2), mass=1.0, fluid_density=1.0)
gait = gaits.Circle(plane=(0, 1), radius=1.0, period=2 * np.pi, n_params=3)
traj = sw.simulate(gait, 2 * np.pi, impulse=(0.2, 0.1, 0.05), t_eval=np.linspace(0, 2 * np.pi, 25))

# %%
# The flow at one instant
# -----------------------
# Pressure relative to infinity in colour, streamlines of the lab-frame velocity, the body in
# grey; the title gives the force and torque the pressure exerts at that instant.

fig = plotting.plot_flow(sw, traj, traj.t[6], fluid="pressure", n=80)

# %%
# Pressure force against momentum rate
# ------------------------------------
# Lines: the force and torque integrated from the pressure; circles: the rate of change of
# the body's own momentum from the equations of motion. Below, their relative difference, at
# rounding: the fluid's force is the body's momentum change.

fig2 = plotting.plot_forces(sw, traj)
print("force at t =", traj.t[6], ":", sw.hydrodynamic_force(traj, traj.t[6]))
