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

from swimrs import control, paper, plotting

# %%
# The scan
# --------
# 20,000 random states ``(d1, d2, theta, s1, s2, s3)`` of the closed-form model with zero
# impulse; at each, the rank of the depth-1 brackets and the ratio of the smallest to the
# largest singular value. ``most_singular`` picks the states closest to losing rank.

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

# %%
# Where the scan is singular
# --------------------------
# Each point is a sampled state, projected on ``(s2, s3)`` and coloured by its ratio; the red
# points, the 200 most singular, sit on the derived circle (dashed), not at the origin.

fig, ax = plt.subplots(figsize=(5.6, 5), constrained_layout=True)
sc = ax.scatter(res.states[:, 4], res.states[:, 5], s=1, c=np.log10(res.ratio), cmap="viridis")
fig.colorbar(sc, ax=ax, shrink=0.85, label=r"$\log_{10}\,\sigma_{min}/\sigma_{max}$")
ax.scatter(worst[:, 4], worst[:, 5], s=6, color="C3", label="200 most singular states")
th = np.linspace(0, 2 * np.pi, 200)
ax.plot(radius * np.cos(th), radius * np.sin(th), "k--", lw=1, label="derived circle")
ax.set_aspect("equal")
ax.set_xlabel("$s_2$")
ax.set_ylabel("$s_3$")
ax.legend(fontsize=8, loc="lower left")
_ = ax.set_title("depth-1 brackets of the closed-form model, zero impulse")

# %%
# The same on a grid
# ------------------
# ``plot_rank_map`` evaluates the ratio on a slice through one state; its white contour is
# where the determinant of the brackets changes sign: the circle itself.

fig2 = plotting.plot_rank_map(
    cf, (0.0, 0.0, 0.3, 0.5, 0.0, 0.0), extent=5.0, n=61, labels=["closed form, zero impulse"]
)
