"""
A Monte Carlo scan finds the singular circle
============================================

The paper says the determinant of its first brackets vanishes at ``s2 = s3 = 0``; computed, the
closed-form model loses a direction on the circle ``s2^2 + s3^2 = M / (2 pi eps^2 rho)`` instead.
A rank scan over random states finds it: the states with the smallest singular-value ratio lie
on the circle.
"""

import matplotlib.pyplot as plt
import numpy as np

from swimrs import control, paper

cf = paper.ClosedFormModel(mass=1.0, fluid_density=1.0, eps=0.1)
res = control.rank_scan(
    cf,
    20000,
    low=[-1, -1, -np.pi, -0.5, -6, -6],
    high=[1, 1, np.pi, 0.5, 6, 6],
    depth=1,
    impulse="zero",
    seed=1,
    progress=False,
)
radius = np.sqrt(1.0 / (2 * np.pi * 0.1**2 * 1.0))
worst = res.most_singular(200)
print(res.histogram, "circle radius", radius)

fig, ax = plt.subplots(figsize=(5, 5))
ax.scatter(res.states[:, 4], res.states[:, 5], s=1, c=np.log10(res.ratio), cmap="viridis")
ax.scatter(worst[:, 4], worst[:, 5], s=6, color="C3", label="200 most singular states")
th = np.linspace(0, 2 * np.pi, 200)
ax.plot(radius * np.cos(th), radius * np.sin(th), "k--", lw=1, label="derived circle")
ax.set_aspect("equal")
ax.set_xlabel("$s_2$")
ax.set_ylabel("$s_3$")
ax.legend(fontsize=8, loc="lower left")
ax.set_title("depth-1 brackets, closed form, p = 0")
