"""The incident wave's surface and velocities at an open boundary, from theory.

A sum of linear (Airy) components, each of amplitude a_i (m), angular frequency w_i (rad/s),
wavenumber k_i (1/m, the linear dispersion relation) and phase p_i (rad), travelling in +x:

    eta = r(t) sum a_i cos th_i,                    th_i = w_i t' + p_i - k_i (x - x0)
    u   = r(t) sum a_i w_i cosh k_i (z + d) / sinh k_i d  cos th_i
    w   = -r(t) sum a_i w_i sinh k_i (z + d) / sinh k_i d  sin th_i

(Dean & Dalrymple 1991, ch. 4), z measured from the still-water level, t' = t - start, r the
wave maker's ramp; so at x = x0 the surface is the paddle's target elevation
sum a_i cos(w_i t' + p_i).  Above the still-water level the velocities are those at it (constant
extension; the buffer's top row is at most a wave amplitude above it).  A regular wave of
``order = 2`` adds the second-order Stokes terms (Dean & Dalrymple, Eq. 11.27-11.29, H = 2 a):

    eta2 = (pi H^2 / 8 L) cosh kd (2 + cosh 2kd) / sinh^3 kd  cos 2 th
    u2   = (3/16) H^2 w k cosh 2k(z + d) / sinh^4 kd  cos 2 th
    w2   = -(3/16) H^2 w k sinh 2k(z + d) / sinh^4 kd  sin 2 th

each with r^2.  The bound second-order waves of a component sea are not imposed (a sea of
``order = 2`` is refused at an inlet, :func:`coastsph.case.open_boundaries.incident_from_maker`).

The component sums run in compiled loops (a sea has hundreds of components, and the buffer's
velocities are imposed after every stage of a step): cosh k(z + d) / sinh kd and
sinh k(z + d) / sinh kd are evaluated as exp(k(z' - d)) (1 +- exp(-2kz')) / (1 - exp(-2kd))
with z' = z + d, which neither overflows nor loses digits however deep the water is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .theory import stokes2_amplitude, wavenumber


@njit(parallel=True, cache=True)
def _component_elevations(amps, omegas, ks, phases, x0, tt, x, out):
    """out[i] = sum_j a_j cos(w_j tt + p_j - k_j (x_i - x0)) (m)."""
    for i in prange(x.shape[0]):
        xi = x[i] - x0
        s = 0.0
        for j in range(amps.shape[0]):
            s += amps[j] * math.cos(omegas[j] * tt + phases[j] - ks[j] * xi)
        out[i] = s


@njit(parallel=True, cache=True)
def _component_velocities(amps, omegas, ks, phases, depth, x0, tt, x, zz, u, w):
    """(u, w)[i] = the linear components' velocities (m/s) at x_i and z'_i = zz[i] above the
    bed (0 <= z' <= depth), unramped."""
    nc = amps.shape[0]
    fac = np.empty(nc)           # a w / (1 - exp(-2 k d))
    for j in range(nc):
        fac[j] = amps[j] * omegas[j] / (1.0 - math.exp(-2.0 * ks[j] * depth))
    for i in prange(x.shape[0]):
        xi = x[i] - x0
        zi = zz[i]
        su = 0.0
        sw = 0.0
        for j in range(nc):
            k = ks[j]
            th = omegas[j] * tt + phases[j] - k * xi
            q = fac[j] * math.exp(-k * (depth - zi))   # a w exp(k (z' - d)) / (1 - exp(-2kd))
            e2 = math.exp(-2.0 * k * zi)
            su += q * (1.0 + e2) * math.cos(th)
            sw -= q * (1.0 - e2) * math.sin(th)
        u[i] = su
        w[i] = sw


@dataclass
class IncidentWave:
    """Linear components (and a regular wave's Stokes second order) at depth ``depth`` (m);
    ``ramp`` (s) the smooth start's length, ``start`` (s) when it begins; ``x0`` (m) where the
    phases are referred to; ``stokes2`` the regular wave's H for its second-order terms (0:
    first order only)."""

    amps: np.ndarray
    omegas: np.ndarray
    phases: np.ndarray
    depth: float
    ramp: float = 0.0
    start: float = 0.0
    x0: float = 0.0
    stokes2: float = 0.0
    g: float = 9.81

    def __post_init__(self):
        self.amps = np.ascontiguousarray(self.amps, float)
        self.omegas = np.ascontiguousarray(self.omegas, float)
        self.phases = np.ascontiguousarray(self.phases, float)
        self.ks = np.atleast_1d(np.asarray(wavenumber(self.omegas, self.depth, self.g), float))

    @property
    def peak(self) -> tuple[float, float]:
        """(w, k) of the largest component (rad/s, 1/m)."""
        i = int(np.argmax(self.amps))
        return float(self.omegas[i]), float(self.ks[i])

    def _ramp(self, tt: float) -> float:
        if tt <= 0:
            return 0.0
        if self.ramp <= 0 or tt >= self.ramp:
            return 1.0
        return 0.5 * (1.0 - math.cos(math.pi * tt / self.ramp))

    def elevation(self, t: float, x: float | None = None) -> float:
        """eta (m) at time ``t`` (s) and ``x`` (m; default x0)."""
        return float(self.elevations(t, np.array([self.x0 if x is None else x]))[0])

    def elevations(self, t: float, x: np.ndarray) -> np.ndarray:
        """eta (m) at time ``t`` (s) at the positions ``x`` (m), vectorised."""
        x = np.asarray(x, float)
        tt = t - self.start
        r = self._ramp(tt)
        if r == 0.0 or x.size == 0:
            return np.zeros(x.shape)
        xr = np.ascontiguousarray(x.ravel())
        eta = np.empty(xr.size)
        _component_elevations(self.amps, self.omegas, self.ks, self.phases, float(self.x0),
                              float(tt), xr, eta)
        eta *= r
        if self.stokes2:
            a2 = stokes2_amplitude(self.stokes2, float(self.ks[0]), self.depth)
            th = self.omegas[0] * tt + self.phases[0] - self.ks[0] * (xr - self.x0)
            eta += r * r * a2 * np.cos(2.0 * th)
        return eta.reshape(x.shape)

    def velocity(self, t: float, x: np.ndarray, zr: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u, w) (m/s) at time ``t`` (s), positions ``x`` (m) and heights ``zr`` (m) above the
        still-water level (clipped at 0 above it, and at -depth below)."""
        x = np.asarray(x, float)
        u = np.zeros(x.shape)
        w = np.zeros(x.shape)
        tt = t - self.start
        r = self._ramp(tt)
        if r == 0.0 or x.size == 0:
            return u, w
        zz = np.clip(np.asarray(zr, float), -self.depth, 0.0) + self.depth   # z + d >= 0
        xr = np.ascontiguousarray(x.ravel())
        uf, wf = np.empty(xr.size), np.empty(xr.size)
        _component_velocities(self.amps, self.omegas, self.ks, self.phases, float(self.depth),
                              float(self.x0), float(tt), xr,
                              np.ascontiguousarray(np.broadcast_to(zz, x.shape).ravel()), uf, wf)
        u += r * uf.reshape(x.shape)
        w += r * wf.reshape(x.shape)
        if self.stokes2:
            k, om, H = float(self.ks[0]), float(self.omegas[0]), self.stokes2
            th = 2.0 * (om * tt + float(self.phases[0]) - k * (x - self.x0))
            f = r * r * 3.0 / 16.0 * H * H * om * k / math.sinh(k * self.depth) ** 4
            u += f * np.cosh(2 * k * zz) * np.cos(th)
            w -= f * np.sinh(2 * k * zz) * np.sin(th)
        return u, w
