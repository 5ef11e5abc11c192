"""
Added mass of an ellipse and a polygon
======================================

The fluid's added-mass matrix of a static closed curve, from the exterior Laplace solve with an
error estimate, against the closed forms: an ellipse with semi-axes ``a``, ``b`` has
``m_x = rho pi b^2``, ``m_y = rho pi a^2``, ``m_theta = rho pi (a^2 - b^2)^2 / 8``; a square of
side 2 has ``m = 2 pi C^2 - 4 = 4.7538...`` (Schwarz–Christoffel) in translation.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs

# %%
# Ellipses from a circle to a flat plate
# --------------------------------------
# ``swimrs.added_mass`` takes the outline as complex points and returns the 3 x 3 matrix of
# the fluid's kinetic energy in the body's velocity ``(u, v, omega)``. Its diagonal is compared
# with the closed forms for aspect ratios ``b / a`` from 0.1 to 1.

t = 2 * np.pi * np.arange(256) / 256
ratios = np.linspace(0.1, 1.0, 10)
num, exact = [], []
for b in ratios:
    m = swimrs.added_mass(np.cos(t) + 1j * b * np.sin(t))
    num.append(np.diag(m))
    exact.append([np.pi * b**2, np.pi, np.pi * (1 - b**2) ** 2 / 8])
num, exact = np.array(num), np.array(exact)

# %%
# The lines are the closed forms, the circles swimrs; the title gives the largest relative
# error, at the level of the solver's tolerance.

fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
for k, name in enumerate(("$m_x$", "$m_y$", r"$m_\theta$")):
    ax.plot(ratios, exact[:, k], color=f"C{k}", label=f"{name} closed form")
    ax.plot(ratios, num[:, k], "o", color=f"C{k}", mfc="none", label=f"{name} swimrs")
ax.set_xlabel("$b / a$")
ax.set_ylabel("added mass ($\\rho = 1$, $a = 1$)")
ax.legend(fontsize=7, ncol=2)
_ = ax.set_title(f"ellipse: largest relative error {np.max(np.abs(num - exact) / exact.max()):.1e}")

# %%
# A polygon
# ---------
# A curve with corners works too (``CurveShape.polygon``): the square of side 2 against its
# Schwarz–Christoffel value 4.7538.

square = swimrs.CurveShape.polygon([1 - 1j, 1 + 1j, -1 + 1j, -1 - 1j])
print("square, m_xx =", swimrs.added_mass(square)[0, 0])
