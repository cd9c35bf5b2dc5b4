"""Settling: a damped run before t = 0 that lets water at rest find its equilibrium next to
surfaces that do not line up with the particle lattice (slopes, sea-wall faces).

Why: the lattice fill leaves the water near a slope with spacings of 0.5-1.5 dx to the wall
particles; the symmetric pressure gradient (Eq. 5) is not zeroth-order consistent there, so the
hydrostatic state at t = 0 is not in equilibrium (accelerations of several g at the toe of a
1:2 sea-wall face at dx = 0.02 m) and the water would slosh for seconds.  Settling runs the model
with gravity and every force, multiplying fluid velocities by exp(-dt/tau) after each step
(a viscous relaxation, as particle-packing steps in other SPH codes), then sets velocities to zero
and the clock back to 0.  Moving boundaries stay at their t = 0 positions, and an open end's
buffer particles stand still like walls.
"""

from __future__ import annotations

import math

import numpy as np

from .particles import FLUID


def settle(model, duration: float, tau: float = 0.05) -> dict:
    """Damped relaxation for ``duration`` seconds (s); ``tau`` (s) the damping time.  Returns
    the number of steps and the largest fluid speed (m/s) at the end, before it is zeroed."""
    if duration <= 0:
        return {"steps": 0, "vmax": 0.0}
    motions, model.motions = model.motions, {}
    # open ends' buffers stand still too (they take their imposed state from the first step)
    opened, model.open_boundaries = model.open_boundaries, []
    t = 0.0
    steps = 0
    try:
        while t < duration - 1e-12:
            dt = min(model.stable_dt(), duration - t)
            model.step(dt)
            t += dt
            steps += 1
            p = model.particles
            f = math.exp(-dt / tau)
            fl = p.kind == FLUID
            p.u[fl] *= f
            p.w[fl] *= f
    finally:
        model.motions = motions
        model.open_boundaries = opened
    p = model.particles
    fl = p.kind == FLUID
    vmax = float(np.hypot(p.u[fl], p.w[fl]).max()) if fl.any() else 0.0
    p.u[fl] = 0.0
    p.w[fl] = 0.0
    model.time = 0.0
    model.iteration = 0
    model.apply_motions(p, 0.0)
    return {"steps": steps, "vmax": vmax}
