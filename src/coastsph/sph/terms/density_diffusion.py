"""Density diffusion (delta-SPH) of Molteni & Colagrossi (2009) with the hydrostatic correction of
Fourtakas et al. (2019), as DualSPHysics uses it - an option beyond the paper (off by default):

    D_a = 2 delta h c0 sum_b (rho_ab - rho^H_ab) (r_ab . grad_a W_ab) / (r_ab^2 + eta^2) V_b,

rho_ab = rho_a - rho_b, r_ab = r_a - r_b, and the hydrostatic part rho^H_ab = rho0 g (z_b - z_a)/c0^2
(first order), so a hydrostatic column is hardly diffused: what remains is the curvature of the
Tait profile, delta h c0 d2rho/dz2 = delta h c0 rho0 (1 - gamma) g^2 / c0^4 (about -0.08 kg/m^3/s
for delta = 0.1, h0 = 0.3 m, dx = 0.02 m; tests/unit/test_probes.py).  Fluid-fluid pairs only.
"""

from numba import njit


@njit(inline="always", cache=True)
def diffusion_pair(coef, vb, rho_ab, rhoh_ab, r2fac, inv_r2eta):
    """Contribution to drho_a/dt (kg/m^3/s); coef = 2 delta h c0 (m^2/s), r2fac = r . grad_a W."""
    return coef * (rho_ab - rhoh_ab) * r2fac * inv_r2eta * vb
