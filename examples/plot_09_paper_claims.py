"""
The paper's claims, checked
===========================

``swimrs paper-report`` decides each controllability claim of the paper by computation. Here a
few of them, with their verdicts, and the evidence against one of them drawn.
"""

import matplotlib.pyplot as plt
import numpy as np

from swimrs import control, paper, report

# %%
# The verdicts
# ------------
# ``check_claims`` runs the computation behind each claim and says whether it reproduces;
# where it does not, ``instead`` says what the computation finds.

claims = report.check_claims(only=["det_p0", "theorem_drift", "invariant_sets", "scallop"])
for c in claims:
    print(f"{c.verdict:>14s}  {c.title}")
    if c.instead:
        print(" " * 16 + "instead: " + c.instead)

# %%
# The evidence against the drift theorem
# --------------------------------------
# The paper claims rank 9 for the brackets with a non-zero impulse. At random states of the
# closed-form model the singular values of the depth-2 brackets (unit columns) show rank 6:
# the last three fall to rounding, one for each conserved quantity (the spatial impulse
# ``P_x``, ``P_y`` and the angular impulse ``L``).

cf = paper.ClosedFormModel()
rng = np.random.default_rng(0)
fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
for q in rng.uniform(-0.5, 0.5, (12, 9)):
    r = control.lie_rank(cf, q, depth=2, impulse="free")
    ax.semilogy(np.arange(1, r.dim + 1), r.singular_values[: r.dim], "o-", color="C0", alpha=0.5)
ax.axhline(r.tol, color="C3", ls="--", label="rank tolerance")
ax.axvspan(6.5, 9.5, color="0.9", label="directions the invariants forbid")
ax.set_xlabel("index of the singular value")
ax.set_ylabel("singular value")
ax.legend(fontsize=8, loc="lower left")
_ = ax.set_title(f"12 random states with impulse: rank {r.rank} of {r.dim}, not 9")
