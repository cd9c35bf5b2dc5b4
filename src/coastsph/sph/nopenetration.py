"""No-penetration under mDBC (``physics.no_penetration``, on by default with mDBC).

mDBC's walls carry the water's own pressure (:mod:`coastsph.sph.mdbc`): they hold water at rest
at its rest distance, dx/2 from the wall surface, but a wall particle's pressure does not grow
as a fluid particle runs at it the way a dynamic boundary's does, and in swash, sheets and the
thin water at a shoreline a particle can cross the wall surface and go on into the wall
(docs/validation/walls.md, section 8).  This correction stops that motion, not the particle's
place: after each step, a fluid particle closer to a wall surface than ``NO_PENETRATION_DISTANCE``
dx (half its rest distance, which water at rest never comes near) and moving into the wall
loses the part of its velocity, relative to the wall's, that points into it - an inelastic
contact.  Its position is never changed, so continuity sees every displacement.  The number of
corrections is in the run summary (``no_penetration_corrections``).

Each wall particle b of the first layer (|g_b| < 1.5 dx) stands for its piece of the wall
surface: the point r_s = r_b + g_b / 2 with the normal n = g_b / |g_b| into the water; a fluid
particle within dx/2 of r_s along the wall, at d = (r - r_s) . n between -3 dx (behind the
surface) and NO_PENETRATION_DISTANCE dx, is checked.  Serial: a particle near a corner is seen
by two pieces, which must not write at once.
"""

from __future__ import annotations

import math

from numba import njit

from .neighbours import stencil
from .particles import FLUID

NO_PENETRATION_DISTANCE = 0.25   # dx: closer than this to a wall surface, no motion into it
DEPTH = 3.0                      # dx: as far behind the surface as a particle is checked


@njit(cache=True)
def stop_approach(x, z, u, w, kind, gx, gz, cells, dx, um, wm):
    """Remove the velocity into the wall of fluid particles closer than NO_PENETRATION_DISTANCE
    dx to a wall surface (see the module); returns how many were corrected.  ``cells``
    (:class:`coastsph.sph.interaction.CellList`) the state is sorted by; ``um, wm``: the Verlet
    integrator's velocities of the step before (``u, w`` themselves under the
    predictor-corrector), which take the corrected velocity too."""
    cell_start = cells.start
    inv = 1.0 / cells.cell
    n = x.shape[0]
    dmin = NO_PENETRATION_DISTANCE * dx
    dlow = -DEPTH * dx
    half = 0.5 * dx * (1.0 + 1e-9)
    count = 0
    for b in range(n):
        if kind[b] == FLUID:
            continue
        gl = math.sqrt(gx[b] * gx[b] + gz[b] * gz[b])
        if gl == 0.0 or gl > 1.5 * dx:
            continue
        nx = gx[b] / gl
        nz = gz[b] / gl
        sx = x[b] + 0.5 * gx[b]
        sz = z[b] + 0.5 * gz[b]
        cx0, cx1, cz0, cz1 = stencil(sx, sz, cells.xmin, cells.zmin, inv, cells.ncx, cells.ncz)
        for cx in range(cx0, cx1):
            col = cx * cells.ncz
            for j in range(cell_start[col + cz0], cell_start[col + cz1]):
                if kind[j] != FLUID:
                    continue
                rx = x[j] - sx
                rz = z[j] - sz
                d = rx * nx + rz * nz
                if d >= dmin or d < dlow:
                    continue
                tx = rx - d * nx
                tz = rz - d * nz
                if tx * tx + tz * tz > half * half:
                    continue
                vn = (u[j] - u[b]) * nx + (w[j] - w[b]) * nz
                if vn < 0.0:
                    u[j] -= vn * nx
                    w[j] -= vn * nz
                    um[j] = u[j]
                    wm[j] = w[j]
                    count += 1
    return count
