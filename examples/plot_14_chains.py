"""
Articulated swimmers: three links, with and without their interaction
=====================================================================

GeometricSystemPlotter's three-link swimmer (``sysf_three_link_HighRe``): ellipse links of length
1 and aspect 0.1 whose tips are 0.1 apart at zero joint angles, the body frame at the centre of
mass with the mean orientation. GSP gives each link the added mass it would have alone (with
``fluid_density*(a^2-b^2)^2`` for the rotation, 8/π times Lamb's value; swimrs' isolated model
is Lamb's). swimrs can also solve the links together, in one fluid, with zero circulation around
each: ``interaction=True``. The figure shows how much the interaction changes the local
connection along a line of shapes.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs

chain = swimrs.ChainShape.ellipses(n_links=3, length=1.0, aspect=0.1, separation=0.1)
models = {
    "isolated links (GSP, Lamb)": swimrs.Swimmer(chain, interaction=False),
    "links interacting": swimrs.Swimmer(chain, interaction=True),
}

# %%
# The chain at one shape
# ----------------------
# ``boundaries(s)`` gives each link's outline in the body frame; the joints sit halfway between
# neighbouring tips.

s0 = np.array([0.8, -0.6])
fig, ax = plt.subplots(figsize=(6, 3), constrained_layout=True)
for b in models["links interacting"].boundaries(s0):
    ax.fill(b.real, b.imag, alpha=0.5)
ax.plot(0, 0, "k+", ms=12, label="body frame origin (centre of mass)")
ax.set_aspect("equal")
ax.set_title(f"GSP's three-link swimmer at s = ({s0[0]:g}, {s0[1]:g})")
_ = ax.legend(loc="lower right", fontsize=8)

# %%
# The local connection along a line of shapes
# -------------------------------------------
# ``A(s) = M_r^-1 N``: the body velocity per unit joint rate is ``-A(s) s'``. Along
# ``s = (sigma, 0.5)`` the two models differ most in the lateral and rotational components.

sig = np.linspace(-1.5, 1.5, 31)
fig, axes = plt.subplots(1, 3, figsize=(11, 3.4), constrained_layout=True, sharex=True)
names = ["$A_{x,1}$", "$A_{y,1}$", r"$A_{\theta,1}$"]
for (label, sw), style in zip(models.items(), ("--", "-"), strict=True):
    a = np.array([sw.connection([x, 0.5]) for x in sig])
    for i, axi in enumerate(axes):
        axi.plot(sig, a[:, i, 0], style, label=label)
for axi, name in zip(axes, names, strict=True):
    axi.set_xlabel(r"$s_1$ (with $s_2 = 0.5$)")
    axi.set_title(name)
_ = axes[0].legend(fontsize=8)

# %%
# The curvature of the connection
# -------------------------------
# The x-component of ``F_12`` over the joint angles: a small loop around ``s`` moves the chain
# by about ``-F_12 * area`` (the curvature law). Both maps come from exact shape derivatives of
# the mass matrices (for interacting links, implicit differentiation of the many-body solve).

grid = np.linspace(-1.6, 1.6, 11)
fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True, sharey=True)
maps = {}
for label, sw in models.items():
    f = np.array([[sw.curvature([x, y])[0, 0, 1] for x in grid] for y in grid])
    maps[label] = f
lim = max(np.abs(f).max() for f in maps.values())
for (label, f), axi in zip(maps.items(), axes, strict=True):
    im = axi.pcolormesh(grid, grid, f, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
    axi.set_title(f"$F_{{12}}^x$, {label}")
    axi.set_xlabel("$s_1$")
    axi.set_aspect("equal")
axes[0].set_ylabel("$s_2$")
fig.colorbar(im, ax=axes, shrink=0.8)

# %%
# The flow between the links
# --------------------------
# ``fluid_velocity`` around the interacting chain at one instant of a stroke (started from
# rest): the sum of one Cauchy integral per link of its boundary velocity, accurate up to the
# links, ``NaN`` inside them (drawn over by the links). The speed is coloured, the
# streamlines drawn in the lab frame.

stroke = swimrs.gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
sw_on = models["links interacting"]
tr = sw_on.simulate(stroke, 1.0, t_eval=[1.0])
X, Y = np.meshgrid(np.linspace(-2.2, 2.2, 89), np.linspace(-1.4, 1.4, 57))
v = sw_on.fluid_velocity(tr, 1.0, (X + 1j * Y).ravel()).reshape(X.shape)
fig, ax = plt.subplots(figsize=(8, 4.2), constrained_layout=True)
speed = np.abs(v)
top = np.nanpercentile(speed, 99)  # the tips' peaks would flatten the rest
im = ax.pcolormesh(X, Y, np.nan_to_num(speed), cmap="viridis", vmax=top, shading="gouraud")
ax.streamplot(X, Y, v.real, v.imag, color="w", density=1.2, linewidth=0.6, arrowsize=0.7)
d1, d2, th = tr.pose[0]
for b in sw_on.boundaries(tr.shape[0]):
    lab = complex(d1, d2) + np.exp(1j * th) * b
    ax.fill(lab.real, lab.imag, color="0.85", ec="k", lw=0.8)
ax.set_aspect("equal")
ax.set_title(f"fluid speed and streamlines around the interacting chain, t = {tr.t[0]:g}")
fig.colorbar(im, ax=ax, shrink=0.8, label="|u| (clipped at its 99th percentile)")

# %%
# What the interaction changes in a stroke
# ----------------------------------------
# One loop of radius 0.6 in the joint angles: the net displacement per period.

g = swimrs.gaits.Circle((0, 1), 0.6, 2 * np.pi, 2)
for label, sw in models.items():
    net = np.round(sw.holonomy(g, rtol=1e-8), 5) + 0.0  # + 0.0: no "-0."
    print(f"{label:28s} net motion per period: {net}")
