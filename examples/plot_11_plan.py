"""
A point-to-point plan
=====================

A stroke from rest shape to rest shape that carries the swimmer to a target pose in a given
time: a guess from the curvature at the rest shape, Newton with the exact Jacobian of the final
pose, then re-simulated to report the final pose error.
"""

import numpy as np

from swimrs import design, paper, plotting

# %%
# The plan
# --------
# The target is a pose ``(d1, d2, theta)``; ``order`` is the number of harmonics of the
# stroke. The plan's trajectory is the re-simulation at a tight tolerance, so its final pose
# error is the one a user would see.

cf = paper.ClosedFormModel()
p = design.plan(cf, (0.01, -0.005, 0.01), t_end=2 * np.pi, order=2, optimize=False)
print("final pose", p.trajectory.pose[-1], "error", p.error)

# %%
# The figure
# ----------
# Top: the body along the path at true scale, and the path zoomed with the target (cross and
# heading arrow). Bottom: the stroke, from the rest shape back to it, and the pose over time
# reaching its target (dashed).

fig = plotting.plot_plan(p, cf.shape)
