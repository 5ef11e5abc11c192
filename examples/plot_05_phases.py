"""
Geometric and dynamic phase with impulse
========================================

With a non-zero initial impulse the body drifts even without a stroke. The motion over one
period splits into a dynamic phase (the drift of the impulse) and a geometric phase (what the
shape change adds); swimrs checks that they add up to the total on every call.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs
from swimrs import gaits

# %%
# The phases over a range of impulses
# -----------------------------------
# ``phases`` integrates the stroke once per initial impulse ``p = (p1, 0, 0)`` and returns the
# total net motion with its dynamic and geometric parts (each ``(d1, d2, theta)``).

sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.1), mass=1.0, fluid_density=1.0)
gait = gaits.Circle(plane=(0, 1), radius=1.0, period=2 * np.pi, n_params=3)
p1 = np.linspace(0.0, 0.4, 9)
rows = [sw.phases(gait, impulse=(p, 0.0, 0.0)) for p in p1]
print(rows[-1])

# %%
# What to look at: at ``p1 = 0`` the dynamic phase vanishes and the total is the geometric
# phase; as the impulse grows the drift takes over, and the two parts always add up to the
# total.

fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
for key, style in (("total", "-"), ("dynamic", "--"), ("geometric", ":")):
    ax.plot(p1, [r[key][0] for r in rows], style, lw=2, label=f"{key}: $\\Delta d_1$")
ax.set_xlabel("initial impulse $p_1$")
ax.set_ylabel("$\\Delta d_1$ over one period")
ax.legend()
_ = ax.set_title("total = dynamic + geometric phase")
