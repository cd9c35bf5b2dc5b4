"""Wave makers: paddle motions for moving boundary particles (the case's ``[wavemaker]``).

Each is a motion in the sense of :mod:`coastsph.motion`: ``state(t, xref, zref) -> (x, z, u, w)``
for the paddle particles, whose rest positions are ``xref, zref``; ``displacement(t)`` is the
paddle (or, for a flap, the still-water-level) excursion X(t) in m.

- :class:`SolitaryPiston` - the paper's Eq. 17-18 (Guizien & Barthelemy 2002), a piston stroke
  that makes a solitary wave of height H0 in depth h0; the analytic profile is Eq. 14-16
  (:func:`coastsph.waves.solitary_profile`).
- :class:`RegularPaddle` - regular waves of height H and period T, piston or flap, first-order
  wave-maker theory (Biesel transfer function from the linear dispersion relation), a smooth
  ramp over ``ramp_periods``, and optionally the second-order correction of Madsen (1971) that
  suppresses the spurious free second harmonic (piston only).
- :class:`FilePaddle` - a paddle signal read from a file of time (s) and displacement (m).
- :class:`ActiveAbsorption` - wraps a piston motion and adds the correction velocity
  U_c = sqrt(g/h) (eta_target - eta_measured) from the surface elevation measured just in front
  of the paddle (the shallow-water form of the active absorption of Schaffer & Klopman 2000), so
  that waves reflected back to the paddle are absorbed instead of re-reflected.

To add a wave maker: write a class with ``state`` and ``displacement`` here and name it in
:func:`make_wavemaker`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .waves.theory import (flap_transfer, piston_transfer, solitary_celerity, solitary_n,
                           wavenumber)

G = 9.81


def ramp(t: float, duration: float) -> tuple[float, float]:
    """Smooth ramp r(t) = (1 - cos(pi t / duration)) / 2 on [0, duration], 1 after; and dr/dt."""
    if duration <= 0 or t >= duration:
        return 1.0, 0.0
    if t <= 0:
        return 0.0, 0.0
    a = math.pi / duration
    return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t)


class _Paddle:
    """Rigid piston (type 'piston') or a flap hinged at (x_hinge, z_hinge) (type 'flap') whose
    still-water-level point moves by X(t)."""

    kind: str = "piston"
    x_hinge: float = 0.0
    z_hinge: float = 0.0
    arm: float = 1.0          # still-water level above the hinge (m)

    def motion(self, t: float) -> tuple[float, float]:  # X(t), dX/dt
        raise NotImplementedError

    def displacement(self, t: float) -> float:
        return self.motion(t)[0]

    def state(self, t, xref, zref):
        X, U = self.motion(t)
        if self.kind == "piston":
            return xref + X, zref.copy(), np.full(xref.shape, U), np.zeros(xref.shape)
        # flap: rotate about the hinge by theta = atan(X / arm)
        th = math.atan2(X, self.arm)
        dth = U * self.arm / (self.arm ** 2 + X ** 2)
        rx, rz = xref - self.x_hinge, zref - self.z_hinge
        c, s = math.cos(th), math.sin(th)
        x = self.x_hinge + rx * c + rz * s
        z = self.z_hinge - rx * s + rz * c
        return x, z, dth * (z - self.z_hinge), -dth * (x - self.x_hinge)


@dataclass
class SolitaryPiston(_Paddle):
    """Eq. 17-18: X(t) = (2 H0 / (h0 beta)) h0 tanh(beta C t'/2) / (h0 + H0 (1 - tanh^2(beta C t'/2))),
    beta = 2 sqrt(3 H0 / (4 h0^2 (H0 + h0))), C = sqrt(g (H0 + h0)), shifted so that the paddle
    starts at rest at t = start (t' = t - start - t_half, with tanh(-beta C t_half / 2) = -0.999)
    and moves forward by the stroke S = 4 sqrt(H0 (H0 + h0) / 3)."""

    height: float
    depth: float
    start: float = 0.0
    g: float = G

    def __post_init__(self):
        self.beta = 2.0 * solitary_n(self.height, self.depth)
        self.c = solitary_celerity(self.height, self.depth, self.g)
        self.t_half = 2.0 * math.atanh(0.999) / (self.beta * self.c)
        self.x0 = self._X(-self.t_half)

    def _X(self, tp: float) -> float:
        H, h = self.height, self.depth
        th = math.tanh(0.5 * self.beta * self.c * tp)
        return (2.0 * H / (h * self.beta)) * h * th / (h + H * (1.0 - th * th))

    @property
    def stroke(self) -> float:
        return self._X(1e9) - self.x0

    @property
    def crest_time(self) -> float:
        """Time (s) at which the paddle moves fastest (the crest leaves the paddle)."""
        return self.start + self.t_half

    def motion(self, t):
        tp = t - self.start - self.t_half
        if t <= self.start:
            return 0.0, 0.0
        d = 1e-6
        X = self._X(tp) - self.x0
        U = (self._X(tp + d) - self._X(tp - d)) / (2 * d)
        return X, U


@dataclass
class RegularPaddle(_Paddle):
    """X(t) = r(t) [S/2 sin(w t) + S2/2 sin(2 w t)], S = H / (H/S)(kh) (piston or flap transfer
    function), r the ramp over ``ramp_periods``; with ``order = 2`` (piston) Madsen's (1971)
    second-order stroke S2/2 = H^2/(32 h) (3 cosh kh / sinh^3 kh - 2 / m1), m1 = H/S, as used by
    DualSPHysics (Altomare et al. 2017)."""

    height: float
    period: float
    depth: float
    ramp_periods: float = 2.0
    order: int = 1
    kind: str = "piston"
    start: float = 0.0
    g: float = G

    def __post_init__(self):
        self.omega = 2.0 * math.pi / self.period
        self.k = wavenumber(self.omega, self.depth, self.g)
        kh = self.k * self.depth
        self.transfer = piston_transfer(kh) if self.kind == "piston" else flap_transfer(kh)
        self.stroke = self.height / self.transfer
        self.a2 = 0.0
        if self.order == 2:
            self.a2 = self.height ** 2 / (32.0 * self.depth) * (
                3.0 * math.cosh(kh) / math.sinh(kh) ** 3 - 2.0 / self.transfer)
        self.arm = self.depth

    def motion(self, t):
        tt = t - self.start
        if tt <= 0:
            return 0.0, 0.0
        r, dr = ramp(tt, self.ramp_periods * self.period)
        w = self.omega
        a1 = 0.5 * self.stroke
        f = a1 * math.sin(w * tt) + self.a2 * math.sin(2 * w * tt)
        df = a1 * w * math.cos(w * tt) + 2 * w * self.a2 * math.cos(2 * w * tt)
        return r * f, dr * f + r * df

    def target_elevation(self, t: float) -> float:
        """First-order surface elevation the paddle makes at its face (m)."""
        tt = t - self.start
        if tt <= 0:
            return 0.0
        return ramp(tt, self.ramp_periods * self.period)[0] * 0.5 * self.height * math.cos(self.omega * tt)

    @property
    def amplitude(self) -> float:
        return 0.5 * self.stroke + abs(self.a2)


@dataclass
class FilePaddle(_Paddle):
    """Displacement X(t) (m) interpolated linearly in a table of (time s, X m); velocity from
    the table's slopes; at rest (X(t0)) before the first time and held after the last."""

    times: np.ndarray
    values: np.ndarray
    kind: str = "piston"

    def __post_init__(self):
        self.slopes = np.diff(self.values) / np.diff(self.times)

    def motion(self, t):
        ts = self.times
        if t <= ts[0] or t >= ts[-1]:
            return float(np.interp(t, ts, self.values)) - float(self.values[0]), 0.0
        i = int(np.searchsorted(ts, t, side="right")) - 1
        return float(np.interp(t, ts, self.values)) - float(self.values[0]), float(self.slopes[i])

    @property
    def amplitude(self) -> float:
        return float(np.max(np.abs(self.values - self.values[0])))


@dataclass
class ActiveAbsorption(_Paddle):
    """A piston whose motion is the target motion plus an absorbing correction
    X_c(t) = int U_c dt, U_c = sqrt(g/h) (eta_target - eta_measured); eta is measured after each
    step as the top of the water within ``window`` (m) in front of the paddle."""

    target: object
    depth: float
    level: float
    spacing: float
    g: float = G
    xc: float = 0.0
    uc: float = 0.0
    history: list = field(default_factory=list)

    def motion(self, t):
        X, U = self.target.motion(t)
        return X + self.xc, U + self.uc

    def get_state(self):
        return {"xc": self.xc, "uc": self.uc}

    def set_state(self, st):
        self.xc, self.uc = float(st["xc"]), float(st["uc"])

    def after_step(self, model, dt: float, face_x: float) -> None:
        p = model.particles
        sel = (p.kind == 0) & (p.x > face_x) & (p.x < face_x + 3.0 * self.spacing)
        if not np.any(sel):
            return
        eta = float(p.z[sel].max()) + 0.5 * self.spacing - self.level
        uc = math.sqrt(self.g / self.depth) * (self.target.target_elevation(model.time) - eta)
        self.xc += 0.5 * (self.uc + uc) * dt
        self.uc = uc
        self.history.append((model.time, eta, self.xc))


def make_wavemaker(cfg, depth: float, level: float, spacing: float, x_face: float, z_bed: float,
                   g: float = G):
    """The motion object for a ``[wavemaker]`` table (see :class:`coastsph.params.WaveMakerConfig`)."""
    if cfg.wave == "solitary":
        m = SolitaryPiston(cfg.height, depth, start=cfg.start_time, g=g)
    elif cfg.wave == "regular":
        m = RegularPaddle(cfg.height, cfg.period, depth, cfg.ramp_periods, cfg.order, cfg.type,
                          start=cfg.start_time, g=g)
    else:
        d = np.loadtxt(cfg.file, comments="#", ndmin=2)
        m = FilePaddle(d[:, 0] + cfg.start_time, d[:, 1], kind=cfg.type)
    m.kind = cfg.type
    m.x_hinge, m.z_hinge, m.arm = x_face, z_bed, level - z_bed
    if cfg.active_absorption:
        a = ActiveAbsorption(m, depth, level, spacing, g=g)
        a.kind = "piston"
        return a
    return m
