"""Second-order irregular waves: the bound waves of a sum of linear components, and the
second-order piston motion that makes them without spurious free waves (Schaffer 1996).

First order.  A piston moving X1 = Re sum_n X_n e^{i w_n t} makes, for each component, the
progressive mode of amplitude A_n (X_n = -i A_n / c_n, c_n = H/S the Biesel transfer
function) and the evanescent modes that the piston's uniform velocity profile needs beside
it: phi1 = Re sum_n sum_j Phi_nj cosh k_nj(z+h) / cosh k_nj h e^{i(w_n t - k_nj x)}, with
k_n0 = k_n (w^2 = g k tanh kh) and k_nj = -i kappa_nj for j >= 1 (w^2 = -g kappa tan kappa h,
kappa_nj h in ((j - 1/2) pi, j pi)).  Phi_n0 = i g A_n / w_n, and the evanescent amplitudes
follow from projecting the piston's velocity i w_n X_n on cos kappa_nj (z+h) (Dean &
Dalrymple 1991, Sec. 6.3).  Written with a complex wavenumber an evanescent mode is one more
"component" of the same frequency, so every formula below holds for every mode.

Second order.  Each ordered pair of modes (n i, m j) interacts at the sum frequency
w = w_n + w_m (coefficient in A_n A_m) and, for n != m, at the difference frequency
w_n - w_m (in A_n A_m*); for the difference the second member is the complex conjugate mode
(-w_m, -conj(k_mj), conj(Phi_mj)), and then both cases are one formula:

* free-surface forcing (the combined condition at z = 0)
  phi2_tt + g phi2_z = -d/dt |grad phi1|^2 + (1/g) phi1_t d/dz (phi1_tt + g phi1_z) = Re R e^{..};
* bound potential B = R / (g k tanh kh - w^2), k = k_ni + k_mj, and bound elevation
  eta2 = -(1/g) [phi2_t + |grad phi1|^2 / 2 + eta1 phi1_tz] at z = 0 (for one component the
  progressive pair gives Stokes' second-order wave; for a narrow pair at the difference
  frequency, the set-down of Longuet-Higgins & Stewart 1962);
* the paddle: to second order the piston condition at x = 0 is phi2_x = X2_t - X1 phi1_xx.
  The second-order potential is the bound one plus a wave-maker field that obeys the
  homogeneous free-surface condition; its progressive part, of the free wavenumber K(w), is
  the projection of X2_t - X1 phi1_xx - dB/dx on cosh K(z+h).  X2 makes that projection vanish:
  no free second-order wave leaves the paddle.  The pairs with an evanescent member are
  Schaffer's terms "related to the first-order evanescent modes".

The evanescent series converge as 1/J in the number of modes J; the sums are taken to J and to
J/2 and extrapolated (Richardson, 2 S_J - S_J/2).  Checked (tests): one component's bound
wave is Stokes'; a narrow pair's bound wave is Longuet-Higgins & Stewart's set-down; in the
narrow-band limit the subharmonic paddle carries exactly the bound long wave's volume flux,
h dX2/dt = c_g eta_bound (mass conservation), which the progressive modes alone miss by 9 % at
kh = 0.8; in shallow water one component's stroke is Madsen's (1971).  The elevation given for
the paddle's target is the progressive pairs' (the bound wave that travels); the local
evanescent parts are left out of it.  Piston only.

All SI: w (rad/s), k (1/m), h (m), A (m); X2 (m) per m^2 of A_n A_m.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .theory import G, piston_transfer, wavenumber

EVANESCENT_MODES = 10


def evanescent_wavenumbers(omega: float, depth: float, modes: int, g: float = G) -> np.ndarray:
    """kappa_j (1/m), j = 1..modes, of w^2 = -g kappa tan(kappa h), kappa_j h in
    ((j - 1/2) pi, j pi) (bisection to machine precision)."""
    c = omega * omega * depth / g
    lo = (np.arange(1, modes + 1) - 0.5) * math.pi + 1e-13
    hi = np.arange(1, modes + 1) * math.pi - 1e-13
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        pos = c + mid * np.tan(mid) > 0            # y tan y runs from -inf up to 0 in the bracket
        hi = np.where(pos, mid, hi)
        lo = np.where(pos, lo, mid)
    return 0.5 * (lo + hi) / depth


def first_order_modes(omegas, depth: float, modes: int = EVANESCENT_MODES, g: float = G):
    """(k (N, modes+1) complex 1/m, Phi (N, modes+1) complex m^2/s, X (N,) complex) per unit
    progressive amplitude A_n = 1: the wavenumbers and surface potentials of each component's
    progressive (column 0) and evanescent modes, and its piston motion X_n = -i / c_n."""
    w = np.asarray(omegas, float)
    k = np.zeros((w.size, modes + 1), complex)
    phi = np.zeros((w.size, modes + 1), complex)
    X = np.zeros(w.size, complex)
    for n, wn in enumerate(w):
        kn = float(wavenumber(wn, depth, g))
        X[n] = -1j / piston_transfer(kn * depth)
        k[n, 0], phi[n, 0] = kn, 1j * g / wn
        if modes:
            kap = evanescent_wavenumbers(wn, depth, modes, g)
            lam = depth / 2.0 + np.sin(2.0 * kap * depth) / (4.0 * kap)
            d = -1j * wn * X[n] * np.sin(kap * depth) / (kap ** 2 * lam)
            k[n, 1:] = -1j * kap
            phi[n, 1:] = d * np.cos(kap * depth)
    return k, phi, X


@njit(cache=True)
def _ratio(k, ck, sk_over_ck, Kf, CK, SK, h):
    """int_0^h cosh(k s) cosh(Kf s) ds / cosh(k h), from cosh/sinh of k h and Kf h."""
    out = 0.0 + 0.0j
    for sg in (1.0, -1.0):
        x = k + sg * Kf
        if abs(x * h) < 1e-8:
            out += 0.5 * h / ck
        else:
            out += 0.5 * (sk_over_ck * CK + sg * SK) / x
    return out


class Modes(NamedTuple):
    """The first-order modes of N components (:func:`first_order_modes`), as a pair's member
    sees them: signed angular frequencies w (N,) (rad/s), wavenumbers k (N, modes+1) (complex,
    1/m), surface potentials phi (N, modes+1) (complex, m^2/s, per unit amplitude), and
    cosh(k h), sinh(k h) (N, modes+1) (complex, -)."""

    w: np.ndarray
    k: np.ndarray
    phi: np.ndarray
    cosh: np.ndarray
    sinh: np.ndarray


class Pairs(NamedTuple):
    """Ordered pairs m of components: first member ii[m], second jj[m] (int64 indices), and the
    free wavenumber kf[m] (1/m, signed as the pair's frequency) of the pair's frequency with
    cosh(kf h), sinh(kf h) (-)."""

    ii: np.ndarray
    jj: np.ndarray
    kf: np.ndarray
    cosh: np.ndarray
    sinh: np.ndarray


@njit(cache=True, parallel=True)
def _pairs_kernel(pairs, first, second, X, h, g, J):
    """The pairs of :func:`_interaction` (:class:`Pairs`): first members' modes ``first``,
    second members' (possibly conjugated, with signed frequencies) modes ``second`` (both
    :class:`Modes`), the first members' piston motions X (N,) (complex, per unit amplitude),
    depth h (m), gravity g (m/s^2) and J evanescent modes; so the inner loops are arithmetic
    only."""
    # parallel loop: arrays taken from the groups by attribute (see GROUPS_IN_PARALLEL in
    # coastsph.sph.interaction)
    ii = pairs.ii
    jj = pairs.jj
    Kf = pairs.kf
    CK = pairs.cosh
    SK = pairs.sinh
    w = first.w
    K = first.k
    P = first.phi
    C = first.cosh
    S = first.sinh
    w2s = second.w
    K2 = second.k
    P2 = second.phi
    C2 = second.cosh
    S2 = second.sinh
    M = ii.shape[0]
    eta = np.zeros(M, np.complex128)
    x2 = np.zeros(M, np.complex128)
    half = J // 2
    for m in prange(M):
        i, j = ii[m], jj[m]
        w1, w2 = w[i], w2s[j]
        ww = w1 + w2
        kf, ckf, skf = Kf[m], CK[m], SK[m]
        full = 0.0 + 0.0j
        part = 0.0 + 0.0j
        for a in range(J + 1):
            k1, p1, c1, s1 = K[i, a], P[i, a], C[i, a], S[i, a]
            t1 = s1 / c1
            for b in range(J + 1):
                k2, p2, c2, s2 = K2[j, b], P2[j, b], C2[j, b], S2[j, b]
                t2 = s2 / c2
                k = k1 + k2
                ck = c1 * c2 + s1 * s2
                th = (s1 * c2 + c1 * s2) / ck
                V = 0.5 * p1 * p2 * k1 * k2 * (t1 * t2 - 1.0)
                R = -1j * ww * V + 0.5 / g * (1j * w1 * p1) * p2 * (g * k2 * k2 - w2 ** 4 / g)
                B = R / (g * k * th - ww * ww)
                if a == 0 and b == 0:
                    a1 = -1j * w1 * p1 / g
                    eta[m] = -(B * 1j * ww + 0.5 * V + 0.5 * a1 * (1j * w2 * k2 * t2 * p2)) / g
                term = -1j * k * B * _ratio(k, ck, th, kf, ckf, skf, h)
                full += term
                if a <= half and b <= half:
                    part += term
            # the piston term X1 phi1_xx: the first member's motion, the second's mode a
            k2, p2, c2, s2 = K2[j, a], P2[j, a], C2[j, a], S2[j, a]
            term = -0.5 * k2 * k2 * X[i] * p2 * _ratio(k2, c2, s2 / c2, kf, ckf, skf, h)
            full += term
            if a <= half:
                part += term
        proj = 2.0 * full - part if J >= 2 else full
        sc = h if abs(kf * h) < 1e-8 else skf / kf
        x2[m] = proj / (1j * ww * sc)
    return eta, x2


def _interaction(ii, jj, conj: bool, w, K, P, X, depth, g, J):
    """(eta, X2) of the ordered pairs (ii[m], jj[m]) of components of frequencies ``w`` with
    first-order modes (K, P) and piston motions X (:func:`first_order_modes`), the second
    member conjugated for a difference pair (``conj``): the progressive pair's bound elevation
    and the paddle motion, with the evanescent sums extrapolated from J and J/2 modes."""
    ii = np.ascontiguousarray(ii, np.int64)
    jj = np.ascontiguousarray(jj, np.int64)
    w = np.asarray(w, float)
    ww = w[ii] - w[jj] if conj else w[ii] + w[jj]
    Kf = np.sign(ww) * np.asarray(wavenumber(np.abs(ww), depth, g))
    C, S = np.cosh(K * depth), np.sinh(K * depth)
    if conj:      # the conjugate mode: -w, -conj(k), conj(Phi); cosh even, sinh odd
        w2, K2, P2, C2, S2 = -w, -np.conj(K), np.conj(P), np.conj(C), -np.conj(S)
    else:
        w2, K2, P2, C2, S2 = w, K, P, C, S
    pairs = Pairs(ii, jj, Kf, np.cosh(Kf * depth), np.sinh(Kf * depth))
    return _pairs_kernel(pairs, Modes(w, K, P, C, S), Modes(w2, K2, P2, C2, S2), X,
                         float(depth), float(g), int(J))


def pair_transfer(w1: float, w2: float, depth: float, g: float = G, difference: bool = False,
                  modes: int = EVANESCENT_MODES):
    """(eta_bound, X2) per unit A1 A2 (A1 A2* for a ``difference`` pair) for the ordered pair
    of components of angular frequencies w1, w2 (rad/s): the coefficients of
    e^{i((w1 +- w2) t - (k1 +- k2) x)} in the bound elevation and of e^{i(w1 +- w2) t} in the
    second-order piston motion (m/m^2), with ``modes`` evanescent modes (0: progressive only)."""
    w = np.array([w1, w2], float)
    k, p, X = first_order_modes(w, depth, modes, g)
    e, x = _interaction(np.array([0]), np.array([1]), difference, w, k, p, X, depth, g, modes)
    return complex(e[0]), complex(x[0])


def transfer_matrices(omegas, depth: float, g: float = G, min_difference: float = 0.0,
                      modes: int = EVANESCENT_MODES):
    """The (N, N) complex matrices (eta+, X+, eta-, X-) for components of angular frequencies
    ``omegas``: sum interactions (coefficients of A_n A_m e^{i(w_n + w_m) t}) and difference
    ones (of A_n A_m* e^{i(w_n - w_m) t}; zero on the diagonal, where w_n - w_m = 0 is the mean
    flow, not a wave, and for |f_n - f_m| below ``min_difference`` (Hz)).  The subharmonic
    paddle motion goes as 1/(w_n - w_m): the slowest difference pairs are a slow drift of the
    paddle (tens of centimetres over a long record) that makes almost no elevation, and
    laboratories high-pass them out of the second-order signal to keep the stroke.

    Cached on the arguments (a 400-component sea takes a few seconds)."""
    w = np.ascontiguousarray(omegas, float)
    return _matrices(w.tobytes(), float(depth), float(g), float(min_difference), int(modes))


@lru_cache(maxsize=8)
def _matrices(wbytes: bytes, depth: float, g: float, min_difference: float, modes: int):
    w = np.frombuffer(wbytes, float)
    n = w.size
    k, p, X = first_order_modes(w, depth, modes, g)
    W1, W2 = w[:, None], w[None, :]
    i, j = np.nonzero(np.ones((n, n), bool))
    ep, xp = (v.reshape(n, n) for v in _interaction(i, j, False, w, k, p, X, depth, g, modes))
    em = np.zeros((n, n), complex)
    xm = np.zeros((n, n), complex)
    off = ~np.eye(n, dtype=bool) & (np.abs(W1 - W2) >= 2.0 * np.pi * min_difference)
    if off.any():
        i, j = np.nonzero(off)
        em[i, j], xm[i, j] = _interaction(i, j, True, w, k, p, X, depth, g, modes)
    # one coefficient per physical pair: Re[v^T M v] keeps only M's symmetric part and
    # Re[v^T M v*] only its Hermitian part (the two orderings of a difference pair are large,
    # ~ 1/(w_n - w_m), and nearly cancel; adding them here keeps the cancellation exact)
    out = (0.5 * (ep + ep.T), 0.5 * (xp + xp.T), 0.5 * (em + em.conj().T),
           0.5 * (xm + xm.conj().T))
    for m in out:
        m.setflags(write=False)
    return out


def second_order_series(t, omegas, amps, phases, mats, rows=(0, 1, 2), chunk: int = 512):
    """(eta2, X2, dX2/dt) at the times ``t`` (s) of the first-order sea
    eta1 = sum a_n cos(w_n t + phi_n), from the matrices of :func:`transfer_matrices`:
    eta2 = Re[v^T (eta+) v + v^T (eta-) v*], v_n = a_n e^{i(w_n t + phi_n)}, and likewise X2.
    ``rows`` picks which of the three to compute (the others are left zero)."""
    t = np.asarray(t, float)
    w = np.asarray(omegas, float)
    ep, xp, em, xm = mats
    pairs = {0: (ep, em), 1: (xp, xm)}
    if 2 in rows:
        pairs[2] = (1j * (w[:, None] + w[None, :]) * xp, 1j * (w[:, None] - w[None, :]) * xm)
    out = np.zeros((3, t.size))
    for s in range(0, t.size, chunk):
        tt = t[s:s + chunk]
        v = amps * np.exp(1j * (np.outer(tt, w) + phases))          # (nt, N)
        vc = np.conj(v)
        for row in rows:
            mp, mm = pairs[row]
            out[row, s:s + chunk] = np.real(np.sum((v @ mp) * v + (v @ mm) * vc, axis=1))
    return out[0], out[1], out[2]
