"""The SPH core's settings: the model's physics (``[physics]``) and its time stepping (``[time]``),
every parameter with its unit, default and description.

They are the part of a case that :class:`coastsph.sph.model.Model` reads; the rest of the case
schema (flume, water, wave maker, probes, outputs) is in :mod:`coastsph.case.schema`, which
includes these two as ``Case.physics`` and ``Case.time``.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import model_validator

from ..config.fields import StrictModel, param
from .presets import DEFAULT as DEFAULT_PRESET
from .presets import PRESETS, fill

_f = param  # the field helper (coastsph.config.fields.param) under its short local name


class PhysicsParams(StrictModel):
    """The WCSPH-LES model of Mahmoudi et al. (2014) and what coastsph adds to it; equation
    numbers are the paper's.  The defaults are the ``"coastal"`` preset; ``preset = "paper"``
    gives the paper's own set (:mod:`coastsph.sph.presets`)."""

    preset: Literal[tuple(PRESETS)] = _f(
        DEFAULT_PRESET, "-", "numerical set the other keys default to (coastsph.sph.presets): "
        "'coastal' (these defaults: mDBC walls, density diffusion 0.1, Fickian shifting in "
        "continuity, h = 2 spacings, adaptive dt, the exact solitary paddle) or 'paper' "
        "(Mahmoudi et al.: h = 1.3 spacings, dynamic boundaries, MLS every 30 steps, XSPH 0.5, "
        "fixed dt = 5e-5 s, Eq. 17-18 paddle); a key given in the case overrides its preset")

    @model_validator(mode="before")
    @classmethod
    def _preset(cls, data):
        if isinstance(data, dict) and data.get("preset", DEFAULT_PRESET) in PRESETS:
            return fill(data, "physics", data.get("preset", DEFAULT_PRESET))
        return data

    rho0: float = _f(1000.0, "kg/m^3", "reference density of water (Eq. 13)", gt=0)
    gravity: float = _f(9.81, "m/s^2", "gravitational acceleration, acting along -z", ge=0)
    gamma: float = _f(7.0, "-", "Tait exponent gamma (Eq. 13)", gt=1)
    sound_speed_factor: float = _f(
        16.0, "-", "k in c0 = k*sqrt(g*h0); k = 16 gives the paper's B = 256 g h0 rho0/gamma", gt=0)
    h_factor: float = _f(
        2.0, "-", "smoothing length h = h_factor * particle spacing; the paper uses 1.3 (which lets "
        "the fluid row on a floor slide in still water); 2.0 keeps the height of solitary and "
        "regular waves over 40 depths where 1.3-1.4 lose a third of it (docs/validation/"
        "fidelity.md)", gt=0.5, le=3.0)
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
    xsph_eps: float = _f(
        0.0, "-", "XSPH coefficient epsilon (Eq. 11; the paper's 0.5); 0 switches XSPH off, the "
        "coastal preset: continuity does not see the XSPH velocity, so over a long record the "
        "particles drift from the density they carry (docs/validation/packing.md)", ge=0, le=1)
    density_filter: Literal["mls", "shepard", "none"] = _f(
        "none", "-", "density filter: MLS (Dilts 1999, the paper's), Shepard, or none (the "
        "coastal preset, whose density diffusion takes the filter's place)")
    density_diffusion: float = _f(
        0.1, "-", "delta of the density diffusion term (Molteni & Colagrossi 2009, Fourtakas et al. "
        "2019 hydrostatic form; 0.1 as DualSPHysics); 0 = off, the paper's model", ge=0, le=1)
    artificial_pressure: float = _f(
        0.0, "-", "epsilon of Monaghan's (2000) artificial pressure against the tensile "
        "instability (particles clumping where the pressure is negative; 0.2 recommended); "
        "0 = off, the paper's model", ge=0, le=1)
    boundary: Literal["dbc", "mdbc"] = _f(
        "mdbc", "-", "solid walls: 'dbc' dynamic boundary particles (Crespo et al. 2007, the "
        "paper's; density by continuity) or 'mdbc' (English et al. 2022: density extrapolated "
        "from the fluid at ghost nodes mirrored across the wall, coastsph.sph.mdbc)")
    boundary_layout: Literal["layers", "stairs"] = _f(
        "layers", "-", "the outline the wall particles follow: 'layers' the true surfaces "
        "(slopes too), in rows from dx/2 behind them, staggered; 'stairs' the surfaces rounded "
        "to the fluid's lattice (the lattice cells whose centres are wet), so that on a slope "
        "fluid and wall rows match as on a flat bed: in still water on a 1:2 face the current "
        "the 'layers' outline drives up the face is 0.19 m/s, on stairs 0.01 m/s "
        "(docs/validation/walls.md)")
    wall_slip: Literal["no-slip", "free-slip", "wall"] = _f(
        "no-slip", "-", "mDBC wall velocity in the viscous terms: 'no-slip' (2 u_wall - "
        "u_ghost) or 'free-slip' (the ghost velocity mirrored in the wall; continuity sees that "
        "mirrored velocity in both), or 'wall': the wall's own velocity in every term, as "
        "DualSPHysics 5.0")
    wall_pressure: Literal["carried", "extrapolated"] = _f(
        "carried", "-", "mDBC wall density: 'carried' each fluid neighbour's pressure carried to "
        "the wall particle along gravity less the wall's acceleration (Adami et al. 2012), in "
        "every wall particle that sees fluid; 'extrapolated' the first-order value at the ghost "
        "node extrapolated by its density gradient, Shepard or rho0 where that is not possible "
        "(English et al. 2022, as coastsph was before; docs/validation/walls.md)")
    wall_continuity: Literal["mirrored", "wall"] = _f(
        "wall", "-", "mDBC: the wall velocity continuity sees: 'wall' the wall's own (zero, or "
        "the paddle's), so that the fluid's density keeps following the kernel sum of its "
        "positions, wall particles included (docs/validation/packing.md), as DualSPHysics; in "
        "the still tank over 4 s the water then drifts 0.008 m/s against 0.052 m/s with "
        "'mirrored', the ghost velocity mirrored in the wall (the flow continued into the wall "
        "without divergence; docs/validation/walls.md); the viscous terms keep "
        "physics.wall_slip's")
    wall_riemann: bool = _f(
        True, "-", "mDBC, carried pressure: each fluid neighbour moving at the wall at normal "
        "speed v_n (away from it: v_n < 0) is carried with p + rho c0 v_n, the pressure of the "
        "linearised solid-wall Riemann problem, so that the wall pushes back on water running "
        "at it before it reaches the surface; at rest nothing changes (Buchner: P1 peak 0.67 "
        "against 0.69 rho g H measured, 0.91 without; docs/validation/walls.md section 8)")
    no_penetration: bool = _f(
        True, "-", "mDBC only: after each step a fluid particle closer than dx/4 to a wall "
        "surface loses its velocity into the wall, relative to the wall's (an inelastic "
        "contact; its position is never changed: coastsph.sph.nopenetration); the number of "
        "corrections is in the run summary")
    shifting: Literal["none", "fickian"] = _f(
        "fickian", "-", "particle shifting at the end of each step (coastsph.sph.shifting): "
        "'fickian' (Lind et al. 2012, D = A h |u| dt as Skillen et al. 2013, tangential only in "
        "the free-surface region); 'none' = off, the paper's model")
    shifting_continuity: bool = _f(
        True, "-", "add to each particle's density what continuity would for the shifts "
        "(coastsph.sph.xsph_density), so that it keeps following the kernel sum of the shifted "
        "positions; false: the fields are not corrected for the shift, as DualSPHysics")
    shifting_coefficient: float = _f(2.0, "-", "A of the shifting coefficient D = A h |u| dt",
                                     gt=0, le=10)
    shifting_surface: float = _f(
        1.5, "-", "position divergence below which a particle is at the free surface and is "
        "shifted along it only (2 inside the fluid in 2-D)", gt=0, lt=2)
    filter_every: int = _f(30, "steps", "apply the density filter every N steps (0 = never)", ge=0)
    filter_interval: float | None = _f(
        None, "s", "apply the density filter every this many seconds of simulated time instead "
        "of every filter_every steps, so that a change of spacing or h_factor (which changes dt) "
        "does not change how often it acts; unset: filter_every", gt=0)
    boundary_layers: int | None = _f(
        None, "-", "number of staggered dynamic-boundary particle layers; unset: enough for the "
        "kernel support of the fluid next to a wall, max(3, ceil(2 h_factor - 1))", ge=2, le=6)

    @model_validator(mode="after")
    def _layers(self):
        if self.boundary_layers is None:
            # layer k sits (k + 1/2) spacings behind the wall, (k + 1) from the first fluid row
            self.__dict__["boundary_layers"] = max(3, math.ceil(2.0 * self.h_factor - 1.0 - 1e-9))
        return self


class TimeParams(StrictModel):
    """Time stepping: Monaghan (1989) predictor-corrector or Verlet, fixed or adaptive dt."""

    scheme: Literal["predictor-corrector", "verlet"] = _f(
        "predictor-corrector", "-", "time integrator: 'predictor-corrector' (Monaghan 1989, the "
        "paper's; two force evaluations a step) or 'verlet' (Verlet as in DualSPHysics, "
        "Gomez-Gesteira et al. 2012: one evaluation a step, a leap over two steps with an "
        "Euler-like step every verlet_steps; coastsph.sph.model)")
    verlet_steps: int = _f(40, "steps", "verlet: take the Euler-like step every this many steps "
                           "(DualSPHysics' VerletSteps), which keeps the two interleaved "
                           "leapfrog sequences from drifting apart", ge=1)
    dt_mode: Literal["adaptive", "fixed"] = _f("adaptive", "-", "adaptive (CFL/force/viscous) or fixed dt")
    dt: float = _f(5.0e-5, "s", "time step when dt_mode = 'fixed' (the paper's 5e-5 s)", gt=0)
    cfl: float = _f(0.2, "-", "coefficient of the adaptive time-step conditions (Monaghan 1992)",
                    gt=0, le=1)
    dt_min: float = _f(1.0e-8, "s", "smallest allowed dt; a smaller one is reported as a blow-up", gt=0)
    remove_density_outside: tuple[float, float] | None = _f(
        None, "kg/m^3", "remove (and count) fluid particles whose density leaves this range, as "
        "DualSPHysics' RhopOutMin/RhopOutMax (700, 1300) do; unset: a fluid density outside 0.5-2 "
        "rho0 stops the run as a blow-up")
    remove_density_limit: float = _f(
        0.002, "-", "fraction of the fluid particles that may be removed for their density before "
        "the run stops as a blow-up", gt=0, le=1)

    @model_validator(mode="after")
    def _dt(self):
        if self.dt_mode == "fixed" and self.dt < self.dt_min:
            raise ValueError(f"time.dt = {self.dt} s is below time.dt_min = {self.dt_min} s")
        band = self.remove_density_outside
        if band is not None and not (0 < band[0] < band[1]):
            raise ValueError(f"time.remove_density_outside = {list(band)}: give [low, high] with "
                             f"0 < low < high (kg/m^3)")
        return self


def sound_speed(phys: PhysicsParams, depth: float) -> float:
    """c0 = k sqrt(g h0) (m/s); with k = 16, B = c0^2 rho0 / gamma = 256 g h0 rho0 / gamma."""
    return phys.sound_speed_factor * math.sqrt(max(phys.gravity, 1e-12) * depth)
