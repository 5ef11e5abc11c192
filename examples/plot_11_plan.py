"""
A point-to-point plan
=====================

A stroke from rest shape to rest shape that carries the swimmer to a target pose in a given
time: a guess from the curvature at the rest shape, Newton with the exact Jacobian of the final
pose, then re-simulated to report the final pose error.
"""

import numpy as np

from swimrs import design, paper, plotting

cf = paper.ClosedFormModel()
p = design.plan(cf, (0.01, -0.005, 0.01), t_end=2 * np.pi, order=2, optimize=False)
print("final pose", p.trajectory.pose[-1], "error", p.error)
fig = plotting.plot_plan(p, cf.shape)
