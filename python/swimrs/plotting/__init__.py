"""Figures (matplotlib): the path with body outlines, the stroke in shape space, the invariants,
maps over shape space (:mod:`.maps`), optimal gaits and plans (:mod:`.design`), the fluid
(:mod:`.flow`) and animations (:mod:`.animation`).

Every function returns the matplotlib ``Figure`` and draws into ``ax`` when one is given. The
figures share one visual language: their titles say what they show (model, stroke, impulse) in
words, the fixed frame's axes are :math:`d_1, d_2` and shape space's :math:`s_i, s_j` (the
paper's names, counted from 1, while ``plane=(0, 1)`` counts from 0 as Python does: it is the
:math:`(s_1, s_2)` plane),
every colour mapped from data has a labelled colour bar, and nothing is drawn outside the
figure (``fig.savefig`` without ``bbox_inches="tight"`` keeps it all).

In a script, ``plt.show()`` shows the figures as usual. In Jupyter, with the inline backend, a
figure made by these functions is not kept in pyplot's list of open figures: a call as a cell's
last expression shows its figure once (as the value of the cell), not twice (once by the inline
backend at the end of the cell, once as the value). A figure assigned to a name is shown by
``display(fig)`` or by ending the cell with ``fig``.

Example
-------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import numpy as np
>>> from swimrs import gaits, paper, plotting
>>> cf = paper.ClosedFormModel()
>>> tr = cf.simulate(gaits.Circle((0, 1), 1.0, 2 * np.pi, 3), 2 * np.pi)
>>> fig = plotting.plot_path(tr, cf.shape)
>>> fig.axes[0].get_xlabel()
'$d_1$'
"""

from __future__ import annotations

from .animation import MAX_FRAMES as MAX_FRAMES
from .animation import animate, animation
from .design import MAP_EDGE as MAP_EDGE
from .design import plot_gait_optimum, plot_plan
from .flow import plot_flow, plot_forces
from .maps import (
    plot_connection_field,
    plot_curvature_map,
    plot_gait_family,
    plot_rank_map,
)
from .motion import plot_invariant_drift, plot_invariants, plot_path, plot_stroke
from .spatial import animate_3d, animation_3d, plot_curvature_map_3d, plot_path_3d

__all__ = [
    "animate",
    "animate_3d",
    "animation",
    "animation_3d",
    "plot_connection_field",
    "plot_curvature_map",
    "plot_curvature_map_3d",
    "plot_flow",
    "plot_forces",
    "plot_gait_family",
    "plot_gait_optimum",
    "plot_invariant_drift",
    "plot_invariants",
    "plot_path",
    "plot_path_3d",
    "plot_plan",
    "plot_rank_map",
    "plot_stroke",
]
