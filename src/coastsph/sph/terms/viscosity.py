"""Viscous terms.

Laminar viscosity of Lo & Shao (2002), the paper's Eq. 6:
    nu0 lap(u)_a = sum_b m_b 4 nu0 (r_ab . grad_a W_ab) / ((rho_a + rho_b)(|r_ab|^2 + eta^2)) u_ab,
with eta^2 = 0.01 h^2 guarding r -> 0 (standard; the paper omits it).

Monaghan (1992) artificial viscosity (an alternative, off by default):
    -sum_b m_b Pi_ab grad_a W_ab,  Pi_ab = -alpha c_ab mu_ab / rho_ab if u_ab . r_ab < 0 else 0,
    mu_ab = h u_ab . r_ab / (r_ab^2 + eta^2).
"""

from numba import njit


@njit(inline="always", cache=True)
def laminar_pair(mb, nu0, inv_rho_sum, rdotgrad, inv_r2eta):
    """Scalar s with contribution s * u_ab (1/s); takes 1/(rho_a + rho_b) and 1/(r^2 + eta^2),
    which the loop shares with other terms."""
    return mb * 4.0 * nu0 * rdotgrad * inv_rho_sum * inv_r2eta


@njit(inline="always", cache=True)
def artificial_pair(mb, alpha, c_ab, inv_rho_sum, mu):
    """Scalar s with contribution s * grad_a W_ab; mu = h u_ab.r_ab / (r^2 + eta^2) (m/s)."""
    if mu >= 0.0:
        return 0.0
    return 2.0 * mb * alpha * c_ab * mu * inv_rho_sum
