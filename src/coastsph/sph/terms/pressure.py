"""Symmetric pressure gradient, the paper's Eq. 5:
-(1/rho) grad P = -sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab."""

from numba import njit


@njit(inline="always", cache=True)
def pressure_pair(mb, pa_rho2, pb_rho2):
    """Scalar s with contribution s * grad_a W_ab (m^5/kg/s^2 x kernel gradient)."""
    return -mb * (pa_rho2 + pb_rho2)
