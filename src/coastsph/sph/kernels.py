"""Smoothing kernels (2-D).

The paper's Eq. 3 is the Wendland (1995) C2 kernel, W = alpha_d (1 - q/2)^4 (2q + 1), 0 <= q <= 2,
q = r/h.  The extracted text prints the 2-D normalisation as "7 pi h^2 / 4"; the correct value,
which makes the kernel integrate to one, is alpha_d = 7 / (4 pi h^2) (Wendland 1995; Crespo et
al. 2015, DualSPHysics).  Support is 2h.

Pair functions are ``@njit(inline="always")`` so that the fused neighbour loop
(:mod:`coastsph.sph.interaction`) pays no call overhead.  ``fac`` returns (dW/dr)/r, so that the
gradient is simply ``grad_a W_ab = fac * (r_a - r_b)``; it is finite at r = 0.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


def wendland_alpha(h: float) -> float:
    """2-D normalisation alpha_d = 7/(4 pi h^2) (1/m^2)."""
    return 7.0 / (4.0 * math.pi * h * h)


@njit(inline="always", cache=True)
def wendland_w(r, h, alpha):
    """W(r, h) of Eq. 3 (1/m^2); zero for r >= 2h."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    t2 = t * t
    return alpha * t2 * t2 * (2.0 * q + 1.0)


@njit(inline="always", cache=True)
def wendland_fac(r, h, alpha):
    """(dW/dr)/r (1/m^4): dW/dr = -5 alpha q (1 - q/2)^3 / h, so (dW/dr)/r = -5 alpha (1-q/2)^3/h^2."""
    q = r / h
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return -5.0 * alpha * t * t * t / (h * h)


@njit(cache=True)
def kernel_values(r, h):
    """Vectorised W for tests and probes."""
    alpha = 7.0 / (4.0 * math.pi * h * h)
    out = np.empty(r.shape[0])
    for i in range(r.shape[0]):
        out[i] = wendland_w(r[i], h, alpha)
    return out


@njit(cache=True)
def kernel_gradient_factors(r, h):
    """Vectorised (dW/dr)/r for tests."""
    alpha = 7.0 / (4.0 * math.pi * h * h)
    out = np.empty(r.shape[0])
    for i in range(r.shape[0]):
        out[i] = wendland_fac(r[i], h, alpha)
    return out


@njit(inline="always", cache=True)
def solve_first_order(a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2):
    """Cramer's rule for the 3 x 3 system of a first-order (kernel-gradient corrected, Liu &
    Liu 2006) interpolation: returns (value, d/dx, d/dz, det).  Shared by the mDBC ghost nodes
    and the corrected pressure probe; the caller tests det before using the result."""
    det = (a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20)
           + a02 * (a10 * a21 - a11 * a20))
    if det == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    f0 = (r0 * (a11 * a22 - a12 * a21) - a01 * (r1 * a22 - a12 * r2)
          + a02 * (r1 * a21 - a11 * r2)) / det
    f1 = (a00 * (r1 * a22 - a12 * r2) - r0 * (a10 * a22 - a12 * a20)
          + a02 * (a10 * r2 - r1 * a20)) / det
    f2 = (a00 * (a11 * r2 - r1 * a21) - a01 * (a10 * r2 - r1 * a20)
          + r0 * (a10 * a21 - a11 * a20)) / det
    return f0, f1, f2, det


def kernel_sum(x: np.ndarray, z: np.ndarray, mass: np.ndarray, h: float) -> np.ndarray:
    """sum_b m_b W_ab over every particle given, a itself included (kg/m^3): the density the
    positions imply (summation density).  A diagnostic (scipy's k-d tree, not the model's cell
    lists): the continuity equation is its time derivative, so it shows whether the density
    the particles carry still follows their positions (docs/validation/packing.md)."""
    from scipy.spatial import cKDTree
    t = cKDTree(np.c_[x, z])
    d = t.sparse_distance_matrix(t, 2.0 * h, output_type="coo_matrix")
    w = kernel_values(d.data, h)
    # (the coo matrix keeps the zero distances: each particle's own term is in it)
    return np.bincount(d.row, weights=mass[d.col] * w, minlength=len(x))
