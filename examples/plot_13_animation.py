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

sw = swimrs.Swimmer(swimrs.ConformalShape(m=2), mass=1.0, fluid_density=1.0)
gait = gaits.Circle(plane=(0, 2), radius=0.15, period=2 * np.pi, n_params=4)
traj = sw.simulate(gait, 2 * np.pi, impulse=(0.3, 0.0, 0.0), t_eval=np.linspace(0, 2 * np.pi, 13))

# the animation object for the gallery (the same drawing as Trajectory.animate writes)
anim = plotting.animation(traj, sw.shape, frames=12, fluid="speed", model=sw, grid=40)
plt.show()
