"""
An optimal gait
===============

The paper's future work: the Fourier stroke that moves furthest along ``x`` per unit length of
the stroke, here of second order for the paper's closed-form model, found by SLSQP with exact
gradients of the net motion; the figure draws the loop over the curvature it exploits.
"""

from swimrs import design, paper

cf = paper.ClosedFormModel()
opt = design.optimize_gait(cf, "x", order=2, margin=0.3, maxiter=60, seed=0)
print(f"efficiency {opt.efficiency:.5f}: net motion {opt.net} per length {opt.cost:.4f}")
fig = opt.plot(cf)
