"""Writers: they read the model and write files, and never change the model.

- :class:`VTKWriter` - one ``.vtu`` file of particles per snapshot (position, velocity, density,
  pressure, kind, group) and a ``.pvd`` series index that ParaView opens, rewritten after each
  snapshot so that an interrupted run still has a valid index.
- :class:`PressureImageWriter` - PNG images of the particles coloured by pressure.
- :class:`SeriesCSVWriter` - a CSV of named scalar probes (e.g. the surge front) over time.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable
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
        from pyevtk.hl import pointsToVTK
        m = sim.model
        p = m.particles
        k = len(self.entries)
        stem = self.folder / f"{self.prefix}_{k:05d}"
        data = {
            "velocity": (np.ascontiguousarray(p.u), np.zeros(len(p)), np.ascontiguousarray(p.w)),
            "density": np.ascontiguousarray(p.rho),
            "pressure": np.ascontiguousarray(m.pressure()),
            "kind": p.kind.astype(np.int32),
            "group": p.group.astype(np.int32),
        }
        pointsToVTK(str(stem), np.ascontiguousarray(p.x), np.zeros(len(p)),
                    np.ascontiguousarray(p.z), data=data)
        self.entries.append((m.time, stem.name + ".vtu"))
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


def scatter_particles(ax, x, z, pres, kind, spacing: float, vmax: float, xrange: float,
                      zrange: float):
    """Walls in grey, fluid coloured by pressure (Pa) on [0, vmax]; markers sized so that a
    particle covers about one spacing of an axes spanning xrange x zrange.  Returns the mappable."""
    fl = kind == FLUID
    size = marker_size(ax, spacing, xrange, zrange)
    ax.scatter(x[~fl], z[~fl], s=size, c="0.55", marker="s", linewidths=0)
    return ax.scatter(x[fl], z[fl], s=size, c=pres[fl], cmap="jet", vmin=0.0, vmax=vmax,
                      linewidths=0)


def plot_particles(ax, model, vmax: float | None = None, title: str | None = None):
    """Scatter of the model's particles coloured by pressure (Pa); walls in grey."""
    p = model.particles
    fl = p.kind == FLUID
    pres = model.pressure()
    vmax = vmax if vmax is not None else max(float(np.percentile(pres[fl], 99)) if fl.any() else 1.0, 1.0)
    sc = scatter_particles(ax, p.x, p.z, pres, p.kind, model.spacing, vmax, float(np.ptp(p.x)),
                           float(np.ptp(p.z)))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(title if title is not None else f"t = {model.time:.3f} s")
    return sc


@dataclass
class PressureImageWriter:
    """PNG ``<prefix>_t<time>.png`` of particles coloured by pressure (Pa)."""

    folder: Path
    prefix: str = "pressure"
    vmax: float | None = None
    files: list = field(default_factory=list)

    def __call__(self, sim) -> None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        m = sim.model
        fig, ax = plt.subplots(figsize=(8, 4.5), dpi=110)
        sc = plot_particles(ax, m, self.vmax)
        fig.colorbar(sc, ax=ax, label="pressure (Pa)", shrink=0.8)
        fig.tight_layout()
        path = Path(self.folder) / f"{self.prefix}_t{m.time:07.3f}.png"
        fig.savefig(path)
        plt.close(fig)
        self.files.append(path)


@dataclass
class SeriesCSVWriter:
    """Samples named scalar functions of the model into a CSV (``time`` first, s); with
    ``path = None`` the samples are only kept in memory (``array()``)."""

    path: Path | None
    probes: dict[str, Callable]
    units: dict[str, str] = field(default_factory=dict)
    rows: list = field(default_factory=list)

    def __call__(self, sim) -> None:
        m = sim.model
        self.rows.append([m.time] + [float(f(m)) for f in self.probes.values()])
        self.flush()

    def flush(self) -> None:
        if self.path is None:
            return
        path = Path(self.path)
        tmp = path.with_suffix(".tmp")
        with open(tmp, "w", newline="") as fh:
            wr = csv.writer(fh)
            wr.writerow(["time_s"] + [f"{k}_{self.units.get(k, '')}".rstrip("_") for k in self.probes])
            for r in self.rows:
                wr.writerow([f"{v:.9g}" for v in r])
        os.replace(tmp, path)

    def array(self) -> np.ndarray:
        return np.asarray(self.rows, dtype=float)
