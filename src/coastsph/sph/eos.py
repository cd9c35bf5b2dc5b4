"""Tait equation of state (the paper's Eq. 13) and the hydrostatic initial density (Eq. 19)."""

from __future__ import annotations

import numpy as np
from numba import njit, prange


def tait_b(c0: float, rho0: float, gamma: float) -> float:
    """B = c0^2 rho0 / gamma (Pa)."""
    return c0 * c0 * rho0 / gamma


@njit(inline="always", cache=True)
def tait_pressure(rho, b, rho0, gamma):
    """P = B [(rho/rho0)^gamma - 1] (Pa), Eq. 13."""
    return b * ((rho / rho0) ** gamma - 1.0)


@njit(inline="always", cache=True)
def tait_sound_speed(rho, c0, rho0, gamma):
    """Local speed of sound c = c0 (rho/rho0)^((gamma-1)/2) (m/s)."""
    return c0 * (rho / rho0) ** (0.5 * (gamma - 1.0))


@njit(parallel=True, cache=True)
def pressures(rho, b, rho0, gamma, out):
    for i in prange(rho.shape[0]):
        out[i] = tait_pressure(rho[i], b, rho0, gamma)


@njit(parallel=True, cache=True)
def pressures_and_reciprocals(rho, b, rho0, gamma, p, pr2, irho2):
    """P (Pa), P/rho^2 and 1/rho^2 per particle, shared by every pair of the force loop."""
    for i in prange(rho.shape[0]):
        r = rho[i]
        ir2 = 1.0 / (r * r)
        pi = tait_pressure(r, b, rho0, gamma)
        p[i] = pi
        pr2[i] = pi * ir2
        irho2[i] = ir2


def hydrostatic_density(z: np.ndarray, surface: float, rho0: float, g: float, b: float,
                        gamma: float) -> np.ndarray:
    """rho = rho0 (1 + rho0 g (H - z)/B)^(1/gamma), Eq. 19; rho0 above the surface (kg/m^3)."""
    depth = np.maximum(surface - z, 0.0)
    return rho0 * (1.0 + rho0 * g * depth / b) ** (1.0 / gamma)
