"""Density filters applied to fluid particles every N steps.

MLS (moving least squares, first order; Dilts 1999, as used by Colagrossi & Landrini 2003 and
Panizzo 2004 for SPH): rho_a = sum_b m_b W^MLS_ab with W^MLS_ab = beta(r_a) . [1, x_ab, z_ab] W_ab,
beta = A^-1 [1, 0, 0]^T, A = sum_b V_b W_ab [1, x_ab, z_ab]^T [1, x_ab, z_ab], V_b = m_b/rho_b.
It reproduces a linear density field exactly.  The sums include particle a itself and run over
fluid neighbours only (as DualSPHysics' Shepard filter); where A is near singular (a particle
with too few neighbours) the zeroth-order Shepard filter is used instead.

Shepard: rho_a = sum_b m_b W_ab / sum_b V_b W_ab.
"""

from __future__ import annotations

import math

from numba import njit, prange

from .kernels import wendland_w
from .neighbours import stencil

FLUID = 0


@njit(parallel=True, cache=True)
def density_filter(x, z, rho, mass, kind, cell_start, xmin, zmin, cell, ncx, ncz, h, use_mls, out):
    n = x.shape[0]
    inv = 1.0 / cell
    alpha = 7.0 / (4.0 * math.pi * h * h)
    r2max = 4.0 * h * h
    for a in prange(n):
        if kind[a] != FLUID:
            out[a] = rho[a]
            continue
        xa = x[a]
        za = z[a]
        a00 = a01 = a02 = a11 = a12 = a22 = 0.0
        sw = 0.0
        smw = 0.0
        cx0, cx1, cz0, cz1 = stencil(xa, za, xmin, zmin, inv, ncx, ncz)
        for cx in range(cx0, cx1):
            col = cx * ncz
            for b in range(cell_start[col + cz0], cell_start[col + cz1]):
                if kind[b] != FLUID:
                    continue
                dx = xa - x[b]
                dz = za - z[b]
                r2 = dx * dx + dz * dz
                if r2 >= r2max:
                    continue
                wab = wendland_w(math.sqrt(r2), h, alpha)
                vw = mass[b] / rho[b] * wab
                sw += vw
                smw += mass[b] * wab
                a00 += vw
                a01 += vw * dx
                a02 += vw * dz
                a11 += vw * dx * dx
                a12 += vw * dx * dz
                a22 += vw * dz * dz
        shep = smw / sw
        if not use_mls:
            out[a] = shep
            continue
        # cofactors of the symmetric 3x3 matrix: first column of A^-1
        c00 = a11 * a22 - a12 * a12
        c01 = a02 * a12 - a01 * a22
        c02 = a01 * a12 - a02 * a11
        det = a00 * c00 + a01 * c01 + a02 * c02
        # scale-free singularity test: det relative to a00 * (second moments)
        scale = a00 * (a11 * a22) + 1e-300
        if abs(det) < 1e-6 * scale:
            out[a] = shep
            continue
        b0 = c00 / det
        b1 = c01 / det
        b2 = c02 / det
        acc = 0.0
        for cx in range(cx0, cx1):
            col = cx * ncz
            for b in range(cell_start[col + cz0], cell_start[col + cz1]):
                if kind[b] != FLUID:
                    continue
                dx = xa - x[b]
                dz = za - z[b]
                r2 = dx * dx + dz * dz
                if r2 >= r2max:
                    continue
                wab = wendland_w(math.sqrt(r2), h, alpha)
                acc += mass[b] * wab * (b0 + b1 * dx + b2 * dz)
        out[a] = acc
