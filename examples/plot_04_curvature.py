"""
The curvature map and the small-loop law
========================================

For a small closed stroke the net motion is about ``-1/2 F_ij`` times the signed area the stroke
encloses in the ``(s_i, s_j)`` plane (eq. curvature of the connection). The map shows the
curvature component over a slice of shape space, with a stroke and its integrated and predicted
motion; below, the prediction against the simulation as the loop shrinks.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs
from swimrs import gaits, plotting

# %%
# The curvature over a slice
# --------------------------
# ``plot_curvature_map`` evaluates ``F_12`` (one panel per component x, y, theta) on the slice
# of shape space spanned by ``s_1, s_2`` through the round shape. The small stroke is drawn on
# top; each title compares its net motion, integrated, with the curvature's prediction.

sw = swimrs.Swimmer(swimrs.ConformalShape(m=2), mass=1.0, fluid_density=1.0)
stroke = gaits.Circle((0, 1), 0.05, 2 * np.pi, 4)
fig = plotting.plot_curvature_map(sw, np.zeros(4), (0, 1), extent=0.15, n=31, gait=stroke)

# %%
# The small-loop law
# ------------------
# For circles of radius ``r`` the prediction's relative error should fall like ``r`` (the next
# order of the expansion): the fitted slope on the log-log axes says so.

radii = np.array([0.1, 0.05, 0.025, 0.0125])
F = sw.curvature(np.zeros(4))
errors = []
for r in radii:
    g = gaits.Circle((0, 1), r, 2 * np.pi, 4)
    net = sw.holonomy(g)
    predicted = -0.5 * F[:, 0, 1] * np.pi * r**2 * 2  # the (0,1) and (1,0) entries
    errors.append(np.max(np.abs(net - predicted)) / np.max(np.abs(net)))
slope = np.polyfit(np.log(radii), np.log(errors), 1)[0]
fig2, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
ax.loglog(radii, errors, "o-")
ax.set_xlabel("stroke radius $r$")
ax.set_ylabel("relative error of $-\\frac{1}{2} F \\cdot$ area")
_ = ax.set_title(f"the small-loop law: the error falls like $r^{{{slope:.2f}}}$")
