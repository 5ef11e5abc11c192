"""The se(2) conventions of :meth:`swimrs.Swimmer.curvature`, for use in user code and tests."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def se2_bracket(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
    """``[(v, w), (v', w')] = (w J v' - w' J v, 0)``, ``J(v1, v2) = (-v2, v1)``: the matrix
    commutator of se(2) in the coordinates ``(v1, v2, w)`` of the body velocity."""
    return np.array([-x[2] * y[1] + y[2] * x[1], x[2] * y[0] - y[2] * x[0], 0.0])
