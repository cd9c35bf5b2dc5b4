"""Still water at rest in a closed rectangular tank: the hydrostatic test case."""

from __future__ import annotations

from ..sph.eos import hydrostatic_density, tait_b
from .geometry import fluid_block, tank
from ..sph.model import Domain, Model
from ..sph.settings import PhysicsParams, TimeParams, sound_speed


def build_still_water(length: float = 1.0, depth: float = 0.5, height: float | None = None,
                      spacing: float = 0.025, physics: PhysicsParams | None = None,
                      time: TimeParams | None = None) -> Model:
    """Tank ``length`` x ``height`` (m) holding water ``depth`` (m) deep, hydrostatic at t = 0."""
    ph = physics or PhysicsParams()
    height = height or 1.5 * depth
    c0 = sound_speed(ph, depth)
    B = tait_b(c0, ph.rho0, ph.gamma)
    p = fluid_block(0.0, length, 0.0, depth, spacing).concat(
        tank(length, height, spacing, ph.boundary_layers))
    p.rho[:] = hydrostatic_density(p.z, depth, ph.rho0, ph.gravity, B, ph.gamma)
    p.mass[:] = ph.rho0 * spacing ** 2
    m = (ph.boundary_layers + 2) * spacing
    return Model(p, ph, spacing, depth, Domain(-m, length + m, -m, height + 4 * m),
                 time_params=time or TimeParams())
