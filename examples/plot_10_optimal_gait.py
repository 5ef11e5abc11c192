"""
An optimal gait
===============

The paper's future work: the Fourier stroke that moves furthest along ``x`` per unit length of
the stroke, here of second order for the paper's closed-form model, found by SLSQP with exact
gradients of the net motion; the figure draws the loop over the curvature it exploits.
"""

from swimrs import design, paper

# %%
# The optimisation
# ----------------
# ``optimize_gait`` searches the strokes of two harmonics, from a few starts, for the best
# efficiency: net ``dx`` per length of the stroke in shape space. ``margin`` keeps the loop
# away from the edge of the admissible shapes.

cf = paper.ClosedFormModel()
opt = design.optimize_gait(cf, "x", order=2, margin=0.3, maxiter=60, seed=0)
print(f"efficiency {opt.efficiency:.5f}: net motion {opt.net} per length {opt.cost:.4f}")

# %%
# The loop over the curvature
# ---------------------------
# The loop is drawn in its widest plane over ``w . F_ij``, the curvature's component along
# the optimised direction: a loop gains where it encloses curvature of one sign. For the
# closed form the curvature is constant on this slice (the title says its value), so the
# best loop is the largest the margin allows for its length.

fig = opt.plot(cf)
