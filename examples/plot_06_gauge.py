"""
A gauge change of the body frame
================================

The connection depends on where the body frame sits in the body; a shape-dependent rigid offset
``Omega(s)`` changes it (``swimrs.gauge``), and the curvature transforms by ``Ad_Omega``. The net
motion of a closed stroke, read in the frame at its start, does not change.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs
from swimrs import gauge

# %%
# Two frames for one body
# -----------------------
# The gauge offsets the body frame linearly in the shape. One entry of the connection, ``A_x``
# along ``s_2``, is evaluated along a line of shapes in both frames.

sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.1), mass=1.0, fluid_density=1.0)
g = gauge.Gauge.linear(0.1 * np.arange(9.0).reshape(3, 3), base=np.zeros(3))
s1 = np.linspace(-1, 1, 41)
shapes = np.c_[s1, 0.3 * np.ones_like(s1), -0.2 * np.ones_like(s1)]
a = np.array([sw.connection(s)[0, 1] for s in shapes])
a_new = np.array([g.connection(sw, s)[0, 1] for s in shapes])

# %%
# The two curves differ: the connection is not a property of the body alone but of the frame
# chosen in it. (The net motion of a closed stroke, and the curvature up to ``Ad_Omega``, are
# the frame-independent objects.)

fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
ax.plot(s1, a, label="$A_{x,2}$, centre-of-mass frame")
ax.plot(s1, a_new, "--", label="$\\tilde A_{x,2}$, offset frame")
ax.set_xlabel("$s_1$")
ax.set_ylabel("connection entry")
ax.legend()
_ = ax.set_title("the connection is gauge dependent")
