"""A numerically exact solitary wave: surface, velocity and pressure fields of the steady,
irrotational, inviscid solitary wave on water of constant depth.

Method
------
The stream-function Fourier method of Rienecker & Fenton (1981, J. Fluid Mech. 104, 119-137;
Fenton 1988, Int. J. Numer. Methods Fluids 8, 1011-1017), applied to a periodic wave whose
period L is so long that its crests are isolated: the trough is flat to a relative 1e-8 of the
height, so within the period the wave *is* the solitary wave to that accuracy (the same device as
Fenton's program for long cnoidal waves).  In the frame moving with the wave, X = x - c t and Y
up from the bed,

    psi(X, Y) = -U Y + sum_j B_j sinh(j k Y) / cosh(j k d) cos(j k X),      k = 2 pi / L,

satisfies Laplace's equation and the bed condition psi(X, 0) = 0 exactly.  The N + 1 surface
elevations eta_m at X_m = m L / (2 N), the N coefficients B_j, U, the volume flux Q and the
Bernoulli constant R are found by Newton's method (finite-difference Jacobian) from

    psi(X_m, eta_m) = -Q                                    (the surface is a streamline)
    (psi_X^2 + psi_Y^2) / 2 + g eta_m = R                   (the surface is at zero pressure)
    eta_0 - eta_N = H,   eta_N = d                          (height; the still depth far away)

with a continuation in height from a KdV first guess.  The far-field flow in the wave frame is
a uniform stream of -c over the depth d, so c = Q / d; the Bernoulli constant then gives a second
estimate, c^2 = 2 (R - g d), whose agreement measures how isolated the crest is.  Inside the
water the lab-frame velocity is (psi_Y + c, -psi_X) and the pressure comes from Bernoulli's
equation of the steady flow, p = rho (R - g Y - |grad psi|^2 / 2), exact for this flow.

The result agrees with the asymptotic series: the Froude number with
F^2 = 1 + e - e^2/20 - 3 e^3/70 + O(e^4) (Grimshaw 1971; Fenton 1972), and the surface with
Grimshaw's third order (both checked in the tests).  It is what the ``[initial_wave]`` case key
puts in the domain at t = 0 (:mod:`coastsph.case.initial_wave`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

G = 9.81


@dataclass(frozen=True)
class SolitaryWave:
    """A solved solitary wave in units of the depth d and sqrt(g d) (nondimensional), with
    :meth:`fields` and :meth:`elevation` in SI units."""

    height: float          # m, crest above the still level
    depth: float           # m, still-water depth d
    g: float               # m/s^2
    period_length: float   # L/d of the periodic approximation
    eta_nodes: np.ndarray  # eta_m / d at X_m, crest (m = 0) to trough (m = N)
    B: np.ndarray          # B_j / (d sqrt(g d)), j = 1..N
    U: float               # U / sqrt(g d)
    Q: float               # Q / (d sqrt(g d))
    R: float               # R / (g d)
    residual: float        # largest residual of the collocation equations (nondimensional)

    @property
    def modes(self) -> int:
        return len(self.B)

    @property
    def froude(self) -> float:
        """c / sqrt(g d) from the volume flux (c = Q / d)."""
        return self.Q

    @property
    def celerity(self) -> float:
        """c (m/s)."""
        return self.Q * math.sqrt(self.g * self.depth)

    @property
    def celerity_bernoulli(self) -> float:
        """c (m/s) from the Bernoulli constant, c^2 = 2 (R - g d): equal to :attr:`celerity`
        to the accuracy with which the crest is isolated."""
        return math.sqrt(max(2.0 * (self.R - 1.0), 0.0) * self.g * self.depth)

    @property
    def half_length(self) -> float:
        """Half the period of the approximation (m): beyond it the water is still."""
        return 0.5 * self.period_length * self.depth

    def _k(self) -> float:
        return 2.0 * math.pi / self.period_length

    def _series(self, X: np.ndarray, Y: np.ndarray):
        """psi, psi_X, psi_Y (nondimensional, wave frame) at nondimensional X, Y."""
        k = self._k()
        j = np.arange(1, self.modes + 1, dtype=float)
        psi = -self.U * Y
        px = np.zeros_like(X)
        py = np.full_like(X, -self.U)
        for jj, b in zip(j, self.B):
            a = jj * k
            # sinh(aY)/cosh(a) and cosh(aY)/cosh(a) without overflow
            e1 = np.exp(a * (Y - 1.0))
            e2 = np.exp(-a * (Y + 1.0))
            den = 1.0 + math.exp(-2.0 * a)
            s = (e1 - e2) / den
            c = (e1 + e2) / den
            cx, sx = np.cos(a * X), np.sin(a * X)
            psi = psi + b * s * cx
            px = px - b * a * s * sx
            py = py + b * a * c * cx
        return psi, px, py

    def elevation(self, x, x_crest: float = 0.0) -> np.ndarray:
        """Surface elevation above the still level, eta(x) - d (m), with the crest at
        ``x_crest``; 0 beyond half a period from the crest."""
        X = (np.asarray(x, dtype=float) - x_crest) / self.depth
        out = np.zeros_like(X)
        inside = np.abs(X) < 0.5 * self.period_length
        out[inside] = self._surface(np.abs(X[inside])) - 1.0
        return out * self.depth

    def _surface(self, X: np.ndarray) -> np.ndarray:
        """eta/d at 0 <= X <= L/2: the streamline psi = -Q through the nodes, found by Newton's
        method from their cosine interpolant."""
        eta = _interpolate(self, X)
        for _ in range(20):
            psi, _, py = self._series(X, eta)
            step = (psi + self.Q) / py
            eta = eta - step
            if np.max(np.abs(step), initial=0.0) < 1e-14:
                break
        return eta

    def fields(self, x, z, x_crest: float = 0.0, z_bed: float = 0.0, rho: float = 1000.0):
        """Lab-frame velocity (u, w) (m/s) and pressure p (Pa, zero at the surface) at points
        (x, z) inside the water of the wave whose crest is at ``x_crest`` over a bed at
        ``z_bed``; beyond half a period the water is still and hydrostatic."""
        x = np.asarray(x, dtype=float)
        z = np.asarray(z, dtype=float)
        d, sg = self.depth, math.sqrt(self.g * self.depth)
        X = (x - x_crest) / d
        Y = (z - z_bed) / d
        u = np.zeros_like(X)
        w = np.zeros_like(X)
        p = rho * self.g * d * (1.0 - Y)
        inside = np.abs(X) < 0.5 * self.period_length
        if inside.any():
            _, px, py = self._series(X[inside], Y[inside])
            u[inside] = (py + self.Q) * sg
            w[inside] = -px * sg
            p[inside] = rho * self.g * d * (self.R - Y[inside] - 0.5 * (px * px + py * py))
        return u, w, p


def _interpolate(wave: SolitaryWave, X: np.ndarray) -> np.ndarray:
    """eta/d at 0 <= X <= L/2 (nondimensional): the cosine interpolant of the nodes."""
    N = wave.modes
    eta = wave.eta_nodes
    # discrete cosine coefficients E_j of the nodes (trapezoid weights), then the series
    m = np.arange(N + 1)
    wgt = np.ones(N + 1)
    wgt[0] = wgt[-1] = 0.5
    jj = np.arange(N + 1)[:, None]
    E = (2.0 / N) * (np.cos(np.pi * jj * m[None, :] / N) * (wgt * eta)[None, :]).sum(axis=1)
    E[0] *= 0.5
    E[-1] *= 0.5
    k = 2.0 * math.pi / wave.period_length
    return (E[None, :] * np.cos(k * np.outer(X, np.arange(N + 1)))).sum(axis=1)


def _residuals(v: np.ndarray, N: int, L: float, H: float) -> np.ndarray:
    eta = v[:N + 1]
    B = v[N + 1:2 * N + 1]
    U, Q, R = v[2 * N + 1:]
    wave = SolitaryWave(H, 1.0, 1.0, L, eta, B, U, Q, R, 0.0)
    X = np.arange(N + 1) * (L / (2 * N))
    psi, px, py = wave._series(X, eta)
    f = np.empty(2 * N + 4)
    f[:N + 1] = psi + Q
    f[N + 1:2 * N + 2] = 0.5 * (px * px + py * py) + eta - R
    f[2 * N + 2] = eta[0] - eta[N] - H
    f[2 * N + 3] = eta[N] - 1.0
    return f


def _kdv_guess(N: int, L: float, H: float) -> np.ndarray:
    X = np.arange(N + 1) * (L / (2 * N))
    kap = math.sqrt(0.75 * H / (1.0 + H))
    c = math.sqrt(1.0 + H)
    eta = 1.0 + H / np.cosh(kap * X) ** 2
    ulab = c * (eta - 1.0) / eta
    # cosine coefficients of ulab over the half period: ulab ~ mean + sum_j A_j cos(j k X)
    m = np.arange(N + 1)
    wgt = np.ones(N + 1)
    wgt[0] = wgt[-1] = 0.5
    A = np.array([(2.0 / N) * np.sum(wgt * ulab * np.cos(np.pi * j * m / N)) for j in range(1, N + 1)])
    A[-1] *= 0.5
    k = 2.0 * math.pi / L
    B = A / (np.arange(1, N + 1) * k)
    mean = (1.0 / N) * np.sum(wgt * ulab)
    return np.concatenate([eta, B, [c - mean, c, 0.5 * c * c + 1.0]])


def _newton(v: np.ndarray, N: int, L: float, H: float, iterations: int = 30) -> np.ndarray:
    """Newton's method on :func:`_residuals` with a forward-difference Jacobian."""
    n = len(v)
    for _ in range(iterations):
        f = _residuals(v, N, L, H)
        if not np.all(np.isfinite(f)) or np.max(np.abs(f)) < 1e-13:
            break
        J = np.empty((n, n))
        for i in range(n):
            h = 1e-7 * max(1.0, abs(v[i]))
            dv = v.copy()
            dv[i] += h
            J[:, i] = (_residuals(dv, N, L, H) - f) / h
        try:
            v = v - np.linalg.solve(J, f)
        except np.linalg.LinAlgError:
            break
    return v


def default_length(height_ratio: float, tol: float = 1e-9) -> float:
    """L/d for which the KdV tail at half a period is below ``tol`` of the height."""
    kap = math.sqrt(0.75 * height_ratio / (1.0 + height_ratio))
    return math.log(4.0 / tol) / kap


def solve(height: float, depth: float, g: float = G, modes: int = 64,
          length: float | None = None) -> SolitaryWave:
    """The solitary wave of crest ``height`` above the still level (m) on ``depth`` (m).
    ``modes``: Fourier modes N; ``length``: the period of the approximation in depths
    (default :func:`default_length`).  Raises ValueError where the iteration does not converge
    (H/d above about 0.75; the highest solitary wave has H/d = 0.833)."""
    eps = height / depth
    if not 0.0 < eps <= 0.75:
        raise ValueError(f"height/depth = {eps:.4g}: the solver takes 0 < H/d <= 0.75")
    L = default_length(eps) if length is None else float(length)
    N = int(modes)
    steps = max(1, math.ceil(eps / 0.1))
    v = None
    for Hs in np.linspace(eps / steps, eps, steps):
        if v is None:
            v = _kdv_guess(N, L, Hs)
        else:
            # rescale the previous solution's elevation to the new height as the guess
            eta = v[:N + 1]
            v = v.copy()
            v[:N + 1] = 1.0 + (eta - 1.0) * (Hs / (eta[0] - 1.0))
        v = _newton(v, N, L, Hs)
    res = float(np.max(np.abs(_residuals(v, N, L, eps))))
    if not np.all(np.isfinite(v)) or res > 1e-8:
        raise ValueError(f"height/depth = {eps:.4g}: the solitary-wave iteration did not converge "
                         f"(residual {res:.2e}); try more modes")
    return SolitaryWave(height, depth, g, L, v[:N + 1].copy(), v[N + 1:2 * N + 1].copy(),
                        float(v[2 * N + 1]), float(v[2 * N + 2]), float(v[2 * N + 3]), res)


def grimshaw_elevation(x, height: float, depth: float, x_crest: float = 0.0) -> np.ndarray:
    """Grimshaw's (1971) third-order surface elevation above the still level (m):
    eta/d = e s^2 - 3/4 e^2 s^2 t^2 + e^3 (5/8 s^2 t^2 - 101/80 s^4 t^2), s = sech(a x/d),
    t = tanh(a x/d), a = sqrt(3 e / 4) (1 - 5/8 e + 71/128 e^2), e = H/d."""
    e = height / depth
    a = math.sqrt(0.75 * e) * (1.0 - 5.0 / 8.0 * e + 71.0 / 128.0 * e * e)
    q = a * (np.asarray(x, dtype=float) - x_crest) / depth
    s2 = 1.0 / np.cosh(q) ** 2
    t2 = np.tanh(q) ** 2
    return depth * (e * s2 - 0.75 * e * e * s2 * t2
                    + e ** 3 * (5.0 / 8.0 * s2 * t2 - 101.0 / 80.0 * s2 * s2 * t2))


def froude_series(height_ratio: float) -> float:
    """c / sqrt(g d) to third order: sqrt(1 + e - e^2/20 - 3 e^3/70) (Grimshaw 1971)."""
    e = height_ratio
    return math.sqrt(1.0 + e - e * e / 20.0 - 3.0 * e ** 3 / 70.0)
