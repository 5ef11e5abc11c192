"""swimrs: swimming by shape changes in an unbounded 2-D ideal fluid.

After Zoppello & Cardin [ZC], "Swim-like motion of bodies immersed in an ideal fluid". Heavy
numerics live in the Rust extension ``swimrs._core``; this package is the typed, documented API.
Sources are cited by the keys of the documentation's references page ([ZC], [MB], [Kress],
[HO], [HNW], ...), the paper's equations by label and number (its labels page).
"""

import sys as _sys

from . import gaits, geometry
from ._arrays import memory_budget, memory_report, output_limit, set_memory_budget, set_output_limit
from ._core import (
    InputError,
    IntegrationError,
    MemoryLimitError,
    ShapeError,
    SolverError,
    SwimrsError,
    __version__,
)
from .bodies import added_mass
from .chain import ChainShape, ChainSwimmer
from .model import Model, NoBoundaryError
from .shapes import ConformalShape, CurveShape, RadialShape, Shape, SwimrsWarning
from .swimmer import Swimmer
from .trajectory import Trajectory

# the geometry room's modules under their former top-level names
for _name in ("analysis", "gauge", "phases"):
    _sys.modules.setdefault(f"{__name__}.{_name}", getattr(geometry, _name))
analysis = geometry.analysis
gauge = geometry.gauge
phases = geometry.phases

__all__ = [
    "ConformalShape",
    "CurveShape",
    "InputError",
    "IntegrationError",
    "MemoryLimitError",
    "Model",
    "NoBoundaryError",
    "RadialShape",
    "Shape",
    "ShapeError",
    "SolverError",
    "Swimmer",
    "SwimrsError",
    "SwimrsWarning",
    "Trajectory",
    "__version__",
    "added_mass",
    "ChainShape",
    "ChainSwimmer",
    "gaits",
    "geometry",
    "memory_budget",
    "memory_report",
    "output_limit",
    "paper",
    "plotting",
    "set_memory_budget",
    "set_output_limit",
    "spatial",
]


#: Subpackages and modules loaded on first use (sympy: control, paper, report, printed;
#: matplotlib: plotting; hypothesis: testing); fluid, geometry (with phases, gauge, analysis)
#: and trajectory load with the swimmer.
LAZY = (
    "cli",
    "control",
    "design",
    "paper",
    "plotting",
    "printed",
    "report",
    "spatial",
    "testing",
)


def __getattr__(name: str) -> object:
    """The subpackages of :data:`LAZY`, imported on first use (PEP 562): after
    ``import swimrs``, ``swimrs.control`` and ``swimrs.design`` work without an import of
    their own."""
    if name in LAZY:
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'swimrs' has no attribute {name!r}")


def __dir__() -> list[str]:
    """The public names, the lazy subpackages among them (for tab completion)."""
    return sorted(set(__all__) | set(LAZY) | {"analysis", "fluid", "gauge", "phases"})
