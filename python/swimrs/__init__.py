"""swimrs: swimming by shape changes in an unbounded 2-D ideal fluid.

After Zoppello & Cardin, "Swim-like motion of bodies immersed in an ideal fluid". Heavy numerics
live in the Rust extension ``swimrs._core``; this package is the typed, documented API.
"""

from ._core import (
    InputError,
    IntegrationError,
    ShapeError,
    SolverError,
    SwimrsError,
    __version__,
)
from .shapes import ConformalShape, CurveShape, RadialShape, Shape
from .swimmer import Swimmer, added_mass

__all__ = [
    "ConformalShape",
    "CurveShape",
    "InputError",
    "IntegrationError",
    "RadialShape",
    "Shape",
    "ShapeError",
    "SolverError",
    "Swimmer",
    "SwimrsError",
    "__version__",
    "added_mass",
]
