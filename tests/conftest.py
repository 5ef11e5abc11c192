"""Shared helpers for the test suite."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, settings

import swimrs

#: Hypothesis profiles of the fuzz suite (tests/test_fuzz.py, tests/test_extreme_ints.py), chosen
#: with ``SWIMRS_FUZZ_PROFILE``: "ci" (default; fixed seed, a quick run) or "thorough". Tests that
#: set their own ``max_examples`` keep it; the fuzz suite scales its counts from the profile's.
settings.register_profile(
    "ci",
    max_examples=10,
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=list(HealthCheck),
    phases=[Phase.explicit, Phase.generate],  # no shrinking: failures print as found
    print_blob=True,
)
settings.register_profile(
    "thorough",
    max_examples=400,
    deadline=None,
    suppress_health_check=list(HealthCheck),
    print_blob=True,
)
settings.load_profile(os.environ.get("SWIMRS_FUZZ_PROFILE", "ci"))
if os.environ.get("SWIMRS_FUZZ_EXAMPLES"):
    # the loaded profile with another base count (the README's reliability run uses 80)
    settings.register_profile(
        "custom", settings.default, max_examples=int(os.environ["SWIMRS_FUZZ_EXAMPLES"])
    )
    settings.load_profile("custom")


def ellipse(a: float, b: float, n: int, center: complex = 0.0) -> np.ndarray:
    """``n`` equispaced samples of the ellipse with semi-axes ``a`` (x), ``b`` (y)."""
    t = 2 * np.pi * np.arange(n) / n
    return a * np.cos(t) + 1j * b * np.sin(t) + center


def ellipse_added_mass(a: float, b: float, rho: float = 1.0) -> np.ndarray:
    """Closed-form added masses ``(m_x, m_y, m_theta)`` of an ellipse (Lamb, §72)."""
    return rho * np.pi * np.array([b * b, a * a, (a * a - b * b) ** 2 / 8])


def random_conformal(rng: np.random.Generator, m: int, t_max: float = 0.8) -> np.ndarray:
    """A random admissible ``s`` of the conformal family, T-norm at most ``t_max``."""
    c = rng.normal(size=m) + 1j * rng.normal(size=m)
    k = np.arange(1, m + 1)
    c *= t_max * rng.uniform(0.2, 1.0) / np.sum(k * np.abs(c))
    s = np.empty(2 * m)
    s[0::2], s[1::2] = c.real, c.imag
    return s


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture
def mason_burdick() -> swimrs.Swimmer:
    return swimrs.Swimmer(swimrs.RadialShape.mason_burdick(0.1), mass=1.0, fluid_density=1.0)
