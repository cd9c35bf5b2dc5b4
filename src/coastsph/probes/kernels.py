"""Compiled loops shared by the probes (particles sorted by cell; see :class:`ProbeContext`).

Their arrays come in the groups of :mod:`coastsph.sph.interaction`: the particles as a
:class:`~coastsph.sph.interaction.ParticleArrays` (x, z, u, w, rho, mass, kind), their cell list
as a :class:`~coastsph.sph.interaction.CellList` (start, xmin, zmin, cell, ncx, ncz), and the
pressure p (Pa) per particle beside them.  The loops are parallel, so each takes the arrays out
of its groups before its prange loop (GROUPS_IN_PARALLEL in :mod:`coastsph.sph.interaction`)."""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..sph.kernels import solve_first_order, wendland_fac, wendland_w
from ..sph.neighbours import stencil
from ..sph.particles import FLUID
from ..sph.terms.pressure import pressure_pair
from ..sph.terms.viscosity import laminar_pair


@njit(parallel=True, cache=True)
def interpolate_fluid(px, pz, pa, p, cells, h, alpha):
    """At each point (px, pz) (m): S = sum_b V_b W (the fluid volume fraction, V_b = m_b/rho_b)
    and the sums sum_b V_b W f_b for f = p, u, w, and for f = rho_b (z_b - pz) (the mass above
    the point, to carry each particle's pressure down to it along gravity: the 'carried'
    pressure), over fluid particles b only; ``pa`` (ParticleArrays), ``p`` (Pa) and ``cells``
    (CellList) as in the module, ``h`` (m), ``alpha`` the Wendland normalisation (1/m^2).
    Returns (n, 5)."""
    x = pa.x
    z = pa.z
    u = pa.u
    w = pa.w
    rho = pa.rho
    mass = pa.mass
    kind = pa.kind
    cell_start = cells.start
    xmin = cells.xmin
    zmin = cells.zmin
    cell = cells.cell
    ncx = cells.ncx
    ncz = cells.ncz
    n = px.shape[0]
    out = np.zeros((n, 5))
    inv = 1.0 / cell
    r2max = 4.0 * h * h
    for i in prange(n):
        cx0, cx1, cz0, cz1 = stencil(px[i], pz[i], xmin, zmin, inv, ncx, ncz)
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        s3 = 0.0
        s4 = 0.0
        for cx in range(cx0, cx1):
            col = cx * ncz
            for b in range(cell_start[col + cz0], cell_start[col + cz1]):
                if kind[b] != FLUID:
                    continue
                dx = px[i] - x[b]
                dz = pz[i] - z[b]
                r2 = dx * dx + dz * dz
                if r2 >= r2max:
                    continue
                vw = mass[b] / rho[b] * wendland_w(np.sqrt(r2), h, alpha)
                s0 += vw
                s1 += vw * p[b]
                s2 += vw * u[b]
                s3 += vw * w[b]
                s4 -= vw * rho[b] * dz
        out[i, 0] = s0
        out[i, 1] = s1
        out[i, 2] = s2
        out[i, 3] = s3
        out[i, 4] = s4
    return out


@njit(parallel=True, cache=True)
def extrapolate_corrected(tx, tz, px, pz, pa, p, cells, h, alpha, full_support):
    """At each point (px, pz) (m): the fluid volume fraction S = sum_b V_b W and the pressure and
    its gradient from the first-order (kernel-gradient corrected, Liu & Liu 2006) interpolation over
    fluid particles, which reproduces a linear pressure field exactly also where the kernel
    support is cut by a wall or the free surface; returned is that linear field at the target
    (tx, tz): p + (t - p) . grad p (the target is the point itself for a plain interpolation, a
    wall point for an extrapolation along the wall normal).  Falls back to the Shepard value at
    the point where the 3 x 3 system is near singular (|det| < 1e-3 S^3: scaled by the
    fraction, so that a point a gap of h from the water is still extrapolated; on a lattice
    |det|/S^3 is 0.44 with the support full to one side, 0.14 with the nearest row h away,
    1e-14 at 1.5 h).  With ``full_support`` > 0 the Shepard value is also used where fluid and
    wall particles together fill less than that fraction of the support (a node at the free
    surface or at a front: a gradient from half a support is not extrapolated).  ``pa``
    (ParticleArrays), ``p`` (Pa) and ``cells`` (CellList) as in the module, ``h`` (m), ``alpha``
    the Wendland normalisation (1/m^2).  Returns (n, 2)."""
    x = pa.x
    z = pa.z
    rho = pa.rho
    mass = pa.mass
    kind = pa.kind
    cell_start = cells.start
    xmin = cells.xmin
    zmin = cells.zmin
    cell = cells.cell
    ncx = cells.ncx
    ncz = cells.ncz
    n = px.shape[0]
    out = np.zeros((n, 2))
    inv = 1.0 / cell
    r2max = 4.0 * h * h
    for i in prange(n):
        cx0, cx1, cz0, cz1 = stencil(px[i], pz[i], xmin, zmin, inv, ncx, ncz)
        a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
        r0 = r1 = r2 = 0.0
        sb = 0.0
        for cx in range(cx0, cx1):
            col = cx * ncz
            for b in range(cell_start[col + cz0], cell_start[col + cz1]):
                dx = x[b] - px[i]
                dz = z[b] - pz[i]
                d2 = dx * dx + dz * dz
                if d2 >= r2max:
                    continue
                rr = np.sqrt(d2)
                wv = wendland_w(rr, h, alpha)
                if kind[b] != FLUID:
                    sb += mass[b] / rho[b] * wv
                    continue
                fac = wendland_fac(rr, h, alpha)
                wx = -fac * dx
                wz = -fac * dz
                vb = mass[b] / rho[b]
                a00 += vb * wv
                a01 += vb * dx * wv
                a02 += vb * dz * wv
                a10 += vb * wx
                a11 += vb * dx * wx
                a12 += vb * dz * wx
                a20 += vb * wz
                a21 += vb * dx * wz
                a22 += vb * dz * wz
                r0 += vb * p[b] * wv
                r1 += vb * p[b] * wx
                r2 += vb * p[b] * wz
        out[i, 0] = a00
        if a00 <= 0.0:
            continue
        val, dpx, dpz, det = solve_first_order(a00, a01, a02, a10, a11, a12, a20, a21, a22,
                                               r0, r1, r2)
        if abs(det) >= 1e-3 * a00 * a00 * a00 and a00 + sb >= full_support:
            out[i, 1] = val + (tx[i] - px[i]) * dpx + (tz[i] - pz[i]) * dpz
        else:
            out[i, 1] = r0 / a00
    return out


@njit(parallel=True, cache=True)
def boundary_forces(pa, p, group, gid, cells, h, alpha, nu0, eta2):
    """Per particle of boundary group ``gid`` (``group``: each particle's group id): the force
    (N/m) the fluid exerts on it, the reaction to the pressure (Eq. 5) and laminar viscous
    (Eq. 6) pair forces on each fluid neighbour a, f_b = -sum_a m_a (dv_a/dt from b); ``pa``
    (ParticleArrays), ``p`` (Pa) and ``cells`` (CellList) as in the module, ``h`` (m), ``alpha``
    the Wendland normalisation (1/m^2), ``nu0`` (m^2/s), ``eta2`` = 0.01 h^2 (m^2).  Returned per
    particle (n, 2); summing them in order keeps the total independent of the thread count."""
    x = pa.x
    z = pa.z
    u = pa.u
    w = pa.w
    rho = pa.rho
    mass = pa.mass
    kind = pa.kind
    cell_start = cells.start
    xmin = cells.xmin
    zmin = cells.zmin
    cell = cells.cell
    ncx = cells.ncx
    ncz = cells.ncz
    n = x.shape[0]
    out = np.zeros((n, 2))
    inv = 1.0 / cell
    r2max = 4.0 * h * h
    for b in prange(n):
        if kind[b] == FLUID or group[b] != gid:
            continue
        cx0, cx1, cz0, cz1 = stencil(x[b], z[b], xmin, zmin, inv, ncx, ncz)
        fx = 0.0
        fz = 0.0
        pb = p[b] / (rho[b] * rho[b])
        for cx in range(cx0, cx1):
            col = cx * ncz
            for a in range(cell_start[col + cz0], cell_start[col + cz1]):
                if kind[a] != FLUID:
                    continue
                dx = x[a] - x[b]
                dz = z[a] - z[b]
                r2 = dx * dx + dz * dz
                if r2 >= r2max or r2 == 0.0:
                    continue
                fac = wendland_fac(np.sqrt(r2), h, alpha)
                # acceleration of a due to b: s_p grad_a W + s_v (v_a - v_b)
                sp = pressure_pair(mass[b], p[a] / (rho[a] * rho[a]), pb)
                sv = laminar_pair(mass[b], nu0, 1.0 / (rho[a] + rho[b]), r2 * fac, 1.0 / (r2 + eta2))
                ax = sp * fac * dx + sv * (u[a] - u[b])
                az = sp * fac * dz + sv * (w[a] - w[b])
                fx -= mass[a] * ax
                fz -= mass[a] * az
        out[b, 0] = fx
        out[b, 1] = fz
    return out
