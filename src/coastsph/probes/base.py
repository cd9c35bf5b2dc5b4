"""What every probe shares: the sampling context and the probe interface."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..kernels import wendland_alpha
from ..neighbours import sort_by_cell


def read_measurements(path, scale: float = 1.0, time_shift: float = 0.0) -> np.ndarray:
    """A probe's data file (two columns, time s and value; '#' comments) as (time + time_shift,
    value * scale) columns."""
    d = np.loadtxt(path, comments="#", ndmin=2)
    return np.column_stack([d[:, 0] + time_shift, d[:, 1] * scale])


@dataclass
class ProbeContext:
    """One sampling instant: the model's particles sorted by cell (a private copy, so probes
    never change the model) and their pressures, computed once and shared by all probes."""

    model: object
    geometry: object

    @cached_property
    def sorted(self) -> dict:
        m = self.model
        p = m.particles
        order, cs = sort_by_cell(p.x, p.z, m.grid)
        pres = m.pressure()
        d = {k: np.ascontiguousarray(v[order]) for k, v in
             (("x", p.x), ("z", p.z), ("u", p.u), ("w", p.w), ("rho", p.rho), ("mass", p.mass),
              ("kind", p.kind), ("group", p.group))}
        d["p"] = np.ascontiguousarray(pres[order])
        d["cell_start"] = cs
        return d

    @property
    def grid_args(self):
        g = self.model.grid
        return g.xmin, g.zmin, g.cell, g.ncx, g.ncz

    @property
    def h(self) -> float:
        return self.model.h

    @property
    def alpha(self) -> float:
        return wendland_alpha(self.model.h)

    def interpolate(self, px, pz) -> np.ndarray:
        """(n, 4): fluid volume fraction S and S-weighted sums of p, u, w at the points."""
        from .kernels import interpolate_fluid
        s = self.sorted
        return interpolate_fluid(np.ascontiguousarray(px, dtype=float),
                                 np.ascontiguousarray(pz, dtype=float), s["x"], s["z"], s["rho"],
                                 s["mass"], s["kind"], s["p"], s["u"], s["w"], s["cell_start"],
                                 *self.grid_args, self.h, self.alpha)


@dataclass
class Variable:
    name: str
    units: str
    description: str


@dataclass
class Probe:
    """A probe: ``family`` names its NetCDF dimension (probes of one type share it),
    ``variables`` what each sample holds, ``coords`` per-probe values stored as coordinates
    (e.g. its x).  ``sample(ctx)`` returns one float per variable."""

    config: object
    built: object
    family: str = "probe"
    variables: list = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.config.name

    @property
    def coords(self) -> dict:
        return {}

    def sample(self, ctx: ProbeContext) -> tuple:
        raise NotImplementedError

    def get_state(self) -> dict:
        """What a checkpoint must keep for this probe to continue exactly (JSON-able)."""
        return {}

    def set_state(self, st: dict) -> None:
        pass
