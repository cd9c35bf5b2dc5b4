"""Particle shifting: a small displacement of the fluid particles at the end of each step that
keeps their distribution uniform (``physics.shifting = "fickian"``; off by default, the paper's
model).

In a flow that stretches and folds the particles (breaking, a run-up sheet, the backwash vortex
at a wall toe) the Lagrangian particles bunch up along streamlines and leave voids, which
degrades the kernel sums and, where the pressure is negative, lets particles clump (the tensile
instability).  Fickian shifting (Lind et al. 2012, J. Comput. Phys. 231, 1499-1523) moves each
particle down the gradient of the particle concentration C_a = sum_b V_b W_ab:

    dr_a = -D_a sum_b V_b [1 + R (W_ab / W(Delta))^n] grad_a W_ab,      D_a = A h |u_a| dt

with the coefficient proportional to the particle's own displacement per step (Skillen et al.
2013, Comput. Methods Appl. Mech. Eng. 265, 163-173; A = ``physics.shifting_coefficient``,
2 as in DualSPHysics) so that still water is not shifted, and the tensile-correction weight of
Monaghan (2000) inside the sum (R = 0.2, n = 4, as Lind et al.), which pushes apart particles
closer than Delta.  The sums run over fluid and boundary neighbours (the walls are part of the
concentration, so no particle is pushed into or away from a wall by their absence).

Free surface (Lind et al. 2012; Sun et al. 2017, Comput. Phys. Commun. 211, 53-60): near the
surface the concentration falls outward, and shifting down its gradient would lift particles
into the surface and raise it.  A particle whose position divergence div r_a = -sum_b V_b
r_ab . grad_a W_ab is below ``physics.shifting_surface`` (2 inside the fluid in 2-D; 1.5 as in
DualSPHysics) is at the surface; it and every particle within 2h of a surface particle (the
free-surface region of Sun et al.) are shifted only along the surface: the component along the
normal n_a = -grad C_a / |grad C_a| is removed.  Particles with div r_a below half the threshold
(splashes, isolated drops) are not shifted.
A shift is capped at a tenth of the spacing.

The fields are not corrected for the shift (no Taylor correction of u and rho), as in
DualSPHysics (Mokos et al. 2017, Comput. Part. Mech. 4, 377-391): the shifts are a small
fraction of a particle's own displacement per step.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .interaction import N_BLOCKS, column_blocks, column_span, gather_candidates
from .kernels import wendland_fac, wendland_w
from .neighbours import stencil
from .particles import FLUID

TENSILE_R = 0.2    # weight of the tensile correction (Lind et al. 2012)
TENSILE_N = 4      # its exponent
MAX_SHIFT = 0.1    # largest shift per step, in spacings


class ShiftArrays(NamedTuple):
    """What :func:`shifts` writes per particle: the shift sx, sz (m) and the position divergence
    div r (-, 2 inside the fluid in 2-D)."""

    sx: np.ndarray
    sz: np.ndarray
    div: np.ndarray


@njit(cache=True, fastmath=True)
def _concentration_column(c, x, z, rho, mass, kind, cells, h, alpha, iwdp, gcx, gcz, dv, buf):
    """Pass 1 over the pairs whose lower-indexed member is stored in column ``c`` (inside the
    column, b > a, and with column c + 1), gathered as the force pass gathers them
    (:func:`coastsph.sph.interaction.gather_candidates`): each pair adds its share of the
    concentration gradient (with the tensile weight) and of the position divergence to each of
    its fluid members.  ``buf``: candidate scratch of at least ``cells.capacity``.  Not
    parallel, so the group is read in place."""
    zs = cells.zs
    near = cells.near
    reach = cells.cell
    r2max = 4.0 * h * h
    a0, a1, has_next, n1 = column_span(c, cells)
    lo_ptr = a1
    for a in range(a0, a1):
        if near[a] == 0:
            continue
        k, lo_ptr = gather_candidates(a, a1, n1, has_next, lo_ptr, x, z, zs, reach, r2max, buf)
        if k == 0:
            continue
        xa = x[a]
        za = z[a]
        fa = kind[a] == FLUID
        va = mass[a] / rho[a]
        sx = 0.0
        sz = 0.0
        sd = 0.0
        for kk in range(k):
            b = buf[kk]
            fb = kind[b] == FLUID
            if not (fa or fb):
                continue
            dx = xa - x[b]
            dz = za - z[b]
            r2 = dx * dx + dz * dz
            rr = math.sqrt(r2)
            fac = wendland_fac(rr, h, alpha)       # grad_a W_ab = fac r_ab = -grad_b W_ab
            wr = wendland_w(rr, h, alpha) * iwdp
            wr2 = wr * wr
            tf = (1.0 + TENSILE_R * wr2 * wr2) * fac
            dd = fac * r2
            if fa:
                vb = mass[b] / rho[b]
                sx += vb * tf * dx
                sz += vb * tf * dz
                sd -= vb * dd
            if fb:
                gcx[b] -= va * tf * dx
                gcz[b] -= va * tf * dz
                dv[b] -= va * dd
        if fa:
            gcx[a] += sx
            gcz[a] += sz
            dv[a] += sd


@njit(parallel=True, cache=True)
def _surface_cells(start, kind, div, surface, flag):
    """flag[c] = 1 where cell c holds a fluid particle at the free surface (div r below
    ``surface``), else 0."""
    for c in prange(flag.shape[0]):
        f = 0
        for b in range(start[c], start[c + 1]):
            if kind[b] == FLUID and div[b] < surface:
                f = 1
                break
        flag[c] = f


@njit(parallel=True, cache=True, fastmath=True)
def shifts(pa, cells, h, spacing, coef_dt, surface, out):
    """The shift (m) of every fluid particle into ``out.sx, out.sz`` and its position divergence
    into ``out.div`` (``out``: :class:`ShiftArrays`; 0 for boundary particles).  ``pa``
    (:class:`coastsph.sph.interaction.ParticleArrays`): the state, of which x, z, u, w, rho,
    mass, kind are read; ``cells`` (:class:`coastsph.sph.interaction.CellList`): the cell list
    it is sorted by.  ``h`` and ``spacing`` (m); ``coef_dt`` = A dt (s); ``surface``: the
    divergence below which a particle is at the free surface.  Two passes:

    1. the concentration gradient and the divergence of every fluid particle, each pair
       evaluated once in the force pass's column sweep (its fixed column blocks, in two
       phases, so the sums' order and the result do not depend on the thread count);
    2. the shift, tangential only for a particle at the surface or within 2h of one (the
       free-surface region of Sun et al. 2017).  A particle looks for surface neighbours only
       in the cells of its 3 x 3 that hold a surface particle, so the interior does not walk
       its neighbours again."""
    # parallel loops: arrays taken from the groups by attribute (see GROUPS_IN_PARALLEL in
    # coastsph.sph.interaction); the whole groups go to the serial _concentration_column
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
    capacity = cells.capacity
    sx = out.sx
    sz = out.sz
    div = out.div
    n = x.shape[0]
    inv = 1.0 / cell
    alpha = 7.0 / (4.0 * math.pi * h * h)
    r2max = 4.0 * h * h
    iwdp = 1.0 / wendland_w(spacing, h, alpha)
    cap = MAX_SHIFT * spacing
    # pass 1: grad C (into sx, sz for now) and div r
    for a in prange(n):
        sx[a] = 0.0
        sz[a] = 0.0
        div[a] = 0.0
    bounds = column_blocks(cell_start, ncx, ncz, N_BLOCKS, kind)
    nb = bounds.shape[0] - 1
    for phase in range(2):
        for k in prange(nb):
            buf = np.empty(capacity, dtype=np.int64)   # the block's candidate scratch
            c_first = bounds[k] if phase == 0 else bounds[k + 1] - 1
            c_end = bounds[k + 1] - 1 if phase == 0 else bounds[k + 1]
            for c in range(c_first, c_end):
                _concentration_column(c, x, z, rho, mass, kind, cells, h, alpha, iwdp, sx, sz,
                                      div, buf)
    # pass 2: the shift; the surface region is read from pass 1's div of the neighbours
    flag = np.empty(ncx * ncz, dtype=np.int8)
    _surface_cells(cell_start, kind, div, surface, flag)
    for a in prange(n):
        if kind[a] != FLUID:
            continue
        dv = div[a]
        gcx = sx[a]
        gcz = sz[a]
        if dv < 0.5 * surface:
            continue                    # a splash or an isolated drop: not shifted (set below)
        near = dv < surface
        if not near:
            xa = x[a]
            za = z[a]
            cx0, cx1, cz0, cz1 = stencil(xa, za, xmin, zmin, inv, ncx, ncz)
            for cx in range(cx0, cx1):
                col = cx * ncz
                for cz in range(cz0, cz1):
                    if flag[col + cz] == 0:
                        continue
                    for b in range(cell_start[col + cz], cell_start[col + cz + 1]):
                        if kind[b] != FLUID or div[b] >= surface:
                            continue
                        dx = xa - x[b]
                        dz = za - z[b]
                        if dx * dx + dz * dz < r2max:
                            near = True
                            break
                    if near:
                        break
                if near:
                    break
        d = coef_dt * h * math.sqrt(u[a] * u[a] + w[a] * w[a])
        ox = -d * gcx
        oz = -d * gcz
        if near:
            g = math.sqrt(gcx * gcx + gcz * gcz)
            if g > 0.0:
                nx = -gcx / g
                nz = -gcz / g
                on = ox * nx + oz * nz
                ox -= on * nx
                oz -= on * nz
        m = math.sqrt(ox * ox + oz * oz)
        if m > cap:
            ox *= cap / m
            oz *= cap / m
        sx[a] = ox
        sz[a] = oz
    for a in prange(n):
        if kind[a] == FLUID and div[a] < 0.5 * surface:
            sx[a] = 0.0
            sz[a] = 0.0


@njit(parallel=True, cache=True)
def apply_shifts(x, z, sx, sz):
    for a in prange(x.shape[0]):
        x[a] += sx[a]
        z[a] += sz[a]
