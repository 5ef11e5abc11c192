"""Input coercion shared by the public API: every bad input becomes a swimrs ``InputError``.

Numbers that reach a size, an index or an allocation are range-checked here, in Python, before
they reach the core (which takes 64-bit integers: a larger Python int would raise a bare
``OverflowError``). Outputs whose size follows from the arguments are counted before they are
allocated and refused above the output limit (:func:`set_output_limit`).
"""

from __future__ import annotations

import math
import os
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._core import InputError as InputError

#: Bounds of positive physical scales (masses, densities, amplitudes, times, periods, radii):
#: products and squares of a few of them stay normal, finite float64 numbers. The core's table
#: (``_core.LIMITS``), which its own checks of the mass and the density use too.
TINY = float(_core.LIMITS["min_scale"])
HUGE = float(_core.LIMITS["max_scale"])
#: Admissible fixed node counts of every boundary discretisation (``n_boundary``,
#: ``max_boundary``; the core rounds them up to a multiple of 8): the core's one rule.
BOUNDARY_NODES = (
    int(_core.LIMITS["min_boundary_nodes"]),
    int(_core.LIMITS["max_boundary_nodes"]),
)

_GIB = float(2**30)

# a process forked from this one (a ``fork`` multiprocessing worker) gets a thread pool of its
# own: the copy of the parent's has no threads
os.register_at_fork(after_in_child=_core.after_fork)


def numeric(x: Any, name: str) -> NDArray[Any]:
    try:
        a = np.asarray(x)
    except Exception as e:  # ragged lists and the like
        raise InputError(f"{name} must be an array of numbers: {e}") from None
    if a.dtype == object or a.dtype.kind not in "biuf":
        raise InputError(f"{name} must be real numbers, got an array of dtype {a.dtype}")
    return a


def real_array(x: Any, name: str, ndims: tuple[int, ...]) -> NDArray[np.float64]:
    """``x`` as a C-contiguous float64 array with one of the allowed numbers of dimensions."""
    a = numeric(x, name)
    if a.ndim not in ndims:
        allowed = " or ".join(str(d) for d in ndims)
        raise InputError(f"{name} must have {allowed} dimension(s), got shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def finite(a: NDArray[Any], name: str) -> NDArray[Any]:
    """``a`` itself when every entry is finite."""
    bad = np.flatnonzero(~np.isfinite(a))
    if len(bad):
        v = fmt(float(a.flat[bad[0]]))
        raise InputError(f"{name} must be finite, but entry {bad[0]} is {v}")
    return a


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


def fmt(x: float) -> str:
    """A short, exact rendering of a number for messages (``NaN``, ``inf``, ``1e+300``)."""
    if isinstance(x, float) and math.isnan(x):
        return "NaN"
    # float() first: NumPy 2 writes a numpy scalar as ``np.float64(0.5)``
    return repr(float(x)) if isinstance(x, (float, np.floating)) else str(x)


def _bound(x: float) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def _range(low: Any, high: Any, open_low: bool, open_high: bool = False) -> str:
    if low is not None and high is not None:
        if open_low or open_high:
            left, right = "(["[not open_low], ")]"[not open_high]
            return f"in {left}{_bound(low)}, {_bound(high)}{right}"
        return f"between {_bound(low)} and {_bound(high)}"
    if low is not None:
        return f"{'>' if open_low else '>='} {_bound(low)}"
    return f"{'<' if open_high else '<='} {_bound(high)}"


def integer(x: Any, name: str, low: int | None = None, high: int | None = None) -> int:
    """A Python int from an integral number (bools refused), in ``[low, high]`` when given."""
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)):
        raise InputError(f"{name} must be an integer, got {describe(x)}")
    v = int(x)
    if (low is not None and v < low) or (high is not None and v > high):
        raise InputError(f"{name}={v} must be {_range(low, high, False)}")
    return v


def real(
    x: Any,
    name: str,
    low: float | None = None,
    high: float | None = None,
    open_low: bool = False,
    open_high: bool = False,
) -> float:
    """A Python float from a real number; with a bound, also finite and in ``[low, high]``
    (``(low, ...`` with ``open_low``, ``..., high)`` with ``open_high``)."""
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise InputError(f"{name} must be a real number, got {describe(x)}")
    try:
        v = float(x)
    except OverflowError:  # an int beyond the float64 range
        raise InputError(
            f"{name}={describe(x)} is beyond the float64 range (about 1.8e308)"
        ) from None
    if low is None and high is None:
        return v
    below = low is not None and (v <= low if open_low else v < low)
    above = high is not None and (v >= high if open_high else v > high)
    if not math.isfinite(v) or below or above:
        bounds = _range(low, high, open_low, open_high)
        raise InputError(f"{name}={fmt(v)} must be finite and {bounds}")
    return v


def scale(x: Any, name: str, zero: bool = False, low: float = TINY, high: float = HUGE) -> float:
    """A positive physical scale (mass, density, amplitude) in ``[low, high]`` (by default
    ``[TINY, HUGE]``), or 0 when ``zero`` is allowed."""
    v = real(x, name)
    if (zero and v == 0) or low <= v <= high:
        return v
    either = "0 or " if zero else ""
    raise InputError(f"{name}={fmt(v)} must be {either}finite and {_range(low, high, False)}")


@overload
def boolean(x: Any, name: str) -> bool: ...
@overload
def boolean(x: Any, name: str, allow_none: Literal[False]) -> bool: ...
@overload
def boolean(x: Any, name: str, allow_none: bool) -> bool | None: ...
def boolean(x: Any, name: str, allow_none: bool = False) -> bool | None:
    """``True`` or ``False`` (NumPy bools too; ``None`` when allowed); anything else, even a
    truthy string such as ``"no"``, is refused."""
    if x is None and allow_none:
        return None
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    allowed = "True, False or None" if allow_none else "True or False"
    raise InputError(f"{name} must be {allowed}, got {describe(x)}")


def output_limit() -> int:
    """The largest output, in bytes, that one call may allocate (default 8 GiB); requests
    above it raise :class:`swimrs.InputError` before any work or allocation.

    Example
    -------
    >>> import swimrs
    >>> swimrs.output_limit() // 2**30  # GiB
    8
    """
    return int(_core.output_limit())


def set_output_limit(nbytes: int) -> None:
    """Set the largest output, in bytes, that one call may allocate (1 MiB to 2**63 - 1).

    Example
    -------
    >>> import swimrs
    >>> old = swimrs.output_limit()
    >>> swimrs.set_output_limit(2**20)
    >>> swimrs.output_limit()
    1048576
    >>> swimrs.set_output_limit(old)
    """
    _core.set_output_limit(integer(nbytes, "nbytes", 2**20, 2**63 - 1))


def memory_budget() -> int:
    """The solvers' memory budget in bytes: the working memory (kernels, systems and LU
    factors on ``N`` boundary nodes) that the solves running at one time may reserve; a solve
    above it raises :class:`swimrs.MemoryLimitError` before it allocates. The default is half
    the physical memory; under an address-space limit (``ulimit -v``) at most half of the
    address space left is used, whatever the budget (:func:`memory_report` says which applies).

    Example
    -------
    >>> import swimrs
    >>> swimrs.memory_budget() >= 2**20
    True
    """
    return int(_core.memory_budget()["budget"])


def set_memory_budget(nbytes: int | None) -> None:
    """Set the solvers' memory budget in bytes (``2**20`` to ``2**63 - 1``); ``None`` restores
    the default (half the physical memory).

    Example
    -------
    >>> import swimrs
    >>> swimrs.set_memory_budget(2**30)
    >>> swimrs.memory_budget()
    1073741824
    >>> swimrs.set_memory_budget(None)
    """
    _core.set_memory_budget(None if nbytes is None else integer(nbytes, "nbytes", 2**20, 2**63 - 1))


def memory_report() -> dict[str, int | str]:
    """The memory budget in force and why: ``budget`` (the user's or the default), ``default``,
    ``effective`` (what solves may reserve now: the budget, or half the address space left under
    ``RLIMIT_AS`` when that is smaller), ``reason``, and ``in_use`` (bytes reserved by the solves
    running now), all in bytes.

    Example
    -------
    >>> import swimrs
    >>> r = swimrs.memory_report()
    >>> r["effective"] <= r["budget"], r["in_use"]
    (True, 0)
    """
    d = _core.memory_budget()
    return {k: (v if isinstance(v, str) else int(v)) for k, v in d.items()}


def check_output(values: float, what: str, itemsize: int = 8) -> None:
    """Refuse an output of ``values`` items of ``itemsize`` bytes (float64 by default) above the
    output limit; ``what`` says what it is (``"1e+11 output times x 10 values"``)."""
    need, limit = float(values) * itemsize, output_limit()
    if not need <= limit:
        raise InputError(
            f"{what} would need {need / _GIB:.3g} GiB, above the output limit of "
            f"{limit / _GIB:.3g} GiB (swimrs.set_output_limit)"
        )


def describe(x: Any, limit: int = 60) -> str:
    """``repr(x)`` for messages, cut to ``limit`` characters (an array can print pages)."""
    r = fmt(x) if isinstance(x, float) else repr(x)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def bounded(a: NDArray[Any], name: str, bound: float = HUGE) -> NDArray[Any]:
    """``a`` itself when every entry is finite and at most ``bound`` in magnitude (so that
    products of a few entries stay finite)."""
    bad = np.flatnonzero(~(np.abs(a) <= bound))
    if len(bad):
        v = fmt(float(a.flat[bad[0]]))
        raise InputError(f"{name} must be finite and within +-{bound:g}, but entry {bad[0]} is {v}")
    return a


def vectors(x: Any, name: str, size: int = 3, min_ndim: int = 1) -> NDArray[np.float64]:
    """Real vectors of ``size`` entries on the last axis (``(..., size)``, at least
    ``min_ndim`` dimensions), finite and bounded by :data:`HUGE`."""
    a = numeric(x, name)
    if a.ndim < min_ndim or a.shape[-1:] != (size,):
        raise InputError(f"{name} must have shape (..., {size}), got shape {a.shape}")
    return bounded(np.asarray(a, dtype=np.float64), name)


def model(x: Any, name: str = "model") -> Any:
    """``x`` itself when it is a swimmer model (a :class:`swimrs.Model`: a
    :class:`swimrs.Swimmer` or a :class:`swimrs.paper.ClosedFormModel`)."""
    # the base class is above this floor: a model is what has the methods of its contract
    if not all(callable(getattr(x, m, None)) for m in ("control_core", "connection", "simulate")):
        raise InputError(f"{name} must be a Swimmer or a paper.ClosedFormModel, got {describe(x)}")
    return x


def choice(x: Any, name: str, options: tuple[str, ...]) -> str:
    """``x`` itself when it is one of the strings ``options``."""
    if not isinstance(x, str) or x not in options:
        raise InputError(f"{name}={describe(x)} must be one of {options}")
    return x


def point(p: Any, name: str) -> complex:
    """A point given as a complex number or an ``(x, y)`` pair, finite (``|p| <= 1e100``)."""
    v = np.asarray(p)
    if v.shape == (2,) and np.isrealobj(v):
        z = complex(float(v[0]), float(v[1]))
    elif v.shape == ():
        try:
            z = complex(v.item())
        except (TypeError, ValueError):
            raise InputError(f"{name} must be a complex number or (x, y), got {p!r}") from None
    else:
        raise InputError(f"{name} must be a complex number or (x, y), got {p!r}")
    if not (np.isfinite(z.real) and np.isfinite(z.imag) and abs(z) <= 1e100):
        raise InputError(f"{name}={p!r} must be finite (|{name}| <= 1e100)")
    return z
