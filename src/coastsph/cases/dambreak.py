"""The paper's dam break (its Fig. 1): a 1 m x 2 m water column against the left wall of a
4 m long dry tank, released at t = 0 (Koshizuka & Oka 1996 geometry)."""

from __future__ import annotations

import numpy as np

from ..eos import hydrostatic_density, tait_b
from ..geometry import fluid_block, tank
from ..model import Domain, Model
from ..params import DamBreakCase, sound_speed
from ..particles import FLUID, Particles


def build_particles(case: DamBreakCase, B: float) -> Particles:
    dx = case.spacing
    ph = case.physics
    fluid = fluid_block(0.0, case.column_width, 0.0, case.column_height, dx)
    walls = tank(case.tank_length, case.tank_height, dx, ph.boundary_layers)
    p = fluid.concat(walls)
    # Eq. 19 under the water column; walls of the dry part of the tank carry no water
    dry = (p.kind != FLUID) & (p.x > case.column_width + dx)
    surface = np.where(dry, 0.0, case.column_height)
    p.rho[:] = hydrostatic_density(p.z, surface, ph.rho0, ph.gravity, B, ph.gamma)
    p.mass[:] = ph.rho0 * dx * dx
    return p


def build_model(case: DamBreakCase) -> Model:
    ph = case.physics
    c0 = sound_speed(ph, case.column_height)
    B = tait_b(c0, ph.rho0, ph.gamma)
    p = build_particles(case, B)
    margin = (ph.boundary_layers + 2) * case.spacing
    dom = Domain(-margin, case.tank_length + margin, -margin, 2.0 * case.tank_height)
    return Model(p, ph, case.spacing, case.column_height, dom, time_params=case.time)


def surge_front(model: Model) -> float:
    """Front position (m from the back wall): the largest x of the fluid particles within 2
    spacings of the floor, as DualSPHysics' and PySPH's dam-break examples measure it."""
    p = model.particles
    sel = (p.kind == FLUID) & (p.z < 2 * model.spacing + 0.5 * model.spacing)
    if not np.any(sel):
        return float("nan")
    return float(p.x[sel].max())
