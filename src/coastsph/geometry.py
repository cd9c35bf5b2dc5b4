"""Geometry builders: particles for fluid blocks and for walls of dynamic boundary particles.

Convention: fluid particles sit at cell centres of a lattice of spacing ``dx`` aligned with the
wall surfaces, so the first fluid row is dx/2 inside the water.  Wall particles sit in
``layers`` rows behind each wall surface, the first at dx/2 behind it (so fluid and wall
particles start a full dx apart), each row shifted by dx/2 along the wall from the previous one
(the staggered arrangement of dynamic boundary particles, Crespo et al. 2007).  Corners are
filled by extending the vertical walls down through the floor's layers, leaving no gap.
"""

from __future__ import annotations

import numpy as np

from .particles import FIXED, FLUID, MOVING, Particles


def _along(a0: float, a1: float, dx: float, faces: bool = False) -> np.ndarray:
    """Points along [a0, a1]: cell centres (i + 1/2) dx, or the cell faces i dx including both
    ends; either set is symmetric about the segment's middle."""
    n = int(np.floor((a1 - a0) / dx + 1e-9))
    if faces:
        return a0 + np.arange(n + 1) * dx
    return a0 + (np.arange(n) + 0.5) * dx


def fluid_block(x0: float, x1: float, z0: float, z1: float, dx: float) -> Particles:
    """Fluid particles filling the rectangle [x0, x1] x [z0, z1] on a dx lattice."""
    xs = _along(x0, x1, dx)
    zs = _along(z0, z1, dx)
    X, Z = np.meshgrid(xs, zs)
    return Particles.new(X.ravel(), Z.ravel(), FLUID, group=0)


def wall_segment_vertical(x_surface: float, outward: int, z0: float, z1: float, dx: float,
                          layers: int, kind: int = FIXED, group: int = 1) -> Particles:
    """Wall particles behind a vertical surface at ``x_surface``; ``outward`` = -1 (wall to the
    left of the fluid) or +1 (to the right); rows span z0..z1."""
    xs, zs = [], []
    for k in range(layers):
        zk = _along(z0, z1, dx, faces=(k % 2 == 1))
        xs.append(np.full(zk.shape, x_surface + outward * (k + 0.5) * dx))
        zs.append(zk)
    return Particles.new(np.concatenate(xs), np.concatenate(zs), kind, group=group)


def wall_segment_horizontal(z_surface: float, outward: int, x0: float, x1: float, dx: float,
                            layers: int, kind: int = FIXED, group: int = 1) -> Particles:
    """Wall particles below (``outward`` = -1) or above (+1) a horizontal surface."""
    xs, zs = [], []
    for k in range(layers):
        xk = _along(x0, x1, dx, faces=(k % 2 == 1))
        xs.append(xk)
        zs.append(np.full(xk.shape, z_surface + outward * (k + 0.5) * dx))
    return Particles.new(np.concatenate(xs), np.concatenate(zs), kind, group=group)


def tank(length: float, height: float, dx: float, layers: int, group: int = 1) -> Particles:
    """An open-topped rectangular tank [0, length] x [0, height]: floor and two side walls."""
    t = layers * dx
    floor = wall_segment_horizontal(0.0, -1, 0.0, length, dx, layers, group=group)
    left = wall_segment_vertical(0.0, -1, -t, height, dx, layers, group=group)
    right = wall_segment_vertical(length, +1, -t, height, dx, layers, group=group)
    return floor.concat(left).concat(right)


def piston(x_surface: float, z0: float, z1: float, dx: float, layers: int, group: int) -> Particles:
    """A vertical paddle of moving boundary particles with its wet face at ``x_surface``
    (fluid to its right)."""
    return wall_segment_vertical(x_surface, -1, z0, z1, dx, layers, kind=MOVING, group=group)
