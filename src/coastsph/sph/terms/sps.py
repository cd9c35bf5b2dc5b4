"""Sub-particle-scale (SPS) turbulence stress of Dalrymple & Rogers (2006), the paper's Eq. 7-9.

The extracted Eq. 7-8 are garbled (a stray minus sign in S_ij, the trace term misplaced); the
standard form of Dalrymple & Rogers (2006, Coastal Eng. 53) is used:

    tau_ij / rho = 2 nu_t (S_ij - S_kk delta_ij / 3) - (2/3) C_I Dl^2 |S|^2 delta_ij,
    S_ij = (du_i/dx_j + du_j/dx_i) / 2,   |S| = sqrt(2 S_ij S_ij),   nu_t = (Cs Dl)^2 |S|,

with velocity gradients from Eq. 9, (du_i/dx_j)_a = sum_b (m_b/rho_b)(u_b - u_a)_i dW_ab/dx_j,a,
and the stress divergence in symmetric form sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad_a W.
Dl is the initial particle spacing.  The stress acts between fluid particles only (boundary
particles carry no SPS stress, as in DualSPHysics).  The 1/3 trace factor of the 3-D form is kept
in 2-D, as DualSPHysics does.

By default (``physics.sps_lagged = true``) the stress used in a force evaluation is formed from
the velocity gradient gathered during the previous evaluation (half a time step earlier), so
each evaluation walks its neighbours once, as DualSPHysics does; ``sps_lagged = false`` runs a
separate gradient pass first.  tests/physics/test_dambreak.py checks both give the same surge
front (within 0.02 L).
"""

import math

from numba import njit


@njit(inline="always", cache=True)
def sps_stress(dudx, dudz, dwdx, dwdz, rho, cs_dl2, ci_dl2):
    """Return (tau_xx, tau_xz, tau_zz, nu_t) in Pa, Pa, Pa, m^2/s from the velocity gradient."""
    sxx = dudx
    szz = dwdz
    sxz = 0.5 * (dudz + dwdx)
    s2 = 2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz)
    smag = math.sqrt(s2)
    nut = cs_dl2 * smag
    trace = (sxx + szz) / 3.0
    iso = (2.0 / 3.0) * ci_dl2 * s2
    txx = rho * (2.0 * nut * (sxx - trace) - iso)
    tzz = rho * (2.0 * nut * (szz - trace) - iso)
    txz = rho * (2.0 * nut * sxz)
    return txx, txz, tzz, nut


@njit(inline="always", cache=True)
def velocity_gradient_pair(vb, dux, duz, gx, gz):
    """Eq. 9 contribution of neighbour b, (m_b/rho_b)(u_b - u_a) grad_a W_ab, returned as
    (du/dx, du/dz, dw/dx, dw/dz) (1/s); ``vb`` = m_b/rho_b, ``dux, duz`` = u_a - u_b."""
    return -vb * dux * gx, -vb * dux * gz, -vb * duz * gx, -vb * duz * gz


@njit(inline="always", cache=True)
def store_sps(a, dudx, dudz, dwdx, dwdz, rho, cs_dl2, ci_dl2, txx, txz, tzz, nut):
    """Write the SPS stress and eddy viscosity of particle a from its velocity gradient; a zero
    gradient (boundary particles) stores zeros."""
    t1, t2, t3, nt = sps_stress(dudx, dudz, dwdx, dwdz, rho, cs_dl2, ci_dl2)
    txx[a] = t1
    txz[a] = t2
    tzz[a] = t3
    nut[a] = nt
