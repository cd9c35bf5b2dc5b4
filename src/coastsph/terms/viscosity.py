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
def laminar_pair(mb, nu0, rho_a, rho_b, rdotgrad, r2, eta2):
    """Scalar s with contribution s * u_ab (1/s)."""
    return mb * 4.0 * nu0 * rdotgrad / ((rho_a + rho_b) * (r2 + eta2))


@njit(inline="always", cache=True)
def artificial_pair(mb, alpha, h, c_ab, rho_a, rho_b, udotr, r2, eta2):
    """Scalar s with contribution s * grad_a W_ab."""
    if udotr >= 0.0:
        return 0.0
    mu = h * udotr / (r2 + eta2)
    return mb * alpha * c_ab * mu / (0.5 * (rho_a + rho_b))
