"""Artificial pressure of Monaghan (2000), against the tensile instability - an option beyond the
paper (``physics.artificial_pressure``, 0 = off, the paper's model).

Where the pressure is negative, SPH particles attract each other and clump in pairs (the tensile
instability; Swegle et al. 1995).  Monaghan (2000, J. Comput. Phys. 159, 290-311) adds a
repulsion that grows as two particles come closer than the initial spacing Delta p:

    dv_a/dt += -sum_b m_b R_ab f_ab^n grad_a W_ab,      f_ab = W(r_ab) / W(Delta p),

    R_ab = R_a + R_b,  R_a = eps |P_a| / rho_a^2 if P_a < 0 else 0;
    if both P_a and P_b are positive, R_ab = 0.01 (P_a / rho_a^2 + P_b / rho_b^2),

with eps = 0.2 and n = 4 the values Monaghan (2000) and Gray, Monaghan & Swift (2001) recommend.
R_ab is symmetric in a and b, so the term has the pair form m_b x (symmetric scalar) x grad_a W
that the pair-once loop of :mod:`coastsph.sph.interaction` needs.  f_ab is 1 at r = Delta p and falls
fast with distance, so particles at the lattice spacing feel it weakly and clumped ones strongly.
"""

from numba import njit

N_EXPONENT = 4          # n in f_ab^n (Monaghan 2000)
POSITIVE_FRACTION = 0.01  # R_ab when both pressures are positive, relative to the pressure term


@njit(inline="always", cache=True)
def artificial_pressure_pair(mb, eps, pa_rho2, pb_rho2, w_ratio):
    """Scalar s with contribution s * grad_a W_ab (like the pressure term); ``pa_rho2`` =
    P_a/rho_a^2, ``w_ratio`` = W(r_ab)/W(Delta p), ``eps`` the coefficient (0.2)."""
    if pa_rho2 > 0.0 and pb_rho2 > 0.0:
        r = POSITIVE_FRACTION * (pa_rho2 + pb_rho2)
    else:
        r = 0.0
        if pa_rho2 < 0.0:
            r -= eps * pa_rho2
        if pb_rho2 < 0.0:
            r -= eps * pb_rho2
    f2 = w_ratio * w_ratio
    return -mb * r * f2 * f2
