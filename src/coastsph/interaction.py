"""The fused neighbour loops of one force evaluation.

:func:`build_interaction` is a small factory: the model options (viscosity kind, SPS on/off,
XSPH on/off) are closure constants, so Numba compiles one specialised loop per combination with
dead branches removed, and caches each on disk.  Each loop is a *gather*: particle ``a`` sums the
contributions of its neighbours into its own slots only, so a parallel ``prange`` over ``a`` gives
the same result for any thread count (no racy scatter-adds).

Two passes per force evaluation when SPS is on:
1. :func:`sps_pass` - velocity gradient (Eq. 9) of every fluid particle from its fluid neighbours
   and the SPS stress tau (Eq. 7-8);
2. :func:`force_pass` - continuity (Eq. 12), pressure (Eq. 5), viscosity (Eq. 6 or Monaghan),
   SPS divergence (Eq. 10), XSPH (Eq. 11) and the time-step criteria.

Scalar parameters travel in one float64 array ``prm``, indexed by the constants below.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .kernels import wendland_fac, wendland_w
from .neighbours import stencil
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

_CACHE: dict = {}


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
            cz0, cz1, cx0, cx1 = stencil(xa, za, xmin, zmin, inv, ncx, ncz)
            for cz in range(cz0, cz1):
                row = cz * ncx
                for b in range(cell_start[row + cx0], cell_start[row + cx1]):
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
        @njit(parallel=True, cache=True, error_model="numpy", fastmath=True)
        def force_pass_impl(x, z, u, w, rho, p, pr2, irho2, mass, kind, txx, txz, tzz, cell_start,
                            xmin, zmin, cell, ncx, ncz, prm, ax, az, drho, vx, vz, visc_max,
                            ntxx, ntxz, ntzz, nnut):
            n = x.shape[0]
            inv = 1.0 / cell
            h = prm[P_H]
            alpha = prm[P_ALPHA]
            nu0 = prm[P_NU0]
            avisc = prm[P_AVISC]
            c0 = prm[P_C0]
            rho0 = prm[P_RHO0]
            gam = prm[P_GAMMA]
            g = prm[P_G]
            eps = prm[P_EPS]
            eta2 = prm[P_ETA2]
            cs_dl2 = prm[P_CSDL2]
            ci_dl2 = prm[P_CIDL2]
            dd_coef = prm[P_DD]
            dd_h = prm[P_DDH]
            r2max = 4.0 * h * h
            cexp = 0.5 * (gam - 1.0)
            for a in prange(n):
                xa = x[a]
                za = z[a]
                ua = u[a]
                wa = w[a]
                rhoa = rho[a]
                cz0, cz1, cx0, cx1 = stencil(xa, za, xmin, zmin, inv, ncx, ncz)
                dr = 0.0
                if kind[a] != FLUID:
                    # dynamic boundary particle: density from Eq. 12 with its fluid neighbours
                    # only (boundary-boundary pairs are skipped, so a paddle sliding over the bed
                    # does not compress itself)
                    for cz in range(cz0, cz1):
                        row = cz * ncx
                        for b in range(cell_start[row + cx0], cell_start[row + cx1]):
                            if kind[b] != FLUID:
                                continue
                            dx = xa - x[b]
                            dz = za - z[b]
                            r2 = dx * dx + dz * dz
                            if r2 >= r2max:
                                continue
                            fac = wendland_fac(math.sqrt(r2), h, alpha)
                            dr += continuity_pair(mass[b], ua - u[b], wa - w[b], fac * dx, fac * dz)
                    drho[a] = dr
                    visc_max[a] = 0.0
                    ax[a] = 0.0
                    az[a] = 0.0
                    vx[a] = ua
                    vz[a] = wa
                    if lagged_sps:
                        store_sps(a, 0.0, 0.0, 0.0, 0.0, rhoa, cs_dl2, ci_dl2, ntxx, ntxz, ntzz, nnut)
                    continue
                ira2 = irho2[a]
                pa = pr2[a]
                ca = 0.0 if use_laminar else c0 * (rhoa / rho0) ** cexp
                sa_xx = txx[a] * ira2
                sa_xz = txz[a] * ira2
                sa_zz = tzz[a] * ira2
                fx = 0.0
                fz = 0.0
                xu = 0.0
                xw = 0.0
                vmax = 0.0
                dudx = 0.0
                dudz = 0.0
                dwdx = 0.0
                dwdz = 0.0
                for cz in range(cz0, cz1):
                    row = cz * ncx
                    for b in range(cell_start[row + cx0], cell_start[row + cx1]):
                        dx = xa - x[b]
                        dz = za - z[b]
                        r2 = dx * dx + dz * dz
                        if r2 >= r2max:
                            continue
                        # b == a contributes exactly zero to every term (dx = dz = 0, u_aa = 0)
                        r = math.sqrt(r2)
                        fac = wendland_fac(r, h, alpha)
                        gx = fac * dx
                        gz = fac * dz
                        mb = mass[b]
                        rhob = rho[b]
                        irb2 = irho2[b]
                        irs = 1.0 / (rhoa + rhob)
                        ire = 1.0 / (r2 + eta2)
                        dux = ua - u[b]
                        duz = wa - w[b]
                        dr += continuity_pair(mb, dux, duz, gx, gz)
                        mu = h * (dux * dx + duz * dz) * ire
                        if abs(mu) > vmax:
                            vmax = abs(mu)
                        s = pressure_pair(mb, pa, pr2[b])
                        if not use_laminar:
                            cb = c0 * (rhob / rho0) ** cexp
                            s += artificial_pair(mb, avisc, 0.5 * (ca + cb), irs, mu)
                        fx += s * gx
                        fz += s * gz
                        if use_laminar:
                            lv = laminar_pair(mb, nu0, irs, fac * r2, ire)
                            fx += lv * dux
                            fz += lv * duz
                        if kind[b] == FLUID:
                            if use_dd:
                                dr += diffusion_pair(dd_coef, mb / rhob, rhoa - rhob, -dd_h * dz,
                                                     fac * r2, ire)
                            if use_sps:
                                sxx = sa_xx + txx[b] * irb2
                                sxz = sa_xz + txz[b] * irb2
                                szz = sa_zz + tzz[b] * irb2
                                fx += mb * (sxx * gx + sxz * gz)
                                fz += mb * (sxz * gx + szz * gz)
                                if lagged_sps:
                                    g1, g2, g3, g4 = velocity_gradient_pair(mb / rhob, dux, duz,
                                                                            gx, gz)
                                    dudx += g1
                                    dudz += g2
                                    dwdx += g3
                                    dwdz += g4
                            if use_xsph:
                                xs = xsph_pair(mb, irs, wendland_w(r, h, alpha))
                                xu -= xs * dux
                                xw -= xs * duz
                drho[a] = dr
                visc_max[a] = vmax
                ax[a] = fx
                az[a] = fz - g
                vx[a] = ua + eps * xu
                vz[a] = wa + eps * xw
                if lagged_sps:
                    store_sps(a, dudx, dudz, dwdx, dwdz, rhoa, cs_dl2, ci_dl2, ntxx, ntxz, ntzz, nnut)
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
