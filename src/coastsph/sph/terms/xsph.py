"""XSPH position correction of Monaghan (1989), the paper's Eq. 11:
dr_a/dt = u_a + eps sum_b m_b / rho_ab (u_b - u_a) W_ab, rho_ab = (rho_a + rho_b)/2 (fluid b only)."""

from numba import njit


@njit(inline="always", cache=True)
def xsph_pair(mb, inv_rho_sum, wab):
    """Scalar s with contribution eps * s * (u_b - u_a); takes 1/(rho_a + rho_b)."""
    return 2.0 * mb * wab * inv_rho_sum
