"""Figure of the near-bed instability at the Li et al. (2004) sea wall's toe (li_2004.md).

Usage: python studies/li_toe_figure.py RUN_DIR OUT.png — reads RUN_DIR/vtk frames at
t = 15.0, 15.3, 15.6 and 16.0 s and plots the fluid near the toe coloured by density.

Page: the toe figure of docs/validation/li_2004.md.
Regenerate (from the project root): ``python studies/li_toe_figure.py RUN_DIR OUT.png``.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import meshio
import numpy as np

from coastsph.sph.particles import FLUID
from coastsph.output.plotting import save_report_figure

run, out = Path(sys.argv[1]), Path(sys.argv[2])
times = [15.0, 15.3, 15.6, 16.0]
fig, axes = plt.subplots(len(times), 1, figsize=(8, 1.9 * len(times) + 0.4), dpi=90, sharex=True)
for ax, t in zip(axes, times):
    m = meshio.read(run / "vtk" / f"particles_{int(round(t / 0.1)):05d}.vtu")
    x, z = m.points[:, 0], m.points[:, 2]
    rho, kind = m.point_data["density"], m.point_data["kind"]
    u = m.point_data["velocity"]
    view = (x > 3.9) & (x < 4.7) & (z < 0.25)
    fl = view & (kind == FLUID)
    sc = ax.scatter(x[fl], z[fl], c=rho[fl], s=4, cmap="coolwarm", vmin=900, vmax=1100)
    ax.scatter(x[view & (kind != FLUID)], z[view & (kind != FLUID)], c="0.4", s=3)
    speed = np.hypot(u[fl, 0], u[fl, 2])
    ax.set_title(f"t = {t:.1f} s: fluid density {rho[fl].min():.0f}-{rho[fl].max():.0f} kg/m^3, "
                 f"fastest {speed.max():.1f} m/s", fontsize=8)
    ax.set_aspect("equal")
    ax.set_ylabel("z (m)", fontsize=8)
axes[-1].set_xlabel("x (m); the toe is at x = 4.4 m", fontsize=8)
fig.colorbar(sc, ax=axes, shrink=0.6, label="density (kg/m^3)")
save_report_figure(fig, out, bbox_inches="tight")
