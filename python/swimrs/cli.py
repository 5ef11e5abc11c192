"""Command line: ``swimrs demo`` (the main job, from an embedded default configuration)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from . import __version__
from ._core import SwimrsError
from .shapes import RadialShape
from .swimmer import Swimmer

#: The embedded default of ``swimrs demo``: the Mason–Burdick swimmer of the paper.
DEMO_CONFIG = {
    "eps": 0.1,
    "mass": 1.0,
    "fluid_density": 1.0,
    "shapes": [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.5, -0.5, 1.0)],
}


def _matrix(name: str, a: np.ndarray) -> str:
    rows = [" ".join(f"{v: .6e}" for v in row) for row in np.atleast_2d(a)]
    pad = " " * (len(name) + 3)
    return f"{name} = " + f"\n{pad}".join(rows)


def demo(out: Sequence[str] | None = None) -> int:
    """Print the mass matrices and the local connection of the Mason–Burdick swimmer."""
    cfg = DEMO_CONFIG
    shape = RadialShape.mason_burdick(cfg["eps"])
    sw = Swimmer(shape, mass=cfg["mass"], fluid_density=cfg["fluid_density"])
    print(
        f"swimrs {__version__}: Mason-Burdick swimmer, eps={cfg['eps']}, M={cfg['mass']}, "
        f"rho={cfg['fluid_density']} (solver={sw.solver}, N={sw.n_boundary} boundary nodes)"
    )
    for s in cfg["shapes"]:
        mr, n, _ = sw.mass_matrices(s)
        a = sw.connection(s)
        print(f"\ns = {s}  (area {shape.area(s):.6f}, min F {shape.min_radius(s):.4f})")
        print(_matrix("M_r", mr))
        print(_matrix("N  ", n))
        print(_matrix("A  ", a))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swimrs`` command."""
    parser = argparse.ArgumentParser(prog="swimrs", description=__doc__)
    parser.add_argument("--version", action="version", version=f"swimrs {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("demo", help="mass matrices and connection of the Mason-Burdick swimmer")
    args = parser.parse_args(argv)
    try:
        if args.command == "demo":
            return demo()
    except SwimrsError as e:
        print(f"swimrs: error: {e}", file=sys.stderr)
        return 2
    return 1


if __name__ == "__main__":
    sys.exit(main())
