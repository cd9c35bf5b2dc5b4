"""Point probes: pressure and velocity, Shepard-normalised over fluid only (each a config model
and a probe class)."""

from __future__ import annotations

import math
from typing import Literal

from ..config import param
from .base import AtPointConfig, Probe, Variable

DRY = 0.1  # below this fluid volume fraction a point counts as dry


class PressureConfig(AtPointConfig):
    """Pressure (Pa) at a point, Shepard-normalised kernel interpolation over fluid only."""

    type: Literal["pressure"] = "pressure"
    x: float = param(..., "m", "x of the point")
    z: float = param(..., "m", "z of the point")


class VelocityConfig(AtPointConfig):
    """Velocity (u, w) (m/s) at a point, Shepard-normalised over fluid only."""

    type: Literal["velocity"] = "velocity"
    x: float = param(..., "m", "x of the point")
    z: float = param(..., "m", "z of the point")


class PressureProbe(Probe):
    """p = sum_b V_b W p_b / sum_b V_b W over fluid; 0 Pa (gauge) where dry (fraction < 0.1)."""

    config_model = PressureConfig

    def __init__(self, config, built):
        super().__init__(config, built, "pressure_probe",
                         [Variable("pressure", "Pa", "gauge pressure, Shepard-interpolated over "
                                   "fluid (0 where dry)")])

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "z": (self.config.z, "m")}

    def sample(self, ctx):
        s = ctx.interpolate([self.config.x], [self.config.z])[0]
        return (float(s[1] / s[0]) if s[0] >= DRY else 0.0,)


class VelocityProbe(Probe):
    """(u, w) = sum_b V_b W v_b / sum_b V_b W over fluid; NaN where dry (fraction < 0.1)."""

    config_model = VelocityConfig

    def __init__(self, config, built):
        super().__init__(config, built, "velocity_probe",
                         [Variable("u", "m/s", "horizontal velocity (NaN where dry)"),
                          Variable("w", "m/s", "vertical velocity (NaN where dry)")])

    @property
    def coords(self):
        return {"x": (self.config.x, "m"), "z": (self.config.z, "m")}

    def sample(self, ctx):
        s = ctx.interpolate([self.config.x], [self.config.z])[0]
        if s[0] < DRY:
            return (math.nan, math.nan)
        return (float(s[2] / s[0]), float(s[3] / s[0]))
