"""
Shape families and admissibility
================================

The paper's conformal family ``phi(z) = z + sum c_k z^-k`` and the Mason–Burdick radial family
``r = 1 + eps sum s_j f_j(sigma)``. A shape is admissible while the conformal map stays
univalent (the T-norm below 1) or the radius positive (``min F > 0``); outside, swimrs raises
:class:`swimrs.ShapeError` with the measured value.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs

# %%
# Two families
# ------------
# A conformal family with two modes has four parameters ``s = (a1, b1, a2, b2)``; the
# Mason–Burdick family has three, each the amplitude of one radial mode scaled by ``eps``.

conformal = swimrs.ConformalShape(m=2)  # s = (a1, b1, a2, b2)
radial = swimrs.RadialShape.mason_burdick(eps=0.2)  # s = (s1, s2, s3)

# %%
# Boundaries as the parameters grow
# ---------------------------------
# ``boundary(s, n)`` gives ``n`` points of the body's outline as complex numbers. The legend
# gives each shape's distance to the edge of the admissible set: the T-norm (below 1) for the
# conformal family, the smallest radius ``min F`` (above 0) for the radial one.

fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 4.2), constrained_layout=True)
for a in (0.0, 0.15, 0.3):
    s = np.array([a, 0.0, 0.5 * a, 0.2 * a])
    b = conformal.boundary(s, 200)
    a1.plot(b.real, b.imag, label=f"$a_1$ = {a:g}, T-norm {conformal.t_norm(s):.2f}")
for s2 in (0.0, 1.0, 2.0):
    s = np.array([0.5, s2, -0.5])
    b = radial.boundary(s, 200)
    a2.plot(b.real, b.imag, label=f"$s_2$ = {s2:g}, min F {radial.min_radius(s):.2f}")
for a, title in ((a1, "conformal family, m = 2"), (a2, "Mason–Burdick family, eps = 0.2")):
    a.set_aspect("equal")
    a.legend(fontsize=8)
    a.set_title(title)
    a.set_xlabel("$x$ (body frame)")
    a.set_ylabel("$y$ (body frame)")

# %%
# An inadmissible shape
# ---------------------
# Past the edge the map folds over itself; swimrs refuses the shape and says by how much.

try:
    conformal.validate([0.9, 0.0, 0.3, 0.0])
except swimrs.ShapeError as e:
    print(e)
