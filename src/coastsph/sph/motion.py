"""Prescribed motions of moving boundary particles (wave paddles, pistons, test walls).

A motion is a :class:`Motion`: ``state(t, xref, zref) -> (x, z, u, w)`` gives the positions (m)
and velocities (m/s) at time t (s) of particles whose rest positions are ``xref, zref``; the
model calls it for each moving group at every stage of every step, calls ``after_step(model,
dt)`` once after each step, and a checkpoint keeps ``get_state()`` (restored by ``set_state``).
A rigid translation only needs :class:`Translation` with a displacement function.  Wave makers
(the case's ``[wavemaker]``) are motions too: to add one, see :mod:`coastsph.wavemakers`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Callable

import numpy as np


class Motion(ABC):
    """A prescribed motion of one moving group; the hooks default to doing nothing."""

    @abstractmethod
    def state(self, t: float, xref: np.ndarray, zref: np.ndarray):
        """Positions x, z (m) and velocities u, w (m/s) at time t of the particles at rest at
        ``xref, zref``."""

    def after_step(self, model, dt: float) -> None:
        """Called once after each completed step (``model.time`` is the new time); default: none."""

    def get_state(self) -> dict:
        """What a checkpoint must keep for the motion to continue exactly (JSON-able); default {}."""
        return {}

    def set_state(self, st: dict) -> None:
        """Restore what :meth:`get_state` returned; default: nothing to restore."""


@dataclass
class Translation(Motion):
    """Rigid horizontal/vertical translation: displacement X(t), Z(t) (m), velocity U(t), W(t)."""

    displacement: Callable[[float], tuple[float, float]]
    velocity: Callable[[float], tuple[float, float]]

    def state(self, t, xref, zref):
        dx, dz = self.displacement(t)
        u, w = self.velocity(t)
        return xref + dx, zref + dz, np.full(xref.shape, u), np.full(xref.shape, w)


def constant_velocity(u: float, w: float = 0.0, start: float = 0.0) -> Translation:
    """Moves at (u, w) m/s from time ``start`` (s); at rest before."""
    return Translation(
        displacement=lambda t: (u * max(t - start, 0.0), w * max(t - start, 0.0)),
        velocity=lambda t: (u, w) if t >= start else (0.0, 0.0),
    )


def sinusoidal_piston(stroke: float, period: float) -> Translation:
    """X(t) = (stroke/2) sin(2 pi t / T): a monochromatic piston paddle, no ramp (m, s)."""
    om = 2.0 * math.pi / period
    return Translation(
        displacement=lambda t: (0.5 * stroke * math.sin(om * t), 0.0),
        velocity=lambda t: (0.5 * stroke * om * math.cos(om * t), 0.0),
    )
