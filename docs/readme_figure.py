"""Draw the README's figure, ``docs/_static/readme-flow.png``.

Run from the repository root: ``python docs/readme_figure.py``. The pressure and the streamlines
around a Mason–Burdick swimmer (eps = 0.2) a quarter of the way through a circular stroke in the
(s1, s2) plane, at zero impulse.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

import swimrs  # noqa: E402
from swimrs import gaits, plotting  # noqa: E402

OUT = Path(__file__).resolve().parent / "_static" / "readme-flow.png"


def main() -> None:
    sw = swimrs.Swimmer(swimrs.RadialShape.mason_burdick(eps=0.2), mass=1.0, fluid_density=1.0)
    gait = gaits.Circle(plane=(0, 1), radius=1.0, period=2 * np.pi, n_params=3)
    traj = sw.simulate(gait, t_end=2 * np.pi, t_eval=np.linspace(0, 2 * np.pi, 9))
    fig = plotting.plot_flow(sw, traj, traj.t[2], fluid="pressure")
    fig.savefig(OUT, dpi=80, bbox_inches="tight")


if __name__ == "__main__":
    main()
