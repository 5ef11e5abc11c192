"""The validation helpers of ``swimrs._arrays`` (private: the one validation policy every
public module uses)."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import _arrays


def test_integer_helper():
    assert _arrays.integer(np.int64(5), "k", 0, 5) == 5
    with pytest.raises(swimrs.InputError, match="k=6 must be between 0 and 5"):
        _arrays.integer(6, "k", 0, 5)
    with pytest.raises(swimrs.InputError, match="k=-1 must be >= 0"):
        _arrays.integer(-1, "k", 0)
    with pytest.raises(swimrs.InputError, match="k must be an integer, got 2.0"):
        _arrays.integer(2.0, "k", 0)


@pytest.mark.parametrize("big", [2**1100, -(2**1100)])
def test_an_int_beyond_float64_is_an_input_error(big):
    with pytest.raises(swimrs.InputError, match="beyond the float64 range"):
        swimrs.Swimmer(swimrs.ConformalShape(1), mass=big)
    with pytest.raises(swimrs.InputError, match="beyond the float64 range"):
        swimrs.gaits.Circle((0, 1), 0.1, big, 2)
