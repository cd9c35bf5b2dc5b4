"""Run-up gauge: the highest point the water reaches up a slope or a structure face.

Like DualSPHysics' maximum-elevation gauge restricted to the water touching the ground (and
like a laboratory run-up wire laid on the slope), it takes the fluid particles within
``layer`` spacings of the local ground (bed or structure) between x0 and x1, and reports the
highest of them: the elevation z of its top (its centre plus half a spacing, the surface a
particle represents, as for the lattice's still-water level), that height above the still-water
level (the run-up R) and its x.  One particle is enough, so a film thinner than one spacing is seen only as far as particles
reach; the 2 % exceedance run-up R2% of a sea state is taken from the series afterwards.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import model_validator

from ..config.fields import param
from ..sph.particles import FLUID
from .base import Probe, ProbeConfig, Summary, Variable


class RunupConfig(ProbeConfig):
    """Run-up (m) on the ground between x0 and x1: the highest fluid particle within ``layer``
    spacings of the bed or structure there."""

    type: Literal["runup"] = "runup"
    x0: float = param(..., "m", "seaward end of the stretch of slope the gauge watches")
    x1: float = param(..., "m", "landward end of that stretch, x1 > x0")
    layer: float = param(2.5, "spacings", "how close to the ground a particle must be to count "
                         "(in particle spacings)", gt=0, le=20)

    @model_validator(mode="after")
    def _order(self):
        if not self.x1 > self.x0:
            raise ValueError(f"x1 = {self.x1} must be larger than x0 = {self.x0}")
        return self

    def position(self):
        return 0.5 * (self.x0 + self.x1), None

    def advise(self, built, key):
        """The gauge takes the highest water within ``layer`` spacings of the ground: on a face
        steeper than that reach (a vertical wall) the water against the face is farther than
        that from the ground below it, and the gauge reads the water at its foot."""
        geo = built.geometry
        dx = built.case.spacing
        xs = np.linspace(self.x0, self.x1, max(3, int((self.x1 - self.x0) / (0.25 * dx)) + 1))
        gz = geo.ground(xs)
        step = np.abs(np.diff(gz)) / np.diff(xs)
        k = int(np.argmax(step)) if step.size else 0
        if step.size and step[k] > 2.0 * self.layer:       # steeper than the layer's reach
            return [f"{key} = [{self.x0}, {self.x1}] m ({self.name!r}, runup) covers a face "
                    f"rising {step[k]:.3g} m per m at x = {xs[k]:.4g} m (a vertical wall or nearly): "
                    f"the gauge takes water within layer = {self.layer:g} spacings of the "
                    f"ground, so there it reads the water at the face's foot; for the run-up on "
                    f"a vertical wall use a surface gauge half a spacing in front of it"]
        return []

    def check(self, case, key: str) -> None:
        L = case.flume.length
        if self.x0 < 0 or self.x1 > L:
            raise ValueError(f"{key} = [{self.x0}, {self.x1}] m ({self.name!r}) is outside the "
                             f"flume [0, {L}] m")


class RunupGauge(Probe):
    """Highest fluid particle within ``layer`` spacings of the ground between x0 and x1: the z
    of its top, that height above the still-water level (run-up) and its x; NaN while no water
    is there."""

    config_model = RunupConfig
    summaries = (Summary("max_runup_height", "m", "largest run-up above the still-water level "
                         "(run-up probes)"),)
    result_units = {"max": ("m", "largest run-up above still water"), "max_time": ("s", "at")}

    def __init__(self, config, built):
        self.level = built.case.water.level
        vs = [Variable("runup_z", "m", "elevation of the highest water touching the ground"),
              Variable("runup_x", "m", "x of that point")]
        if self.level is not None:
            vs.insert(0, Variable("runup", "m", f"run-up above the still-water level z = "
                                  f"{self.level} m"))
        super().__init__(config, built, "runup_gauge", vs)

    @property
    def coords(self):
        return {"x0": (self.config.x0, "m"), "x1": (self.config.x1, "m")}

    def sample(self, ctx):
        m = ctx.model
        p = m.particles
        c = self.config
        sel = (p.kind == FLUID) & (p.x >= c.x0) & (p.x <= c.x1)
        idx = np.nonzero(sel)[0]
        near = p.z[idx] - self.built.geometry.ground(p.x[idx]) < c.layer * m.spacing
        idx = idx[near]
        if idx.size == 0:
            vals = (math.nan, math.nan)
        else:
            k = idx[np.argmax(p.z[idx])]
            vals = (float(p.z[k]) + 0.5 * m.spacing, float(p.x[k]))
        if self.level is None:
            return vals
        return (vals[0] - self.level,) + vals

    @classmethod
    def summarize(cls, ds):
        if "runup" not in ds:
            return {}
        r = ds["runup"].values
        return {"max_runup_height": float(np.nanmax(r)) if np.isfinite(r).any() else math.nan}

    @classmethod
    def results(cls, ds, rec):
        """Per run-up gauge: the largest run-up above the still-water level and when."""
        from .gauges import _largest
        return _largest(ds, "runup", "runup_gauge")
