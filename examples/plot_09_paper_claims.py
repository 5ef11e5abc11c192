"""
The paper's claims, checked
===========================

``swimrs paper-report`` decides each controllability claim of the paper by computation. Here a
few of them, with their verdicts.
"""

from swimrs import report

claims = report.check_claims(only=["det_p0", "theorem_drift", "invariant_sets", "scallop"])
for c in claims:
    print(f"{c.verdict:>12s}  {c.title}")
    if c.instead:
        print(" " * 14 + "instead: " + c.instead)
