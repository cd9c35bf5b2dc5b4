"""Free-surface, inundation and front gauges."""

from __future__ import annotations

import numpy as np

from ..particles import FLUID
from .base import Probe, ProbeContext, Variable

THRESHOLD = 0.5  # fluid volume fraction that marks the free surface


def surface_elevation(ctx: ProbeContext, x: float, z_ground: float, z_top: float) -> float:
    """Highest z in [z_ground, z_top] at which the fluid volume fraction sum_b V_b W reaches
    0.5, interpolated linearly between samples spaced spacing/4 (DualSPHysics' surface-gauge
    method); ``z_ground`` where no water is found (dry)."""
    dz = 0.25 * ctx.model.spacing
    zs = np.arange(z_ground, z_top + dz, dz)
    c = ctx.interpolate(np.full(zs.shape, x), zs)[:, 0]
    wet = np.nonzero(c >= THRESHOLD)[0]
    if wet.size == 0:
        return float(z_ground)
    k = int(wet[-1])
    if k + 1 >= zs.size:
        return float(zs[k])
    return float(zs[k] + (c[k] - THRESHOLD) / (c[k] - c[k + 1]) * dz)


class SurfaceGauge(Probe):
    """Free-surface elevation at x (see :func:`surface_elevation`)."""

    def __init__(self, config, built):
        level = built.case.water.level
        vs = [Variable("elevation", "m", "z of the free surface (ground level where dry)")]
        if level is not None:
            vs.append(Variable("eta", "m", f"surface elevation above the still-water level z = {level} m"))
        super().__init__(config, built, "surface_gauge", vs)
        self.ground = float(built.geometry.ground(config.x))
        self.level = level

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "ground_z": (self.ground, "m")}

    def sample(self, ctx):
        e = surface_elevation(ctx, self.config.x, self.ground, self.built.case.flume.height)
        return (e,) if self.level is None else (e, e - self.level)


class InundationGauge(Probe):
    """Water depth above the local ground (bed or structure) at x; 0 when dry."""

    def __init__(self, config, built):
        super().__init__(config, built, "inundation_gauge",
                         [Variable("depth", "m", "water depth above the local ground (0 when dry)")])
        self.ground = float(built.geometry.ground(config.x))

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "ground_z": (self.ground, "m")}

    def sample(self, ctx):
        e = surface_elevation(ctx, self.config.x, self.ground, self.built.case.flume.height)
        return (max(e - self.ground, 0.0),)


class FrontGauge(Probe):
    """Largest x of fluid within 2.5 spacings of the local ground (the surge front)."""

    def __init__(self, config, built):
        super().__init__(config, built, "front_gauge",
                         [Variable("front", "m", "largest x of water within 2.5 spacings of the ground")])

    def sample(self, ctx):
        m = ctx.model
        p = m.particles
        fl = p.kind == FLUID
        near = fl & (p.z - self.built.geometry.ground(p.x) < 2.5 * m.spacing)
        return (float(p.x[near].max()) if near.any() else float("nan"),)
