"""Continuity with the displacement the particles are given beyond their velocity: particle
shifting's share in continuity (``physics.shifting_continuity``, on in the coastal preset).

The continuity equation (Eq. 12) is the time derivative of the kernel sum: for particles that
move with their velocity u,

    d/dt sum_b m_b W_ab = sum_b m_b (u_a - u_b) . grad_a W_ab = d rho_a/dt,

so a particle's density minus its kernel sum stays fixed and any crowding of the particles
shows in the density, and so in the pressure that resists it.  A displacement the particles are
given on top of their velocity (particle shifting, or XSPH's u + du, Eq. 11) is a motion the
continuity equation does not see, and the kernel sum drifts away from the density the particles
carry (docs/validation/packing.md measures this for XSPH, which the coastal preset therefore
leaves off).  :func:`add_transport_continuity` adds what a displacement (du, dw) contributes,

    sum_b m_b (du_a - du_b) . grad_a W_ab,

to every particle's density (or density rate, for a velocity).  With
``physics.shifting_continuity`` the sum over the shifts themselves (in m, so that it gives the
density change) is added to the density, the gradient taken halfway through the shift
(:meth:`coastsph.sph.model.Model.apply_shifting`).  Boundary particles have du = 0 and take
their share as in Eq. 12 (under mDBC their density is set from the fluid anyway).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .interaction import N_BLOCKS, column_blocks, column_span, gather_candidates
from .kernels import wendland_fac
from .particles import FLUID


@njit(cache=True, fastmath=True)
def _sweep_column(c, x, z, du, dw, mass, kind, cells, h, alpha, drho, buf):
    """The pairs whose lower-indexed member is in column ``c``: inside the column (b > a) and
    with column c + 1, gathered as the force pass gathers them
    (:func:`coastsph.sph.interaction.gather_candidates`, from ``cells``, a
    :class:`coastsph.sph.interaction.CellList`: start, ncx, ncz, zs, near and cell as the
    reach); each pair's share goes to both members.  ``buf``: candidate scratch of at least
    ``cells.capacity``.  Not parallel, so the group is read in place."""
    zs = cells.zs
    near = cells.near
    reach = cells.cell
    r2max = 4.0 * h * h
    a0, a1, has_next, n1 = column_span(c, cells)
    lo_ptr = a1
    for a in range(a0, a1):
        if near[a] == 0:
            continue
        xa = x[a]
        za = z[a]
        k, lo_ptr = gather_candidates(a, a1, n1, has_next, lo_ptr, x, z, zs, reach, r2max, buf)
        fa = kind[a] == FLUID
        dua = du[a]
        dwa = dw[a]
        ma = mass[a]
        acc = 0.0
        for kk in range(k):
            b = buf[kk]
            if not (fa or kind[b] == FLUID):
                continue
            dx = xa - x[b]
            dz = za - z[b]
            fac = wendland_fac(math.sqrt(dx * dx + dz * dz), h, alpha)
            t = fac * ((dua - du[b]) * dx + (dwa - dw[b]) * dz)
            acc += mass[b] * t
            drho[b] += ma * t
        drho[a] += acc


@njit(parallel=True, cache=True, fastmath=True)
def add_transport_continuity(x, z, du, dw, mass, kind, cells, h, drho):
    """drho_a += sum_b m_b (du_a - du_b) . grad_a W_ab: the share of the continuity equation of
    a motion (du, dw) the particles make on top of the velocity continuity saw (m/s, giving
    kg/m^3/s; or m, giving the density change in kg/m^3), zero for boundary particles; x, z (m),
    mass (kg/m), kind per particle, ``h`` (m).  ``cells``: the
    :class:`coastsph.sph.interaction.CellList` (start, ncx, ncz, zs, near, cell as the reach,
    capacity) as the force pass takes it, and its column blocks in two phases, so that the sums
    are in a fixed order (a resumed run repeats them bit for bit)."""
    # parallel loops: arrays taken from the group by attribute before them (see
    # GROUPS_IN_PARALLEL in coastsph.sph.interaction); the whole group goes to the serial
    # _sweep_column, which only reads it
    start = cells.start
    ncx = cells.ncx
    ncz = cells.ncz
    capacity = cells.capacity
    alpha = 7.0 / (4.0 * math.pi * h * h)
    bounds = column_blocks(start, ncx, ncz, N_BLOCKS, kind)
    nb = bounds.shape[0] - 1
    for phase in range(2):
        for k in prange(nb):
            buf = np.empty(capacity, dtype=np.int64)   # the block's candidate scratch
            c_first = bounds[k] if phase == 0 else bounds[k + 1] - 1
            c_end = bounds[k + 1] - 1 if phase == 0 else bounds[k + 1]
            for c in range(c_first, c_end):
                _sweep_column(c, x, z, du, dw, mass, kind, cells, h, alpha, drho, buf)
