"""
Lie brackets and the rank at a state
====================================

Controllability (the paper's Section 4): the control fields ``g_i`` and the drift ``f`` of the
full model, their Lie brackets with exact Jacobians, and the rank of the bracket set with its
singular values. With a non-zero impulse the rank falls three short of the state's dimension
(7 of 10 for this four-parameter swimmer): the spatial and angular impulse are conserved, which
the result says.
"""

import matplotlib.pyplot as plt
import numpy as np

import swimrs
from swimrs import control

# %%
# The rank at one state
# ---------------------
# The state is ``(d, theta, p, s)``: pose, body-frame impulse and the four shape parameters of
# a conformal swimmer. ``lie_rank`` builds the brackets up to depth 2 and explains a rank
# deficit by the conserved quantities it finds.

sw = swimrs.Swimmer(swimrs.ConformalShape(m=2), mass=1.0, fluid_density=1.0)
q = np.r_[0.1, -0.2, 0.4, 0.5, 0.2, -0.3, 0.05, 0.02, -0.03, 0.01]  # (d, theta, p, s)
r = control.lie_rank(sw, q, depth=2, impulse="free")
print("rank", r.rank, "of", r.dim, "-", r.explanation)

# %%
# The singular values
# -------------------
# Of the bracket matrix with unit columns: seven stand well above the rank tolerance, the
# last three fall below it: the directions the conserved impulse forbids.

fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
ax.semilogy(np.arange(1, len(r.singular_values) + 1), r.singular_values, "o-")
ax.axhline(r.tol, color="C3", ls="--", label="rank tolerance")
ax.set_xlabel("index")
ax.set_ylabel("singular value")
ax.set_title(f"brackets to depth 2: rank {r.rank} of {r.dim}")
_ = ax.legend()
