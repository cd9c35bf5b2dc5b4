"""Writers: they read the model and write files, and never change the model.

- :class:`VTKWriter` - one ``.vtu`` file of particles per snapshot (position, velocity, density,
  pressure, kind, group; written with meshio, read back by ``coastsph plot``) and a ``.pvd``
  series index that ParaView opens, rewritten after each snapshot so that an interrupted run
  still has a valid index.
- :class:`ImageWriter` - PNG images of the particles coloured by a field (pressure by default).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .particles import FLUID


def _atomic_write_text(path: Path, text: str) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


@dataclass
class VTKWriter:
    """Particle snapshots ``<prefix>_NNNNN.vtu`` plus ``<prefix>.pvd`` in ``folder``."""

    folder: Path
    prefix: str = "particles"
    entries: list = field(default_factory=list)

    def __post_init__(self):
        self.folder = Path(self.folder)

    def __call__(self, sim) -> None:
        self.write_particles(sim.model.particles, sim.model, sim.model.time)

    def write_particles(self, p, model, time: float) -> None:
        """One snapshot of particles ``p`` (the model's, or a saved copy) at ``time``."""
        import meshio
        from .eos import pressures
        k = len(self.entries)
        name = f"{self.prefix}_{k:05d}.vtu"
        n = len(p)
        pres = np.empty(n)
        pressures(p.rho, model.B, model.physics.rho0, model.physics.gamma, pres)
        pts = np.column_stack([p.x, np.zeros(n), p.z])
        data = {
            "velocity": np.column_stack([p.u, np.zeros(n), p.w]),
            "density": np.ascontiguousarray(p.rho),
            "pressure": pres,
            "kind": p.kind.astype(np.int32),
            "group": p.group.astype(np.int32),
        }
        tmp = self.folder / (name + ".tmp.vtu")
        meshio.write_points_cells(tmp, pts, [("vertex", np.arange(n).reshape(-1, 1))],
                                  point_data=data, binary=True)
        os.replace(tmp, self.folder / name)
        self.entries.append((time, name))
        self.write_index()

    def write_index(self) -> None:
        rows = "\n".join(f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>'
                         for t, f in self.entries)
        text = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" '
                'byte_order="LittleEndian">\n  <Collection>\n' + rows +
                '\n  </Collection>\n</VTKFile>\n')
        _atomic_write_text(self.folder / f"{self.prefix}.pvd", text)


def marker_size(ax, spacing: float, xrange: float, zrange: float) -> float:
    """Scatter marker area (pt^2) so that a particle covers about one spacing on the axes."""
    fig = ax.figure
    bbox = ax.get_position()
    w_pt = bbox.width * fig.get_figwidth() * 72.0
    h_pt = bbox.height * fig.get_figheight() * 72.0
    scale = min(w_pt / max(xrange, 1e-9), h_pt / max(zrange, 1e-9))
    return max(0.05, (0.9 * spacing * scale) ** 2)


FIELD_LABELS = {"pressure": "pressure (Pa)", "speed": "speed (m/s)", "u": "u (m/s)",
                "w": "w (m/s)", "density": "density (kg/m^3)"}


def particle_field(model, name: str) -> np.ndarray:
    """A per-particle field by name: pressure (Pa), speed, u, w (m/s), density (kg/m^3)."""
    p = model.particles
    return {"pressure": model.pressure, "speed": lambda: np.hypot(p.u, p.w), "u": lambda: p.u,
            "w": lambda: p.w, "density": lambda: p.rho}[name]()


def scatter_particles(ax, x, z, values, kind, spacing: float, vmax: float, xrange: float,
                      zrange: float, vmin: float = 0.0, cmap: str = "jet"):
    """Walls in grey, fluid coloured by ``values`` on [vmin, vmax]; markers sized so that a
    particle covers about one spacing of an axes spanning xrange x zrange.  Returns the mappable."""
    fl = kind == FLUID
    size = marker_size(ax, spacing, xrange, zrange)
    ax.scatter(x[~fl], z[~fl], s=size, c="0.55", marker="s", linewidths=0)
    return ax.scatter(x[fl], z[fl], s=size, c=values[fl], cmap=cmap, vmin=vmin, vmax=vmax,
                      linewidths=0)


def _limits(values, fl, field: str, vmax):
    if vmax is not None:
        return (0.0 if field in ("pressure", "speed") else -vmax), vmax
    v = values[fl] if fl.any() else np.zeros(1)
    if field == "density":
        return float(np.percentile(v, 1)), float(np.percentile(v, 99)) + 1e-9
    if field in ("u", "w"):
        a = max(float(np.percentile(np.abs(v), 99)), 1e-6)
        return -a, a
    return 0.0, max(float(np.percentile(v, 99)), 1e-6)


def plot_particles(ax, model, vmax: float | None = None, title: str | None = None,
                   field: str = "pressure"):
    """Scatter of the model's particles coloured by ``field``; walls in grey."""
    p = model.particles
    fl = p.kind == FLUID
    vals = particle_field(model, field)
    lo, hi = _limits(vals, fl, field, vmax)
    cmap = "RdBu_r" if field in ("u", "w") else "jet"
    sc = scatter_particles(ax, p.x, p.z, vals, p.kind, model.spacing, hi, float(np.ptp(p.x)),
                           float(np.ptp(p.z)), vmin=lo, cmap=cmap)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(title if title is not None else f"t = {model.time:.3f} s")
    return sc


@dataclass
class ImageWriter:
    """PNG ``<field>_t<time>.png`` of the particles coloured by a field (pressure by default)."""

    folder: Path
    colour_by: str = "pressure"
    vmax: float | None = None
    files: list = field(default_factory=list)

    def __call__(self, sim) -> None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        m = sim.model
        xr = float(np.ptp(m.particles.x)) or 1.0
        zr = float(np.ptp(m.particles.z)) or 1.0
        w = 10.0
        hgt = min(max(2.5, w * zr / xr + 1.2), 8.0)
        fig, ax = plt.subplots(figsize=(w, hgt), dpi=110)
        sc = plot_particles(ax, m, self.vmax, field=self.colour_by)
        fig.colorbar(sc, ax=ax, label=FIELD_LABELS[self.colour_by], shrink=0.8)
        fig.tight_layout()
        path = Path(self.folder) / f"{self.colour_by}_t{m.time:07.3f}.png"
        tmp = path.with_suffix(".tmp.png")
        fig.savefig(tmp)
        plt.close(fig)
        os.replace(tmp, path)
        self.files.append(path)
