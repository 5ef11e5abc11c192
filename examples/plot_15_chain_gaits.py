"""
Optimal gaits of the three-link swimmer, interaction on and off
===============================================================

GeometricSystemPlotter designs the gaits of its three-link swimmer with isolated links. How
much does the links' interaction through the fluid change the best stroke, and what does it cost
a stroke designed without it? ``design.optimize_gait`` maximises the net forward motion per
unit length of the stroke in the joint angles (one harmonic, joint angles within ±π/2, the
default box of a chain), with the exact gradient from the stroke sensitivities: for the
interacting chain the rows and their exact shape derivatives are interpolated in time along each
stroke tried, one many-body solve per sample.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs
from swimrs import design

chain = swimrs.ChainShape.ellipses(n_links=3, length=1.0, aspect=0.1, separation=0.1)
off = swimrs.Swimmer(chain, interaction=False)
on = swimrs.Swimmer(chain, interaction=True, solver_tol=1e-10)

# %%
# The optimum of each model
# -------------------------
# The isolated-link optimum first (seconds); the interacting optimiser then starts from it
# (a few iterations: each gradient is a few seconds of many-body solves).

best_off = design.optimize_gait(off, "x", order=1, maxiter=100, progress=False)
best_on = design.optimize_gait(on, "x", order=1, maxiter=3, start=best_off.gait, progress=False)
table = {
    (row, col): design.gait_efficiency(model, res.gait)[0]
    for row, res in (("isolated optimum", best_off), ("interacting optimum", best_on))
    for col, model in (("isolated model", off), ("interacting model", on))
}
for (row, col), eta in table.items():
    print(f"{row:20s} on the {col:18s}: efficiency {eta:.5f}")
loss = (
    1 - table["isolated optimum", "interacting model"] / table["isolated optimum", "isolated model"]
)
print(f"the interaction costs the isolated optimum {100 * loss:.1f} % of its efficiency")

# %%
# The two strokes and their efficiencies
# --------------------------------------
# Left: both optimal loops in the joint angles over the isolated model's curvature ``F_12^x``
# (a loop's net motion is about the curvature it encloses); both press on the box
# ``|s_i| <= pi/2``. Right: each stroke's efficiency on each model. The interaction lowers the
# efficiency of every stroke by about 9 %, but barely moves the best one: a stroke designed with
# isolated links is within 0.2 % of the interacting optimum.

grid = np.linspace(-1.6, 1.6, 17)
f = np.array([[off.curvature([x, y])[0, 0, 1] for x in grid] for y in grid])
t = np.linspace(0, best_off.gait.period, 200)
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True)
lim = np.abs(f).max()
im = ax.pcolormesh(grid, grid, f, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
for res, style, label in (
    (best_off, "k-", "isolated optimum"),
    (best_on, "g--", "interacting optimum"),
):
    s = res.gait(t)[0]
    ax.plot(s[:, 0], s[:, 1], style, lw=2, label=label)
ax.set_xlabel("$s_1$")
ax.set_ylabel("$s_2$")
ax.set_aspect("equal")
ax.set_title("optimal strokes over $F_{12}^x$ (isolated links)")
_ = ax.legend(loc="lower right", fontsize=8)
fig.colorbar(im, ax=ax, shrink=0.8)
x = np.arange(2)
for k, (row, colour) in enumerate((("isolated optimum", "0.3"), ("interacting optimum", "g"))):
    vals = [table[row, "isolated model"], table[row, "interacting model"]]
    bars = bx.bar(x + (k - 0.5) * 0.38, vals, width=0.36, color=colour, label=row)
    bx.bar_label(bars, fmt="%.4f", fontsize=8)
bx.set_xticks(x, ["isolated model", "interacting model"])
bx.set_ylim(0, 0.08)
bx.set_ylabel("efficiency (net x per unit stroke length)")
bx.set_title("each optimum on each model")
_ = bx.legend(fontsize=8)
