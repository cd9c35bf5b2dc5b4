"""Every numerical and physical parameter of coastsph, with its unit and default, in one place.

Each field carries ``description`` (one line) and ``unit`` (SI); ``coastsph show`` and the README
table are generated from these models, so this file is the single source of truth.
Validation errors are turned into one-line messages naming the offending key by
:func:`coastsph.errors.format_validation_error`.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator


def _f(default, unit: str, description: str, **kw):
    return Field(default, description=description, json_schema_extra={"unit": unit}, **kw)


class StrictModel(BaseModel):
    """Base: unknown keys are errors; numbers must be finite."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_assignment=True)


class PhysicsParams(StrictModel):
    """The WCSPH-LES model of Mahmoudi et al. (2014); equation numbers are the paper's."""

    rho0: float = _f(1000.0, "kg/m^3", "reference density of water (Eq. 13)", gt=0)
    gravity: float = _f(9.81, "m/s^2", "gravitational acceleration, acting along -z", ge=0)
    gamma: float = _f(7.0, "-", "Tait exponent gamma (Eq. 13)", gt=1)
    sound_speed_factor: float = _f(
        16.0, "-", "k in c0 = k*sqrt(g*h0); k = 16 gives the paper's B = 256 g h0 rho0/gamma", gt=0)
    h_factor: float = _f(
        1.4, "-", "smoothing length h = h_factor * particle spacing; the paper uses 1.3, but with "
        "dynamic boundaries 1.3 lets the fluid row on a floor slide unstably in still water "
        "(tests/physics/test_still_water.py), so the default is 1.4 (DualSPHysics: 1.414)",
        gt=0.5, le=3.0)
    viscosity: Literal["laminar", "artificial"] = _f(
        "laminar", "-", "'laminar' = Lo & Shao (Eq. 6); 'artificial' = Monaghan (1992)")
    nu0: float = _f(1.0e-6, "m^2/s", "kinematic viscosity of water for the laminar term (Eq. 6)", ge=0)
    alpha_visc: float = _f(0.01, "-", "Monaghan artificial-viscosity coefficient alpha", ge=0)
    sps: bool = _f(True, "-", "sub-particle-scale (Smagorinsky) turbulence stress (Eq. 7-9)")
    sps_lagged: bool = _f(
        True, "-", "form the SPS stress from the velocity gradient of the previous force "
        "evaluation (one neighbour walk per evaluation, as DualSPHysics) instead of a fresh pass")
    cs_smagorinsky: float = _f(0.12, "-", "Smagorinsky constant Cs (Eq. 7)", ge=0)
    ci_blinn: float = _f(0.00066, "-", "isotropic SPS coefficient C_I of Blinn et al. (Eq. 7)", ge=0)
    xsph_eps: float = _f(0.5, "-", "XSPH coefficient epsilon (Eq. 11); 0 switches XSPH off", ge=0, le=1)
    density_filter: Literal["mls", "shepard", "none"] = _f(
        "mls", "-", "density filter: MLS (Dilts 1999), Shepard, or none")
    filter_every: int = _f(30, "steps", "apply the density filter every N steps (0 = never)", ge=0)
    boundary_layers: int = _f(3, "-", "number of staggered dynamic-boundary particle layers", ge=2, le=6)


class TimeParams(StrictModel):
    """Time stepping: Monaghan (1989) predictor-corrector, fixed or adaptive dt."""

    dt_mode: Literal["adaptive", "fixed"] = _f("adaptive", "-", "adaptive (CFL/force/viscous) or fixed dt")
    dt: float = _f(5.0e-5, "s", "time step when dt_mode = 'fixed' (the paper's 5e-5 s)", gt=0)
    cfl: float = _f(0.2, "-", "coefficient of the adaptive time-step conditions (Monaghan 1992)",
                    gt=0, le=1)
    dt_min: float = _f(1.0e-8, "s", "smallest allowed dt; a smaller one is reported as a blow-up", gt=0)


class DamBreakCase(StrictModel):
    """The paper's dam break (its Fig. 1): a water column against the left wall of a dry tank."""

    name: Literal["dambreak"] = "dambreak"
    tank_length: float = _f(4.0, "m", "inner length of the tank", gt=0)
    tank_height: float = _f(3.0, "m", "inner height of the tank walls", gt=0)
    column_width: float = _f(1.0, "m", "width of the water column against the left wall", gt=0)
    column_height: float = _f(2.0, "m", "height of the water column", gt=0)
    spacing: float = _f(0.02, "m", "initial particle spacing (dx = dz)", gt=0)
    end_time: float = _f(1.5, "s", "simulated time at which the run stops", gt=0)
    physics: PhysicsParams = Field(default_factory=PhysicsParams)
    time: TimeParams = Field(default_factory=TimeParams)
    output_every: float = _f(0.05, "s", "interval between VTK snapshots and front samples", gt=0)
    image_times: list[float] = _f([0.4, 0.8, 1.2], "s", "times of the PNG pressure snapshots")

    @model_validator(mode="after")
    def _check_geometry(self):
        if self.column_height > self.tank_height:
            raise ValueError(f"column_height = {self.column_height} m is taller than tank_height = "
                             f"{self.tank_height} m")
        if self.column_width >= self.tank_length:
            raise ValueError(f"column_width = {self.column_width} m does not fit tank_length = "
                             f"{self.tank_length} m")
        if self.spacing > min(self.column_width, self.column_height) / 4:
            raise ValueError(f"spacing = {self.spacing} m is too coarse: the column must be at least "
                             "4 particles wide and high")
        n_est = (self.column_width * self.column_height) / self.spacing ** 2
        if n_est > 2.0e7:
            raise ValueError(f"spacing = {self.spacing} m gives about {n_est:.3g} fluid particles "
                             "(more than 2e7)")
        return self


def sound_speed(phys: PhysicsParams, depth: float) -> float:
    """c0 = k sqrt(g h0) (m/s); with k = 16, B = c0^2 rho0 / gamma = 256 g h0 rho0 / gamma."""
    return phys.sound_speed_factor * math.sqrt(max(phys.gravity, 1e-12) * depth)


def parameter_table() -> str:
    """Markdown table of every case parameter: key, default, unit, meaning (for docs and CLI)."""
    def rows(model, prefix):
        out = []
        for name, f in model.model_fields.items():
            if name in ("physics", "time", "name"):
                continue
            unit = (f.json_schema_extra or {}).get("unit", "")
            d = f.default if f.default_factory is None else f.default_factory()
            out.append(f"| `{prefix}{name}` | {d} | {unit} | {f.description} |")
        return out
    lines = ["| key | default | unit | meaning |", "|---|---|---|---|"]
    lines += rows(DamBreakCase, "") + rows(PhysicsParams, "physics.") + rows(TimeParams, "time.")
    return "\n".join(lines)
