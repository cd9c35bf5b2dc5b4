"""The fused neighbour loops of one force evaluation.

:func:`build_interaction` is a small factory: the model options (:class:`Options`: viscosity
kind, SPS on/off and lagged, XSPH, density diffusion, artificial pressure) are closure constants,
so Numba compiles one specialised loop per combination with dead branches removed, and caches
each on disk.  :class:`Options` is the cache key.

Arrays travel in a few named groups (Numba named tuples), not as dozens of positional arguments:

- :class:`ParticleArrays` - the state a force evaluation reads (x, z, u, w, rho, mass, kind);
- :class:`PressureArrays` - p, p/rho^2 and 1/rho^2 from the equation of state;
- :class:`Stress` - the SPS stress (txx, txz, tzz) and eddy viscosity nut;
- :class:`CellList` - the cell-sorted index (cell_start) and the grid it refers to;
- :class:`Rates` - what the force pass returns: accelerations, density rate, XSPH velocity and
  the largest |h u.r / (r^2 + eta^2)| per particle (for the time step).

Scalar parameters travel in one float64 array built by :func:`pack_params` (indexed by the
``P_*`` constants below); the model and the tests both build it there.

The force pass walks each neighbour pair once (``sweep_column``): every term of the paper's
equations is m_b x (a scalar symmetric in a, b) x (a vector antisymmetric in a, b), or for
continuity and the velocity gradient m_b x (a product symmetric in a, b), so the pair's
contribution to b is the same expression with m_a in place of m_b (and the sign of the vector
flipped).  The term functions of :mod:`coastsph.sph.terms` are called with unit mass and the two
masses applied here; a new term must have that form (or go into a gather loop like
``sps_pass``).  Race-free in parallel: the particles are sorted by cell column; a column
sweep touches only its own column and the next, so the columns are cut into ``N_BLOCKS``
blocks of about equal work (:func:`column_blocks`), the blocks are swept in
parallel except their last columns, and then the last columns are swept in parallel.  The
blocks do not depend on the thread count, so neither does the summation order nor the result.
Each column is ordered by z (:mod:`coastsph.sph.neighbours`), so a particle's candidates are the
run of its own and the next column within one cell side in z, gathered without a branch; wall
particles with no fluid in their 3 x 3 cells are skipped.

Two passes per force evaluation when SPS is on and not lagged:
1. ``sps_pass`` (a gather loop) - velocity gradient (Eq. 9) of every fluid particle from its
   fluid neighbours and the SPS stress tau (Eq. 7-8);
2. the force pass - continuity (Eq. 12), pressure (Eq. 5), viscosity (Eq. 6 or Monaghan),
   SPS divergence (Eq. 10), XSPH (Eq. 11), the optional terms and the time-step criteria.
With ``sps_lagged`` (the default) the force pass also gathers the velocity gradient for the
next evaluation's stress, so an evaluation is one walk.

To add a pair term: write its pair function in :mod:`coastsph.sph.terms`, add its switch to
:class:`Options` (and :meth:`Options.from_physics`), its coefficients to ``PARAMS`` and
:func:`pack_params`, and call it in ``sweep_column`` under its switch (docs/extending.md).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .kernels import wendland_alpha, wendland_fac, wendland_w
from .neighbours import CELLS_PER_RADIUS, near_fluid, stencil
from .particles import FLUID
from .terms.artificial_pressure import artificial_pressure_pair
from .terms.continuity import continuity_pair
from .terms.density_diffusion import diffusion_pair
from .terms.pressure import pressure_pair
from .terms.sps import store_sps, velocity_gradient_pair
from .terms.viscosity import artificial_pair, laminar_pair
from .terms.xsph import xsph_pair

# ---------------------------------------------------------------------------- parameters
# the scalar parameters of a force evaluation, in the order of the prm array
PARAMS = (
    "h",         # smoothing length (m)
    "alpha",     # Wendland normalisation 7 / (4 pi h^2) (1/m^2)
    "nu0",       # laminar kinematic viscosity (m^2/s)
    "avisc",     # Monaghan artificial-viscosity alpha (-)
    "c0",        # speed of sound (m/s)
    "rho0",      # reference density (kg/m^3)
    "gamma",     # Tait exponent (-)
    "g",         # gravity (m/s^2)
    "eps",       # XSPH epsilon (-)
    "eta2",      # 0.01 h^2 (m^2)
    "csdl2",     # (Cs Delta)^2 (m^2)
    "cidl2",     # C_I Delta^2 (m^2)
    "dd",        # 2 delta h c0, density diffusion (m^2/s)
    "ddh",       # rho0 g / c0^2, its hydrostatic part (kg/m^4)
    "ap_eps",    # artificial-pressure coefficient (-)
    "ap_iwdp",   # 1 / W(Delta p), artificial pressure (m^2)
)
(P_H, P_ALPHA, P_NU0, P_AVISC, P_C0, P_RHO0, P_GAMMA, P_G, P_EPS, P_ETA2, P_CSDL2, P_CIDL2, P_DD,
 P_DDH, P_AP_EPS, P_AP_IWDP) = range(len(PARAMS))
N_PRM = len(PARAMS)


def pack_params(*, h: float, c0: float, spacing: float, rho0: float = 1000.0,
                gamma: float = 7.0, g: float = 9.81, nu0: float = 1.0e-6,
                alpha_visc: float = 0.01, xsph_eps: float = 0.5, cs_smagorinsky: float = 0.12,
                ci_blinn: float = 0.00066, density_diffusion: float = 0.0,
                artificial_pressure: float = 0.0) -> np.ndarray:
    """The prm array of a force evaluation from physical values (SI; the keyword names and
    defaults are those of :class:`coastsph.sph.settings.PhysicsParams`).  ``spacing`` is the initial
    particle spacing Delta (m): the SPS length scale and the artificial pressure's Delta p."""
    prm = np.zeros(N_PRM)
    prm[P_H] = h
    prm[P_ALPHA] = wendland_alpha(h)
    prm[P_NU0] = nu0
    prm[P_AVISC] = alpha_visc
    prm[P_C0] = c0
    prm[P_RHO0] = rho0
    prm[P_GAMMA] = gamma
    prm[P_G] = g
    prm[P_EPS] = xsph_eps
    prm[P_ETA2] = 0.01 * h * h
    prm[P_CSDL2] = (cs_smagorinsky * spacing) ** 2
    prm[P_CIDL2] = ci_blinn * spacing ** 2
    prm[P_DD] = 2.0 * density_diffusion * h * c0
    prm[P_DDH] = rho0 * g / (c0 * c0)
    prm[P_AP_EPS] = artificial_pressure
    prm[P_AP_IWDP] = 1.0 / wendland_w(spacing, h, wendland_alpha(h))
    return prm


def physics_params(physics, h: float, c0: float, spacing: float) -> np.ndarray:
    """:func:`pack_params` from a :class:`coastsph.sph.settings.PhysicsParams`."""
    ph = physics
    return pack_params(h=h, c0=c0, spacing=spacing, rho0=ph.rho0, gamma=ph.gamma, g=ph.gravity,
                       nu0=ph.nu0, alpha_visc=ph.alpha_visc, xsph_eps=ph.xsph_eps,
                       cs_smagorinsky=ph.cs_smagorinsky, ci_blinn=ph.ci_blinn,
                       density_diffusion=ph.density_diffusion,
                       artificial_pressure=ph.artificial_pressure)


@dataclass(frozen=True)
class Options:
    """The compile-time choices of the force pass (each combination is compiled once)."""

    viscosity: str = "laminar"        # "laminar" (Eq. 6) or "artificial" (Monaghan 1992)
    sps: bool = True                  # SPS stress (Eq. 7-10)
    sps_lagged: bool = True           # stress from the previous evaluation's gradient
    xsph: bool = True                 # XSPH velocity (Eq. 11)
    diffusion: bool = False           # density diffusion (delta-SPH)
    artificial_pressure: bool = False  # Monaghan (2000) tensile correction
    wall_viscous_velocity: bool = False  # mDBC: the viscous terms read ParticleArrays.uv, wv

    def __post_init__(self):
        if self.viscosity not in ("laminar", "artificial"):
            raise ValueError(f"unknown viscosity {self.viscosity!r}")

    @classmethod
    def from_physics(cls, physics) -> "Options":
        ph = physics
        return cls(viscosity=ph.viscosity, sps=ph.sps, sps_lagged=ph.sps and ph.sps_lagged,
                   xsph=ph.xsph_eps > 0, diffusion=ph.density_diffusion > 0,
                   artificial_pressure=ph.artificial_pressure > 0,
                   wall_viscous_velocity=ph.boundary == "mdbc")

    @property
    def lagged(self) -> bool:
        return self.sps and self.sps_lagged


# ---------------------------------------------------------------------------- array groups
class ParticleArrays(NamedTuple):
    """The state a force evaluation reads: positions (m), velocities (m/s), density (kg/m^3),
    mass (kg/m), kind (coastsph.sph.particles codes), and the velocities the viscous terms see
    (m/s): the same arrays as u, w except under mDBC, where a wall particle's continuity
    velocity (u, w) and viscous velocity (uv, wv) differ (:mod:`coastsph.sph.mdbc`)."""

    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    uv: np.ndarray
    wv: np.ndarray

    @classmethod
    def of(cls, p) -> "ParticleArrays":
        """The arrays of a :class:`coastsph.sph.particles.Particles`."""
        return cls(p.x, p.z, p.u, p.w, p.rho, p.mass, p.kind, p.u, p.w)


class PressureArrays(NamedTuple):
    """p (Pa), p / rho^2 and 1 / rho^2 per particle."""

    p: np.ndarray
    pr2: np.ndarray
    irho2: np.ndarray

    @classmethod
    def of(cls, p, rho) -> "PressureArrays":
        irho2 = 1.0 / (rho * rho)
        return cls(p, p * irho2, irho2)


class Stress(NamedTuple):
    """SPS stress tau_xx, tau_xz, tau_zz (Pa) and eddy viscosity nu_t (m^2/s); as the lagged
    pass's output, first the velocity gradient sums, then the stress formed from them."""

    txx: np.ndarray
    txz: np.ndarray
    tzz: np.ndarray
    nut: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> "Stress":
        return cls(*(np.zeros(n) for _ in range(4)))


@njit(cache=True)
def two_column_capacity(cell_start, ncx, ncz):
    """The most particles in two adjacent cell columns (at least 1): the longest candidate list
    a particle of a column sweep can have."""
    cap = 1
    for c in range(ncx):
        c2 = min(c + 2, ncx)
        cap = max(cap, cell_start[c2 * ncz] - cell_start[c * ncz])
    return cap


class CellList(NamedTuple):
    """Particles sorted by cell: cell c holds cell_start[c] .. cell_start[c + 1] - 1; cells are
    column-major (c = cx * ncz + cz) on the grid of origin (xmin, zmin) and side ``cell`` (m).
    ``zs``: each particle's z (m) at the sort, by which every column is ordered
    (:func:`coastsph.sph.neighbours.sort_by_cell`); ``near``: 1 where fluid was stored in the
    particle's 3 x 3 cells at the sort (:func:`coastsph.sph.neighbours.near_fluid`; a wall particle
    with 0 is skipped); ``capacity``: the force pass's candidate scratch length
    (:func:`two_column_capacity`).  No particle may have moved more than cell / 2 - h from where it was
    sorted (the model re-sorts before that)."""

    start: np.ndarray
    xmin: float
    zmin: float
    cell: float
    ncx: int
    ncz: int
    zs: np.ndarray
    near: np.ndarray
    capacity: int

    @classmethod
    def of(cls, cell_start, grid, zs, kind) -> "CellList":
        """The cell list of particles just sorted (``zs`` their z, ``kind`` their kinds)."""
        ncx, ncz = int(grid.ncx), int(grid.ncz)
        return cls(cell_start, float(grid.xmin), float(grid.zmin), float(grid.cell), ncx, ncz,
                   zs, near_fluid(cell_start, kind, ncx, ncz, FLUID),
                   int(two_column_capacity(cell_start, ncx, ncz)))


class Rates(NamedTuple):
    """What a force pass writes: accelerations ax, az (m/s^2), density rate drho (kg/m^3/s),
    the XSPH velocity vx, vz (m/s) and the largest |h u_ab.r_ab / (r^2 + eta^2)| (m/s)."""

    ax: np.ndarray
    az: np.ndarray
    drho: np.ndarray
    vx: np.ndarray
    vz: np.ndarray
    visc_max: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> "Rates":
        return cls(*(np.zeros(n) for _ in range(6)))


# GROUPS_IN_PARALLEL: inside an @njit(parallel=True) function, take each array out of its group
# by attribute into a local (``x = pa.x``) before the prange loops.  Numba (0.59-0.68) silently
# drops writes made through a named tuple inside a prange body - tuple unpacking
# (``x, z = pa``) or ``pa.x[i] = ...`` (numba issues 5872, 7135).  Passing a whole group to a
# non-parallel @njit function called from the loop (``sweep_column``) is safe.  The reference
# tests of tests/unit/test_terms.py catch a violation (the outputs stay NaN).

# the column sweep reaches one cell column and one cell row either side: radius-wide cells
if CELLS_PER_RADIUS != 1:  # pragma: no cover - a configuration error caught at import
    raise ImportError("sweep_column assumes cells one kernel radius wide (CELLS_PER_RADIUS = 1)")

N_BLOCKS = 64   # column blocks of a force pass: fixed, so the summation order (and the result)
                # does not depend on the thread count

BOUNDARY_WEIGHT = 0.25   # work of a boundary particle in a force pass relative to a fluid one

_CACHE: dict = {}


@njit(inline="always", cache=True)
def gather_candidates(a, a1, n1, has_next, lo_ptr, x, z, zs, reach, r2max, buf):
    """The partners of particle ``a`` (stored in a column ending before ``a1``) that a column
    sweep evaluates: those after it in its own column and, if ``has_next``, those of the next
    column (stored up to ``n1``), within 2h (``r2max``), gathered into ``buf`` without a branch
    (in a disordered flow about half the candidates are in reach, and a branch on each would be
    mispredicted half the time).  Both runs are windows in the z of the last sort (``zs``),
    one cell side (``reach``) either side of a; ``lo_ptr`` is the next column's first particle
    within reach below the previous a of the column, and slides up.  Returns (the count
    gathered, the new lo_ptr)."""
    xa = x[a]
    za = z[a]
    zsa = zs[a]
    ztop = zsa + reach
    k = 0
    for b in range(a + 1, a1):
        if zs[b] >= ztop:
            break
        dx = xa - x[b]
        dz = za - z[b]
        buf[k] = b
        k += np.int64(dx * dx + dz * dz < r2max)
    if has_next:
        zbot = zsa - reach
        while lo_ptr < n1 and zs[lo_ptr] <= zbot:
            lo_ptr += 1
        for b in range(lo_ptr, n1):
            if zs[b] >= ztop:
                break
            dx = xa - x[b]
            dz = za - z[b]
            buf[k] = b
            k += np.int64(dx * dx + dz * dz < r2max)
    return k, lo_ptr


@njit(inline="always", cache=True)
def column_span(c, cells):
    """Column ``c`` of ``cells`` (a :class:`CellList`) as a column sweep walks it: its particles
    a0 .. a1 - 1, whether a column follows it, and that column's end n1 (a1 if none).
    Returns (a0, a1, has_next, n1)."""
    start = cells.start
    col = c * cells.ncz
    a0 = start[col]
    a1 = start[col + cells.ncz]
    has_next = c + 1 < cells.ncx
    n1 = start[col + 2 * cells.ncz] if has_next else a1
    return a0, a1, has_next, n1


@njit(cache=True)
def column_blocks(cell_start, ncx, ncz, nblocks, kind):
    """Split the ncx cell columns into at most ``nblocks`` contiguous blocks of about equal work
    (a fluid particle counts 1, a boundary particle BOUNDARY_WEIGHT: it interacts with its fluid
    neighbours only), each at least two columns wide (one block if there are fewer than four
    columns) and no lighter than the heaviest two adjacent columns (so that a static split of the
    blocks over the threads is balanced).  Returns the block bounds (column indices, first 0, last ncx)."""
    cum = np.zeros(ncx + 1)
    for c in range(ncx):
        wsum = 0.0
        for a in range(cell_start[c * ncz], cell_start[(c + 1) * ncz]):
            wsum += 1.0 if kind[a] == FLUID else BOUNDARY_WEIGHT
        cum[c + 1] = cum[c] + wsum
    total = cum[ncx]
    # blocks no lighter than the heaviest two adjacent columns, so they can be of equal work
    wmax2 = 0.0
    for c in range(ncx - 1):
        wmax2 = max(wmax2, cum[c + 2] - cum[c])
    if wmax2 > 0.0:
        nblocks = max(1, min(nblocks, int(total // wmax2)))
    bounds = np.empty(nblocks + 1, dtype=np.int64)
    bounds[0] = 0
    k = 1
    c = 0
    for j in range(1, nblocks):
        target = total * j / nblocks
        while c < ncx and cum[c] < target:
            c += 1
        b = max(c, bounds[k - 1] + 2)
        if b > ncx - 2:
            break
        bounds[k] = b
        k += 1
    bounds[k] = ncx
    return bounds[:k + 1]


@dataclass(frozen=True)
class Interaction:
    """The compiled loops for one :class:`Options`:

    - ``force_pass(pa, pres, tau, cells, prm, out, grad)`` - one force evaluation into ``out``
      (:class:`Rates`).  Lagged SPS: ``tau`` is the stress used, ``grad`` receives the stress for
      the next evaluation; otherwise ``grad`` is not touched (pass ``tau``).
    - ``sps_pass(pa, cells, prm, tau)`` - the fresh SPS stress into ``tau`` (SPS not lagged).
    """

    options: Options
    force_pass: object
    sps_pass: object


def build_interaction(options: Options | None = None) -> Interaction:
    """The compiled :class:`Interaction` for ``options`` (default :class:`Options`), built once
    per combination."""
    opts = Options() if options is None else options
    if opts in _CACHE:
        return _CACHE[opts]
    use_laminar = opts.viscosity == "laminar"
    use_sps = opts.sps
    use_xsph = opts.xsph
    use_dd = opts.diffusion
    use_ap = opts.artificial_pressure
    lagged_sps = opts.lagged
    wall_visc = opts.wall_viscous_velocity

    @njit(parallel=True, cache=True, error_model="numpy", fastmath=True)
    def sps_pass(pa, cells, prm, tau):
        # parallel loops: arrays taken from the groups by attribute (see GROUPS_IN_PARALLEL)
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
        txx = tau.txx
        txz = tau.txz
        tzz = tau.tzz
        nut = tau.nut
        n = x.shape[0]
        inv = 1.0 / cell
        h = prm[P_H]
        alpha = prm[P_ALPHA]
        r2max = 4.0 * h * h
        cs_dl2 = prm[P_CSDL2]
        ci_dl2 = prm[P_CIDL2]
        for a in prange(n):
            if kind[a] != FLUID:
                store_sps(a, 0.0, 0.0, 0.0, 0.0, rho[a], cs_dl2, ci_dl2, txx, txz, tzz, nut)
                continue
            xa = x[a]
            za = z[a]
            ua = u[a]
            wa = w[a]
            dudx = 0.0
            dudz = 0.0
            dwdx = 0.0
            dwdz = 0.0
            cx0, cx1, cz0, cz1 = stencil(xa, za, xmin, zmin, inv, ncx, ncz)
            for cx in range(cx0, cx1):
                col = cx * ncz
                for b in range(cell_start[col + cz0], cell_start[col + cz1]):
                    dx = xa - x[b]
                    dz = za - z[b]
                    r2 = dx * dx + dz * dz
                    if r2 >= r2max or b == a or kind[b] != FLUID:
                        continue
                    fac = wendland_fac(math.sqrt(r2), h, alpha)
                    g1, g2, g3, g4 = velocity_gradient_pair(mass[b] / rho[b], ua - u[b],
                                                            wa - w[b], fac * dx, fac * dz)
                    dudx += g1
                    dudz += g2
                    dwdx += g3
                    dwdz += g4
            store_sps(a, dudx, dudz, dwdx, dwdz, rho[a], cs_dl2, ci_dl2, txx, txz, tzz, nut)

    def sweep_column(c, pa, pres, tau, cells, prm, out, grad, buf):
        """Every pair whose lower-indexed member is stored in column ``c``: the pairs inside
        column ``c`` (b > a) and those with column ``c + 1``.  Each pair's contribution is added
        to a and its reaction to b.  Writes only to the particles of columns c and c + 1.

        The columns are ordered by the z of the last sort (``cells.zs``), so a particle's
        candidates in a column are the contiguous run within one cell side of it in z (a
        sliding window in the next column).  The candidates within 2h are first gathered into
        ``buf`` (scratch, at least as long as two columns) without a branch, then the pairs
        are evaluated: in a disordered flow about half the candidates are in reach, and a
        branch on each would be mispredicted half the time (it cost a third of the pass)."""
        x, z, u, w, rho, mass, kind, uv, wv = pa
        pr2 = pres.pr2
        irho2 = pres.irho2
        txx, txz, tzz, _ = tau
        zs = cells.zs
        near = cells.near
        reach = cells.cell
        fx, fz, drho, xu, xw, vmax = out
        gxx, gxz, gzx, gzz = grad
        h = prm[P_H]
        alpha = prm[P_ALPHA]
        nu0 = prm[P_NU0]
        avisc = prm[P_AVISC]
        c0 = prm[P_C0]
        rho0 = prm[P_RHO0]
        gam = prm[P_GAMMA]
        eta2 = prm[P_ETA2]
        dd_coef = prm[P_DD]
        dd_h = prm[P_DDH]
        ap_eps = prm[P_AP_EPS]
        ap_iwdp = prm[P_AP_IWDP]
        r2max = 4.0 * h * h
        cexp = 0.5 * (gam - 1.0)
        a0, a1, has_next, n1 = column_span(c, cells)
        lo_ptr = a1          # the first particle of column c + 1 within reach below a
        for a in range(a0, a1):
            if near[a] == 0:
                continue   # a dry wall particle: no fluid within 2h
            xa = x[a]
            za = z[a]
            k, lo_ptr = gather_candidates(a, a1, n1, has_next, lo_ptr, x, z, zs, reach, r2max,
                                          buf)
            if k == 0:
                continue
            ua = u[a]
            wa = w[a]
            rhoa = rho[a]
            ma = mass[a]
            fa = kind[a] == FLUID
            if wall_visc:
                uva = uv[a]
                wva = wv[a]
            pa_ = pr2[a]
            ira2 = irho2[a]
            sa_xx = txx[a] * ira2
            sa_xz = txz[a] * ira2
            sa_zz = tzz[a] * ira2
            ca = 0.0 if use_laminar else c0 * (rhoa / rho0) ** cexp
            dra = 0.0
            fxa = 0.0
            fza = 0.0
            xua = 0.0
            xwa = 0.0
            vma = 0.0
            g1a = 0.0
            g2a = 0.0
            g3a = 0.0
            g4a = 0.0
            for kk in range(k):
                b = buf[kk]
                dx = xa - x[b]
                dz = za - z[b]
                r2 = dx * dx + dz * dz
                fb = kind[b] == FLUID
                if not (fa or fb):
                    continue   # boundary-boundary pairs do not interact
                rr = math.sqrt(r2)
                fac = wendland_fac(rr, h, alpha)
                gx = fac * dx
                gz = fac * dz
                mb = mass[b]
                rhob = rho[b]
                dux = ua - u[b]
                duz = wa - w[b]
                # continuity: m_b u_ab.grad_a W to a, m_a u_ab.grad_a W to b
                dra += continuity_pair(mb, dux, duz, gx, gz)
                drho[b] += continuity_pair(ma, dux, duz, gx, gz)
                irs = 1.0 / (rhoa + rhob)
                ire = 1.0 / (r2 + eta2)
                if wall_visc and not (fa and fb):
                    # a wall pair under mDBC: the viscous terms see the wall's
                    # physics.wall_slip velocity, continuity the mirrored one
                    dux = uva - uv[b]
                    duz = wva - wv[b]
                mu = h * (dux * dx + duz * dz) * ire
                amu = abs(mu)
                # momentum per unit mass of the partner: t to a (times m_b), -t to b
                pb_ = pr2[b]
                sg = pressure_pair(1.0, pa_, pb_)
                if use_ap:
                    wr = wendland_w(rr, h, alpha) * ap_iwdp
                    sg += artificial_pressure_pair(1.0, ap_eps, pa_, pb_, wr)
                if not use_laminar:
                    cb = c0 * (rhob / rho0) ** cexp
                    sg += artificial_pair(1.0, avisc, 0.5 * (ca + cb), irs, mu)
                tx = sg * gx
                tz = sg * gz
                if use_laminar:
                    lv = laminar_pair(1.0, nu0, irs, fac * r2, ire)
                    tx += lv * dux
                    tz += lv * duz
                if fa and fb:
                    if use_dd:
                        dd = diffusion_pair(dd_coef, 1.0, rhoa - rhob, -dd_h * dz,
                                            fac * r2, ire)
                        dra += dd * (mb / rhob)
                        drho[b] -= dd * (ma / rhoa)
                    if use_sps:
                        irb2 = irho2[b]
                        sxx = sa_xx + txx[b] * irb2
                        sxz = sa_xz + txz[b] * irb2
                        szz = sa_zz + tzz[b] * irb2
                        tx += sxx * gx + sxz * gz
                        tz += sxz * gx + szz * gz
                        if lagged_sps:
                            g1, g2, g3, g4 = velocity_gradient_pair(1.0, dux, duz, gx, gz)
                            vb = mb / rhob
                            va = ma / rhoa
                            g1a += vb * g1
                            g2a += vb * g2
                            g3a += vb * g3
                            g4a += vb * g4
                            gxx[b] += va * g1
                            gxz[b] += va * g2
                            gzx[b] += va * g3
                            gzz[b] += va * g4
                    if use_xsph:
                        xs = xsph_pair(1.0, irs, wendland_w(rr, h, alpha))
                        xua -= mb * xs * dux
                        xwa -= mb * xs * duz
                        xu[b] += ma * xs * dux
                        xw[b] += ma * xs * duz
                if fa:
                    fxa += mb * tx
                    fza += mb * tz
                    if amu > vma:
                        vma = amu
                if fb:
                    fx[b] -= ma * tx
                    fz[b] -= ma * tz
                    if amu > vmax[b]:
                        vmax[b] = amu
            drho[a] += dra
            if fa:
                fx[a] += fxa
                fz[a] += fza
                xu[a] += xua
                xw[a] += xwa
                if vma > vmax[a]:
                    vmax[a] = vma
                if lagged_sps:
                    gxx[a] += g1a
                    gxz[a] += g2a
                    gzx[a] += g3a
                    gzz[a] += g4a

    sweep_column = njit(cache=True, error_model="numpy", fastmath=True)(_named(sweep_column, opts))

    def force_pass(pa, pres, tau, cells, prm, out, grad):
        kind = pa.kind
        u = pa.u
        w = pa.w
        rho = pa.rho
        ax = out.ax
        az = out.az
        drho = out.drho
        vx = out.vx
        vz = out.vz
        visc_max = out.visc_max
        ntxx = grad.txx
        ntxz = grad.txz
        ntzz = grad.tzz
        nnut = grad.nut
        n = kind.shape[0]
        g = prm[P_G]
        eps = prm[P_EPS]
        cs_dl2 = prm[P_CSDL2]
        ci_dl2 = prm[P_CIDL2]
        # the outputs accumulate the pair sums: ax, az forces; vx, vz the XSPH sums;
        # grad the velocity gradient (lagged SPS)
        for a in prange(n):
            ax[a] = 0.0
            az[a] = 0.0
            drho[a] = 0.0
            vx[a] = 0.0
            vz[a] = 0.0
            visc_max[a] = 0.0
            if lagged_sps:
                ntxx[a] = 0.0
                ntxz[a] = 0.0
                ntzz[a] = 0.0
                nnut[a] = 0.0
        bounds = column_blocks(cells.start, cells.ncx, cells.ncz, N_BLOCKS, kind)
        nb = bounds.shape[0] - 1
        cap = cells.capacity
        # phase 1: each block sweeps its columns but the last; phase 2: the last columns
        for phase in range(2):
            for k in prange(nb):
                buf = np.empty(cap, dtype=np.int64)   # the block's candidate scratch
                c_first = bounds[k] if phase == 0 else bounds[k + 1] - 1
                c_end = bounds[k + 1] - 1 if phase == 0 else bounds[k + 1]
                for c in range(c_first, c_end):
                    sweep_column(c, pa, pres, tau, cells, prm, out, grad, buf)
        for a in prange(n):
            if kind[a] == FLUID:
                az[a] -= g
                vx[a] = u[a] + eps * vx[a]
                vz[a] = w[a] + eps * vz[a]
                if lagged_sps:
                    store_sps(a, ntxx[a], ntxz[a], ntzz[a], nnut[a], rho[a], cs_dl2, ci_dl2,
                              ntxx, ntxz, ntzz, nnut)
            else:
                vx[a] = u[a]
                vz[a] = w[a]
                if lagged_sps:
                    store_sps(a, 0.0, 0.0, 0.0, 0.0, rho[a], cs_dl2, ci_dl2, ntxx, ntxz, ntzz,
                              nnut)

    force_pass = njit(parallel=True, cache=True, error_model="numpy",
                      fastmath=True)(_named(force_pass, opts))
    _cache_by_options(force_pass, opts)
    built = Interaction(opts, force_pass, sps_pass if use_sps and not lagged_sps else None)
    _CACHE[opts] = built
    return built


def _named(func, opts: Options):
    """``func`` with its qualified name tagged by ``opts``.  Numba names a compiled function's
    symbols (its parallel regions' too) after it and a counter of the process that compiled it:
    two option sets' force passes compiled in different processes could then carry the same
    names, and when both were loaded from the cache into one process the second ran the first's
    parallel region (tests/unit/test_terms.py caught it: the lagged SPS gradient read zero).
    The tag also gives each option set cache files of its own."""
    func.__qualname__ = f"{func.__qualname__}_{_options_tag(opts)[:12]}"
    return func


def _options_tag(opts: Options) -> str:
    """A digest that names an option set in the cache (the same in every process)."""
    return hashlib.sha256(repr(opts).encode()).hexdigest()


def _cache_by_options(kernel, opts: Options) -> None:
    """Key ``kernel``'s on-disk cache by ``opts`` instead of by its closure's contents.

    Numba keys a cached closure by a serialisation of its cells.  ``force_pass`` closes over
    ``sweep_column``, another compiled function, whose serialised form carries a random
    per-process id and the signatures compiled so far: the key never matched, so every new
    process compiled the force pass again (about 5 s on 2 cores, each ``coastsph run``, sweep
    member and CLI test) and appended one more entry to the cache index.  Every cell of
    ``force_pass`` (and of ``sweep_column`` inside it) is a function of the options and of this
    module's code, so the options name the compiled kernel exactly; numba still checks this
    file's time stamp, and the bytecode hash stays in the key.  Each option set has cache files
    of its own (its name is tagged, :func:`_named`), so that processes compiling different
    option sets at once (a sweep's workers) never write the same file.  Should numba's cache
    internals change, the kernel keeps numba's own cache (correct, compiled in every process).
    """
    try:
        from numba.core.caching import FunctionCache
    except ImportError:   # pragma: no cover - numba moved its cache classes
        return
    tag = _options_tag(opts)

    class _OptionsCache(FunctionCache):
        def _index_key(self, sig, codegen):
            digest = hashlib.sha256(self._py_func.__code__.co_code).hexdigest()
            return (sig, codegen.magic_tuple(), (digest, tag))

    try:
        kernel._cache = _OptionsCache(kernel.py_func)
    except (AttributeError, TypeError):   # pragma: no cover - numba changed its internals
        return


@njit(parallel=True, cache=True)
def timestep_limits(ax, az, visc_max, rho, kind, h, c0, rho0, gamma):
    """Force and CFL-viscous limits of Monaghan & Kos (1999), as in SPHysics (s):
    dt_f = min_a sqrt(h / |f_a|),  dt_cv = min_a h / (c_a + max_b |h u_ab.r_ab / (r_ab^2 + eta^2)|)."""
    n = ax.shape[0]
    dtf = np.full(n, np.inf)
    dtcv = np.full(n, np.inf)
    cexp = 0.5 * (gamma - 1.0)
    for i in prange(n):
        if kind[i] == FLUID:
            f = math.sqrt(ax[i] * ax[i] + az[i] * az[i])
            if f > 0.0:
                dtf[i] = math.sqrt(h / f)
            dtcv[i] = h / (c0 * (rho[i] / rho0) ** cexp + visc_max[i])
    return dtf.min(), dtcv.min()
