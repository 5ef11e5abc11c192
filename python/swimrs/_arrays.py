"""Input coercion shared by the public API: every bad input becomes a swimrs ``InputError``."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._core import InputError


def _numeric(x: Any, name: str) -> NDArray[Any]:
    try:
        a = np.asarray(x)
    except Exception as e:  # ragged lists and the like
        raise InputError(f"{name} must be an array of numbers: {e}") from None
    if a.dtype == object or a.dtype.kind not in "biuf":
        raise InputError(f"{name} must be real numbers, got an array of dtype {a.dtype}")
    return a


def real_array(x: Any, name: str, ndims: tuple[int, ...]) -> NDArray[np.float64]:
    """``x`` as a C-contiguous float64 array with one of the allowed numbers of dimensions."""
    a = _numeric(x, name)
    if a.ndim not in ndims:
        allowed = " or ".join(str(d) for d in ndims)
        raise InputError(f"{name} must have {allowed} dimension(s), got shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def shape_params(s: Any, n: int, name: str = "s") -> tuple[NDArray[np.float64], bool]:
    """Shape parameters as ``(n,)`` or ``(k, n)``; returns the array and whether it is a batch."""
    a = real_array(s, name, (1, 2))
    if a.shape[-1] != n:
        raise InputError(f"{name} must have {n} entries per shape, got shape {a.shape}")
    return a, a.ndim == 2


def points(p: Any, name: str = "points") -> NDArray[np.complex128]:
    """Plane points as a complex ``(N,)`` array; accepts complex ``(N,)`` or real ``(N, 2)``."""
    try:
        a = np.asarray(p)
    except Exception as e:
        raise InputError(f"{name} must be an array of points: {e}") from None
    if a.dtype.kind == "c" and a.ndim == 1:
        return np.ascontiguousarray(a, dtype=np.complex128)
    if a.dtype.kind in "biuf" and a.ndim == 2 and a.shape[1] == 2:
        a = np.asarray(a, dtype=np.float64)
        return np.ascontiguousarray(a[:, 0] + 1j * a[:, 1])
    raise InputError(
        f"{name} must be complex of shape (N,) or real of shape (N, 2); "
        f"got dtype {a.dtype} and shape {a.shape}"
    )


def integer(x: Any, name: str) -> int:
    """A Python int from an integral number (bools refused)."""
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)):
        raise InputError(f"{name} must be an integer, got {x!r}")
    return int(x)


def real(x: Any, name: str) -> float:
    """A Python float from a real number."""
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise InputError(f"{name} must be a real number, got {x!r}")
    return float(x)
