"""Writers: they read the model and write files, and never change the model.

- :class:`VTKWriter` - one ``.vtu`` file of particles per snapshot (position, velocity, density,
  pressure, kind, group; written with meshio, read back by ``coastsph plot``) and a ``.pvd``
  series index that ParaView opens, rewritten after each snapshot so that an interrupted run
  still has a valid index.
- :class:`ImageWriter` - PNG images of the particles coloured by a field (pressure by default),
  drawn by :func:`coastsph.output.plotting.save_particle_image`.

The drawing helpers (marker sizes, particle scatters, colour limits) live in
:mod:`coastsph.output.plotting`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np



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
        from ..sph.eos import pressures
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


@dataclass
class ImageWriter:
    """PNG ``<field>_t<time>.png`` of the particles coloured by a field (pressure by default)."""

    folder: Path
    colour_by: str = "pressure"
    vmax: float | None = None
    files: list = field(default_factory=list)

    def __call__(self, sim) -> None:
        from .plotting import save_particle_image
        m = sim.model
        path = Path(self.folder) / f"{self.colour_by}_t{m.time:07.3f}.png"
        save_particle_image(m, path, field=self.colour_by, vmax=self.vmax)
        self.files.append(path)
