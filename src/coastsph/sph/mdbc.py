"""Modified dynamic boundary conditions (mDBC): ``physics.boundary = "mdbc"``.

With the plain dynamic boundary (``"dbc"``, Crespo et al. 2007, the paper's) the wall particles
evolve their density by the continuity equation like fluid, and the fluid is held off the wall
by the pressure they build up: a gap of 1-2 h opens between the water and the wall, and the wall
pressure is noisy.  mDBC sets the wall particles' density from the fluid instead, before every
force evaluation.  The extrapolated rule (English et al. 2022, Comput. Part. Mech. 9, 1-15, as in
DualSPHysics 5):

- each boundary particle b has a *ghost node* g mirrored across the wall surface into the
  fluid, r_g = r_b + 2 (r_s - r_b) with r_s the nearest point of the wall surface (fixed at
  build time; it moves with the particle's rigid motion);
- at g, the density and its gradient come from the fluid neighbours j by the first-order
  (kernel-gradient corrected) interpolation of Liu & Liu (2006):

      [ sum V W     sum V x_jg W     sum V z_jg W   ] [ rho_g    ]   [ sum m W   ]
      [ sum V W_x   sum V x_jg W_x   sum V z_jg W_x ] [ drho/dx  ] = [ sum m W_x ]
      [ sum V W_z   sum V x_jg W_z   sum V z_jg W_z ] [ drho/dz  ]   [ sum m W_z ]

  with V = m_j/rho_j, W = W(|r_g - r_j|), W_x its x derivative with respect to r_g,
  x_jg = x_j - x_g;
- the boundary particle takes rho_b = rho_g + (r_b - r_g) . grad rho_g; where the matrix is
  near singular (|det| < 1e-3, a ghost with few fluid neighbours) the zeroth-order Shepard value
  rho_b = sum m W / sum V W; with no fluid near the ghost rho_b = rho0.  As with the dynamic
  boundary, rho_b is not allowed below rho0.

So the wall's pressure is the fluid's, extrapolated: under standing water it is the
hydrostatic pressure at the wall particle's depth, and the water rests against the wall.  That is
``physics.wall_pressure = "extrapolated"`` (:func:`mdbc_update`).  It carries thin water badly:
where the ghost's support is cut by a free surface or is empty, the Shepard value or rho0 has no
term for the depth between ghost and wall, and a film one particle deep gets about a third of its
weight from the bed (docs/validation/walls.md, section 8).

The default, ``"carried"`` (:func:`carried_update`), takes each wall particle's pressure from
the fluid around the particle itself, each neighbour's pressure carried to it along gravity less
the wall's acceleration (Adami, Hu & Adams 2012): exact for water at rest however little of the
support it fills, with the same velocities as below.  The ghost offsets then give the wall
normal only.

Velocity.  A wall particle carries two velocities into the force pass, as Adami et al. (2012,
J. Comput. Phys. 231, 7057) separate them:

- *continuity* sees, with ``physics.wall_continuity = "mirrored"``, u_g (the Shepard velocity
  at the ghost; under "carried" around the wall particle) mirrored in the wall: tangential
  part kept, normal part reversed about the wall's.  That continues the flow into the wall
  without divergence, so an approaching particle is compressed and one sliding along the wall
  is not.  (Using the no-slip velocity 2 u_wall - u_g here instead continues the flow with
  divergence 2 du_n/dn: in the still tank the water then starts to circulate, 3.5 m/s after
  2 s, and particles cross the bed; docs/validation/walls.md.)
- *the viscous terms* see ``physics.wall_slip``: ``"no-slip"`` 2 u_wall - u_g, so that the
  velocity interpolated at the wall is the wall's; ``"free-slip"`` the mirrored velocity.

``physics.wall_slip = "wall"`` gives both terms the wall's own velocity (zero, or the paddle's),
as DualSPHysics 5.0's mDBC.  ``physics.wall_continuity = "wall"`` (the default) gives continuity
the wall's own velocity whatever the slip: the fluid's density then follows the kernel sum of its
positions, and the still tank drifts 0.008 m/s in 4 s instead of 0.05 m/s.

Nothing puts fluid back out of a wall: the walls hold the water by their pressure alone, and
each run counts the fluid found inside a wall at every output
(:meth:`coastsph.case.geometry.FlumeGeometry.fluid_inside_walls`; before issue 35 a position
guard moved particles out after every step).

Moving boundaries (the piston) translate their ghost nodes with them and carry their pressure
along g less their acceleration (:meth:`coastsph.sph.model.Model.wall_accelerations`); a flap,
which rotates, is not supported with mDBC.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .kernels import solve_first_order, wendland_fac, wendland_w
from .neighbours import stencil
from .particles import BUFFER, FLUID

DET_MIN = 1e-3     # below this |det| the first-order system is not used (Shepard instead)
SHEPARD_MIN = 0.1  # below this kernel sum sum V W at the ghost there is no fluid: rho0
FRONT_ONLY = True   # carried: fluid behind a wall particle's surface is not carried to it
FULL_SUPPORT = 0.9  # below this sum over fluid and wall the ghost is near the free surface:
                    # Shepard, not extrapolated


class WallVelocities(NamedTuple):
    """What :func:`mdbc_update` writes per particle: the velocity continuity sees, u, w (m/s),
    and the velocity the viscous terms see, uv, wv (m/s) - the fields of the same names of
    :class:`coastsph.sph.interaction.ParticleArrays` in the force pass under mDBC."""

    u: np.ndarray
    w: np.ndarray
    uv: np.ndarray
    wv: np.ndarray


@njit(inline="always", cache=True, fastmath=True)
def _wall_velocities(b, ug, wg, nx, nz, slip, wall_continuity, u, w, ou, ow, vu, vw):
    """The velocities wall particle b shows the force pass (``ou, ow, vu, vw``: the fields of
    :class:`WallVelocities`), from the fluid's velocity (ug, wg) interpolated for it and the wall normal (nx, nz): for
    continuity that velocity mirrored in the wall relative to the wall's (tangential part kept,
    normal part reversed - a divergence-free continuation of the flow into the wall), or with
    ``wall_continuity`` the wall's own; for the viscous terms 2 u_wall - u_g under no-slip
    (``slip`` 0: the velocity interpolated at the wall is the wall's), else the mirror."""
    uw = u[b]
    ww = w[b]
    du = ug - uw
    dw = wg - ww
    dn = du * nx + dw * nz
    ou[b] = uw + du - 2.0 * dn * nx
    ow[b] = ww + dw - 2.0 * dn * nz
    if slip == 0:
        vu[b] = 2.0 * uw - ug
        vw[b] = 2.0 * ww - wg
    else:
        vu[b] = ou[b]
        vw[b] = ow[b]
    if wall_continuity:
        ou[b] = uw
        ow[b] = ww


@njit(parallel=True, cache=True, fastmath=True)
def mdbc_update(pa, gx, gz, cells, h, rho0, slip, inside, out, wall_continuity=False):
    """Set rho of every boundary particle from its ghost node (see the module), and the
    velocities the force pass uses into ``out`` (:class:`WallVelocities`): ``out.u, out.w`` for
    continuity, ``out.uv, out.wv`` for the viscous terms (the particle's own for fluid; for
    walls see the module).  ``pa`` (:class:`coastsph.sph.interaction.ParticleArrays`): the state,
    of which x, z, u, w, rho, mass, kind are read and rho is written; ``pa.u, pa.w`` themselves
    are not changed: for a wall particle they are its wall velocity, zero or its motion's.
    ``gx, gz``: each particle's offset to its ghost node (m); ``cells``
    (:class:`coastsph.sph.interaction.CellList`): the cell list the state is sorted by (start,
    xmin, zmin, cell, ncx, ncz are used); ``h`` (m), ``rho0`` (kg/m^3).
    ``slip``: 0 no-slip, 1 free-slip, 2 the wall's own velocity; ``wall_continuity``:
    continuity sees the wall's own velocity whatever ``slip`` is (``physics.wall_continuity =
    "wall"``), so that a fluid particle's density keeps following its kernel sum, fixed wall
    particles included (docs/validation/packing.md).  ``inside`` receives 1 where
    the first-order system was used, 0.5 Shepard, 0 no fluid (a diagnostic)."""
    # parallel loop: arrays taken from the groups by attribute (see GROUPS_IN_PARALLEL in
    # coastsph.sph.interaction)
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
    ou = out.u
    ow = out.w
    vu = out.uv
    vw = out.wv
    n = x.shape[0]
    inv = 1.0 / cell
    alpha = 7.0 / (4.0 * math.pi * h * h)
    r2max = 4.0 * h * h
    for b in prange(n):
        ou[b] = u[b]
        ow[b] = w[b]
        vu[b] = u[b]
        vw[b] = w[b]
        if kind[b] == FLUID or kind[b] == BUFFER:
            continue   # (a buffer particle is no wall: its values are imposed)
        xg = x[b] + gx[b]
        zg = z[b] + gz[b]
        a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
        r0 = r1 = r2 = 0.0
        su = sw = 0.0
        sb = 0.0
        cx0, cx1, cz0, cz1 = stencil(xg, zg, xmin, zmin, inv, ncx, ncz)
        for cx in range(cx0, cx1):
            col = cx * ncz
            for j in range(cell_start[col + cz0], cell_start[col + cz1]):
                dx = x[j] - xg
                dz = z[j] - zg
                d2 = dx * dx + dz * dz
                if d2 >= r2max:
                    continue
                rr = math.sqrt(d2)
                if kind[j] != FLUID and kind[j] != BUFFER:
                    # the wall's share of the support (its volume at rest: the wall densities
                    # are being written)
                    sb += mass[j] / rho0 * wendland_w(rr, h, alpha)
                    continue
                wv = wendland_w(rr, h, alpha)
                fac = wendland_fac(rr, h, alpha)
                wx = -fac * dx          # d W / d x_g = fac (x_g - x_j)
                wz = -fac * dz
                vj = mass[j] / rho[j]
                a00 += vj * wv
                a01 += vj * dx * wv
                a02 += vj * dz * wv
                a10 += vj * wx
                a11 += vj * dx * wx
                a12 += vj * dz * wx
                a20 += vj * wz
                a21 += vj * dx * wz
                a22 += vj * dz * wz
                r0 += mass[j] * wv
                r1 += mass[j] * wx
                r2 += mass[j] * wz
                su += vj * wv * u[j]
                sw += vj * wv * w[j]
        if a00 < SHEPARD_MIN:
            rho[b] = rho0
            inside[b] = 0.0
            continue
        rg, gxr, gzr, det = solve_first_order(a00, a01, a02, a10, a11, a12, a20, a21, a22,
                                              r0, r1, r2)
        if abs(det) >= DET_MIN and a00 + sb >= FULL_SUPPORT:
            inside[b] = 1.0
        else:
            rg = r0 / a00
            inside[b] = 0.5
        rb = rg - (gx[b] * gxr + gz[b] * gzr) if inside[b] == 1.0 else rg
        rho[b] = rb if rb > rho0 else rho0
        if slip == 2:
            continue
        gl = math.sqrt(gx[b] * gx[b] + gz[b] * gz[b])
        nx = gx[b] / gl if gl > 0.0 else 0.0
        nz = gz[b] / gl if gl > 0.0 else 0.0
        _wall_velocities(b, su / a00, sw / a00, nx, nz, slip, wall_continuity, u, w, ou, ow, vu,
                         vw)


class WallLoad(NamedTuple):
    """What :func:`carried_update` needs beyond the state: Tait's B (Pa), rho0 (kg/m^3) and
    gamma, gravity g (m/s^2, pointing down), and each group's wall acceleration ax, az
    (m/s^2; arrays indexed by ``Particles.group``: zero for fixed walls, the paddle's for a
    moving group)."""

    b: float
    rho0: float
    gamma: float
    g: float
    ax: np.ndarray
    az: np.ndarray
    impedance: float = 0.0   # c0 (m/s) with physics.wall_riemann, else 0


@njit(parallel=True, cache=True, fastmath=True)
def carried_update(pa, group, gx, gz, cells, h, load, slip, inside, out, wall_continuity=False):
    """Set rho of every boundary particle b from the fluid around b itself, each fluid
    neighbour's pressure carried to b along the wall's acceleration field (Adami, Hu & Adams
    2012, J. Comput. Phys. 231, 7057, Eq. 27; ``physics.wall_pressure = "carried"``)::

        p_b = sum_j W_bj [p_j + rho_j (g - a_b) . (r_b - r_j)] / sum_j W_bj

    with g = (0, -g) and a_b the wall's acceleration (``load``, :class:`WallLoad`, by
    ``group``: each particle's ``Particles.group``), then rho_b
    from Tait; p_b is not allowed below 0 (rho_b not below rho0), as the dynamic boundary's.  In
    water at rest that is the hydrostatic pressure at b whatever part of b's support the water
    fills: a film one particle deep loads every wall layer that sees it with its weight, where
    the ghost-node extrapolation gave the deeper layers rho0 or a Shepard value without the
    depth between ghost and wall (docs/validation/walls.md, section 8).  A wall particle with
    no fluid within 2h takes rho0 and the wall's own velocity (``inside`` 0; 1 otherwise).

    Velocities as :func:`mdbc_update`, from the Shepard velocity u_s = sum W u_j / sum W around
    b instead of the ghost's: continuity sees u_s mirrored in the wall (normal from the ghost
    offset ``gx, gz``), the viscous terms 2 u_wall - u_s (``slip`` 0), the mirror (1) or the
    wall's own (2)."""
    x = pa.x
    z = pa.z
    u = pa.u
    w = pa.w
    rho = pa.rho
    kind = pa.kind
    cell_start = cells.start
    xmin = cells.xmin
    zmin = cells.zmin
    cell = cells.cell
    ncx = cells.ncx
    ncz = cells.ncz
    ou = out.u
    ow = out.w
    vu = out.uv
    vw = out.wv
    bb = load.b
    rho0 = load.rho0
    gamma = load.gamma
    g = load.g
    gax = load.ax
    gaz = load.az
    imp = load.impedance
    n = x.shape[0]
    inv = 1.0 / cell
    alpha = 7.0 / (4.0 * math.pi * h * h)
    r2max = 4.0 * h * h
    for b in prange(n):
        ou[b] = u[b]
        ow[b] = w[b]
        vu[b] = u[b]
        vw[b] = w[b]
        if kind[b] == FLUID or kind[b] == BUFFER:
            continue   # (a buffer particle is no wall: its values are imposed)
        xb = x[b]
        zb = z[b]
        # the field the pressure is carried along: gravity less the wall's acceleration
        fx = -gax[group[b]]
        fz = -g - gaz[group[b]]
        # the wall surface in front of b (its nearest point, half-way to the ghost) and the
        # normal into the water: fluid behind that surface (inside the wall) is not carried
        gl = math.sqrt(gx[b] * gx[b] + gz[b] * gz[b])
        nx = gx[b] / gl if gl > 0.0 else 0.0
        nz = gz[b] / gl if gl > 0.0 else 0.0
        sx = xb + 0.5 * gx[b]
        sz = zb + 0.5 * gz[b]
        s = sp = su = sw = 0.0
        cx0, cx1, cz0, cz1 = stencil(xb, zb, xmin, zmin, inv, ncx, ncz)
        for cx in range(cx0, cx1):
            col = cx * ncz
            for j in range(cell_start[col + cz0], cell_start[col + cz1]):
                if kind[j] != FLUID and kind[j] != BUFFER:
                    continue
                dx = xb - x[j]
                dz = zb - z[j]
                d2 = dx * dx + dz * dz
                if d2 >= r2max:
                    continue
                if FRONT_ONLY and (x[j] - sx) * nx + (z[j] - sz) * nz < 0.0:
                    continue
                wv = wendland_w(math.sqrt(d2), h, alpha)
                pj = bb * ((rho[j] / rho0) ** gamma - 1.0)
                if imp > 0.0:
                    # the solid-wall Riemann problem: water moving at the wall at normal speed
                    # v_n (away from it: v_n < 0) meets it at p_j + rho_j c v_n
                    # (physics.wall_riemann)
                    pj -= rho[j] * imp * ((u[j] - u[b]) * nx + (w[j] - w[b]) * nz)
                s += wv
                sp += wv * (pj + rho[j] * (fx * dx + fz * dz))
                su += wv * u[j]
                sw += wv * w[j]
        if s <= 0.0:
            rho[b] = rho0
            inside[b] = 0.0
            continue
        inside[b] = 1.0
        pb = sp / s
        rho[b] = rho0 * (pb / bb + 1.0) ** (1.0 / gamma) if pb > 0.0 else rho0
        if slip == 2:
            continue
        _wall_velocities(b, su / s, sw / s, nx, nz, slip, wall_continuity, u, w, ou, ow, vu,
                         vw)


def ghost_offsets(points: np.ndarray, surface) -> np.ndarray:
    """(n, 2) offsets r_g - r_b = 2 (r_s - r_b) of boundary points to their ghost nodes, with r_s
    the nearest point of ``surface`` (a shapely geometry: the wall lines the fluid touches)."""
    import shapely
    pts = shapely.points(points[:, 0], points[:, 1])
    lines = shapely.shortest_line(pts, surface)
    c = shapely.get_coordinates(lines).reshape(-1, 2, 2)
    return 2.0 * (c[:, 1, :] - c[:, 0, :])
