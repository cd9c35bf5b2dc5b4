"""The fused neighbour loops of one force evaluation.

:func:`build_interaction` is a small factory: the model options (viscosity kind, SPS on/off,
XSPH on/off, density diffusion on/off) are closure constants, so Numba compiles one specialised
loop per combination with dead branches removed, and caches each on disk.

The force pass walks each neighbour pair once (``sweep_column``): every term of the paper's
equations is m_b x (a scalar symmetric in a, b) x (a vector antisymmetric in a, b), or for
continuity and the velocity gradient m_b x (a product symmetric in a, b), so the pair's
contribution to b is the same expression with m_a in place of m_b (and the sign of the vector
flipped).  The term functions of :mod:`coastsph.terms` are called with unit mass and the two
masses applied here; a new term must have that form (or go into a gather loop like
:func:`sps_pass`).  Race-free in parallel: the particles are sorted by cell column; a column
sweep touches only its own column and the next, so the columns are cut into ``N_BLOCKS``
blocks of about equal work (:func:`column_blocks`), the blocks are swept in
parallel except their last columns, and then the last columns are swept in parallel.  The
blocks do not depend on the thread count, so neither does the summation order nor the result.
Walking each pair once halves the kernel and term evaluations of the former gather loop
(measured in benchmarks/throughput.py, README "Performance").

Two passes per force evaluation when SPS is on and not lagged:
1. :func:`sps_pass` (a gather loop) - velocity gradient (Eq. 9) of every fluid particle from its
   fluid neighbours and the SPS stress tau (Eq. 7-8);
2. the force pass - continuity (Eq. 12), pressure (Eq. 5), viscosity (Eq. 6 or Monaghan),
   SPS divergence (Eq. 10), XSPH (Eq. 11) and the time-step criteria.
With ``sps_lagged`` (the default) the force pass also gathers the velocity gradient for the
next evaluation's stress, so an evaluation is one walk.

Scalar parameters travel in one float64 array ``prm``, indexed by the constants below.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .kernels import wendland_fac, wendland_w
from .neighbours import CELLS_PER_RADIUS, stencil
from .terms.continuity import continuity_pair
from .terms.density_diffusion import diffusion_pair
from .terms.pressure import pressure_pair
from .terms.sps import store_sps, velocity_gradient_pair
from .terms.viscosity import artificial_pair, laminar_pair
from .terms.xsph import xsph_pair

FLUID = 0
FIXED = 1
MOVING = 2

# indices into prm
(P_H, P_ALPHA, P_NU0, P_AVISC, P_C0, P_RHO0, P_GAMMA, P_G, P_EPS, P_ETA2, P_CSDL2, P_CIDL2, P_DD,
 P_DDH) = range(14)
N_PRM = 14

# the column sweep reaches one cell column and one cell row either side: radius-wide cells
assert CELLS_PER_RADIUS == 1, "sweep_column assumes cells one kernel radius wide"

N_BLOCKS = 64   # column blocks of a force pass: fixed, so the summation order (and the result)
                # does not depend on the thread count

_CACHE: dict = {}


BOUNDARY_WEIGHT = 0.25   # work of a boundary particle in a force pass relative to a fluid one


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


def build_interaction(viscosity: str = "laminar", sps: bool = True, xsph: bool = True,
                      diffusion: bool = False):
    """Return ``(sps_pass, force_pass)`` compiled for the given options."""
    key = (viscosity, bool(sps), bool(xsph), bool(diffusion))
    if key in _CACHE:
        return _CACHE[key]
    if viscosity not in ("laminar", "artificial"):
        raise ValueError(f"unknown viscosity {viscosity!r}")
    use_laminar = viscosity == "laminar"
    use_sps = bool(sps)
    use_xsph = bool(xsph)
    use_dd = bool(diffusion)

    @njit(parallel=True, cache=True, error_model="numpy", fastmath=True)
    def sps_pass(x, z, u, w, rho, mass, kind, cell_start, xmin, zmin, cell, ncx, ncz, prm,
                 txx, txz, tzz, nut):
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

    def make_force_pass(lagged_sps):
        @njit(cache=True, error_model="numpy", fastmath=True)
        def sweep_column(c, x, z, u, w, rho, pr2, irho2, mass, kind, txx, txz, tzz, cell_start, ncx,
                         ncz, prm, fx, fz, drho, xu, xw, vmax, gxx, gxz, gzx, gzz):
            """Every pair whose lower-indexed member is stored in column ``c``: the pairs inside
            column ``c`` (b > a) and those with column ``c + 1``.  Each pair's contribution is added
            to a and its reaction to b.  Writes only to the particles of columns c and c + 1."""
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
            r2max = 4.0 * h * h
            cexp = 0.5 * (gam - 1.0)
            col = c * ncz
            nxt = col + ncz
            has_next = c + 1 < ncx
            for r in range(ncz):
                lo = max(r - 1, 0)
                hi = min(r + 2, ncz)
                end_same = cell_start[col + hi]
                for a in range(cell_start[col + r], cell_start[col + r + 1]):
                    xa = x[a]
                    za = z[a]
                    ua = u[a]
                    wa = w[a]
                    rhoa = rho[a]
                    ma = mass[a]
                    fa = kind[a] == FLUID
                    pa = pr2[a]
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
                    for part in range(2):
                        if part == 0:
                            b0 = a + 1
                            b1 = end_same
                        else:
                            if not has_next:
                                break
                            b0 = cell_start[nxt + lo]
                            b1 = cell_start[nxt + hi]
                        for b in range(b0, b1):
                            dx = xa - x[b]
                            dz = za - z[b]
                            r2 = dx * dx + dz * dz
                            if r2 >= r2max:
                                continue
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
                            mu = h * (dux * dx + duz * dz) * ire
                            amu = abs(mu)
                            # momentum per unit mass of the partner: t to a (times m_b), -t to b
                            sg = pressure_pair(1.0, pa, pr2[b])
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

        @njit(parallel=True, cache=True, error_model="numpy", fastmath=True)
        def force_pass_impl(x, z, u, w, rho, p, pr2, irho2, mass, kind, txx, txz, tzz, cell_start,
                            xmin, zmin, cell, ncx, ncz, prm, ax, az, drho, vx, vz, visc_max,
                            ntxx, ntxz, ntzz, nnut):
            n = x.shape[0]
            g = prm[P_G]
            eps = prm[P_EPS]
            cs_dl2 = prm[P_CSDL2]
            ci_dl2 = prm[P_CIDL2]
            # the outputs accumulate the pair sums: ax, az forces; vx, vz the XSPH sums;
            # ntxx .. nnut the velocity gradient (lagged SPS)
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
            bounds = column_blocks(cell_start, ncx, ncz, N_BLOCKS, kind)
            nb = bounds.shape[0] - 1
            # phase 1: each block sweeps its columns but the last; phase 2: the last columns
            for phase in range(2):
                for k in prange(nb):
                    c_first = bounds[k] if phase == 0 else bounds[k + 1] - 1
                    c_end = bounds[k + 1] - 1 if phase == 0 else bounds[k + 1]
                    for c in range(c_first, c_end):
                        sweep_column(c, x, z, u, w, rho, pr2, irho2, mass, kind, txx, txz, tzz,
                                     cell_start, ncx, ncz, prm, ax, az, drho, vx, vz,
                                     visc_max, ntxx, ntxz, ntzz, nnut)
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
        return force_pass_impl

    _fp = make_force_pass(False)
    force_pass_lagged = make_force_pass(True) if use_sps else None

    @njit(cache=True)
    def force_pass(x, z, u, w, rho, p, mass, kind, txx, txz, tzz, cell_start, xmin, zmin, cell,
                   ncx, ncz, prm, ax, az, drho, vx, vz, visc_max):
        irho2 = 1.0 / (rho * rho)
        _fp(x, z, u, w, rho, p, p * irho2, irho2, mass, kind, txx, txz, tzz, cell_start, xmin,
            zmin, cell, ncx, ncz, prm, ax, az, drho, vx, vz, visc_max, txx, txz, tzz, visc_max)

    force_pass.impl = _fp
    force_pass.lagged = force_pass_lagged

    _CACHE[key] = (sps_pass, force_pass)
    return sps_pass, force_pass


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
