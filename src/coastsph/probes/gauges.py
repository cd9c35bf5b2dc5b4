"""Free-surface, inundation and front gauges (each a config model and a probe class)."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ..config import param
from ..particles import FLUID
from .base import AtXConfig, Probe, ProbeConfig, ProbeContext, Summary, Variable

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


class SurfaceConfig(AtXConfig):
    """Free-surface elevation z (m) at x: the highest z where the kernel-interpolated fluid
    volume fraction sum_b V_b W reaches 0.5 (as DualSPHysics' surface gauges)."""

    type: Literal["surface"] = "surface"
    x: float = param(..., "m", "x of the gauge")


class InundationConfig(AtXConfig):
    """Water depth (m) above the local ground (bed or structure) at x; 0 when dry."""

    type: Literal["inundation"] = "inundation"
    x: float = param(..., "m", "x of the gauge")


class FrontConfig(ProbeConfig):
    """Largest x (m) of water within 2.5 spacings of the ground (a dam-break surge front)."""

    type: Literal["front"] = "front"


class SurfaceGauge(Probe):
    """Free-surface elevation at x (see :func:`surface_elevation`)."""

    config_model = SurfaceConfig
    summaries = (Summary("max_elevation", "m", "largest surface elevation (above the still-water "
                         "level where there is one)", "gauge"),
                 Summary("Hm0", "m", "spectral significant wave height of the surface elevation",
                         "gauge"))

    data_variable = "eta"     # measurements are elevations above the still-water level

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

    @classmethod
    def summarize(cls, ds):
        if "elevation" not in ds:
            return {}
        from ..waves import spectrum
        t = ds.time.values
        ev = "eta" if "eta" in ds else "elevation"
        top, hm0 = {}, {}
        for j, g in enumerate(ds["surface_gauge"].values):
            e = ds[ev].values[:, j]
            top[str(g)] = float(np.nanmax(e))
            hm0[str(g)] = spectrum(t, e).Hm0 if t.size > 8 else math.nan
        return {"max_elevation": top, "Hm0": hm0}


class InundationGauge(Probe):
    """Water depth above the local ground (bed or structure) at x; 0 when dry."""

    config_model = InundationConfig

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

    config_model = FrontConfig
    summaries = (Summary("max_runup", "m", "largest front position (front probes)"),)

    def __init__(self, config, built):
        super().__init__(config, built, "front_gauge",
                         [Variable("front", "m", "largest x of water within 2.5 spacings of the ground")])

    def sample(self, ctx):
        m = ctx.model
        p = m.particles
        fl = p.kind == FLUID
        near = fl & (p.z - self.built.geometry.ground(p.x) < 2.5 * m.spacing)
        return (float(p.x[near].max()) if near.any() else float("nan"),)

    @classmethod
    def summarize(cls, ds):
        return {"max_runup": float(np.nanmax(ds["front"].values))} if "front" in ds else {}
