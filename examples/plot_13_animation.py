"""
An animation
============

The swimmer along one stroke with the speed of the fluid around it (written with Pillow, no
ffmpeg needed). In a script, ``traj.animate("swim.gif", fluid="speed", model=sw)``.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs
from swimrs import gaits, plotting

# %%
# The motion
# ----------
# A conformal swimmer with an initial impulse, one stroke in the ``(s1, s3)`` plane; one
# output time per frame of the animation.

sw = swimrs.Swimmer(swimrs.ConformalShape(m=2), mass=1.0, fluid_density=1.0)
gait = gaits.Circle(plane=(0, 2), radius=0.15, period=2 * np.pi, n_params=4)
traj = sw.simulate(gait, 2 * np.pi, impulse=(0.3, 0.0, 0.0), t_eval=np.linspace(0, 2 * np.pi, 21))

# %%
# The animation
# -------------
# ``plotting.animation`` returns the ``FuncAnimation`` that ``Trajectory.animate`` writes: the
# body, its heading and its trail, over the speed of the fluid (one colour scale for all
# frames) and its streamlines, at 20 frames a second.

anim = plotting.animation(traj, sw.shape, frames=21, fluid="speed", model=sw, grid=40)
plt.show()
