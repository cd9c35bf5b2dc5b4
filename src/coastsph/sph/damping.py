"""Wave absorption at the far end: damping zones (numerical beaches).

A :class:`Damping` zone relaxes fluid velocities towards zero after every step,
v <- v exp(-rate s(x)^2 dt) with s = (x - x0)/(x1 - x0) clipped to [0, 1], so the damping starts
smoothly at x0 and reaches ``rate`` (1/s) at x1 (DualSPHysics' damping zones work the same way).
Passive absorption by a beach is geometry (a slope in the bathymetry); active absorption at the
paddle is :class:`coastsph.wavemakers.ActiveAbsorption`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit, prange

from .particles import FLUID


@njit(parallel=True, cache=True)
def _damp(x, u, w, kind, x0, x1, rate_dt):
    inv = 1.0 / (x1 - x0)
    for i in prange(x.shape[0]):
        if kind[i] != FLUID or x[i] <= x0:
            continue
        s = (x[i] - x0) * inv
        if s > 1.0:
            s = 1.0
        f = math.exp(-rate_dt * s * s)
        u[i] *= f
        w[i] *= f


@dataclass
class Damping:
    x0: float      # m
    x1: float      # m
    rate: float    # 1/s

    def apply(self, particles, dt: float, previous=None) -> None:
        """Damp the velocities of ``particles``; with ``previous`` (the Verlet integrator's
        velocities of the step before) those too, at the particles' positions."""
        p = particles
        _damp(p.x, p.u, p.w, p.kind, self.x0, self.x1, self.rate * dt)
        if previous is not None:
            _damp(p.x, previous.u, previous.w, p.kind, self.x0, self.x1, self.rate * dt)
