"""The solitary-wave piston: ``wave = "solitary"``.

Two motions (``wavemaker.motion``):

- ``"exact"`` (the default preset's): the paddle moves with the depth-averaged velocity of the
  numerically exact solitary wave of :mod:`coastsph.waves.solitary_exact`.  For any wave of
  permanent form eta(x - c t) continuity gives the volume flux q = c eta exactly, so the water
  column at the paddle moves at U = c eta / (d + eta), eta taken at the paddle's own position
  X(t): dX/dt = c eta(X - x_crest(t)) / (d + eta(...)), integrated once (RK4) into a table.  The
  stroke is the wave's volume over the depth.
- ``"eq17-18"`` (the paper preset's): the paper's Eq. 17-18 (Guizien & Barthelemy 2002), the same
  rule with the first-order (KdV) sech^2 profile and celerity; at H/h = 0.35 it makes a wave
  about 7 % too high with 18 % more volume than the wave asked for (docs/validation/fidelity.md).

The analytic profile is Eq. 14-16 (:func:`coastsph.waves.solitary_profile`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from pydantic import model_validator

from ..config.fields import param
from ..waves.theory import solitary_celerity, solitary_n
from .base import (G, HEIGHT_DESCRIPTION, WAVE_DESCRIPTION, PaddleSite, WaveMaker, WaveMakerConfig,
                   check_height)


class SolitaryConfig(WaveMakerConfig):
    """``[wavemaker]`` with ``wave = "solitary"``: one solitary wave of height H0."""

    wave: Literal["solitary"] = param("solitary", "-", WAVE_DESCRIPTION)
    height: float | None = param(None, "m", HEIGHT_DESCRIPTION, gt=0)
    motion: Literal["exact", "eq17-18"] | None = param(
        None, "-", "piston motion: 'exact' the depth-averaged velocity of the exact solitary wave "
        "(coastsph.waves.solitary_exact), which makes the wave asked for; 'eq17-18' the paper's "
        "Eq. 17-18 (first-order profile; about 7 % too high at H/h = 0.35); unset: the physics "
        "preset's ('exact' for 'coastal', 'eq17-18' for 'paper')")

    @model_validator(mode="after")
    def _needs(self):
        if self.height is None:
            raise ValueError("height: a solitary wave needs a height")
        return self

    def check(self, depth: float, g: float) -> None:
        check_height(self.height, depth)
        if self.height > 0.78 * depth:
            raise ValueError(f"wavemaker.height = {self.height} m: a solitary wave higher than 0.78 h "
                             f"= {0.78 * depth:.4g} m breaks at the paddle")
        if self.motion != "eq17-18" and self.height > EXACT_LIMIT * depth:
            raise ValueError(f"wavemaker.height = {self.height} m: the exact solitary wave is "
                             f"solved up to H/h = {EXACT_LIMIT} ({EXACT_LIMIT * depth:.4g} m); "
                             f"set wavemaker.motion = 'eq17-18' for a higher one")


@dataclass
class SolitaryPiston(WaveMaker):
    """Eq. 17-18: X(t) = (2 H0 / (h0 beta)) h0 tanh(beta C t'/2) / (h0 + H0 (1 - tanh^2(beta C t'/2))),
    beta = 2 sqrt(3 H0 / (4 h0^2 (H0 + h0))), C = sqrt(g (H0 + h0)), shifted so that the paddle
    starts at rest at t = start (t' = t - start - t_half, with tanh(-beta C t_half / 2) = -0.999)
    and moves forward by the stroke S = 4 sqrt(H0 (H0 + h0) / 3)."""

    height: float
    depth: float
    start: float = 0.0
    g: float = G

    config = SolitaryConfig

    @classmethod
    def from_config(cls, cfg: SolitaryConfig, site: PaddleSite) -> "SolitaryPiston":
        maker = ExactSolitaryPiston if (cfg.motion or "exact") == "exact" else cls
        return maker(cfg.height, site.depth, start=cfg.start_time, g=site.g, **site.rest(cfg.type))

    def __post_init__(self):
        if self.arm is None:
            self.arm = self.depth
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

    @property
    def max_excursion(self) -> float:
        return self.stroke

    @property
    def max_backward_excursion(self) -> float:
        return 0.0                       # the piston only moves forward

    def motion(self, t):
        tp = t - self.start - self.t_half
        if t <= self.start:
            return 0.0, 0.0
        d = 1e-6
        X = self._X(tp) - self.x0
        U = (self._X(tp + d) - self._X(tp - d)) / (2 * d)
        return X, U


EXACT_LIMIT = 0.75   # the exact solver's largest H/h (coastsph.waves.solitary_exact.solve)
TAIL = 1.0e-3        # the paddle starts (and stops) where eta is this fraction of H
TABLE_STEPS = 4000   # RK4 steps of the paddle's table


@lru_cache(maxsize=16)
def _exact_table(height: float, depth: float, g: float):
    """The paddle's table for the exact wave of ``height`` on ``depth``: (c, s0, tau, X, U,
    volume) = the celerity (m/s), how far behind the paddle the crest starts (m), the table's
    times from the paddle's start (s), positions (m) and velocities (m/s), and the wave's volume
    per metre (m^2)."""
    from ..waves.solitary_exact import solve
    wave = solve(height, depth, g)
    c = wave.celerity
    s = np.linspace(-wave.half_length, wave.half_length, 40001)
    eta = wave.elevation(s)
    # where the front of the wave is TAIL of its height: the crest starts this far behind
    front = s[(s > 0) & (eta >= TAIL * height)]
    s0 = float(front.max()) if front.size else wave.half_length
    volume = float(np.sum(0.5 * (eta[1:] + eta[:-1]) * np.diff(s)))
    duration = (2.0 * s0 + volume / depth) / c

    def rate(tau, X):
        e = np.interp(X + s0 - c * tau, s, eta)
        return c * e / (depth + e)

    tau = np.linspace(0.0, duration, TABLE_STEPS + 1)
    X = np.zeros_like(tau)
    dt = tau[1] - tau[0]
    for i in range(TABLE_STEPS):
        t0, x0 = tau[i], X[i]
        k1 = rate(t0, x0)
        k2 = rate(t0 + dt / 2, x0 + dt * k1 / 2)
        k3 = rate(t0 + dt / 2, x0 + dt * k2 / 2)
        k4 = rate(t0 + dt, x0 + dt * k3)
        X[i + 1] = x0 + dt * (k1 + 2 * k2 + 2 * k3 + k4) / 6
    U = np.array([rate(t, x) for t, x in zip(tau, X)])
    return c, s0, tau, X, U, volume


@dataclass
class ExactSolitaryPiston(SolitaryPiston):
    """A piston moving with the depth-averaged velocity c eta / (d + eta) of the exact solitary
    wave at its own position (``motion = "exact"``): the wave it makes is the exact wave of the
    height asked for, up to what the particles do with it.  The crest of the wave the motion
    follows starts where its front is 1e-3 H at the paddle; the paddle stops when the wave has
    passed it (its stroke is the wave's volume per metre over the depth)."""

    def __post_init__(self):
        if self.arm is None:
            self.arm = self.depth
        self.c, self.s0, self._tau, self._X, self._U, self.volume = _exact_table(
            float(self.height), float(self.depth), float(self.g))
        k = int(np.argmax(self._U))
        self.t_half = float(self._tau[k])

    @property
    def stroke(self) -> float:
        return float(self._X[-1])

    def motion(self, t):
        tau = t - self.start
        if tau <= 0.0:
            return 0.0, 0.0
        if tau >= self._tau[-1]:
            return float(self._X[-1]), 0.0
        # cubic Hermite between the RK4 nodes, with the ODE's velocities as the slopes
        dt = self._tau[1] - self._tau[0]
        i = min(int(tau / dt), len(self._tau) - 2)
        a = (tau - self._tau[i]) / dt
        x0, x1 = self._X[i], self._X[i + 1]
        u0, u1 = self._U[i] * dt, self._U[i + 1] * dt
        h00, h10 = 2 * a**3 - 3 * a**2 + 1, a**3 - 2 * a**2 + a
        h01, h11 = -2 * a**3 + 3 * a**2, a**3 - a**2
        X = h00 * x0 + h10 * u0 + h01 * x1 + h11 * u1
        dX = ((6 * a**2 - 6 * a) * x0 + (3 * a**2 - 4 * a + 1) * u0
              + (-6 * a**2 + 6 * a) * x1 + (3 * a**2 - 2 * a) * u1) / dt
        return float(X), float(dX)
