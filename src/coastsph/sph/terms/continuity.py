"""Continuity equation, the paper's Eq. 12: d rho_a/dt = sum_b m_b u_ab . grad_a W_ab."""

from numba import njit


@njit(inline="always", cache=True)
def continuity_pair(mb, dux, duz, gx, gz):
    """m_b (u_a - u_b) . grad_a W_ab (kg/m^3/s)."""
    return mb * (dux * gx + duz * gz)
